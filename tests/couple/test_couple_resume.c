/* Private units on purpose (io/json_exact.h); otherwise the public API.
 * Resuming a coupled trim exactly (docs/coupling.md, "Interrupting and
 * resuming"): the JSON form of the recorded numbers reads back bit for
 * bit, and the coupling loop, handed an earlier run's record of every
 * iteration through its cache, repeats that run bit for bit without
 * evaluating the high-fidelity model, and continues from a recorded start
 * exactly as recorded. The tolerance of every check here is zero: the
 * claim is identity, not closeness. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "io/json_exact.h"
#include "synthetic_hf.h"

/* The bits of x after a trip through printed and parsed JSON. */
static double through_json(double x)
{
    cJSON *arr = ft_json_exact_array(&x, 1);
    assert_non_null(arr);
    char *text = cJSON_PrintUnformatted(arr);
    assert_non_null(text);
    cJSON *back = cJSON_Parse(text);
    assert_non_null(back);
    double y = NAN;
    assert_true(ft_json_exact_array_read(back, &y, 1));
    cJSON_Delete(back);
    cJSON_free(text);
    cJSON_Delete(arr);
    return y;
}

/* 200000 random bit patterns (every finite double is as likely as its
 * pattern: all exponents, subnormals included) and the edge values come
 * back with the same bits; non-finite text and trailing junk are refused,
 * plain JSON numbers (done.json of earlier versions) are read. */
static void test_exact_roundtrip(void **state)
{
    (void)state;
    uint64_t s = 0x9E3779B97F4A7C15u;
    for (int i = 0; i < 200000; i++) {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        double x;
        memcpy(&x, &s, sizeof x);
        if (!isfinite(x))
            continue;
        double y = through_json(x);
        assert_memory_equal(&x, &y, sizeof x);
    }
    const double edge[] = {0.0, -0.0, DBL_MIN, DBL_TRUE_MIN, -DBL_TRUE_MIN, DBL_MAX, -DBL_MAX,
                           1.0, 0.1, M_PI / 180.0, 64.38315191869884 * M_PI / 180.0};
    for (size_t i = 0; i < sizeof edge / sizeof *edge; i++) {
        double y = through_json(edge[i]);
        assert_memory_equal(&edge[i], &y, sizeof y);
    }
    double v = 0.0;
    cJSON *bad[] = {cJSON_CreateString("inf"), cJSON_CreateString("nan"),
                    cJSON_CreateString("0x1p+0 "), cJSON_CreateString(""), cJSON_CreateTrue()};
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
        assert_false(ft_json_exact_value(bad[i], &v));
        cJSON_Delete(bad[i]);
    }
    cJSON *num = cJSON_CreateNumber(0.25);
    assert_true(ft_json_exact_value(num, &v));
    assert_true(v == 0.25);
    cJSON_Delete(num);
}

/* What a first run recorded: every iteration's start and HF loads. */
enum { MAXK = 16 };
typedef struct {
    int n, iterations, replay_from;
    ft_couple_start start[MAXK];
    ft_cycle_loads *hf[MAXK];
    int replaced;     /* iteration whose start the cache alters (-1: none) */
    double new_phi;   /* ... to this phi_max                             */
} record;

static void copy_loads(const ft_cycle_loads *src, ft_cycle_loads *dst)
{
    for (int i = 0; i < src->n; i++) {
        for (int w = 0; w < FT_NWINGS; w++)
            dst->wing[w][i] = src->wing[w][i];
        dst->body[i] = src->body[i];
    }
}

static int recording_cache(void *ctx, int k, ft_couple_start *start, ft_cycle_loads *hf)
{
    (void)hf;
    record *r = ctx;
    assert_true(k < MAXK);
    r->start[k] = *start;
    return 0;
}

static ft_status recording_observer(void *ctx, const ft_couple_iteration *it,
                                    const ft_kinematics *kin, const ft_cycle_loads *hf,
                                    const ft_cycle_loads *qs, const ft_delta *d, ft_error *err)
{
    (void)kin, (void)qs, (void)d;
    record *r = ctx;
    int k = it->iteration;
    if (!r->hf[k] && ft_cycle_loads_create(hf->n, &r->hf[k], err) != FT_OK)
        return err->code;
    copy_loads(hf, r->hf[k]);
    r->iterations = k + 1;
    return FT_OK;
}

