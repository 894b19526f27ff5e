/* Trim solver: convergence, the hover Jacobian, symmetry and failure
 * reporting. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "fixtures.h"
#include "flaptrim/qs.h"
#include "flaptrim/sweep.h"
#include "flaptrim/trim.h"

static ft_trim_result result; /* large: keep it off the stack */

static ft_status trim(fixture *fx, const ft_qs_options *qo, const ft_kinematics *guess)
{
    ft_error err;
    ft_aero_model *m = NULL;
    assert_int_equal(ft_qs_create(qo, &m, &err), FT_OK);
    ft_status st = ft_trim_solve(m, &fx->vehicle, &fx->c.flight, guess, &fx->c.trim, &result, &err);
    ft_aero_destroy(&m);
    return st;
}

static void set_guess(ft_kinematics *k, double phi_max, double phi_off, double beta)
{
    for (int s = 0; s < FT_NWINGS; s++) {
        k->wing[s].phi_max = phi_max;
        k->wing[s].phi_off = phi_off;
        k->wing[s].beta = beta;
    }
}

/* Hover trim converges in a handful of iterations from several starting
 * guesses to one solution (agreement 1e-8 rad: the residual tolerance 1e-10
 * over a Jacobian of order 1 per rad), residual below tolerance. */
static void test_hover_converges_from_several_guesses(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    ft_qs_options qo = fx.c.qs;
    const double guesses[][3] = {{45, 0, 0}, {30, -10, 10}, {70, 15, -15}, {55, 9, 2}};
    double ref[3] = {0};
    for (size_t g = 0; g < sizeof guesses / sizeof *guesses; g++) {
        ft_kinematics k = fx.c.kinematics;
        set_guess(&k, guesses[g][0] * DEG, guesses[g][1] * DEG, guesses[g][2] * DEG);
        assert_int_equal(trim(&fx, &qo, &k), FT_OK);
        assert_true(result.converged);
        assert_true(result.iterations <= 10);
        assert_true(result.residual_norm < fx.c.trim.tolerance);
        assert_true(fabs(result.mean.F[2] + fx.vehicle.weight) < 1e-9 * fx.vehicle.weight);
        for (int i = 0; i < 3; i++) {
            if (g == 0)
                ref[i] = result.x[i];
            else
                assert_true(fabs(result.x[i] - ref[i]) < 1e-8);
        }
    }
    /* flap offset toward the tail balances the hinges 0.3 mm ahead of the CG */
    assert_true(ref[1] > 0.0);
    assert_true(fabs(ref[2]) < 5 * DEG);
}

/* Translational-only (dissertation) model at hover: F_z is proportional to
 * phi_max^2, so dFz/dphi_max = 2 Fz / phi_max; tilting the stroke plane by
 * d beta tilts the mean thrust W by d beta, so dFx/dbeta = W pi/180 per
 * degree; beta = 0 exactly by symmetry. Tolerance 1e-3 relative: the
 * forward difference (step 0.01 deg) has truncation error ~ step/phi_max. */
static void test_hover_jacobian_structure(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    ft_qs_options qo = fx.c.qs;
    qo.variant = FT_QS_DISSERTATION;
    assert_int_equal(trim(&fx, &qo, &fx.c.kinematics), FT_OK);
    double W = fx.vehicle.weight, phi = result.x[0];
    /* rows Fx, Fz, My; columns phi_max, phi_off, beta; SI per degree */
    double dFz_dphi = result.jacobian[1][0], dFx_dbeta = result.jacobian[0][2];
    assert_true(rel_diff(dFz_dphi, 2.0 * (-W) / (phi / DEG), 0) < 1e-3);
    assert_true(rel_diff(dFx_dbeta, W * M_PI / 180.0, 0) < 1e-3);
    assert_true(fabs(result.x[2]) < 1e-9);
    /* appendix A structure: Fx barely depends on phi_max and phi_off, Fz on
     * phi_off and beta; My depends on phi_off */
    assert_true(fabs(result.jacobian[0][0]) < 1e-3 * fabs(dFx_dbeta));
    assert_true(fabs(result.jacobian[1][1]) < 1e-3 * fabs(dFz_dphi));
    assert_true(fabs(result.jacobian[1][2]) < 1e-3 * fabs(dFz_dphi));
    assert_true(result.jacobian[2][1] < 0.0);
}

/* Full six-equation trim of a symmetric flight (and of a turn at zero
 * rate) equals the longitudinal trim, with mirrored wings. 1e-8 rad. */
static void test_full_trim_matches_longitudinal(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    fx.c.flight.speed = 0.4;
    ft_qs_options qo = fx.c.qs;
    assert_int_equal(trim(&fx, &qo, &fx.c.kinematics), FT_OK);
    double lon[3];
    for (int i = 0; i < 3; i++)
        lon[i] = result.x[i];
    fx.c.trim.equations = FT_TRIM_EQ_FULL;
    assert_int_equal(trim(&fx, &qo, &fx.c.kinematics), FT_OK);
    assert_int_equal(result.n, 6);
    for (int i = 0; i < 3; i++) {
        assert_true(fabs(result.x[i] - lon[i]) < 1e-8);     /* right wing */
        assert_true(fabs(result.x[3 + i] - lon[i]) < 1e-8); /* left wing */
    }
}

