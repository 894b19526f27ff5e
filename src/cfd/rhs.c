/* Right-hand side: nonlinear term, penalization, vorticity sponge (rhs.h). */
#include <math.h>
#include <string.h>

#include "cfd/forces.h"
#include "cfd/omp.h"
#include "cfd/parts.h"
#include "cfd/projection.h"
#include "cfd/rhs.h"

/* work1 = src (unless it is work1), work2 = i k × src: the Fourier
 * coefficients of u and ω, ready for the inverse transforms. */
static void velocity_and_vorticity_hat(ft_ns_solver *s, ft_real *const src[3])
{
    ft_ns_curl_hat(s, src, s->work2, src[0] != s->work1[0] ? s->work1 : NULL);
}

/* Penalty on the stretch [*xa, *xb) of the physical row (k, j) that the
 * parts cover, into pen[c n[0] + i]: with pen_dt < 0 the explicit rate
 * −Σ_p (χ_p/C_η)(u − u_s,p); with pen_dt = Δt > 0 the increment δ of the
 * exact penalization over Δt, part after part (so overlapping parts
 * compose exactly instead of overshooting):
 *   u ← u_s,p + (u − u_s,p) e^{−χ_p Δt/C_η},   δ = u_after − u.
 * Returns 0 (and *xa >= *xb) when no part covers the row. */
int ft_ns_penalty_row(const ft_ns_solver *s, int k, int j, size_t row, double pen_dt,
                      double *pen, int *xa, int *xb)
{
    const int nx = s->layout->n[0];
    *xa = nx;
    *xb = 0;
    for (int ip = 0; ip < s->nparts; ip++) {
        const ft_ns_part *p = &s->parts[ip];
        if (ft_ns_part_row(p, s->layout->z0, k, j) < 0)
            continue;
        if (p->box.lo[0] < *xa)
            *xa = p->box.lo[0];
        if (p->box.lo[0] + p->box.count[0] > *xb)
            *xb = p->box.lo[0] + p->box.count[0];
    }
    if (*xa >= *xb)
        return 0;
    for (int c = 0; c < 3; c++)
        memset(pen + (size_t)c * nx + *xa, 0, (size_t)(*xb - *xa) * sizeof(double));
    const double inv_eta = 1.0 / s->opt.c_eta;
    for (int ip = 0; ip < s->nparts; ip++) {
        const ft_ns_part *p = &s->parts[ip];
        long off = ft_ns_part_row(p, s->layout->z0, k, j);
        if (off < 0)
            continue;
        const int x0 = p->box.lo[0], cx = p->box.count[0];
        const double *chi = p->chi + off;
        if (pen_dt > 0.0) {
            const double rate = pen_dt * inv_eta;
            const double *us[3] = {p->us[0] + off, p->us[1] + off, p->us[2] + off};
            for (int i = 0; i < cx; i++) {
                if (chi[i] == 0.0)
                    continue;
                const double keep = ft_ns_split_removed(chi[i] * rate); /* 1 − e^{−χΔt/C_η} */
                for (int c = 0; c < 3; c++) {
                    double *d = pen + (size_t)c * nx + x0 + i;
                    *d += keep * (us[c][i] - (s->work1[c][row + x0 + i] + *d));
                }
            }
            continue;
        }
        for (int c = 0; c < 3; c++) {
            const double *us = p->us[c] + off;
            const ft_real *u = s->work1[c] + row + x0;
            double *pc = pen + (size_t)c * nx + x0;
            for (int i = 0; i < cx; i++)
                pc[i] -= chi[i] * inv_eta * (u[i] - us[i]);
        }
    }
    return 1;
}

/* Physical-space pass over this rank's points: work2 ← u × (ω + 2Ω) + penalty,
 * and with a sponge work1 ← −(χ_sp/C_sp) ω; max |u_a| and Σ|u|² (a NaN
 * or Inf anywhere makes the sum non-finite). With pen_dt > 0 (split
 * scheme) the penalty is instead the exact increment δ (penalty_row): u
 * becomes u^p = u + δ before the products, and δ goes to s->pen (zero
 * outside the parts) for its own transform; pen_dt = 0: no penalty. */