/* Replays the record: every recorded start, and the HF loads of the
 * iterations below replay_from (those the earlier run finished). */
static int replay_cache(void *ctx, int k, ft_couple_start *start, ft_cycle_loads *hf)
{
    record *r = ctx;
    if (k >= r->iterations)
        return 0;
    *start = r->start[k];
    if (k == r->replaced)
        start->kinematics.wing[0].phi_max = start->kinematics.wing[1].phi_max = r->new_phi;
    if (k >= r->replay_from || k == r->replaced)
        return 0;
    copy_loads(r->hf[k], hf);
    return 1;
}

static void run(record *rec, ft_couple_cache cache, ft_couple_observer obs, long *hf_evals,
                ft_couple_result *res)
{
    fixture fx;
    ft_aero_model *qs = NULL, *hf = NULL;
    synthetic_models(0.3, &fx, &qs, &hf);
    ft_couple_options co;
    synthetic_couple_options(1, &co);
    ft_error err;
    ft_status st = ft_couple_run(qs, hf, &fx.vehicle, &fx.c.flight, &fx.c.kinematics, &fx.c.trim,
                                 &co, obs, cache, rec, res, &err);
    if (st != FT_OK)
        fail_msg("coupling: %s", err.message);
    *hf_evals = ft_aero_evaluations(hf);
    ft_aero_destroy(&qs);
    ft_aero_destroy(&hf);
}

static void same_history(const ft_couple_result *a, const ft_couple_result *b)
{
    assert_int_equal(a->iterations, b->iterations);
    for (int k = 0; k < a->iterations; k++) {
        const ft_couple_iteration *p = &a->history[k], *q = &b->history[k];
        assert_memory_equal(p->x, q->x, sizeof p->x);
        assert_memory_equal(&p->qs_trim_residual, &q->qs_trim_residual, sizeof(double));
        assert_memory_equal(&p->hf_mean, &q->hf_mean, sizeof p->hf_mean);
        assert_memory_equal(p->hf_residual, q->hf_residual, sizeof p->hf_residual);
        assert_memory_equal(&p->delta_norm, &q->delta_norm, sizeof(double));
        assert_memory_equal(&p->delta_change, &q->delta_change, sizeof(double));
    }
    assert_memory_equal(&a->kinematics, &b->kinematics, sizeof a->kinematics);
}

static ft_couple_result first, again;

/* A run handed the whole record repeats the first one bit for bit with no
 * HF evaluation; one handed the first two iterations' loads evaluates the
 * rest and still repeats it. */
static void test_replay_is_identical(void **state)
{
    (void)state;
    record *rec = calloc(1, sizeof *rec);
    assert_non_null(rec);
    rec->replaced = -1;
    long evals = 0;
    run(rec, recording_cache, recording_observer, &evals, &first);
    assert_true(first.iterations >= 3);
    assert_int_equal(evals, first.iterations);
    rec->replay_from = first.iterations;
    run(rec, replay_cache, NULL, &evals, &again);
    assert_int_equal(evals, 0);
    same_history(&first, &again);
    rec->replay_from = 2;
    run(rec, replay_cache, NULL, &evals, &again);
    assert_int_equal(evals, first.iterations - 2);
    same_history(&first, &again);
    /* a recorded start that differs from the re-trim's is the one used */
    rec->replaced = 1;
    rec->new_phi = nextafter(rec->start[1].kinematics.wing[0].phi_max, 10.0);
    run(rec, replay_cache, NULL, &evals, &again);
    assert_true(again.history[1].x[0] == rec->new_phi);
    assert_true(first.history[1].x[0] != rec->new_phi);
    for (int k = 0; k < MAXK; k++)
        ft_cycle_loads_destroy(&rec->hf[k]);
    free(rec);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_exact_roundtrip),
        cmocka_unit_test(test_replay_is_identical),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
