/* Private units on purpose (optimize/sqp.h); otherwise the public API.
 * The least-power trim (flaptrim/optimize.h): the SQP core on synthetic
 * objectives with known optima, the QS optimum against the closed form of
 * the translational whole-wing model, bounds and kinematic limits that
 * bind, every optimum a trim, no worse than the plain trim, and the
 * refusal of bad free keys and bounds. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include <cmocka.h>

#include "fixtures.h"
#include "flaptrim/optimize.h"
#include "flaptrim/qs.h"
#include "optimize/sqp.h"

/* ---- the SQP core on synthetic smooth objectives ----------------------- */

/* f = a^2 + 2 b^2 + a b / 2, a = u0 - 0.3, b = u1 - 0.6: a convex quadratic
 * with its minimum at (0.3, 0.6); with g = u0 + u1 - 0.7 <= 0 the minimum
 * moves onto the line, where grad f = lambda grad g gives 2a + b/2 =
 * 4b + a/2, i.e. a = 7b/3, and a + b = -0.2: (a, b) = (-0.14, -0.06). */
static ft_status quad_eval(void *ctx, const double *u, int probe, double *f, double *g,
                           double *h, int *defined, ft_error *err)
{
    int *constrained = ctx;
    double a = u[0] - 0.3, b = u[1] - 0.6;
    *f = a * a + 2.0 * b * b + 0.5 * a * b;
    if (*constrained)
        g[0] = u[0] + u[1] - 0.7;
    return FT_OK;
}

static void run_quadratic(int constrained, double *u)
{
    double lo[2] = {0, 0}, hi[2] = {1, 1}, step[2] = {1e-7, 1e-7}, ctol[1] = {1e-12};
    ft_sqp_problem p = {2, constrained, 0, lo, hi, step, ctol, 1e-10, 1e-15, 200, quad_eval,
                        NULL, &constrained};
    ft_sqp_outcome out;
    ft_error err;
    u[0] = 0.9, u[1] = 0.1;
    assert_int_equal(ft_sqp_minimize(&p, u, &out, &err), FT_OK);
    assert_true(out.nlopt_result > 0);
    assert_true(out.evaluations < 50);
}

/* Tolerance 1e-5: a forward difference with step 1e-7 of a quadratic of
 * curvature <= 4 errs by <= 2e-7 in the gradient, which moves the
 * stationary point by about that over the smallest curvature (~2). */
static void test_sqp_interior_optimum(void **state)
{
    (void)state;
    double u[2];
    run_quadratic(0, u);
    assert_true(fabs(u[0] - 0.3) < 1e-5);
    assert_true(fabs(u[1] - 0.6) < 1e-5);
}

static void test_sqp_constrained_optimum(void **state)
{
    (void)state;
    double u[2];
    run_quadratic(1, u);
    assert_true(fabs(u[0] - 0.16) < 1e-5);
    assert_true(fabs(u[1] - 0.54) < 1e-5);
}

/* f undefined for u0 > 0.5 (as where no trim exists) with the minimum of
 * (u0 - 0.4)^2 inside: the SQP steps back from the undefined region. */
static ft_status partial_eval(void *ctx, const double *u, int probe, double *f, double *g,
                              double *h, int *defined, ft_error *err)
{
    (void)ctx;
    if (u[0] > 0.5) {
        *defined = 0;
        return FT_OK;
    }
    *f = (u[0] - 0.4) * (u[0] - 0.4);
    return FT_OK;
}

static void test_sqp_steps_back_from_undefined(void **state)
{
    (void)state;
    double lo[1] = {0}, hi[1] = {1}, step[1] = {1e-7}, u[1] = {0.05};
    ft_sqp_problem p = {1, 0, 0, lo, hi, step, NULL, 1e-10, 1e-15, 200, partial_eval, NULL, NULL};
    ft_sqp_outcome out;
    ft_error err;
    assert_int_equal(ft_sqp_minimize(&p, u, &out, &err), FT_OK);
    assert_true(fabs(u[0] - 0.4) < 1e-5);
}

/* ---- the QS optimum ----------------------------------------------------- */

static ft_opt_result res; /* large: off the stack */