static void nonlinear_pass(ft_ns_solver *s, double pen_dt, double umax[3], double *usum)
{
    const ft_fft_layout *L = s->layout;
    const ft_ns_grid *g = &s->grid;
    const int nx = L->n[0], ny = L->n[1], nzl = L->nz_local, px = L->px;
    ft_real *const *u = s->work1, *const *w = s->work2;
    const int sponge = s->sponge_on;
    const double inv_csp = sponge ? 1.0 / s->opt.c_sponge : 0.0;
    /* u x omega - 2 Omega x u = u x (omega + 2 Omega) (rotating frame) */
    const double f0 = 2.0 * s->opt.frame_rotation[0], f1 = 2.0 * s->opt.frame_rotation[1],
                 f2 = 2.0 * s->opt.frame_rotation[2];
    double m0 = 0.0, m1 = 0.0, m2 = 0.0, sum = 0.0;
    FT_OMP(parallel for collapse(2) schedule(static) num_threads(s->opt.threads)
           reduction(max: m0, m1, m2) reduction(+: sum))
    for (int k = 0; k < nzl; k++)
        for (int j = 0; j < ny; j++) {
            size_t row = ((size_t)k * ny + j) * px;
            double *pen = s->pen_rows + (size_t)ft_omp_thread() * 3 * nx;
            int xa = 0, xb = 0;
            int penalized = s->nparts > 0 && pen_dt != 0.0 &&
                            ft_ns_penalty_row(s, k, j, row, pen_dt, pen, &xa, &xb);
            if (pen_dt > 0.0) {
                for (int c = 0; c < 3; c++) {
                    ft_real *d = s->pen[c] + row;
                    memset(d, 0, (size_t)nx * sizeof(ft_real));
                    for (int i = xa; penalized && i < xb; i++) {
                        d[i] = pen[(size_t)c * nx + i];
                        u[c][row + i] += d[i];
                    }
                }
                penalized = 0; /* δ is not a rate: not added to the products */
            }
            ft_real *u0 = u[0] + row, *u1 = u[1] + row, *u2 = u[2] + row;
            ft_real *w0 = w[0] + row, *w1 = w[1] + row, *w2 = w[2] + row;
            const double sy = g->sponge[1][j], sz = g->sponge[2][L->z0 + k];
            const double chi_yz = sy > sz ? sy : sz;
            /* Plain comparisons, not fmax (a libm call without
             * -ffinite-math-only); NaN is caught by the sum. */
            for (int i = 0; i < nx; i++) {
                double ux = u0[i], uy = u1[i], uz = u2[i];
                double ox = w0[i], oy = w1[i], oz = w2[i];
                double qx = ox + f0, qy = oy + f1, qz = oz + f2;
                w0[i] = uy * qz - uz * qy;
                w1[i] = uz * qx - ux * qz;
                w2[i] = ux * qy - uy * qx;
                if (sponge) {
                    double sx = g->sponge[0][i];
                    double c = -(sx > chi_yz ? sx : chi_yz) * inv_csp;
                    u0[i] = c * ox;
                    u1[i] = c * oy;
                    u2[i] = c * oz;
                }
                double ax = fabs(ux), ay = fabs(uy), az = fabs(uz);
                m0 = ax > m0 ? ax : m0;
                m1 = ay > m1 ? ay : m1;
                m2 = az > m2 ? az : m2;
                sum += ux * ux + uy * uy + uz * uz;
            }
            if (penalized)
                for (int c = 0; c < 3; c++)
                    for (int i = xa; i < xb; i++)
                        w[c][row + i] += pen[(size_t)c * nx + i];
        }
    umax[0] = m0;
    umax[1] = m1;
    umax[2] = m2;
    *usum = sum;
}

/* work2 ← N̂, mode by mode (ft_ns_rhs_mode reads work2 and work1 at the
 * same element only, so the result can overwrite work2 in place). */
void ft_ns_rhs_finish(ft_ns_solver *s)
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
        ft_fft_backward_parity(s->fft, s->work1[c], ft_ns_polar(c)); /* u */
        ft_fft_backward_parity(s->fft, s->work2[c], ft_ns_axial(c)); /* ω */
    }
    return t == FT_NS_NO_MASKS ? FT_OK : ft_ns_parts_update(s, t, err);
}

ft_status ft_ns_rhs_complete(ft_ns_solver *s, double t, int want_loads, double pen_dt,
                             ft_error *err)
{
    if (s->nparts > 0 && want_loads >= 0)
        ft_ns_forces_compute(s, t, s->work1, want_loads, pen_dt > 0.0 ? pen_dt : 0.0);
    double usum;
    nonlinear_pass(s, s->nparts > 0 ? pen_dt : 0.0, s->umax, &usum);
    ft_fft_max(s->fft, s->umax, 3);
    ft_fft_sum(s->fft, &usum, 1);
    if (!isfinite(usum))
        return ft_error_set(err, FT_EDIVERGE,
                            "cfd: the flow diverged at t = %g (step %ld): the velocity is not "
                            "finite (NaN or Inf)",
                            t, s->steps);
    for (int c = 0; c < 3; c++) {
        ft_fft_forward_parity(s->fft, s->work2[c], ft_ns_polar(c)); /* u × ω + penalty */
        if (s->sponge_on)
            ft_fft_forward_parity(s->fft, s->work1[c], ft_ns_axial(c)); /* −(χ_sp/C_sp) ω */
        if (pen_dt > 0.0 && s->nparts > 0)
            ft_fft_forward_parity(s->fft, s->pen[c], ft_ns_polar(c)); /* δ */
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
        ft_ns_rhs_finish(s);
    return st;
}
