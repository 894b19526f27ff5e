/* RK3_SPLIT: Strang splitting of the penalization from the rest of the
 * equations (docs/theory.md §10.4).
 *
 * Over a step [t_n, t_n + Δt] the exact solution operator is approximated
 * by R(Δt/2) ∘ S(Δt) ∘ R(Δt/2): R the penalization alone, S the rest
 * (advection, sponge, pressure by the projection, viscosity by the
 * integrating factor). The two halves that meet at t_n (the end of step
 * n − 1 and the start of step n) use the same masks, so they are taken
 * together at the start of step n, as one relaxation over
 *   τ_n = (Δt_{n−1} + Δt_n)/2   (τ_0 = Δt_0/2 at the first step),
 * and the state the solver holds at t_n is the one before it.
 *
 * R(τ): the penalized sub-problem du/dt = −P[(χ/C_η)(u − u_s)]. One
 * sub-step of h is the exact pointwise relaxation
 *   u ← u_s + (u − u_s) e^{−χ h/C_η},   δ = u_after − u,
 * then û ← û + P D δ̂ (the increment truncated and projected); m of them,
 * h = τ/m, err by O(h) (P and χ do not commute), so R(τ) is the
 * Richardson extrapolation 2 R_4(τ) − R_2(τ) of 4 and 2 sub-steps, both
 * from û^n, second order in h. The loads at t_n are the same combination
 * of the momentum the sub-steps take from the fluid, per τ (forces.h with
 * pen_dt = h, summed).
 *
 * S(Δt): the low-storage three-stage Runge–Kutta of Williamson (1980),
 *   q ← A_i q + Δt N̂(û, t_n + c_i Δt),   û ← û + B_i q,
 *   A = (0, −5/9, −153/128),  B = (1/3, 15/16, 8/15),  c = (0, 1/3, 3/4),
 * applied to v = e^{ν|k|²t} û (Lawson's integrating factor: third order
 * for the rest, viscosity exact), so between stages û and q are carried
 * by E(h_i), h_i = (c_{i+1} − c_i) Δt. N̂ has no penalty and needs no
 * masks: the masks are evaluated once per step, at t_n. q lives in
 * s->nprev (no AB2 history with this scheme), the work arrays as usual;
 * û^p (after R) is kept in s->pen during S so that a divergence in a
 * stage leaves the penalized state of t_n, not a partial step.
 */
#include <math.h>
#include <string.h>

#include "cfd/backend.h"
#include "cfd/forces.h"
#include "cfd/parts.h"
#include "cfd/rhs.h"
#include "cfd/stepper.h"

/* R(τ): Richardson extrapolation of 2 and 4 sub-steps (the file's
 * comment; docs/validation.md has the measured alternatives). */
static const int relax_substeps[2] = {2, 4};
static const double relax_weights[2] = {-1.0, 2.0};

/* work1 ← the physical velocity of û + d (d = NULL: of û), three inverse
 * transforms. */
static void velocity_to_physical(ft_ns_solver *s, ft_real *const d[3])
{
    for (int c = 0; c < 3; c++) {
        s->be->field_add(s, s->work1[c], s->uhat[c], d ? d[c] : NULL);
        s->be->backward(s, s->work1[c], ft_ns_polar(c));
    }
    s->work_ready = 0;
}

/* R(tau) at s->t, the masks those of s->t, work1 the physical û on entry.
 * Each branch b (weight w_b) takes m_b sub-steps from û; û then becomes
 * û + Σ_b w_b (its increment), and the parts' loads Σ_b w_b (its momentum)
 * per tau. One branch of weight 1: the plain sub-stepped relaxation; two,
 * m and 2m sub-steps with weights −1, 2: its Richardson extrapolation.
 * work2 holds a branch's increment, nprev the total. */