/* The dissertation's whole-wing model (translational only) in hover. */
static void translational_case(ft_case *c)
{
    ft_case_default(c);
    ft_error err;
    assert_int_equal(ft_case_set(c, "qs.model=dissertation", &err), FT_OK);
}

static ft_status optimize(const ft_case *c, const ft_opt_options *o)
{
    ft_aero_model *m = NULL;
    ft_error err;
    assert_int_equal(ft_qs_create(&c->qs, &m, &err), FT_OK);
    ft_status st = ft_optimize(c, m, o, NULL, NULL, &res, &err);
    ft_aero_destroy(&m);
    return st;
}

/* The reported optimum is a trim: re-evaluated independently of the
 * optimiser, its normalised residual is within the case's trim tolerance;
 * and it is no worse than the plain trim. */
static void assert_trimmed_and_no_worse(const ft_case *c)
{
    assert_true(res.trim.converged);
    ft_case at = *c;
    ft_error err;
    ft_vehicle v;
    assert_int_equal(ft_vehicle_init(&at.vehicle, &v, &err), FT_OK);
    ft_aero_model *m = NULL;
    ft_cycle_loads *L = NULL;
    assert_int_equal(ft_qs_create(&c->qs, &m, &err), FT_OK);
    assert_int_equal(ft_cycle_loads_create(c->trim.samples, &L, &err), FT_OK);
    assert_int_equal(ft_aero_evaluate(m, &v, &res.trim.flight, &res.trim.kinematics, L, &err),
                     FT_OK);
    ft_mean_loads mean;
    ft_cycle_loads_mean(L, &mean);
    ft_flight_state fs;
    assert_int_equal(ft_flight_state_eval(&res.trim.flight, v.spec.gravity, &fs, &err), FT_OK);
    double r[6];
    ft_trim_residual(&v, &fs, &mean, r);
    for (int k = 0; k < 6; k++)
        assert_true(fabs(r[k]) <= c->trim.tolerance);
    assert_true(fabs(mean.power - res.power) <= 1e-12 * res.power);
    if (res.plain_converged)
        assert_true(res.power <= res.plain_power * (1.0 + 1e-12));
    ft_cycle_loads_destroy(&L);
    ft_aero_destroy(&m);
}

/* Closed form of the whole-wing translational model in hover: with the tip
 * speed V = 2 pi f phi_max R |sin tau| and alpha(tau) = 90 deg - (90 deg -
 * alpha_mid) tanh(C |sin tau|) / tanh C on both half strokes, the mean lift
 * is K (f phi_max)^2 <sin^2 C_L> and the power (drag at 75 % span times its
 * speed) K' (f phi_max)^3 <|sin|^3 C_D> (<> the mean over the trim's n
 * phases). At fixed lift W, (f phi_max)^2 = W / (K <sin^2 C_L>), so
 *   P / W^(3/2) ~ F(alpha_mid) = <|sin|^3 C_D> / <sin^2 C_L>^(3/2),
 * independent of f and phi_max: the optimum in alpha_mid minimises F, and
 * frequency is a flat direction. */
static double closed_form(double alpha_mid, int n, double C)
{
    double num = 0.0, den = 0.0;
    for (int i = 0; i < n; i++) {
        double s = fabs(sin(2.0 * M_PI * i / n));
        double a = 0.5 * M_PI - (0.5 * M_PI - alpha_mid) * tanh(C * s) / tanh(C);
        double cl, cd;
        ft_coef_eval(FT_COEF_DEFAULT, a, &cl, &cd);
        num += s * s * s * cd;
        den += s * s * cl;
    }
    return (num / n) / pow(den / n, 1.5);
}

/* argmin of the closed form by golden sections on [lo, hi] (unimodal there:
 * checked on a grid by the caller). */
static double closed_form_argmin(double lo, double hi, int n, double C)
{
    const double g = 0.5 * (sqrt(5.0) - 1.0);
    double a = lo, b = hi;
    while (b - a > 1e-12) {
        double x1 = b - g * (b - a), x2 = a + g * (b - a);
        if (closed_form(x1, n, C) < closed_form(x2, n, C))
            b = x2;
        else
            a = x1;
    }
    return 0.5 * (a + b);
}

