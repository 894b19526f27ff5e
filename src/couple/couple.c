/* The delta-airloads coupling loop (flaptrim/couple.h, docs/theory.md §11). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "core/option_check.h"
#include "flaptrim/couple.h"

static const char *const hf_names[FT_HF_COUNT] = {"cfd", "qs", "external"};

const char *ft_hf_solver_name(ft_hf_solver s)
{
    return (s >= 0 && s < FT_HF_COUNT) ? hf_names[s] : NULL;
}

/* What the loop needs: iterations that fit the history, relaxation in
 * (0, 1], tolerances >= 0 (0: that test never passes), a positive q
 * floor, a known q_ref. */
ft_status ft_couple_options_check(const ft_couple_options *o, ft_error *err)
{
    if (!o)
        return ft_error_set(err, FT_EINVAL, "ft_couple_options_check: NULL options");
    ft_status st = ft_option_choice("coupling", "q_ref", (int)o->qref, FT_QREF_COUNT, err);
    if (st != FT_OK)
        return st;
    const ft_option_range r[] = {
        {"max_iterations", o->max_iterations, 1.0, FT_COUPLE_MAX_ITERATIONS, 0},
        {"relaxation", o->relaxation, 0.0, 1.0, FT_LO_OPEN},
        {"var_tol", o->var_tol, 0.0, HUGE_VAL, 0},
        {"force_tol", o->force_tol, 0.0, HUGE_VAL, 0},
        {"moment_tol", o->moment_tol, 0.0, HUGE_VAL, 0},
        {"delta_tol", o->delta_tol, 0.0, HUGE_VAL, 0},
        {"q_floor", o->q_floor, 0.0, HUGE_VAL, FT_LO_OPEN},
    };
    return ft_option_ranges("coupling", r, (int)(sizeof r / sizeof *r), err);
}

/* [coupling] as a whole: known solver and fit, the loop's options, a
 * positive time limit and Jacobian step, external_samples >= 0. */
ft_status ft_coupling_options_check(const ft_coupling_options *o, ft_error *err)
{
    if (!o)
        return ft_error_set(err, FT_EINVAL, "ft_coupling_options_check: NULL options");
    ft_status st = ft_option_choice("coupling", "solver", (int)o->solver, FT_HF_COUNT, err);
    if (st == FT_OK)
        st = ft_option_choice("coupling", "qs_coefficients", (int)o->qs_fit, FT_COEF_COUNT, err);
    if (st == FT_OK)
        st = ft_couple_options_check(&o->opt, err);
    if (st != FT_OK)
        return st;
    const ft_option_range r[] = {
        {"command_timeout", o->command_timeout, 0.0, HUGE_VAL, FT_LO_OPEN},
        {"external_samples", o->external_samples, 0.0, HUGE_VAL, 0},
        {"hf_jacobian_step", o->hf_jacobian_step, 0.0, HUGE_VAL, FT_LO_OPEN},
    };
    return ft_option_ranges("coupling", r, (int)(sizeof r / sizeof *r), err);
}

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* Trim with `model` from `guess`; a failed trim is the coupling's failure. */
static ft_status trim_with(ft_aero_model *model, const ft_vehicle *veh, const ft_flight *flight,
                           const ft_kinematics *guess, const ft_trim_options *topt,
                           ft_trim_result *r, const char *what, ft_error *err)
{
    ft_status st = ft_trim_solve(model, veh, flight, guess, topt, r, err);
    if (st != FT_OK)
        ft_error_prefix(err, "%s: ", what);
    return st;
}

/* Write the trim variables x into a copy of `base` (as the trim solver
 * does, through its result's kinematics). */
static void relax(const ft_trim_result *prev, const ft_trim_result *next, double w,
                  ft_kinematics *kin, ft_flight *flight)
{
    *kin = next->kinematics;
    *flight = next->flight;
    if (w >= 1.0)
        return;
    for (int s = 0; s < FT_NWINGS; s++) {
        ft_wing_motion *m = &kin->wing[s];
        const ft_wing_motion *a = &prev->kinematics.wing[s];
        m->phi_max = a->phi_max + w * (m->phi_max - a->phi_max);
        m->phi_off = a->phi_off + w * (m->phi_off - a->phi_off);
        m->beta = a->beta + w * (m->beta - a->beta);
        m->alpha_mid = a->alpha_mid + w * (m->alpha_mid - a->alpha_mid);
    }
    flight->body_pitch = prev->flight.body_pitch + w * (flight->body_pitch - prev->flight.body_pitch);
}

