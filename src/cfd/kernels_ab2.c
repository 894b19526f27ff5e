/* The CPU backend's IF-AB2 updates (backend.h: ab2_update, add_penalty,
 * heun_predict, heun_correct): the Fourier-space passes of stepper.c (its
 * comment gives the scheme), moved here unchanged, so that the stepper
 * only orders the backend's entries. RK3_SPLIT's are in kernels_rk3.c. */
#include <string.h>

#include "cfd/kernels_cpu.h"
#include "cfd/omp.h"
#include "cfd/projection.h"
#include "cfd/rhs.h"

/* Integrating factor of mode (i, jy, kz) for the Δt of grid->decay. */
static inline double decay(const ft_ns_grid *g, int i, int jy, int kz)
{
    return g->decay[0][i] * g->decay[1][jy] * g->decay[2][kz];
}

/* P D δ̂ / N at Fourier element m of the row (jy, kz): the penalization
 * increment of the split scheme (s->pen holds FFT(δ)), truncated by the 2/3
 * rule and projected; its k = 0 part (the momentum the parts gave the
 * fluid) is kept, as the explicit penalty's is. */
static inline void penalty_mode(const ft_ns_solver *s, int i, int jy, int kz, size_t m,
                                double re[3], double im[3])
{
    const ft_ns_grid *g = &s->grid;
    if (g->keep[0][i] * g->keep[1][jy] * g->keep[2][kz] == 0.0) {
        re[0] = re[1] = re[2] = im[0] = im[1] = im[2] = 0.0;
        return;
    }
    for (int c = 0; c < 3; c++) {
        re[c] = s->inv_points * s->pen[c][m];
        im[c] = s->inv_points * s->pen[c][m + 1];
    }
    const double k[3] = {g->kd[0][i], g->kd[1][jy], g->kd[2][kz]};
    const double k2 = k[0] * k[0] + k[1] * k[1] + k[2] * k[2];
    ft_ns_project_mode(k, k2, re, im);
}

/* û ← û + P D δ̂ on every mode (the split scheme's penalization step,
 * before a start step). */
void ft_ns_cpu_add_penalty(const ft_ns_solver *s)
{
    const ft_fft_layout *L = s->layout;
    FT_NS_FOREACH_ROW(L, s->opt.threads, row, jy, kz) {
        for (int i = 0; i < L->nkx; i++) {
            size_t m = 2 * (row + i);
            double re[3], im[3];
            penalty_mode(s, i, jy, kz, m, re, im);
            for (int c = 0; c < 3; c++) {
                s->uhat[c][m] += re[c];
                s->uhat[c][m + 1] += im[c];
            }
        }
    }
}

/* The AB2 update in one pass over the modes, straight from the
 * transforms ft_ns_rhs_transforms left (N̂ is never stored):
 *   û ← E (û + b10 N̂ + b11 Ñ),  Ñ ← E N̂,
 * and work1 ← û, work2 ← i k × û, the input of the next step's inverse
 * transforms (work_ready). û, N̂ and Ñ vanish outside the 2/3-rule cube
 * (projection.h), so there the pass only clears work1 and work2: 70 % of
 * the modes cost two writes instead of five reads and six writes. */