/* The QS optimum of alpha_mid is the minimum of the closed form. Tolerance
 * 1e-4 deg: the optimiser's gradient is a forward difference of single
 * cycles (noise-free) with step h = 1e-7 in u = (alpha_mid - 5 deg) / 80 deg,
 * whose truncation error, of order J'' h / 2, moves the stationary point by
 * up to about h / 2 = 4e-6 deg, and the SQP stops once a step is below
 * xtol = 1e-7 in u (8e-6 deg); 1e-4 deg is over eight times their sum. The power ratio to the plain trim matches
 * the closed form's to 1e-9 (the trims' tolerance). */
static void test_alpha_mid_matches_closed_form(void **state)
{
    (void)state;
    ft_case c;
    translational_case(&c);
    ft_opt_options o;
    ft_opt_options_default(&o);
    ft_error err;
    assert_int_equal(ft_opt_add_free(&o, &c, "kinematics.alpha_mid", &err), FT_OK);
    assert_int_equal(ft_opt_set_bound(&o, &c, "kinematics.alpha_mid=5:85 deg", &err), FT_OK);
    double C = c.kinematics.wing[0].pitch_sharpness;
    int n = c.trim.samples;
    /* unimodal on the bounds: one sign change of the slope on a 1-deg grid */
    int changes = 0;
    for (int d = 6; d < 85; d++) {
        double s0 = closed_form((d - 0.5) * DEG, n, C) - closed_form((d - 1.0) * DEG, n, C);
        double s1 = closed_form((d + 0.5) * DEG, n, C) - closed_form(d * DEG, n, C);
        changes += (s0 < 0) != (s1 < 0);
    }
    assert_int_equal(changes, 1);
    double a_star = closed_form_argmin(5 * DEG, 85 * DEG, n, C);
    assert_int_equal(optimize(&c, &o), FT_OK);
    assert_true(fabs(res.value[0] - a_star) < 1e-4 * DEG);
    assert_true(res.active[0] == '\0');
    assert_false(res.at_lower[0] || res.at_upper[0]);
    assert_trimmed_and_no_worse(&c);
    /* P_opt / P_plain = F(alpha*) / F(alpha_plain) */
    double ratio = closed_form(res.value[0], n, C) / closed_form(c.kinematics.wing[0].alpha_mid, n, C);
    assert_true(fabs(res.power / res.plain_power - ratio) < 1e-9);
}

/* Bounds above the closed form's minimum: F rises on [alpha*, 90 deg], so
 * the optimum is the lower bound exactly, reported as active. */
static void test_optimum_at_a_bound(void **state)
{
    (void)state;
    ft_case c;
    translational_case(&c);
    int n = c.trim.samples;
    double C = c.kinematics.wing[0].pitch_sharpness;
    double a_star = closed_form_argmin(5 * DEG, 85 * DEG, n, C);
    double lo = ceil(a_star / DEG) + 10.0;
    for (double d = lo; d < 80.0; d += 1.0)
        assert_true(closed_form((d + 1) * DEG, n, C) > closed_form(d * DEG, n, C));
    ft_opt_options o;
    ft_opt_options_default(&o);
    ft_error err;
    char bound[96];
    snprintf(bound, sizeof bound, "kinematics.alpha_mid=%g:80 deg", lo);
    assert_int_equal(ft_opt_add_free(&o, &c, "kinematics.alpha_mid", &err), FT_OK);
    assert_int_equal(ft_opt_set_bound(&o, &c, bound, &err), FT_OK);
    assert_int_equal(optimize(&c, &o), FT_OK);
    assert_true(fabs(res.value[0] - lo * DEG) < 1e-9);
    assert_true(res.at_lower[0]);
    assert_non_null(strstr(res.active, "kinematics.alpha_mid"));
    assert_non_null(strstr(res.active, "lower bound"));
    assert_trimmed_and_no_worse(&c);
}

/* Frequency at fixed lift: the closed form above has no f in it, so the
 * power of the translational model is the same at every frequency (f phi_max
 * fixed by the lift). Freed over [150, 250] Hz the optimiser finds nothing
 * to gain: the saving is within the trims' 1e-9 and every iterate's power
 * equals the plain trim's to that. */
