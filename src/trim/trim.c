/* Newton-Raphson trim on cycle-mean loads (flaptrim/trim.h,
 * docs/theory.md §8). Only the aerodynamic-model contract is used, so a
 * QS, QS + delta or CFD-backed model trims the same way. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_linalg.h>

#include "flaptrim/trim.h"

#define DEG (M_PI / 180.0)

typedef struct {
    ft_aero_model *model;
    const ft_vehicle *veh;
    const ft_trim_options *opt;
    ft_cycle_loads *loads;
    ft_trim_result *res;
    ft_kinematics kin; /* current kinematics and flight, updated from x */
    ft_flight flight;
} trim_ctx;

void ft_trim_unknown_name(const ft_trim_result *r, int i, char *buf, int cap)
{
    const char *v = ft_trim_var_name(r->var[i]);
    if (r->var_wing[i] < 0)
        snprintf(buf, (size_t)cap, "%s", v);
    else
        snprintf(buf, (size_t)cap, "%s.%s", r->var_wing[i] == FT_WING_RIGHT ? "right" : "left", v);
}

static double *wing_var(ft_wing_motion *m, ft_trim_var v)
{
    switch (v) {
    case FT_TRIM_PHI_MAX:
        return &m->phi_max;
    case FT_TRIM_PHI_OFF:
        return &m->phi_off;
    case FT_TRIM_BETA:
        return &m->beta;
    case FT_TRIM_ALPHA_MID:
        return &m->alpha_mid;
    default:
        return NULL;
    }
}

/* Write x into the kinematics (both wings for shared variables). */
static void apply(trim_ctx *c, const double *x)
{
    const ft_trim_result *r = c->res;
    for (int i = 0; i < r->n; i++) {
        if (r->var[i] == FT_TRIM_BODY_PITCH) {
            c->flight.body_pitch = x[i];
            continue;
        }
        for (int s = 0; s < FT_NWINGS; s++)
            if (r->var_wing[i] < 0 || r->var_wing[i] == s)
                *wing_var(&c->kin.wing[s], r->var[i]) = x[i];
    }
}

static void read_vars(trim_ctx *c, double *x)
{
    const ft_trim_result *r = c->res;
    for (int i = 0; i < r->n; i++) {
        int s = r->var_wing[i] < 0 ? FT_WING_RIGHT : r->var_wing[i];
        x[i] = r->var[i] == FT_TRIM_BODY_PITCH ? c->flight.body_pitch
                                               : *wing_var(&c->kin.wing[s], r->var[i]);
    }
}

/* Project x onto the kinematic limits; record the first binding limit. */
static int project(trim_ctx *c, double *x, char *bound, size_t cap)
{
    const ft_trim_options *o = c->opt;
    const ft_trim_result *r = c->res;
    int hit = 0;
#define BIND(cond, fix, ...)                             \
    if (cond) {                                          \
        fix;                                             \
        if (!hit && bound)                               \
            snprintf(bound, cap, __VA_ARGS__);           \
        hit = 1;                                         \
    }
    for (int i = 0; i < r->n; i++) {
        switch (r->var[i]) {
        case FT_TRIM_PHI_MAX:
            BIND(x[i] < 0.1 * DEG, x[i] = 0.1 * DEG, "phi_max >= 0.1 deg");
            break;
        case FT_TRIM_BETA:
            BIND(fabs(x[i]) > o->beta_limit, x[i] = copysign(o->beta_limit, x[i]),
                 "|beta| <= %.4g deg", o->beta_limit / DEG);
            break;
        case FT_TRIM_ALPHA_MID:
            BIND(x[i] < 0.0, x[i] = 0.0, "alpha_mid >= 0");
            BIND(x[i] > 0.5 * M_PI, x[i] = 0.5 * M_PI, "alpha_mid <= 90 deg");
            break;
        case FT_TRIM_BODY_PITCH:
            BIND(fabs(x[i]) > o->body_pitch_limit, x[i] = copysign(o->body_pitch_limit, x[i]),
                 "|body_pitch| <= %.4g deg", o->body_pitch_limit / DEG);
            break;
        default:
            break;
        }
    }
    /* phi_max + |phi_off| <= limit, per wing: shrink phi_max first */
    apply(c, x);
    for (int s = 0; s < FT_NWINGS; s++) {
        ft_wing_motion *m = &c->kin.wing[s];
        double excess = m->phi_max + fabs(m->phi_off) - o->phi_sum_limit;
        if (excess > 0.0) {
            for (int i = 0; i < r->n; i++)
                if (r->var[i] == FT_TRIM_PHI_MAX && (r->var_wing[i] < 0 || r->var_wing[i] == s))
                    x[i] = fmax(0.1 * DEG, x[i] - excess);
            if (!hit && bound)
                snprintf(bound, cap, "phi_max + |phi_off| <= %.4g deg", o->phi_sum_limit / DEG);
            hit = 1;
        }
    }
#undef BIND
    apply(c, x);
    return hit;
}

