/* Right-hand side: nonlinear term, penalization, vorticity sponge (rhs.h). */
#include <math.h>
#include <string.h>

#include "cfd/backend.h"
#include "cfd/forces.h"
#include "cfd/omp.h"
#include "cfd/parts.h"
#include "cfd/rhs.h"

/* work1 = src (unless it is work1), work2 = i k × src: the Fourier
 * coefficients of u and ω, ready for the inverse transforms. */
static void velocity_and_vorticity_hat(ft_ns_solver *s, ft_real *const src[3])
{
    s->be->curl_hat(s, src, s->work2, src[0] != s->work1[0] ? s->work1 : NULL);
}

/* work2 ← N̂, mode by mode (ft_ns_rhs_mode reads work2 and work1 at the
 * same element only, so the result can overwrite work2 in place). */
void ft_ns_rhs_finish(const ft_ns_solver *s)
{
    const ft_fft_layout *L = s->layout;
    const ft_ns_rhs_view v = ft_ns_rhs_view_of(s);
    ft_real *const out[3] = {s->work2[0], s->work2[1], s->work2[2]};
    FT_NS_FOREACH_ROW(L, s->opt.threads, row, jy, kz) {
        for (int i = 0; i < L->nkx; i++) {
            size_t m = 2 * (row + i);
            double re[3], im[3];
            ft_ns_rhs_mode(&v, i, jy, kz, m, re, im);
            for (int c = 0; c < 3; c++) {
                out[c][m] = re[c];
                out[c][m + 1] = im[c];
            }
        }
    }
}

ft_status ft_ns_rhs_prepare(ft_ns_solver *s, double t, ft_real *const src[3], ft_error *err)
{
    s->rhs_count++;
    if (!(s->work_ready && src[0] == s->uhat[0]))
        velocity_and_vorticity_hat(s, src);
    s->work_ready = 0;
    for (int c = 0; c < 3; c++) {
        s->be->backward(s, s->work1[c], ft_ns_polar(c)); /* u */
        s->be->backward(s, s->work2[c], ft_ns_axial(c)); /* ω */
    }
    return t == FT_NS_NO_MASKS ? FT_OK : ft_ns_parts_update(s, t, err);
}

ft_status ft_ns_rhs_complete(ft_ns_solver *s, double t, int want_loads, double pen_dt,
                             ft_error *err)
{
    if (s->nparts > 0 && want_loads >= 0)
        ft_ns_forces_compute(s, t, s->work1, want_loads, pen_dt > 0.0 ? pen_dt : 0.0);
    double usum;
    s->be->nonlinear_pass(s, s->nparts > 0 ? pen_dt : 0.0, s->umax, &usum);
    ft_fft_max(s->fft, s->umax, 3);
    ft_fft_sum(s->fft, &usum, 1);
    if (!isfinite(usum))
        return ft_error_set(err, FT_EDIVERGE,
                            "cfd: the flow diverged at t = %g (step %ld): the velocity is not "
                            "finite (NaN or Inf)",
                            t, s->steps);
    for (int c = 0; c < 3; c++) {
        s->be->forward(s, s->work2[c], ft_ns_polar(c)); /* u × ω + penalty */
        if (s->sponge_on)
            s->be->forward(s, s->work1[c], ft_ns_axial(c)); /* −(χ_sp/C_sp) ω */
        if (pen_dt > 0.0 && s->nparts > 0)
            s->be->forward(s, s->pen[c], ft_ns_polar(c)); /* δ */
    }
    return FT_OK;
}

ft_status ft_ns_rhs_transforms(ft_ns_solver *s, double t, ft_real *const src[3], int want_loads,
                               ft_error *err)
{
    ft_status st = ft_ns_rhs_prepare(s, t, src, err);
    if (st == FT_OK)
        st = ft_ns_rhs_complete(s, t, want_loads, FT_NS_PEN_EXPLICIT, err);
    return st;
}

ft_status ft_ns_rhs(ft_ns_solver *s, double t, ft_real *const src[3], int want_loads,
                    ft_error *err)
{
    ft_status st = ft_ns_rhs_transforms(s, t, src, want_loads, err);
    if (st == FT_OK)
        s->be->rhs_finish(s);
    return st;
}
