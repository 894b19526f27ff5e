/* Delta-airloads coupling against a synthetic high-fidelity model: the QS
 * model with other coefficients and terms, behind the same contract. The
 * coupled trim must converge to the direct trim of that model. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdlib.h>

#include "synthetic_hf.h"

static ft_couple_result result;
static ft_trim_result direct;

/* A high-fidelity model that also loads the body, as the CFD does (the
 * wings' flow meeting it): an inner model's wing loads plus a body force
 * and pitching moment that change with the flap amplitude and the phase. */
typedef struct {
    ft_aero_model *inner;
} body_hf;

static ft_status body_hf_evaluate(void *state, const ft_aero_input *in, ft_cycle_loads *L,
                                  ft_error *err)
{
    body_hf *b = state;
    ft_status st = ft_aero_evaluate(b->inner, in->vehicle, in->flight, in->kinematics, L, err);
    double W = in->vehicle->weight, R = in->vehicle->wing.spec.length;
    double amp = in->kinematics->wing[0].phi_max; /* [rad] */
    for (int i = 0; st == FT_OK && i < L->n; i++) {
        double c = cos(4.0 * M_PI * L->phase[i]);
        L->body[i].F_b[0] = 0.01 * W * c;
        L->body[i].F_b[2] = -0.08 * W * amp * (1.0 + 0.5 * c);
        L->body[i].M_cg[1] = 0.02 * W * R * (amp + c);
    }
    return st;
}

static void body_hf_destroy(void *state)
{
    body_hf *b = state;
    ft_aero_destroy(&b->inner);
    free(b);
}

static const ft_aero_model_type body_hf_type = {"hf+body", body_hf_evaluate, body_hf_destroy, 0};

static ft_aero_model *with_body_loads(ft_aero_model *inner)
{
    body_hf *b = calloc(1, sizeof *b);
    ft_aero_model *m = NULL;
    ft_error err;
    assert_non_null(b);
    b->inner = inner;
    assert_int_equal(ft_aero_create(&body_hf_type, b, &m, &err), FT_OK);
    return m;
}

/* Converged coupling reproduces the direct trim of the HF model: at the
 * fixed point QS + delta equals HF at K*, so K* trims HF. Measured: the
 * error falls about tenfold per iteration; tight tolerances (1e-9 rad,
 * 1e-9 W) reach 2e-10 rad in 10 iterations (asserted: 1e-8 rad); the
 * defaults stop after 4-5 iterations within 0.0015 deg (asserted: 0.01
 * deg, at most 6 iterations). */
static void run_case_hf(double speed, int tight, int body)
{
    fixture fx;
    ft_aero_model *qs = NULL, *hf = NULL;
    synthetic_models(speed, &fx, &qs, &hf);
    ft_error err;
    if (body)
        hf = with_body_loads(hf);
    assert_int_equal(ft_trim_solve(hf, &fx.vehicle, &fx.c.flight, &fx.c.kinematics, &fx.c.trim,
                                   &direct, &err),
                     FT_OK);
    ft_couple_options co;
    synthetic_couple_options(tight, &co);
    ft_status st = ft_couple_run(qs, hf, &fx.vehicle, &fx.c.flight, &fx.c.kinematics, &fx.c.trim,
                                 &co, NULL, NULL, NULL, &result, &err);
    if (st != FT_OK)
        fail_msg("coupling: %s", err.message);
    synthetic_check_direct(&result, &direct, speed, tight);
    ft_aero_destroy(&qs);
    ft_aero_destroy(&hf);
}

static void run_case(double speed, int tight) { run_case_hf(speed, tight, 0); }

/* The coordinated turn at 0.5 m/s and 540 deg/s: six per-wing variables
 * and all six equations, the coupled trim equal to the direct trim of the
 * synthetic model to 1e-8 rad per variable (tight tolerances). */