static double max_abs_eq(const ft_trim_result *r, const double *res6)
{
    double m = 0.0;
    for (int i = 0; i < r->n; i++)
        m = fmax(m, fabs(res6[r->equation[i]]));
    return m;
}

static double norm2_eq(const ft_trim_result *r, const double *res6)
{
    double s = 0.0;
    for (int i = 0; i < r->n; i++)
        s += res6[r->equation[i]] * res6[r->equation[i]];
    return sqrt(s);
}

/* Residual of all six equations at x; fills mean loads. */
static ft_status residual(trim_ctx *c, const double *x, double r6[6], ft_mean_loads *mean,
                          ft_error *err)
{
    apply(c, x);
    ft_status st = ft_aero_evaluate(c->model, c->veh, &c->flight, &c->kin, c->loads, err);
    c->res->evaluations++;
    if (st != FT_OK)
        return st;
    ft_flight_state fs;
    st = ft_flight_state_eval(&c->flight, c->veh->spec.gravity, &fs, err);
    if (st != FT_OK)
        return st;
    ft_cycle_loads_mean(c->loads, mean);
    ft_trim_residual(c->veh, &fs, mean, r6);
    return FT_OK;
}

/* J[i][j] = d r_eq(i) / d x_j by forward differences with absolute step h. */
static ft_status jacobian(trim_ctx *c, const double *x, const double *r6, double J[6][6],
                          ft_error *err)
{
    const ft_trim_result *r = c->res;
    double h = c->opt->fd_step, xp[FT_TRIM_MAX_UNKNOWNS], rp[6];
    ft_mean_loads m;
    for (int j = 0; j < r->n; j++) {
        memcpy(xp, x, sizeof xp);
        /* step away from a limit so the perturbed point stays feasible */
        int down = r->var[j] == FT_TRIM_PHI_MAX &&
                   x[j] + fabs(c->kin.wing[0].phi_off) + h > c->opt->phi_sum_limit;
        double hj = down ? -h : h;
        xp[j] += hj;
        ft_status st = residual(c, xp, rp, &m, err);
        if (st != FT_OK)
            return st;
        for (int i = 0; i < r->n; i++)
            J[i][j] = (rp[r->equation[i]] - r6[r->equation[i]]) / hj;
    }
    apply(c, x);
    return FT_OK;
}

/* Solve J dx = -r (n x n) with GSL's LU; singular (or nearly) is FT_ESING.
 * The pivots are checked before gsl_linalg_LU_solve so GSL's error handler
 * (which would abort) is never reached. */
static ft_status newton_step(int n, double J[6][6], const double *rhs, double *dx, ft_error *err)
{
    double a[36], b[6], y[6];
    size_t perm_data[6];
    gsl_matrix_view A = gsl_matrix_view_array(a, (size_t)n, (size_t)n);
    gsl_vector_view B = gsl_vector_view_array(b, (size_t)n);
    gsl_vector_view X = gsl_vector_view_array(y, (size_t)n);
    gsl_permutation p = {(size_t)n, perm_data};
    double scale = 0.0;
    for (int i = 0; i < n; i++) {
        b[i] = -rhs[i];
        for (int j = 0; j < n; j++) {
            a[i * n + j] = J[i][j];
            scale = fmax(scale, fabs(J[i][j]));
        }
    }
    int sign;
    gsl_linalg_LU_decomp(&A.matrix, &p, &sign);
    for (int i = 0; i < n; i++)
        if (!(fabs(a[i * n + i]) > 1e-13 * scale))
            return ft_error_set(err, FT_ESING,
                                "trim Jacobian is singular: the trim variables do not control "
                                "the trim equations independently here");
    gsl_linalg_LU_solve(&A.matrix, &p, &B.vector, &X.vector);
    for (int i = 0; i < n; i++)
        dx[i] = y[i];
    return FT_OK;
}