static void test_frequency_is_a_flat_direction(void **state)
{
    (void)state;
    ft_case c;
    translational_case(&c);
    ft_opt_options o;
    ft_opt_options_default(&o);
    ft_error err;
    assert_int_equal(ft_opt_add_free(&o, &c, "kinematics.frequency", &err), FT_OK);
    assert_int_equal(ft_opt_set_bound(&o, &c, "kinematics.frequency=150:250 Hz", &err), FT_OK);
    assert_int_equal(optimize(&c, &o), FT_OK);
    assert_true(fabs(res.saving) < 1e-9);
    for (int e = 0; e < res.n_history; e++)
        assert_true(fabs(res.history[e].power / res.plain_power - 1.0) < 1e-9);
    assert_trimmed_and_no_worse(&c);
}

/* A lower phi_sum_limit than the free optimum needs: the optimum sits on
 * phi_max + |phi_off| = limit, named as active, and still trims with the
 * case's own limits. */
static void test_kinematic_limit_binds(void **state)
{
    (void)state;
    ft_case c;
    ft_case_default(&c);
    ft_error err;
    assert_int_equal(ft_case_set(&c, "trim.phi_sum_limit=65 deg", &err), FT_OK);
    ft_opt_options o;
    ft_opt_options_default(&o);
    assert_int_equal(ft_opt_add_free(&o, &c, "kinematics.alpha_mid", &err), FT_OK);
    assert_int_equal(optimize(&c, &o), FT_OK);
    const ft_wing_motion *w = &res.trim.kinematics.wing[0];
    assert_true(fabs(w->phi_max + fabs(w->phi_off) - 65 * DEG) < 1e-6);
    assert_non_null(strstr(res.active, "phi_max + |phi_off|"));
    assert_trimmed_and_no_worse(&c);
    assert_true(res.saving > 0.0);
}

/* Frequencies so low that the lift needs a stroke beyond the limit: no
 * trim within the bounds, FT_EBOUND naming the limit and the bound. */
static void test_infeasible_bounds(void **state)
{
    (void)state;
    ft_case c;
    ft_case_default(&c);
    ft_opt_options o;
    ft_opt_options_default(&o);
    ft_error err;
    assert_int_equal(ft_opt_add_free(&o, &c, "kinematics.frequency", &err), FT_OK);
    assert_int_equal(ft_opt_set_bound(&o, &c, "kinematics.frequency=50:80 Hz", &err), FT_OK);
    assert_int_equal(optimize(&c, &o), FT_EBOUND);
    assert_non_null(strstr(res.why, "phi_max + |phi_off|"));
    assert_non_null(strstr(res.why, "kinematics.frequency = 80 Hz (upper bound)"));
}

/* Both methods reach the same optimum of the full QS model (1e-4 deg, as
 * above; power to 1e-9), the simultaneous one with its answer polished into
 * a trim. */
static void test_methods_agree(void **state)
{
    (void)state;
    ft_case c;
    ft_case_default(&c);
    ft_opt_options o;
    ft_opt_options_default(&o);
    ft_error err;
    assert_int_equal(ft_opt_add_free_list(&o, &c, "kinematics.alpha_mid, kinematics.pitch_sharpness",
                                          &err),
                     FT_OK);
    assert_int_equal(ft_opt_set_bound(&o, &c, "kinematics.pitch_sharpness=1:10", &err), FT_OK);
    assert_int_equal(optimize(&c, &o), FT_OK);
    assert_trimmed_and_no_worse(&c);
    double a = res.value[0], p = res.power;
    o.method = FT_OPT_SIMULTANEOUS;
    assert_int_equal(optimize(&c, &o), FT_OK);
    assert_trimmed_and_no_worse(&c);
    assert_true(fabs(res.value[0] - a) < 1e-4 * DEG);
    assert_true(fabs(res.power - p) < 1e-9 * p);
}

static void count_progress(void *ctx, const ft_opt_point *p)
{
    int *n = ctx;
    assert_int_equal(p->evaluation, *n);
    (*n)++;
}

