/* The CPU backend's physical-space passes (backend.h: nonlinear_pass,
 * relaxation_pass, max_abs): the pointwise products and penalization of
 * rhs.c and stepper_strang.c and the divergence check's maximum, moved
 * here unchanged. */
#include <math.h>
#include <string.h>

#include "cfd/kernels_cpu.h"
#include "cfd/omp.h"
#include "cfd/parts.h"
#include "cfd/rhs.h"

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
void ft_ns_cpu_nonlinear_pass(const ft_ns_solver *s, double pen_dt, double umax[3],
                              double *usum)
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

/* s->pen ← δ of the exact relaxation over tau from the physical u in
 * work1 with the current masks (zero outside the parts). */
void ft_ns_cpu_relaxation_pass(const ft_ns_solver *s, double tau)
{
    const ft_fft_layout *L = s->layout;
    const int nx = L->n[0], ny = L->n[1], nzl = L->nz_local, px = L->px;
    FT_OMP(parallel for collapse(2) schedule(static) num_threads(s->opt.threads))
    for (int k = 0; k < nzl; k++)
        for (int j = 0; j < ny; j++) {
            const size_t row = ((size_t)k * ny + j) * px;
            double *pen = s->pen_rows + (size_t)ft_omp_thread() * 3 * nx;
            int xa = 0, xb = 0;
            const int covered = ft_ns_penalty_row(s, k, j, row, tau, pen, &xa, &xb);
            for (int c = 0; c < 3; c++) {
                ft_real *d = s->pen[c] + row;
                memset(d, 0, (size_t)nx * sizeof(ft_real));
                for (int i = xa; covered && i < xb; i++)
                    d[i] = pen[(size_t)c * nx + i];
            }
        }
}

/* max |f| over this rank's physical points of a field. */
double ft_ns_cpu_max_abs(const ft_ns_solver *s, const ft_real *f)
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
    return m;
}