/* The trim variables of `kin`/`flight` in the order of `r`. */
static void variables(const ft_trim_result *r, const ft_kinematics *kin, const ft_flight *f,
                      double *x)
{
    for (int i = 0; i < r->n; i++) {
        int s = r->var_wing[i] < 0 ? 0 : r->var_wing[i];
        const ft_wing_motion *m = &kin->wing[s];
        switch (r->var[i]) {
        case FT_TRIM_PHI_MAX: x[i] = m->phi_max; break;
        case FT_TRIM_PHI_OFF: x[i] = m->phi_off; break;
        case FT_TRIM_BETA: x[i] = m->beta; break;
        case FT_TRIM_ALPHA_MID: x[i] = m->alpha_mid; break;
        default: x[i] = f->body_pitch; break;
        }
    }
}

ft_status ft_couple_run(ft_aero_model *qs, ft_aero_model *hf, const ft_vehicle *veh,
                        const ft_flight *flight, const ft_kinematics *guess,
                        const ft_trim_options *topt, const ft_couple_options *opt,
                        ft_couple_observer observer, ft_couple_cache cache, void *ctx,
                        ft_couple_result *res, ft_error *err)
{
    return ft_couple_continue(qs, hf, veh, flight, guess, topt, opt, NULL, NULL, observer, cache,
                              ctx, res, err);
}