/* A coordinated turn trims with zero lateral body force and the normal load
 * factor of eq. 6.23: F_z = -W sec(phi_B). */
static void test_coordinated_turn(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    fx.c.flight.speed = 0.5;
    fx.c.flight.turn_rate = 200 * DEG;
    ft_qs_options qo = fx.c.qs;
    assert_int_equal(trim(&fx, &qo, &fx.c.kinematics), FT_OK);
    double roll = atan(0.5 * fx.c.flight.turn_rate / fx.vehicle.spec.gravity);
    double W = fx.vehicle.weight;
    assert_true(fabs(result.mean.F[1]) < 1e-9 * W);
    assert_true(rel_diff(result.mean.F[2], -W / cos(roll), 0) < 1e-9);
    assert_true(fabs(result.x[0] - result.x[3]) > 1e-6); /* the wings differ */
}

/* Speed raises the stroke-plane angle (continuation 0 -> 0.8 m/s). */
static void test_beta_increases_with_speed(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    ft_qs_options qo = fx.c.qs;
    ft_kinematics k = fx.c.kinematics;
    double last = -1.0;
    for (int i = 0; i <= 4; i++) {
        fx.c.flight.speed = 0.2 * i;
        assert_int_equal(trim(&fx, &qo, &k), FT_OK);
        assert_true(result.x[2] > last);
        last = result.x[2];
        k = result.kinematics;
    }
}

/* P ~ W^1.5 for the translational-only model in hover: lift ~ phi^2 so
 * phi ~ W^0.5, power ~ phi^3 ~ W^1.5 (exact for the dissertation model,
 * whose force acts on the pitch axis). 1.2 W vs 0.8 W: ratio 1.5^1.5.
 * Tolerance 1e-8 (trim tolerance 1e-10). */
static void test_power_scales_with_weight(void **state)
{
    (void)state;
    double P[2];
    const double factor[2] = {0.8, 1.2};
    for (int j = 0; j < 2; j++) {
        fixture fx;
        assert_int_equal(fixture_baseline(&fx), 0);
        fx.c.vehicle.mass *= factor[j];
        ft_error err;
        assert_int_equal(ft_vehicle_init(&fx.c.vehicle, &fx.vehicle, &err), FT_OK);
        ft_qs_options qo = fx.c.qs;
        qo.variant = FT_QS_DISSERTATION;
        assert_int_equal(trim(&fx, &qo, &fx.c.kinematics), FT_OK);
        P[j] = result.mean.power;
    }
    assert_true(rel_diff(P[1] / P[0], pow(1.5, 1.5), 0) < 1e-8);
}

/* Failures are reported as such: an iteration cap, and a speed beyond the
 * kinematic limits (phi_max + |phi_off| <= 90 deg binds). */
static void test_failures_reported(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    ft_qs_options qo = fx.c.qs;
    fx.c.trim.max_iterations = 1;
    assert_int_equal(trim(&fx, &qo, &fx.c.kinematics), FT_EMAXITER);
    assert_false(result.converged);
    assert_int_equal(result.n_history, 2);
    assert_true(result.history[1] < result.history[0]);

    assert_int_equal(fixture_baseline(&fx), 0);
    fx.c.flight.speed = 2.5;
    ft_status st = trim(&fx, &qo, &fx.c.kinematics);
    assert_true(st == FT_EBOUND || st == FT_ENOCONV || st == FT_EMAXITER);
    assert_false(result.converged);
    assert_true(result.residual_norm > fx.c.trim.tolerance);
}

/* Body pitch as a trim variable in place of phi_off: with a symmetric
 * stroke (phi_off = 0) the mean wing force acts on the line through the
 * hinges normal to the stroke plane, so hover trim pitches the body until
 * the hinges are straight above the CG, theta_B = atan(x_h / -z_h), with
 * the stroke plane level, beta = theta_B. Tolerance 1e-9 rad (trim tol). */
static void test_body_pitch_as_trim_variable(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    fx.c.trim.vars[1] = FT_TRIM_BODY_PITCH;
    ft_qs_options qo = fx.c.qs;
    assert_int_equal(trim(&fx, &qo, &fx.c.kinematics), FT_OK);
    double expect = atan(fx.c.vehicle.hinge[0] / -fx.c.vehicle.hinge[2]);
    assert_true(fabs(result.x[1] - expect) < 1e-9);
    assert_true(fabs(result.x[2] - expect) < 1e-9);
    assert_true(fabs(result.flight.body_pitch - expect) < 1e-9);
}