void ft_ns_cpu_ab2_update(const ft_ns_solver *s, double b10, double b11, int split)
{
    const ft_fft_layout *L = s->layout;
    const ft_ns_grid *g = &s->grid;
    const ft_ns_rhs_view v = ft_ns_rhs_view_of(s);
    ft_real *const uh[3] = {s->uhat[0], s->uhat[1], s->uhat[2]};
    ft_real *const np[3] = {s->nprev[0], s->nprev[1], s->nprev[2]};
    ft_real *const w1[3] = {s->work1[0], s->work1[1], s->work1[2]};
    ft_real *const w2[3] = {s->work2[0], s->work2[1], s->work2[2]};
    const double *const ex = g->decay[0], *const ey = g->decay[1], *const ez = g->decay[2];
    const double *const kx = g->kd[0], *const ky = g->kd[1], *const kz_ = g->kd[2];
    FT_NS_FOREACH_ROW(L, s->opt.threads, row, jy, kz) {
        const double eyz = ey[jy] * ez[kz];
        const int kept = (g->keep[1][jy] * g->keep[2][kz] != 0.0) ? g->kept_x : 0;
        for (int c = 0; c < 3; c++) {
            memset(w1[c] + 2 * (row + kept), 0, 2 * (size_t)(L->nkx - kept) * sizeof(ft_real));
            memset(w2[c] + 2 * (row + kept), 0, 2 * (size_t)(L->nkx - kept) * sizeof(ft_real));
        }
        for (int i = 0; i < kept; i++) {
            size_t m = 2 * (row + i);
            double nre[3], nim[3], ure[3], uim[3], ore[3], oim[3];
            ft_ns_rhs_mode(&v, i, jy, kz, m, nre, nim);
            const double e = ex[i] * eyz;
            if (split) { /* û^p = û^n + P D δ̂: the penalization step */
                double pre[3], pim[3];
                penalty_mode(s, i, jy, kz, m, pre, pim);
                for (int c = 0; c < 3; c++) {
                    uh[c][m] += pre[c];
                    uh[c][m + 1] += pim[c];
                }
            }
            for (int c = 0; c < 3; c++) {
                ure[c] = e * (uh[c][m] + b10 * nre[c] + b11 * np[c][m]);
                uim[c] = e * (uh[c][m + 1] + b10 * nim[c] + b11 * np[c][m + 1]);
                np[c][m] = e * nre[c];
                np[c][m + 1] = e * nim[c];
                uh[c][m] = w1[c][m] = ure[c];
                uh[c][m + 1] = w1[c][m + 1] = uim[c];
                /* the curl of the stored û: in single precision the
                 * rounded value, as a restored or re-evaluated state
                 * computes it (resumes stay bit for bit); in double the
                 * same number */
                ure[c] = uh[c][m];
                uim[c] = uh[c][m + 1];
            }
            const double k[3] = {kx[i], ky[jy], kz_[kz]};
            ft_ns_curl_mode(k, ure, uim, ore, oim);
            for (int c = 0; c < 3; c++) {
                w2[c][m] = ore[c];
                w2[c][m + 1] = oim[c];
            }
        }
    }
}

/* Heun stage 1: work1 ← û* = E (û + Δt N̂),  nprev ← E N̂. */
void ft_ns_cpu_heun_predict(const ft_ns_solver *s, double dt)
{
    const ft_fft_layout *L = s->layout;
    const ft_ns_grid *g = &s->grid;
    FT_NS_FOREACH_ROW(L, s->opt.threads, row, jy, kz) {
        for (int c = 0; c < 3; c++) {
            const ft_real *u = s->uhat[c] + 2 * row, *nn = s->work2[c] + 2 * row;
            ft_real *star = s->work1[c] + 2 * row, *np = s->nprev[c] + 2 * row;
            for (int i = 0; i < 2 * L->nkx; i++) {
                double e = decay(g, i / 2, jy, kz);
                star[i] = e * (u[i] + dt * nn[i]);
                np[i] = e * nn[i];
            }
        }
    }
}

/* Heun stage 2: û ← E û + Δt/2 (nprev + N̂*)  (N̂* in work2). */
void ft_ns_cpu_heun_correct(const ft_ns_solver *s, double dt)
{
    const ft_fft_layout *L = s->layout;
    const ft_ns_grid *g = &s->grid;
    FT_NS_FOREACH_ROW(L, s->opt.threads, row, jy, kz) {
        for (int c = 0; c < 3; c++) {
            ft_real *u = s->uhat[c] + 2 * row;
            const ft_real *ns = s->work2[c] + 2 * row, *np = s->nprev[c] + 2 * row;
            for (int i = 0; i < 2 * L->nkx; i++)
                u[i] = decay(g, i / 2, jy, kz) * u[i] + 0.5 * dt * (np[i] + ns[i]);
        }
    }
}
