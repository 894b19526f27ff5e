/* Whole-field Fourier-space operators: projection, divergence, curl
 * (projection.h has the per-mode formulas). */
#include "cfd/projection.h"
#include "cfd/omp.h"

void ft_ns_normalise_truncate_project(const ft_ns_solver *s, ft_real *const f[3])
{
    const ft_fft_layout *L = s->layout;
    const ft_ns_grid *g = &s->grid;
    const double norm = s->inv_points;
    FT_NS_FOREACH_ROW(L, s->opt.threads, row, jy, kz) {
        for (int i = 0; i < L->nkx; i++) {
            size_t m = 2 * (row + i);
            double re[3], im[3];
            double scale = norm * g->keep[0][i] * g->keep[1][jy] * g->keep[2][kz];
            for (int c = 0; c < 3; c++) {
                re[c] = scale * f[c][m];
                im[c] = scale * f[c][m + 1];
            }
            double k[3] = {g->kd[0][i], g->kd[1][jy], g->kd[2][kz]};
            ft_ns_project_mode(k, k[0] * k[0] + k[1] * k[1] + k[2] * k[2], re, im);
            for (int c = 0; c < 3; c++) {
                f[c][m] = re[c];
                f[c][m + 1] = im[c];
            }
        }
    }
}

void ft_ns_divergence_hat(const ft_ns_solver *s, ft_real *const f[3], ft_real *out)
{
    const ft_fft_layout *L = s->layout;
    const ft_ns_grid *g = &s->grid;
    FT_NS_FOREACH_ROW(L, s->opt.threads, row, jy, kz) {
        for (int i = 0; i < L->nkx; i++) {
            size_t m = 2 * (row + i);
            double k[3] = {g->kd[0][i], g->kd[1][jy], g->kd[2][kz]};
            double dr = 0.0, di = 0.0;
            for (int c = 0; c < 3; c++) {
                dr -= k[c] * f[c][m + 1]; /* i k (a + i b) = −k b + i k a */
                di += k[c] * f[c][m];
            }
            out[m] = dr;
            out[m + 1] = di;
        }
    }
}

void ft_ns_curl_hat(const ft_ns_solver *s, ft_real *const f[3], ft_real *const out[3],
                    ft_real *const copy[3])
{
    const ft_fft_layout *L = s->layout;
    const ft_ns_grid *g = &s->grid;
    FT_NS_FOREACH_ROW(L, s->opt.threads, row, jy, kz) {
        for (int i = 0; i < L->nkx; i++) {
            size_t m = 2 * (row + i);
            double k[3] = {g->kd[0][i], g->kd[1][jy], g->kd[2][kz]};
            double re[3], im[3], ore[3], oim[3];
            for (int c = 0; c < 3; c++) {
                re[c] = f[c][m];
                im[c] = f[c][m + 1];
            }
            ft_ns_curl_mode(k, re, im, ore, oim);
            for (int c = 0; c < 3; c++) {
                if (copy) {
                    copy[c][m] = re[c];
                    copy[c][m + 1] = im[c];
                }
                out[c][m] = ore[c];
                out[c][m + 1] = oim[c];
            }
        }
    }
}