ft_status ft_couple_continue(ft_aero_model *qs, ft_aero_model *hf, const ft_vehicle *veh,
                             const ft_flight *flight, const ft_kinematics *guess,
                             const ft_trim_options *topt, const ft_couple_options *opt,
                             const ft_delta *delta0, ft_delta *delta_out,
                             ft_couple_observer observer, ft_couple_cache cache, void *ctx,
                             ft_couple_result *res, ft_error *err)
{
    memset(res, 0, sizeof *res);
    ft_status st0 = ft_couple_options_check(opt, err);
    if (st0 != FT_OK)
        return res->status = st0;
    int max_it = opt->max_iterations;
    int n = topt->samples;
    ft_cycle_loads *Lhf = NULL, *Lqs = NULL;
    ft_delta *delta = NULL, *prev_delta = NULL;
    ft_aero_model *qsd = NULL;
    ft_trim_result *cur = calloc(1, sizeof *cur), *next = calloc(1, sizeof *next);
    ft_status st = (cur && next) ? FT_OK : ft_error_set(err, FT_ENOMEM, "out of memory");
    if (st == FT_OK)
        st = ft_cycle_loads_create(n, &Lhf, err);
    if (st == FT_OK)
        st = ft_cycle_loads_create(n, &Lqs, err);
    if (st == FT_OK)
        st = ft_delta_create(n, &delta, err);
    if (st == FT_OK)
        st = ft_delta_create(n, &prev_delta, err);
    if (st == FT_OK) {
        delta->qref = prev_delta->qref = opt->qref;
        delta->q_floor = prev_delta->q_floor = opt->q_floor;
        st = ft_qs_delta_create(qs, delta, &qsd, err);
    }
    /* step 1: trim with QS alone, or with the carried-over delta */
    if (st == FT_OK && delta0) {
        for (int i = 0; i < n; i++)
            delta->phase[i] = (double)i / n;
        st = ft_delta_resample(delta0, delta, err);
        delta->qref = opt->qref;
        delta->q_floor = opt->q_floor;
    }
    if (st == FT_OK)
        st = delta0 ? trim_with(qsd, veh, flight, guess, topt, cur, "QS + carried delta trim", err)
                    : trim_with(qs, veh, flight, guess, topt, cur, "QS trim", err);
    ft_kinematics kin = cur->kinematics;
    ft_flight fl = cur->flight;
    double prev_x[FT_TRIM_MAX_UNKNOWNS] = {0};
    double qs_resid = cur->residual_norm;
    for (int k = 0; st == FT_OK && k < max_it; k++) {
        ft_couple_iteration *it = &res->history[k];
        it->iteration = k;
        it->n = cur->n;
        /* a resumed run takes K_k as the earlier run recorded it */
        double t0 = now();
        int cached = 0;
        if (cache) {
            ft_couple_start start = {kin, fl, qs_resid};
            cached = cache(ctx, k, &start, Lhf);
            kin = cur->kinematics = start.kinematics;
            fl = cur->flight = start.flight;
            qs_resid = start.qs_trim_residual;
        }
        variables(cur, &kin, &fl, it->x);
        it->qs_trim_residual = qs_resid;
        /* steps 2-3: QS and high-fidelity loads at K_k */
        if (cached) {
            /* the cache fills wing-frame loads: derive the rest as evaluate does */
            ft_flight_state fs;
            st = ft_flight_state_eval(&fl, veh->spec.gravity, &fs, err);
            if (st == FT_OK) {
                ft_aero_input in = {veh, &fl, &fs, &kin};
                Lhf->frequency = kin.frequency;
                Lhf->q_ref = ft_reference_pressure(veh, &fl, &kin);
                for (int i = 0; i < n; i++) {
                    Lhf->time[i] = Lhf->phase[i] / kin.frequency;
                    for (int s = 0; s < FT_NWINGS; s++)
                        ft_kinematics_state(&kin, (ft_wing_side)s, veh->hinge[0], Lhf->time[i],
                                            &Lhf->state[s][i]);
                }
                ft_cycle_loads_complete(&in, Lhf);
            }
        } else {
            st = ft_aero_evaluate(hf, veh, &fl, &kin, Lhf, err);
            if (st != FT_OK)
                ft_error_prefix(err, "coupling iteration %d, ", k); /* evaluate names the model */
        }
        it->hf_seconds = cached ? 0.0 : now() - t0;
        res->hf_seconds += it->hf_seconds;
        if (st == FT_OK)
            st = ft_aero_evaluate(qs, veh, &fl, &kin, Lqs, err);
        /* step 4: delta (the QS + delta model reads `delta`; keep the
         * previous one for the convergence test) */
        if (st == FT_OK) {
            memcpy(prev_delta->phase, delta->phase, (size_t)n * sizeof *delta->phase);
            for (int s = 0; s < FT_NWINGS; s++)
                memcpy(prev_delta->dC[s], delta->dC[s], (size_t)n * 6 * sizeof *delta->dC[s]);
            memcpy(prev_delta->dB, delta->dB, (size_t)n * 6 * sizeof *delta->dB);
            st = ft_delta_compute(veh, &fl, &kin, Lhf, Lqs, delta, err);
        }
        if (st != FT_OK)
            break;
        ft_cycle_loads_mean(Lhf, &it->hf_mean);
        ft_flight_state fs;
        ft_flight_state_eval(&fl, veh->spec.gravity, &fs, NULL);
        ft_trim_residual(veh, &fs, &it->hf_mean, it->hf_residual);
        double rf = 0.0, rm = 0.0;
        for (int i = 0; i < cur->n; i++) {
            int e = cur->equation[i];
            if (e < 3)
                rf = fmax(rf, fabs(it->hf_residual[e]));
            else
                rm = fmax(rm, fabs(it->hf_residual[e]));
        }
        it->hf_residual_norm = fmax(rf, rm);
        double s2 = 0.0;
        for (int i = 0; i < 6 * n; i++)
            s2 += delta->dC[0][i] * delta->dC[0][i] + delta->dC[1][i] * delta->dC[1][i] +
                  delta->dB[i] * delta->dB[i];
        it->delta_norm = sqrt(s2 / (3.0 * 6.0 * n)); /* RMS coefficient, wings and body */
        it->delta_change = k > 0 ? ft_delta_relative_change(delta, prev_delta) : INFINITY;
        it->variable_change = INFINITY;
        if (k > 0) {
            it->variable_change = 0.0;
            for (int i = 0; i < cur->n; i++)
                it->variable_change = fmax(it->variable_change, fabs(it->x[i] - prev_x[i]));
        }
        memcpy(prev_x, it->x, sizeof prev_x);
        res->iterations = k + 1;
        if (observer && (st = observer(ctx, it, &kin, Lhf, Lqs, delta, err)) != FT_OK)
            break;
        /* step 6: converged? */
        if (rf <= opt->force_tol && rm <= opt->moment_tol && it->variable_change <= opt->var_tol &&
            it->delta_change <= opt->delta_tol) {
            res->converged = 1;
            break;
        }
        if (k + 1 == max_it)
            break;
        /* step 5: re-trim QS + delta (delta held fixed) */
        st = trim_with(qsd, veh, &fl, &kin, topt, next, "QS + delta trim", err);
        if (st != FT_OK)
            break;
        qs_resid = next->residual_norm;
        relax(cur, next, opt->relaxation, &kin, &fl);
        ft_trim_result *swap = cur;
        cur = next;
        next = swap;
        cur->kinematics = kin;
        cur->flight = fl;
    }
    if (st == FT_OK && !res->converged) {
        const ft_couple_iteration *last = &res->history[res->iterations - 1];
        st = ft_error_set(err, FT_ENOCONV,
                          "coupling did not converge in %d iterations (last: trim variables "
                          "changed by %.3g deg, HF trim residual %.3g, delta change %.3g)",
                          res->iterations, last->variable_change * 180.0 / M_PI,
                          last->hf_residual_norm, last->delta_change);
    }
    if (cur) {
        res->trim = *cur;
        res->kinematics = kin;
        res->flight = fl;
    }
    if (res->iterations > 0)
        res->hf_mean = res->history[res->iterations - 1].hf_mean;
    if (delta_out && res->iterations > 0) {
        ft_status ds = ft_delta_resample(delta, delta_out, st == FT_OK ? err : NULL);
        if (st == FT_OK)
            st = ds;
    }
    if (st != FT_OK && err)
        snprintf(res->why, sizeof res->why, "%.500s", err->message);
    res->status = st;
    ft_aero_destroy(&qsd);
    ft_delta_destroy(&delta);
    ft_delta_destroy(&prev_delta);
    ft_cycle_loads_destroy(&Lhf);
    ft_cycle_loads_destroy(&Lqs);
    free(cur);
    free(next);
    return st;
}