static void test_coupled_equals_direct_turn(void **state)
{
    (void)state;
    fixture fx;
    ft_aero_model *qs = NULL, *hf = NULL;
    synthetic_models(0.5, &fx, &qs, &hf);
    fx.c.flight.turn_rate = 540.0 * DEG;
    ft_error err;
    assert_int_equal(ft_trim_solve(hf, &fx.vehicle, &fx.c.flight, &fx.c.kinematics, &fx.c.trim,
                                   &direct, &err),
                     FT_OK);
    assert_int_equal(direct.n, 6);
    ft_couple_options co;
    synthetic_couple_options(1, &co);
    ft_status st = ft_couple_run(qs, hf, &fx.vehicle, &fx.c.flight, &fx.c.kinematics, &fx.c.trim,
                                 &co, NULL, NULL, NULL, &result, &err);
    if (st != FT_OK)
        fail_msg("coupling: %s", err.message);
    synthetic_check_direct(&result, &direct, 0.5, 1);
    /* the wings differ in a turn: the check compared two distinct sets */
    assert_true(fabs(direct.x[0] - direct.x[3]) + fabs(direct.x[2] - direct.x[5]) > 1e-4);
    ft_aero_destroy(&qs);
    ft_aero_destroy(&hf);
}

/* The body's high-fidelity loads enter the trim, so the delta carries them
 * (without the body delta this coupling stalls at the body's share). */
static void test_coupled_equals_direct_with_body_loads(void **state)
{
    (void)state;
    run_case_hf(0.0, 1, 1);
    run_case_hf(0.6, 0, 1);
}

/* QS + delta at the kinematics the delta was computed at is the HF model
 * there: every mean load, wings and body, to round-off (1e-12 relative to
 * W and W R; the delta is a difference divided and multiplied by the same
 * q S). */
static void test_delta_reproduces_hf(void **state)
{
    (void)state;
    fixture fx;
    ft_aero_model *qs = NULL, *hf = NULL, *qsd = NULL;
    synthetic_models(0.4, &fx, &qs, &hf);
    ft_error err;
    hf = with_body_loads(hf);
    ft_cycle_loads *H = NULL, *Q = NULL;
    ft_delta *d = NULL;
    assert_int_equal(ft_cycle_loads_create(64, &H, &err), FT_OK);
    assert_int_equal(ft_cycle_loads_create(64, &Q, &err), FT_OK);
    assert_int_equal(ft_delta_create(64, &d, &err), FT_OK);
    const ft_vehicle *v = &fx.vehicle;
    for (int mode = 0; mode < FT_QREF_COUNT; mode++) {
        d->qref = (ft_qref_mode)mode;
        assert_int_equal(ft_aero_evaluate(hf, v, &fx.c.flight, &fx.c.kinematics, H, &err), FT_OK);
        assert_int_equal(ft_aero_evaluate(qs, v, &fx.c.flight, &fx.c.kinematics, Q, &err), FT_OK);
        assert_int_equal(ft_delta_compute(v, &fx.c.flight, &fx.c.kinematics, H, Q, d, &err), FT_OK);
        assert_int_equal(ft_qs_delta_create(qs, d, &qsd, &err), FT_OK);
        assert_int_equal(ft_aero_evaluate(qsd, v, &fx.c.flight, &fx.c.kinematics, Q, &err), FT_OK);
        ft_mean_loads mh, mq;
        ft_cycle_loads_mean(H, &mh);
        ft_cycle_loads_mean(Q, &mq);
        double W = v->weight, WR = W * v->wing.spec.length;
        for (int k = 0; k < 3; k++) {
            if (fabs(mh.F[k] - mq.F[k]) > 1e-12 * W || fabs(mh.M[k] - mq.M[k]) > 1e-12 * WR)
                fail_msg("q mode %d component %d: HF F %.15g M %.15g, QS + delta F %.15g M %.15g",
                         mode, k, mh.F[k], mh.M[k], mq.F[k], mq.M[k]);
            assert_true(fabs(mh.body_F[k] - mq.body_F[k]) <= 1e-12 * W);
        }
        ft_aero_destroy(&qsd);
    }
    ft_delta_destroy(&d);
    ft_cycle_loads_destroy(&H);
    ft_cycle_loads_destroy(&Q);
    ft_aero_destroy(&qs);
    ft_aero_destroy(&hf);
}

