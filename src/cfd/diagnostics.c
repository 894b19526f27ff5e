/* Diagnostics: energy and dissipation by Parseval, divergence and the
 * physical fields by inverse transforms into the work arrays. */
#include <math.h>
#include <string.h>

#include "cfd/omp.h"
#include "cfd/projection.h"
#include "cfd/solver.h"

/* Σ_k w_k |k|^(2 power) |û_k|² over the half spectrum, w the Hermitian
 * weight (grid.h), times the mirror weight on a half box: with û = FFT(u)/N, Parseval gives ⟨|u|²⟩ = Σ_k |û_k|². */
static double spectral_sum(const ft_ns_solver *s, int power)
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
                const double re = s->uhat[c][m], im = s->uhat[c][m + 1]; /* in double */
                a2 += re * re + im * im;
            }
            double w = ft_ns_hermitian_weight(i, L->n[0]) * ft_ns_mirror_weight(g, jy);
            if (power == 1)
                w *= kyz2 + g->k[0][i] * g->k[0][i];
            sum += w * a2;
        }
    }
    ft_fft_sum(s->fft, &sum, 1);
    return sum;
}

double ft_ns_energy(const ft_ns_solver *s) { return 0.5 * spectral_sum(s, 0); }

double ft_ns_dissipation(const ft_ns_solver *s) { return s->opt.nu * spectral_sum(s, 1); }

/* max |f| over this rank's physical points of a field, then all ranks. */
static double max_abs(const ft_ns_solver *s, const ft_real *f)
{
    const ft_fft_layout *L = s->layout;
    double m = 0.0;
    FT_OMP(parallel for collapse(2) schedule(static) num_threads(s->opt.threads) reduction(max: m))
    for (int k = 0; k < L->nz_local; k++)
        for (int j = 0; j < L->n[1]; j++) {
            const ft_real *r = f + ((size_t)k * L->n[1] + j) * L->px;
            for (int i = 0; i < L->n[0]; i++)
                m = fmax(m, fabs(r[i]));
        }
    ft_fft_max(s->fft, &m, 1);
    return m;
}

ft_status ft_ns_max_divergence(ft_ns_solver *s, double *div_max, ft_error *err)
{
    (void)err;
    s->work_ready = 0;
    ft_ns_divergence_hat(s, s->uhat, s->work1[0]);
    ft_fft_backward_parity(s->fft, s->work1[0], FT_FFT_EVEN); /* ∇·u: a scalar */
    *div_max = max_abs(s, s->work1[0]);
    return FT_OK;
}

/* Copy the unpadded local rows of physical field f into out. */
static void copy_out(const ft_ns_solver *s, const ft_real *f, double *out)
{
    const ft_fft_layout *L = s->layout;
    for (int k = 0; k < L->nz_local; k++)
        for (int j = 0; j < L->n[1]; j++) {
            const ft_real *src = f + ((size_t)k * L->n[1] + j) * L->px;
            double *dst = out + ((size_t)k * L->n[1] + j) * L->n[0];
            for (int i = 0; i < L->n[0]; i++)
                dst[i] = src[i];
        }
}

ft_status ft_ns_get_velocity(ft_ns_solver *s, double *const u[3], double *const vort[3],
                             ft_error *err)
{
    if (!u)
        return ft_error_set(err, FT_EINVAL, "cfd: get_velocity needs output arrays");
    const size_t bytes = s->layout->field_doubles * sizeof(ft_real);
    s->work_ready = 0;
    for (int c = 0; c < 3; c++)
        memcpy(s->work1[c], s->uhat[c], bytes);
    if (vort)
        ft_ns_curl_hat(s, s->uhat, s->work2, NULL);
    for (int c = 0; c < 3; c++) {
        ft_fft_backward_parity(s->fft, s->work1[c], ft_ns_polar(c));
        copy_out(s, s->work1[c], u[c]);
        if (vort) {
            ft_fft_backward_parity(s->fft, s->work2[c], ft_ns_axial(c));
            copy_out(s, s->work2[c], vort[c]);
        }
    }
    return FT_OK;
}
