/* The CPU backend's RK3_SPLIT updates (backend.h: add_projected_increment,
 * stage_update): the Fourier-space passes of stepper_strang.c, whose
 * comment gives the scheme, moved here unchanged. A file of their own, as
 * before the move: with the AB2 update in the same file GCC stops inlining
 * ft_ns_rhs_mode (rhs.h) into either, 0.4 % more instructions per step. */
#include "cfd/kernels_cpu.h"
#include "cfd/omp.h"
#include "cfd/projection.h"
#include "cfd/rhs.h"

/* With s->pen holding FFT(δ): p = P D FFT(δ)/N, the projected increment
 * of a sub-step; branch ← branch + p (the branch's state less û),
 * total ← total + w p. With an imposed mean flow p(k = 0) is dropped: the
 * force that holds the mean (a uniform pressure gradient) acts within
 * the sub-problem, so the mean the parts take is given back inside every
 * sub-step, also to the fluid in the parts, which the next sub-step
 * relaxes again; given back only after R, it would sit in the parts
 * until the next step's R and lag the loads by a step (first order). */
void ft_ns_cpu_add_projected_increment(const ft_ns_solver *s, ft_real *const branch[3],
                                       ft_real *const total[3], double w)
{
    const ft_fft_layout *L = s->layout;
    const ft_ns_grid *g = &s->grid;
    const int hold_mean = s->opt.impose_mean_flow;
    FT_NS_FOREACH_ROW(L, s->opt.threads, row, jy, kz) {
        const int kept = (g->keep[1][jy] * g->keep[2][kz] != 0.0) ? g->kept_x : 0;
        for (int i = hold_mean && jy == 0 && kz == 0 ? 1 : 0; i < kept; i++) {
            const size_t m = 2 * (row + i);
            double re[3], im[3];
            for (int c = 0; c < 3; c++) {
                re[c] = s->inv_points * s->pen[c][m];
                im[c] = s->inv_points * s->pen[c][m + 1];
            }
            const double k[3] = {g->kd[0][i], g->kd[1][jy], g->kd[2][kz]};
            ft_ns_project_mode(k, k[0] * k[0] + k[1] * k[1] + k[2] * k[2], re, im);
            for (int c = 0; c < 3; c++) {
                branch[c][m] += re[c];
                branch[c][m + 1] += im[c];
                total[c][m] += w * re[c];
                total[c][m + 1] += w * im[c];
            }
        }
    }
}

/* One stage's update straight from the transforms of N̂ (ft_ns_rhs_mode):
 *   q ← a q + Δt N̂,  û ← E(h) (û + b q),  q ← E(h) q,
 * with the decay tables of h set. Outside the 2/3-rule cube û, q and N̂
 * vanish, so only the kept modes are visited. */
void ft_ns_cpu_stage_update(const ft_ns_solver *s, double dt, double a, double b)
{
    const ft_fft_layout *L = s->layout;
    const ft_ns_grid *g = &s->grid;
    const ft_ns_rhs_view v = ft_ns_rhs_view_of(s);
    ft_real *const uh[3] = {s->uhat[0], s->uhat[1], s->uhat[2]};
    ft_real *const q[3] = {s->nprev[0], s->nprev[1], s->nprev[2]};
    FT_NS_FOREACH_ROW(L, s->opt.threads, row, jy, kz) {
        const double eyz = g->decay[1][jy] * g->decay[2][kz];
        const int kept = (g->keep[1][jy] * g->keep[2][kz] != 0.0) ? g->kept_x : 0;
        for (int i = 0; i < kept; i++) {
            const size_t m = 2 * (row + i);
            double nre[3], nim[3];
            ft_ns_rhs_mode(&v, i, jy, kz, m, nre, nim);
            const double e = g->decay[0][i] * eyz;
            for (int c = 0; c < 3; c++) {
                const double qr = a * q[c][m] + dt * nre[c], qi = a * q[c][m + 1] + dt * nim[c];
                uh[c][m] = e * (uh[c][m] + b * qr);
                uh[c][m + 1] = e * (uh[c][m + 1] + b * qi);
                q[c][m] = e * qr;
                q[c][m + 1] = e * qi;
            }
        }
    }
}