static void relax(ft_ns_solver *s, double tau, int nbranch, const int *msub, const double *w)
{
    ft_real *const br[3] = {s->work2[0], s->work2[1], s->work2[2]};
    ft_real *const tot[3] = {s->nprev[0], s->nprev[1], s->nprev[2]};
    for (int c = 0; c < 3; c++)
        s->be->field_zero(s, tot[c]);
    for (int ip = 0; ip < s->nparts; ip++)
        memset(s->parts[ip].impulse, 0, sizeof s->parts[ip].impulse);
    int work1_is_u = 1;
    for (int b = 0; b < nbranch; b++) {
        const double sub = tau / msub[b];
        for (int c = 0; c < 3; c++)
            s->be->field_zero(s, br[c]);
        for (int r = 0; r < msub[b]; r++) {
            if (r == 0 && !work1_is_u)
                velocity_to_physical(s, NULL);
            else if (r > 0)
                velocity_to_physical(s, br);
            work1_is_u = r == 0;
            ft_ns_forces_compute(s, s->t, s->work1, 1, sub);
            for (int ip = 0; ip < s->nparts; ip++)
                for (int c = 0; c < 3; c++) {
                    s->parts[ip].impulse[c] += w[b] * sub * s->parts[ip].loads.force_penal[c];
                    s->parts[ip].impulse[3 + c] +=
                        w[b] * sub * s->parts[ip].loads.moment_penal[c];
                }
            s->be->relaxation_pass(s, sub);
            for (int c = 0; c < 3; c++)
                s->be->forward(s, s->pen[c], ft_ns_polar(c));
            s->be->add_projected_increment(s, br, tot, w[b]);
        }
    }
    for (int c = 0; c < 3; c++)
        s->be->field_add(s, s->uhat[c], s->uhat[c], tot[c]);
    ft_ns_impose_mean(s, s->t, s->uhat);
    for (int ip = 0; ip < s->nparts; ip++) {
        ft_ns_loads *l = &s->parts[ip].loads;
        const double *imp = s->parts[ip].impulse;
        for (int c = 0; c < 3; c++) {
            l->force_penal[c] = imp[c] / tau;
            l->moment_penal[c] = imp[3 + c] / tau;
            l->force[c] = l->force_penal[c] + l->force_unsteady[c];
            l->moment[c] = l->moment_penal[c] + l->moment_unsteady[c];
        }
    }
}

/* Williamson's low-storage RK3 (the file's comment). */
static const double rk_a[3] = {0.0, -5.0 / 9.0, -153.0 / 128.0};
static const double rk_b[3] = {1.0 / 3.0, 15.0 / 16.0, 8.0 / 15.0};
static const double rk_c[4] = {0.0, 1.0 / 3.0, 3.0 / 4.0, 1.0};

static void copy_state(ft_ns_solver *s, ft_real *const to[3], ft_real *const from[3])
{
    for (int c = 0; c < 3; c++)
        s->be->field_copy(s, to[c], from[c]);
}

ft_status ft_ns_strang_step(ft_ns_solver *s, double dt_cap, double *dt_out, double *cfl_out,
                            ft_error *err)
{
    const int pen = s->nparts > 0;
    ft_status st = FT_OK;
    double basis[3] = {s->umax_step[0], s->umax_step[1], s->umax_step[2]};
    if (pen) {
        velocity_to_physical(s, NULL);
        if ((st = ft_ns_parts_update(s, s->t, err)) != FT_OK)
            return st;
        double vs[3];
        ft_ns_parts_speed(s, vs);
        for (int a = 0; a < 3; a++)
            basis[a] = fmax(basis[a], vs[a]);
    }
    double dt = 0.0, cfl = 0.0;
    if ((st = ft_ns_choose_dt(s, basis, dt_cap, &dt, &cfl, err)) != FT_OK)
        return st;
    if (pen) {
        const double tau = s->have_prev ? 0.5 * (s->dt_prev + dt) : 0.5 * dt;
        relax(s, tau, 2, relax_substeps, relax_weights);
    }
    copy_state(s, s->pen, s->uhat); /* û^p, restored on a failure */
    double umax_first[3] = {0.0, 0.0, 0.0};
    for (int i = 0; i < 3 && st == FT_OK; i++) {
        const double t_i = s->t + rk_c[i] * dt;
        st = ft_ns_rhs_prepare(s, FT_NS_NO_MASKS, s->uhat, err);
        if (st == FT_OK)
            st = ft_ns_rhs_complete(s, t_i, -1, 0.0, err);
        if (st != FT_OK)
            break;
        if (i == 0)
            memcpy(umax_first, s->umax, sizeof umax_first);
        ft_ns_grid_set_decay(&s->grid, (rk_c[i + 1] - rk_c[i]) * dt);
        s->be->stage_update(s, dt, rk_a[i], rk_b[i]);
        ft_ns_impose_mean(s, s->t + rk_c[i + 1] * dt, s->uhat);
    }
    if (st != FT_OK) {
        copy_state(s, s->uhat, s->pen);
        return st;
    }
    memcpy(s->umax_step, umax_first, sizeof umax_first);
    memcpy(s->umax, umax_first, sizeof umax_first); /* the step's CFL basis */
    double rate = 0.0;
    for (int a = 0; a < 3; a++)
        rate = fmax(rate, umax_first[a] / s->grid.dx[a]);
    *dt_out = dt;
    *cfl_out = dt * rate;
    return FT_OK;
}
