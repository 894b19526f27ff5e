/* Time stepping: Adams–Bashforth 2 with the viscous integrating factor,
 * variable step, started by one Heun (RK2) step.
 *
 * With E(Δt) = exp(−ν |k|² Δt), v = e^{ν|k|²t} û obeys dv/dt = e^{ν|k|²t} N̂
 * exactly, so viscosity is integrated without error or stability limit
 * and only N̂ (rhs.h) is extrapolated. Variable-step AB2 on v, written for û
 * (Δt = Δt_n, r = Δt_n / Δt_{n−1}):
 *   û^{n+1} = E(Δt) [ û^n + b10 N̂^n + b11 E(Δt_{n−1}) N̂^{n−1} ],
 *   b10 = Δt (1 + r/2),   b11 = −Δt r/2,
 * which is the constant-step 3/2, −1/2 rule when r = 1. The solver keeps
 * Ñ^{n−1} = E(Δt_{n−1}) N̂^{n−1} (nprev) so the last right-hand side is
 * already carried to t_n.
 * Start (no N̂^{n−1} yet), Heun with the integrating factor:
 *   û* = E (û^n + Δt N̂(û^n, t_n)),
 *   û^{n+1} = E û^n + Δt/2 [E N̂(û^n, t_n) + N̂(û*, t_{n+1})],
 * second order like AB2, so the scheme is second order from the start.
 * Time step (ft_ns_options): the smallest of dt_max, the CFL limit
 * cfl / max_a(max|u_a|/Δx_a), penal_dt_factor C_η when parts exist and
 * penal_dt_factor C_sp with a sponge (both damping terms, −u/C_η and
 * −ω/C_sp, are explicit, and AB2 is stable on the negative real axis only
 * for λΔt >= −1), and dt_growth_max Δt_{n−1} (bounded r keeps b10, b11
 * bounded); or dt_fixed. Steps land on the caller's event times: one
 * within Δt is the last step's end, one within (Δt, 2Δt] is reached in
 * two steps of half the distance. The imposed mean flow û(0) = u_∞(t) is
 * set after every update.
 */
#include <math.h>
#include <string.h>

#include "cfd/backend.h"
#include "cfd/parts.h"
#include "cfd/rhs.h"
#include "cfd/solver.h"
#include "cfd/stepper.h"

/* max_a umax_a / Δx_a */
static double cfl_rate(const ft_ns_solver *s, const double umax[3])
{
    double rate = 0.0;
    for (int a = 0; a < 3; a++)
        rate = fmax(rate, umax[a] / s->grid.dx[a]);
    return rate;
}

/* The step Δt from the max |u| in umax (AB2: the last right-hand side's,
 * s->umax; AB2_SPLIT: the CFL basis of split_step). */