/* --vary parsing: points, units, and the errors. */
static void test_sweep_range_parse(void **state)
{
    (void)state;
    ft_sweep_range r;
    ft_error err;
    assert_int_equal(ft_sweep_range_parse("flight.speed=0:0.1:1.8 m/s", &r, &err), FT_OK);
    assert_string_equal(r.key, "flight.speed");
    assert_string_equal(r.unit, "m/s");
    assert_int_equal(r.n, 19);
    assert_true(fabs(ft_sweep_value(&r, 18) - 1.8) < 1e-12);
    assert_int_equal(ft_sweep_range_parse("kinematics.alpha_mid = 50 : -5 : 30 deg", &r, &err), FT_OK);
    assert_int_equal(r.n, 5);
    assert_int_equal(ft_sweep_range_parse("qs.strips=10:10:40", &r, &err), FT_OK);
    assert_string_equal(r.unit, "");
    assert_int_equal(ft_sweep_range_parse("flight.speed=0:0:1", &r, &err), FT_ERANGE);
    assert_int_equal(ft_sweep_range_parse("flight.speed=0:-1:1", &r, &err), FT_ERANGE);
    assert_int_equal(ft_sweep_range_parse("flight.speed=0:0.1", &r, &err), FT_EPARSE);
    assert_int_equal(ft_sweep_range_parse("0:0.1:1", &r, &err), FT_EPARSE);
    assert_int_equal(ft_sweep_range_parse("flight.speed=0:1e-9:1", &r, &err), FT_ERANGE);
    /* the key table answers for the swept keys, per-wing sections included */
    assert_string_equal(ft_case_key_lookup("flight.speed")->unit, "m/s");
    assert_string_equal(ft_case_key_lookup("kinematics.left.phi_max")->key, "phi_max");
    assert_null(ft_case_key_lookup("flight.sped"));
    assert_null(ft_case_key_lookup("speed"));
}

/* A sweep with continuation gives at each point the trim a direct solve
 * from that point's neighbour gives (1e-8 rad), all converged, and rejects
 * an out-of-range value before trimming anything. */
static void test_sweep_matches_direct_trims(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    ft_error err;
    ft_aero_model *m = NULL;
    assert_int_equal(ft_qs_create(&fx.c.qs, &m, &err), FT_OK);
    ft_sweep_range r;
    assert_int_equal(ft_sweep_range_parse("flight.speed=0:0.3:0.9 m/s", &r, &err), FT_OK);
    ft_sweep_point pts[4];
    static ft_trim_result scratch;
    assert_int_equal(ft_sweep_run(&fx.c, m, &r, pts, &scratch, NULL, NULL, &err), FT_OK);
    for (int i = 0; i < r.n; i++) {
        assert_true(pts[i].converged);
        assert_true(fabs(pts[i].value_si - 0.3 * i) < 1e-12);
        fixture f2 = fx;
        f2.c.flight.speed = 0.3 * i;
        ft_kinematics guess = i ? pts[i - 1].kinematics : fx.c.kinematics;
        assert_int_equal(ft_trim_solve(m, &f2.vehicle, &f2.c.flight, &guess, &f2.c.trim, &result, &err),
                         FT_OK);
        for (int j = 0; j < 3; j++)
            assert_true(fabs(result.x[j] - pts[i].x[j]) < 1e-8);
    }
    assert_int_equal(ft_sweep_range_parse("flight.speed=0:50:150 m/s", &r, &err), FT_OK);
    ft_sweep_point many[4];
    assert_int_equal(ft_sweep_run(&fx.c, m, &r, many, &scratch, NULL, NULL, &err), FT_ERANGE);
    ft_aero_destroy(&m);
}

/* The envelope search brackets the first failure within its tolerance and
 * names the binding limit; the trim just below it converges. */
static void test_envelope_speed(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    ft_error err;
    ft_aero_model *m = NULL;
    assert_int_equal(ft_qs_create(&fx.c.qs, &m, &err), FT_OK);
    static ft_envelope_result env;
    static ft_trim_result scratch;
    assert_int_equal(ft_envelope_search(&fx.c, m, "flight.speed", 0.2, 10.0, 1e-3, &env, &scratch,
                                        NULL, NULL, &err),
                     FT_OK);
    assert_true(env.found_failure);
    assert_true(env.failed_si - env.value_si <= 1e-3 && env.failed_si > env.value_si);
    assert_true(env.last.converged);
    assert_non_null(strstr(env.why, "phi_max + |phi_off|"));
    ft_aero_destroy(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hover_converges_from_several_guesses),
        cmocka_unit_test(test_hover_jacobian_structure),
        cmocka_unit_test(test_full_trim_matches_longitudinal),
        cmocka_unit_test(test_coordinated_turn),
        cmocka_unit_test(test_beta_increases_with_speed),
        cmocka_unit_test(test_power_scales_with_weight),
        cmocka_unit_test(test_failures_reported),
        cmocka_unit_test(test_body_pitch_as_trim_variable),
        cmocka_unit_test(test_sweep_range_parse),
        cmocka_unit_test(test_sweep_matches_direct_trims),
        cmocka_unit_test(test_envelope_speed),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