/* Unknowns and equations from the options and the flight condition. */
static ft_status configure(const ft_trim_options *o, const ft_flight *f, ft_trim_result *r,
                           ft_error *err)
{
    ft_trim_equations eq = o->equations;
    if (eq == FT_TRIM_EQ_AUTO)
        eq = f->turn_rate != 0.0 ? FT_TRIM_EQ_FULL : FT_TRIM_EQ_LONGITUDINAL;
    r->n = 0;
    if (eq == FT_TRIM_EQ_LONGITUDINAL) {
        static const int eqs[3] = {0, 2, 4};
        for (int i = 0; i < o->n_vars; i++) {
            r->var[i] = o->vars[i];
            r->var_wing[i] = -1;
            r->equation[i] = eqs[i];
        }
        r->n = o->n_vars;
        if (r->n != 3)
            return ft_error_set(err, FT_EINVAL, "longitudinal trim needs 3 variables (got %d)", r->n);
        return FT_OK;
    }
    for (int s = 0; s < FT_NWINGS; s++)
        for (int i = 0; i < o->n_vars; i++) {
            if (o->vars[i] == FT_TRIM_BODY_PITCH && s == FT_WING_LEFT)
                continue;
            if (r->n >= FT_TRIM_MAX_UNKNOWNS)
                return ft_error_set(err, FT_EINVAL, "too many trim variables");
            r->var[r->n] = o->vars[i];
            r->var_wing[r->n] = o->vars[i] == FT_TRIM_BODY_PITCH ? -1 : s;
            r->n++;
        }
    if (r->n != 6)
        return ft_error_set(err, FT_EINVAL,
                            "six-equation (turn) trim needs six unknowns: per-wing variables "
                            "count twice, body_pitch once (got %d)",
                            r->n);
    for (int i = 0; i < 6; i++)
        r->equation[i] = i;
    return FT_OK;
}

static void finish(trim_ctx *c, const double *x, const double *r6, const ft_mean_loads *m,
                   double J[6][6])
{
    ft_trim_result *r = c->res;
    memcpy(r->x, x, sizeof r->x);
    memcpy(r->residual, r6, sizeof r->residual);
    r->residual_norm = max_abs_eq(r, r6);
    r->mean = *m;
    apply(c, x);
    r->kinematics = c->kin;
    r->flight = c->flight;
    double W = c->veh->weight, WR = W * c->veh->wing.spec.length;
    for (int i = 0; i < r->n; i++)
        for (int j = 0; j < r->n; j++)
            r->jacobian[i][j] = J[i][j] * (r->equation[i] < 3 ? W : WR) * DEG;
}

/* Unknowns and equations, the context at kinematics `kin` and its loads
 * buffer (released by the caller with ft_cycle_loads_destroy(&c->loads)). */
static ft_status begin(trim_ctx *c, ft_aero_model *m, const ft_vehicle *veh,
                       const ft_flight *flight, const ft_kinematics *kin,
                       const ft_trim_options *opt, ft_trim_result *res, ft_error *err)
{
    ft_status st = configure(opt, flight, res, err);
    if (st != FT_OK)
        return st;
    *c = (trim_ctx){m, veh, opt, NULL, res, *kin, *flight};
    st = ft_cycle_loads_create(opt->samples, &c->loads, err);
    if (st != FT_OK)
        res->status = st;
    return st;
}