ft_status ft_ns_choose_dt(const ft_ns_solver *s, const double umax[3], double dt_cap,
                          double *dt_out, double *cfl_out, ft_error *err)
{
    const ft_ns_options *o = &s->opt;
    const double rate = cfl_rate(s, umax); /* max_a max|u_a| / Δx_a */
    /* the split scheme integrates the penalization exactly: no C_η bound */
    const int penal_bound = s->nparts > 0 && o->scheme == FT_NS_SCHEME_AB2;
    /* ... but the Strang split's relaxation is smooth only to τ/C_η ≈ 15 */
    const int split_bound =
        s->nparts > 0 && o->scheme == FT_NS_SCHEME_RK3_SPLIT && o->split_dt_factor > 0.0;
    double dt;
    if (o->dt_fixed > 0.0) {
        dt = o->dt_fixed;
        if (penal_bound && dt > o->penal_dt_factor * o->c_eta)
            return ft_error_set(err, FT_ERANGE,
                                "cfd: dt_fixed = %g exceeds penal_dt_factor * c_eta = %g, where "
                                "the explicit penalization is unstable",
                                dt, o->penal_dt_factor * o->c_eta);
        if (split_bound && dt > o->split_dt_factor * o->c_eta)
            return ft_error_set(err, FT_ERANGE,
                                "cfd: dt_fixed = %g exceeds split_dt_factor * c_eta = %g, beyond "
                                "which the split penalization's loads are rough",
                                dt, o->split_dt_factor * o->c_eta);
        if (s->sponge_on && dt > o->penal_dt_factor * o->c_sponge)
            return ft_error_set(err, FT_ERANGE,
                                "cfd: dt_fixed = %g exceeds penal_dt_factor * c_sponge = %g, where "
                                "the explicit sponge is unstable",
                                dt, o->penal_dt_factor * o->c_sponge);
        if (dt * rate > o->cfl_diverge)
            return ft_error_set(err, FT_EDIVERGE,
                                "cfd: the flow diverged at t = %g (step %ld): CFL = %g with "
                                "dt_fixed = %g exceeds cfl_diverge = %g (max|u| = %g, %g, %g)",
                                s->t, s->steps, dt * rate, dt, o->cfl_diverge, umax[0],
                                umax[1], umax[2]);
    } else {
        dt = o->dt_max;
        if (rate > 0.0)
            dt = fmin(dt, o->cfl / rate);
        if (penal_bound)
            dt = fmin(dt, o->penal_dt_factor * o->c_eta);
        if (split_bound)
            dt = fmin(dt, o->split_dt_factor * o->c_eta);
        if (s->sponge_on)
            dt = fmin(dt, o->penal_dt_factor * o->c_sponge);
        if (s->have_prev)
            dt = fmin(dt, o->dt_growth_max * s->dt_prev);
        double dt_min = o->dt_min > 0.0 ? o->dt_min : 1e-9 * o->dt_max;
        if (dt < dt_min)
            return ft_error_set(err, FT_EDIVERGE,
                                "cfd: the flow diverged at t = %g (step %ld): the CFL time step "
                                "%g fell below dt_min = %g (max|u| = %g, %g, %g)",
                                s->t, s->steps, dt, dt_min, umax[0], umax[1], umax[2]);
    }
    if (dt_cap > 0.0) {
        /* an event less than two steps away is reached in two equal steps:
         * clipping the second to a sliver would cost log2(Δt/sliver) steps
         * of regrowth under dt_growth_max (≈ 2–3 steps at each of the 8
         * span-load phases of a cycle) */
        if (o->dt_fixed <= 0.0 && dt_cap > dt && dt_cap <= 2.0 * dt)
            dt = 0.5 * dt_cap;
        else
            dt = fmin(dt, dt_cap);
    }
    *dt_out = dt;
    *cfl_out = dt * rate;
    return FT_OK;
}

/* The start step, N̂(û^n, t_n) already in work2. û stays intact until the
 * last pass, so a failure in the second stage leaves the state as it was. */
static ft_status heun_step(ft_ns_solver *s, double dt, double pen_dt, ft_error *err)
{
    double umax_start[3] = {s->umax[0], s->umax[1], s->umax[2]};
    s->be->heun_predict(s, dt);
    ft_ns_impose_mean(s, s->t + dt, s->work1);
    /* the split scheme penalizes once per step: none in the second stage */
    ft_status st = ft_ns_rhs_prepare(s, s->t + dt, s->work1, err);
    if (st == FT_OK)
        st = ft_ns_rhs_complete(s, s->t + dt, 0, pen_dt, err);
    if (st == FT_OK)
        s->be->rhs_finish(s);
    for (int a = 0; a < 3; a++)
        s->umax[a] = umax_start[a]; /* report the step's CFL basis */
    if (st != FT_OK)
        return st;
    s->be->heun_correct(s, dt);
    return FT_OK;
}

/* AB2_SPLIT: Δt from the CFL basis max(max|u| of the last step, the mask
 * speed now), known before the pointwise pass that needs it; then the
 * exact penalization over Δt (δ into s->pen, the loads from it), and IF-AB2
 * (or the Heun start) on the rest from û^p = û^n + P D δ̂. On a failure
 * before the update û is untouched; a failure in the start step's second
 * stage leaves û^p (the penalized state of the same time) in place. */