/* In hover every trim lifts exactly W, so the greatest L/P is the least P:
 * both objectives give one optimum (1e-4 deg as above, L/P to 1e-9); the
 * progress callback sees every evaluation, in order. */
static void test_lift_to_power_in_hover_is_least_power(void **state)
{
    (void)state;
    ft_case c;
    ft_case_default(&c);
    ft_opt_options o;
    ft_opt_options_default(&o);
    ft_error err;
    assert_int_equal(ft_opt_add_free(&o, &c, "kinematics.alpha_mid", &err), FT_OK);
    assert_int_equal(optimize(&c, &o), FT_OK);
    double a = res.value[0], lp = res.lift_to_power;
    o.objective = FT_OPT_LIFT_TO_POWER;
    ft_aero_model *m = NULL;
    assert_int_equal(ft_qs_create(&c.qs, &m, &err), FT_OK);
    int calls = 0;
    assert_int_equal(ft_optimize(&c, m, &o, count_progress, &calls, &res, &err), FT_OK);
    ft_aero_destroy(&m);
    assert_int_equal(calls, res.evaluations);
    assert_int_equal(calls, res.n_history);
    assert_true(fabs(res.value[0] - a) < 1e-4 * DEG);
    assert_true(fabs(res.lift_to_power / lp - 1.0) < 1e-9);
    assert_true(res.lift_to_power >= res.plain_lift_to_power);
    assert_trimmed_and_no_worse(&c);
}

/* Fourier harmonics as free keys (pitch_sin[1] and [3] of a sinusoidal
 * pitch law): the optimum is a trim no worse than the plain one, the other
 * coefficients are kept, and its --set assignments (the list written whole)
 * give a case that trims to the same power (to 1e-9, the trims' tolerance). */
static void test_fourier_harmonics(void **state)
{
    (void)state;
    ft_case c;
    ft_case_default(&c);
    ft_error err;
    assert_int_equal(ft_case_set(&c, "kinematics.law=fourier", &err), FT_OK);
    assert_int_equal(ft_case_set(&c, "kinematics.pitch_sin=-50, 0.5, 0 deg", &err), FT_OK);
    ft_opt_options o;
    ft_opt_options_default(&o);
    assert_int_equal(ft_opt_add_free_list(&o, &c, "kinematics.pitch_sin[1],kinematics.pitch_sin[3]",
                                          &err),
                     FT_OK);
    assert_int_equal(o.free[0].harmonic, 1);
    assert_int_equal(ft_opt_set_bound(&o, &c, "kinematics.pitch_sin[1]=-80:-20 deg", &err), FT_OK);
    assert_true(fabs(o.free[0].lo + 80 * DEG) < 1e-15 && fabs(o.free[0].hi + 20 * DEG) < 1e-15);
    assert_int_equal(ft_opt_set_bound(&o, &c, "kinematics.pitch_sin[3]=-20:20 deg", &err), FT_OK);
    assert_int_equal(optimize(&c, &o), FT_OK);
    assert_trimmed_and_no_worse(&c);
    assert_true(res.saving > 0.0);
    const ft_wing_motion *w = &res.trim.kinematics.wing[1];
    assert_true(fabs(w->pitch_sin[0] - res.value[0]) < 1e-15);
    assert_true(fabs(w->pitch_sin[1] - 0.5 * DEG) < 1e-15); /* kept */
    assert_true(fabs(w->pitch_sin[2] - res.value[1]) < 1e-15);
    char lines[FT_OPT_MAX_FREE][FT_OPT_ASSIGN_LEN];
    assert_int_equal(ft_opt_assignments(&o, &c, res.value, lines, &err), 1);
    assert_null(strchr(lines[0], ' '));
    ft_case again = c;
    assert_int_equal(ft_case_set(&again, lines[0], &err), FT_OK);
    ft_vehicle v;
    ft_aero_model *m = NULL;
    static ft_trim_result t;
    assert_int_equal(ft_vehicle_init(&again.vehicle, &v, &err), FT_OK);
    assert_int_equal(ft_qs_create(&again.qs, &m, &err), FT_OK);
    assert_int_equal(ft_trim_solve(m, &v, &again.flight, &again.kinematics, &again.trim, &t, &err),
                     FT_OK);
    ft_aero_destroy(&m);
    assert_true(fabs(t.mean.power / res.power - 1.0) < 1e-9);
    /* a harmonic needs the Fourier law, a list and k in 1..8 */
    ft_opt_options_default(&o);
    assert_int_equal(ft_opt_add_free(&o, &c, "kinematics.pitch_sin[9]", &err), FT_EKEY);
    assert_int_equal(ft_opt_add_free(&o, &c, "kinematics.pitch_mean[1]", &err), FT_EINVAL);
    ft_case_default(&c);
    assert_int_equal(ft_opt_add_free(&o, &c, "kinematics.pitch_sin[1]", &err), FT_EINVAL);
    assert_non_null(strstr(err.message, "law = fourier"));
}