ft_status ft_trim_solve(ft_aero_model *m, const ft_vehicle *veh, const ft_flight *flight,
                        const ft_kinematics *guess, const ft_trim_options *opt,
                        ft_trim_result *res, ft_error *err)
{
    memset(res, 0, sizeof *res);
    res->status = FT_EINVAL;
    if (!m || !veh || !flight || !guess || !opt)
        return ft_error_set(err, FT_EINVAL, "ft_trim_solve: NULL argument");
    ft_status st = ft_trim_options_check(opt, err);
    if (st != FT_OK)
        return res->status = st;
    trim_ctx c;
    st = begin(&c, m, veh, flight, guess, opt, res, err);
    if (st != FT_OK)
        return st;

    double x[FT_TRIM_MAX_UNKNOWNS] = {0}, r6[6], J[6][6] = {{0}};
    ft_mean_loads mean;
    read_vars(&c, x);
    project(&c, x, NULL, 0);
    st = residual(&c, x, r6, &mean, err);
    int at_bound = 0, bound_hits = 0;
    char last_bound[sizeof res->bound] = "";
    while (st == FT_OK) {
        double rn = max_abs_eq(res, r6);
        res->history[res->n_history++] = rn;
        if (rn < opt->tolerance) {
            res->converged = 1;
            break;
        }
        /* iterates that keep running into a limit without progress (the
         * residual fell by less than 10 % over the last 5 iterations), or
         * did so until the iteration cap: the limit is the reason */
        int stalled = bound_hits >= 5 && res->n_history > 5 &&
                      rn > 0.9 * res->history[res->n_history - 6];
        if ((stalled || res->iterations >= opt->max_iterations) && bound_hits > 0) {
            snprintf(res->bound, sizeof res->bound, "%s", last_bound);
            st = ft_error_set(err, FT_EBOUND,
                              "no trim within the kinematic limits: %s binds (%d of %d steps "
                              "reached it; residual %.3g)",
                              last_bound, bound_hits, res->iterations, rn);
            break;
        }
        if (res->iterations >= opt->max_iterations) {
            st = ft_error_set(err, FT_EMAXITER,
                              "trim did not converge in %d iterations (residual %.3g, tolerance "
                              "%.3g)",
                              res->iterations, rn, opt->tolerance);
            break;
        }
        res->iterations++;
        double dx[FT_TRIM_MAX_UNKNOWNS], rhs[FT_TRIM_MAX_UNKNOWNS];
        if ((st = jacobian(&c, x, r6, J, err)) != FT_OK)
            break;
        for (int i = 0; i < res->n; i++)
            rhs[i] = r6[res->equation[i]];
        if ((st = newton_step(res->n, J, rhs, dx, err)) != FT_OK)
            break;
        double big = 0.0;
        for (int i = 0; i < res->n; i++)
            big = fmax(big, fabs(dx[i]));
        double limit = big > opt->max_step ? opt->max_step / big : 1.0;
        /* backtracking on the 2-norm: accept the first lambda that reduces it */
        double n0 = norm2_eq(res, r6), lambda = limit, xt[FT_TRIM_MAX_UNKNOWNS], rt[6];
        ft_mean_loads mt;
        int accepted = 0;
        for (int k = 0; k < 12 && st == FT_OK; k++, lambda *= 0.5) {
            for (int i = 0; i < res->n; i++)
                xt[i] = x[i] + lambda * dx[i];
            at_bound = project(&c, xt, res->bound, sizeof res->bound);
            st = residual(&c, xt, rt, &mt, err);
            if (st == FT_OK && norm2_eq(res, rt) < (1.0 - 1e-4 * lambda) * n0) {
                accepted = 1;
                break;
            }
        }
        if (st != FT_OK)
            break;
        if (!accepted) {
            st = at_bound ? ft_error_set(err, FT_EBOUND,
                                         "no trim within the kinematic limits: %s binds "
                                         "(residual %.3g)",
                                         res->bound, rn)
                          : ft_error_set(err, FT_ENOCONV,
                                         "trim stalled: no step reduces the residual (%.3g)", rn);
            break;
        }
        memcpy(x, xt, sizeof x);
        memcpy(r6, rt, sizeof rt);
        mean = mt;
        if (at_bound) {
            bound_hits++;
            snprintf(last_bound, sizeof last_bound, "%s", res->bound);
        } else {
            res->bound[0] = '\0';
        }
    }
    if (st == FT_OK && res->converged) {
        /* Jacobian at the solution, for the report */
        st = jacobian(&c, x, r6, J, err);
        if (st == FT_OK && at_bound) {
            res->converged = 0;
            st = ft_error_set(err, FT_EBOUND, "trim ends on a kinematic limit: %s", res->bound);
        }
    }
    finish(&c, x, r6, &mean, J);
    ft_cycle_loads_destroy(&c.loads);
    res->status = st;
    return st;
}

ft_status ft_trim_jacobian(ft_aero_model *m, const ft_vehicle *veh, const ft_flight *flight,
                           const ft_kinematics *kin, const ft_trim_options *opt,
                           ft_trim_result *res, ft_error *err)
{
    memset(res, 0, sizeof *res);
    res->status = FT_EINVAL;
    if (!m || !veh || !flight || !kin || !opt)
        return ft_error_set(err, FT_EINVAL, "ft_trim_jacobian: NULL argument");
    ft_status st = ft_trim_options_check(opt, err);
    if (st != FT_OK)
        return res->status = st;
    trim_ctx c;
    st = begin(&c, m, veh, flight, kin, opt, res, err);
    if (st != FT_OK)
        return st;
    double x[FT_TRIM_MAX_UNKNOWNS] = {0}, r6[6] = {0}, J[6][6] = {{0}};
    ft_mean_loads mean;
    memset(&mean, 0, sizeof mean);
    read_vars(&c, x);
    st = residual(&c, x, r6, &mean, err);
    if (st == FT_OK)
        st = jacobian(&c, x, r6, J, err);
    finish(&c, x, r6, &mean, J);
    res->converged = 0;
    ft_cycle_loads_destroy(&c.loads);
    res->status = st;
    return st;
}