static ft_status split_step(ft_ns_solver *s, double dt_cap, double *dt_out, double *cfl_out,
                            ft_error *err)
{
    ft_status st = ft_ns_rhs_prepare(s, s->t, s->uhat, err);
    if (st != FT_OK)
        return st;
    double basis[3];
    ft_ns_parts_speed(s, basis);
    for (int a = 0; a < 3; a++)
        basis[a] = fmax(basis[a], s->umax_step[a]);
    double dt = 0.0, cfl = 0.0;
    if ((st = ft_ns_choose_dt(s, basis, dt_cap, &dt, &cfl, err)) != FT_OK)
        return st;
    if ((st = ft_ns_rhs_complete(s, s->t, 1, dt, err)) != FT_OK)
        return st;
    const int pen = s->nparts > 0;
    double umax_now[3] = {s->umax[0], s->umax[1], s->umax[2]};
    ft_ns_grid_set_decay(&s->grid, dt);
    if (s->have_prev) {
        double r = dt / s->dt_prev;
        s->be->ab2_update(s, dt * (1.0 + 0.5 * r), -0.5 * dt * r, pen);
        s->work_ready = 1; /* the update left û, ω̂ in work1, work2 */
    } else {
        s->be->rhs_finish(s);
        if (pen)
            s->be->add_penalty(s);
        st = heun_step(s, dt, 0.0, err);
    }
    if (st != FT_OK)
        return st;
    for (int a = 0; a < 3; a++)
        s->umax_step[a] = umax_now[a];
    *dt_out = dt;
    *cfl_out = dt * cfl_rate(s, umax_now);
    return FT_OK;
}

ft_status ft_ns_step(ft_ns_solver *s, double dt_cap, ft_error *err)
{
    /* A cap within a rounding error of zero is an output time already
     * reached (t_event - t left over from sums of steps): land on it
     * instead of taking a step of 1e-13, after which the step-growth limit
     * would take dt below dt_min and report a divergence. */
    if (dt_cap > 0.0 && dt_cap <= 1e-12 * fmax(1.0, fabs(s->t))) {
        s->t += dt_cap;
        return FT_OK;
    }
    double t_start = ft_fft_wtime();
    double dt = 0.0, cfl = 0.0;
    ft_status st = FT_OK;
    if (s->opt.scheme == FT_NS_SCHEME_AB2_SPLIT) {
        st = split_step(s, dt_cap, &dt, &cfl, err);
    } else if (s->opt.scheme == FT_NS_SCHEME_RK3_SPLIT) {
        st = ft_ns_strang_step(s, dt_cap, &dt, &cfl, err);
    } else {
        st = ft_ns_rhs_transforms(s, s->t, s->uhat, 1, err);
        if (st == FT_OK)
            st = ft_ns_choose_dt(s, s->umax, dt_cap, &dt, &cfl, err);
        if (st == FT_OK) {
            ft_ns_grid_set_decay(&s->grid, dt);
            if (s->have_prev) {
                double r = dt / s->dt_prev;
                s->be->ab2_update(s, dt * (1.0 + 0.5 * r), -0.5 * dt * r, 0);
                s->work_ready = 1;
            } else {
                s->be->rhs_finish(s);
                st = heun_step(s, dt, FT_NS_PEN_EXPLICIT, err);
            }
        }
    }
    if (st == FT_OK) {
        s->t += dt;
        ft_ns_impose_mean(s, s->t, s->uhat);
        if (s->work_ready)
            ft_ns_impose_mean(s, s->t, s->work1); /* ω̂(0) = 0 already */
        s->steps++;
        s->have_prev = 1;
        s->dt_prev = dt;
        s->dt_last = dt;
        s->cfl_last = cfl;
    }
    s->step_seconds += ft_fft_wtime() - t_start;
    return st;
}

ft_status ft_ns_advance(ft_ns_solver *s, double t_end, long max_steps, long *steps_done,
                        ft_error *err)
{
    long n = 0;
    ft_status st = FT_OK;
    /* Stop within a rounding error of t_end rather than take a step of
     * 1e-16 (whose AB2 weights would be meaningless). */
    const double tol = 1e-12 * fmax(1.0, fabs(t_end));
    while (t_end - s->t > tol && (max_steps <= 0 || n < max_steps)) {
        if ((st = ft_ns_step(s, t_end - s->t, err)) != FT_OK)
            break;
        n++;
    }
    if (st == FT_OK && fabs(t_end - s->t) <= tol)
        s->t = t_end;
    if (steps_done)
        *steps_done = n;
    return st;
}
