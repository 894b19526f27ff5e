/* Diagnostics: energy and dissipation by Parseval, divergence and the
 * physical fields by inverse transforms into the work arrays. */
#include "cfd/backend.h"

/* Σ_k w_k |k|^(2 power) |û_k|² over all ranks (backend.h: spectral_sum). */
static double spectral_sum(const ft_ns_solver *s, int power)
{
    double sum = s->be->spectral_sum(s, s->uhat, power);
    ft_fft_sum(s->fft, &sum, 1);
    return sum;
}

double ft_ns_energy(const ft_ns_solver *s) { return 0.5 * spectral_sum(s, 0); }

double ft_ns_dissipation(const ft_ns_solver *s) { return s->opt.nu * spectral_sum(s, 1); }

/* max |f| over all ranks' physical points of a field. */
static double max_abs(const ft_ns_solver *s, const ft_real *f)
{
    double m = s->be->max_abs(s, f);
    ft_fft_max(s->fft, &m, 1);
    return m;
}

ft_status ft_ns_max_divergence(ft_ns_solver *s, double *div_max, ft_error *err)
{
    (void)err;
    s->work_ready = 0;
    s->be->divergence_hat(s, s->uhat, s->work1[0]);
    s->be->backward(s, s->work1[0], FT_FFT_EVEN); /* ∇·u: a scalar */
    *div_max = max_abs(s, s->work1[0]);
    return FT_OK;
}

ft_status ft_ns_get_velocity(ft_ns_solver *s, double *const u[3], double *const vort[3],
                             ft_error *err)
{
    if (!u)
        return ft_error_set(err, FT_EINVAL, "cfd: get_velocity needs output arrays");
    s->work_ready = 0;
    for (int c = 0; c < 3; c++)
        s->be->field_copy(s, s->work1[c], s->uhat[c]);
    if (vort)
        s->be->curl_hat(s, s->uhat, s->work2, NULL);
    for (int c = 0; c < 3; c++) {
        s->be->backward(s, s->work1[c], ft_ns_polar(c));
        ft_ns_rows_to_host(s, s->work1[c], 1.0, 0, u[c]);
        if (vort) {
            s->be->backward(s, s->work2[c], ft_ns_axial(c));
            ft_ns_rows_to_host(s, s->work2[c], 1.0, 0, vort[c]);
        }
    }
    return FT_OK;
}