/* Bad free keys and bounds are refused naming the option and the key. */
static void test_bad_free_and_bound(void **state)
{
    (void)state;
    ft_case c;
    ft_case_default(&c);
    ft_opt_options o;
    ft_opt_options_default(&o);
    ft_error err;
    assert_int_equal(ft_opt_add_free(&o, &c, "kinematics.phi_max", &err), FT_EINVAL);
    assert_non_null(strstr(err.message, "trim variable"));
    assert_int_equal(ft_opt_add_free(&o, &c, "kinematics.alpha_mdi", &err), FT_EKEY);
    assert_non_null(strstr(err.message, "--free"));
    assert_int_equal(ft_opt_add_free(&o, &c, "kinematics.flap_cos", &err), FT_EINVAL);
    assert_int_equal(ft_opt_add_free(&o, &c, "wing.length", &err), FT_EKEY);
    assert_int_equal(ft_opt_add_free(&o, &c, "kinematics.right.alpha_mid", &err), FT_EINVAL);
    assert_non_null(strstr(err.message, "equations = full"));
    assert_int_equal(ft_opt_add_free_list(&o, &c, "kinematics.alpha_mid,,", &err), FT_EKEY);
    o.n_free = 0;
    assert_int_equal(ft_opt_add_free(&o, &c, "kinematics.alpha_mid", &err), FT_OK);
    assert_int_equal(ft_opt_add_free(&o, &c, "kinematics.alpha_mid", &err), FT_EINVAL);
    assert_int_equal(ft_opt_set_bound(&o, &c, "kinematics.alpha_mid=10:100 deg", &err), FT_ERANGE);
    assert_non_null(strstr(err.message, "--bound"));
    assert_int_equal(ft_opt_set_bound(&o, &c, "kinematics.alpha_mid=10:20", &err), FT_EUNIT);
    assert_int_equal(ft_opt_set_bound(&o, &c, "kinematics.alpha_mid=30:20 deg", &err), FT_ERANGE);
    assert_int_equal(ft_opt_set_bound(&o, &c, "kinematics.frequency=1:2 Hz", &err), FT_EKEY);
    assert_int_equal(ft_opt_set_bound(&o, &c, "kinematics.alpha_mid=10 deg", &err), FT_EPARSE);
    assert_int_equal(ft_opt_set_bound(&o, &c, "kinematics.alpha_mid=10:20 deg", &err), FT_OK);
    assert_true(fabs(o.free[0].lo - 10 * DEG) < 1e-15 && fabs(o.free[0].hi - 20 * DEG) < 1e-15);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sqp_interior_optimum),
        cmocka_unit_test(test_sqp_constrained_optimum),
        cmocka_unit_test(test_sqp_steps_back_from_undefined),
        cmocka_unit_test(test_alpha_mid_matches_closed_form),
        cmocka_unit_test(test_optimum_at_a_bound),
        cmocka_unit_test(test_frequency_is_a_flat_direction),
        cmocka_unit_test(test_kinematic_limit_binds),
        cmocka_unit_test(test_infeasible_bounds),
        cmocka_unit_test(test_methods_agree),
        cmocka_unit_test(test_lift_to_power_in_hover_is_least_power),
        cmocka_unit_test(test_fourier_harmonics),
        cmocka_unit_test(test_bad_free_and_bound),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
