/* The CPU backend's Fourier-space passes of the output and diagnostics
 * code (backend.h: pressure_hat, laplacian_hat, spectral_sum), moved here
 * unchanged from fields_output.c, surface_split.c and diagnostics.c. The
 * step's own (curl, divergence, projection) are in projection.c, the
 * right-hand side's finish in rhs.c. */
#include "cfd/kernels_cpu.h"
#include "cfd/omp.h"

/* out ← Π̂ = −i kd·N̂ / |kd|² from work2 = FFT(N) (unnormalised, not yet
 * truncated): N̂ = D work2 / N; zero at k = 0 and on the discarded modes
 * (cfd/fields_output.h). */
void ft_ns_cpu_pressure_hat(const ft_ns_solver *s, ft_real *out)
{
    const ft_fft_layout *L = s->layout;
    const ft_ns_grid *g = &s->grid;
    ft_real *const *nl = s->work2;
    const double norm = s->inv_points;
    FT_NS_FOREACH_ROW(L, s->opt.threads, row, jy, kz) {
        for (int i = 0; i < L->nkx; i++) {
            size_t m = 2 * (row + i);
            const double k[3] = {g->kd[0][i], g->kd[1][jy], g->kd[2][kz]};
            const double k2 = k[0] * k[0] + k[1] * k[1] + k[2] * k[2];
            const double keep = g->keep[0][i] * g->keep[1][jy] * g->keep[2][kz];
            double a = 0.0, b = 0.0; /* k·N̂ = a + i b */
            for (int c = 0; c < 3; c++) {
                a += k[c] * nl[c][m];
                b += k[c] * nl[c][m + 1];
            }
            /* −i (a + i b) / k2 = (b − i a) / k2 */
            const double scale = (keep != 0.0 && k2 > 0.0) ? norm / k2 : 0.0;
            out[m] = scale * b;
            out[m + 1] = -scale * a;
        }
    }
}

/* out ← −ν kd² u: the Fourier coefficients of ν ∇²u. */
void ft_ns_cpu_laplacian_hat(const ft_ns_solver *s, const ft_real *u, ft_real *out)
{
    const ft_fft_layout *L = s->layout;
    const ft_ns_grid *g = &s->grid;
    const double nu = s->opt.nu;
    FT_NS_FOREACH_ROW(L, s->opt.threads, row, jy, kz) {
        const double ky = g->kd[1][jy], kzv = g->kd[2][kz];
        for (int i = 0; i < L->nkx; i++) {
            size_t m = 2 * (row + i);
            const double kx = g->kd[0][i];
            const double a = -nu * (kx * kx + ky * ky + kzv * kzv);
            out[m] = a * u[m];
            out[m + 1] = a * u[m + 1];
        }
    }
}

/* Σ_k w_k |k|^(2 power) |û_k|² over the half spectrum, w the Hermitian
 * weight (grid.h), times the mirror weight on a half box, this rank's
 * modes: with û = FFT(u)/N, Parseval gives ⟨|u|²⟩ = Σ_k |û_k|². */
double ft_ns_cpu_spectral_sum(const ft_ns_solver *s, ft_real *const f[3], int power)
{
    const ft_fft_layout *L = s->layout;
    const ft_ns_grid *g = &s->grid;
    double sum = 0.0;
    FT_NS_FOREACH_ROW_WITH(L, s->opt.threads, reduction(+: sum), row, jy, kz) {
        double kyz2 = g->k[1][jy] * g->k[1][jy] + g->k[2][kz] * g->k[2][kz];
        for (int i = 0; i < L->nkx; i++) {
            size_t m = 2 * (row + i);
            double a2 = 0.0;
            for (int c = 0; c < 3; c++) {
                const double re = f[c][m], im = f[c][m + 1]; /* in double */
                a2 += re * re + im * im;
            }
            double w = ft_ns_hermitian_weight(i, L->n[0]) * ft_ns_mirror_weight(g, jy);
            if (power == 1)
                w *= kyz2 + g->k[0][i] * g->k[0][i];
            sum += w * a2;
        }
    }
    return sum;
}