static void test_coupled_equals_direct_hover(void **state)
{
    (void)state;
    run_case(0.0, 1);
    run_case(0.0, 0);
}

static void test_coupled_equals_direct_forward(void **state)
{
    (void)state;
    run_case(0.6, 1);
}

/* The delta with the same model as both QS and HF is zero, and QS + zero
 * delta is QS; the instantaneous-q form is floored at stroke reversal
 * (finite everywhere). */
static void test_delta_basics(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    ft_error err;
    ft_aero_model *qs = NULL, *qsd = NULL;
    assert_int_equal(ft_qs_create(&fx.c.qs, &qs, &err), FT_OK);
    ft_cycle_loads *a = NULL, *b = NULL;
    assert_int_equal(ft_cycle_loads_create(50, &a, &err), FT_OK);
    assert_int_equal(ft_cycle_loads_create(50, &b, &err), FT_OK);
    assert_int_equal(ft_aero_evaluate(qs, &fx.vehicle, &fx.c.flight, &fx.c.kinematics, a, &err), FT_OK);
    ft_delta *d = NULL;
    assert_int_equal(ft_delta_create(50, &d, &err), FT_OK);
    for (int mode = 0; mode < FT_QREF_COUNT; mode++) {
        d->qref = (ft_qref_mode)mode;
        assert_int_equal(ft_delta_compute(&fx.vehicle, &fx.c.flight, &fx.c.kinematics, a, a, d, &err),
                         FT_OK);
        for (int i = 0; i < 6 * 50; i++)
            assert_true(d->dC[0][i] == 0.0 && d->dC[1][i] == 0.0 && d->dB[i] == 0.0);
    }
    assert_int_equal(ft_qs_delta_create(qs, d, &qsd, &err), FT_OK);
    assert_string_equal(ft_aero_name(qsd), "qs+delta");
    assert_int_equal(ft_aero_evaluate(qsd, &fx.vehicle, &fx.c.flight, &fx.c.kinematics, b, &err), FT_OK);
    for (int i = 0; i < 50; i++)
        for (int k = 0; k < 3; k++)
            assert_true(a->wing[0][i].F_b[k] == b->wing[0][i].F_b[k]);
    /* mismatched phases are refused */
    ft_delta *d2 = NULL;
    assert_int_equal(ft_delta_create(49, &d2, &err), FT_OK);
    assert_int_equal(ft_delta_compute(&fx.vehicle, &fx.c.flight, &fx.c.kinematics, a, a, d2, &err),
                     FT_EINVAL);
    ft_delta_destroy(&d2);
    ft_delta_destroy(&d);
    ft_aero_destroy(&qsd);
    ft_aero_destroy(&qs);
    ft_cycle_loads_destroy(&a);
    ft_cycle_loads_destroy(&b);
}

/* A coupling that cannot converge in its iterations says so. */
static void test_nonconvergence_reported(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    ft_error err;
    ft_aero_model *qs = NULL, *hf = NULL;
    ft_qs_options ho;
    synthetic_options(&ho);
    assert_int_equal(ft_qs_create(&fx.c.qs, &qs, &err), FT_OK);
    assert_int_equal(ft_qs_create(&ho, &hf, &err), FT_OK);
    ft_couple_options co;
    ft_couple_options_default(&co);
    co.max_iterations = 1;
    assert_int_equal(ft_couple_run(qs, hf, &fx.vehicle, &fx.c.flight, &fx.c.kinematics,
                                   &fx.c.trim, &co, NULL, NULL, NULL, &result, &err),
                     FT_ENOCONV);
    assert_false(result.converged);
    assert_int_equal(result.iterations, 1);
    ft_aero_destroy(&qs);
    ft_aero_destroy(&hf);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_delta_basics),
        cmocka_unit_test(test_delta_reproduces_hf),
        cmocka_unit_test(test_coupled_equals_direct_hover),
        cmocka_unit_test(test_coupled_equals_direct_with_body_loads),
        cmocka_unit_test(test_coupled_equals_direct_forward),
        cmocka_unit_test(test_coupled_equals_direct_turn),
        cmocka_unit_test(test_nonconvergence_reported),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
