/* Private units on purpose (io/fsutil.h); otherwise the public API.
 * The study layer through its library API (flaptrim/study.h), without the
 * CLI: a coupled trim with an external high-fidelity model built by
 * ft_study_hf_model_create, stopped through the hooks' stop request and
 * resumed from its store, ends with the same numbers and files as the run
 * that was never stopped; the [coupling] qs model is the QS model with
 * [coupling] qs_coefficients; ft_study_cfd_prepare places the run files
 * under the directory and hooks up progress and stop. Tolerances: zero
 * (the claim is identity), except where said. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cJSON.h>

#include "flaptrim/study.h"
#include "io/fsutil.h"
#include "synthetic_hf.h"

#define WORK FT_BINARY_DIR "/test_study.work"

static void rm_rf(const char *path)
{
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", path);
    assert_int_equal(system(cmd), 0);
}

/* What the hooks and the observer see. */
typedef struct {
    int stop_after;   /* stop requested once this many iterations were observed (-1: never) */
    int observed;     /* observer calls                                   */
    int polls_stopped; /* stop requests answered yes                      */
    int iteration_lines, resume_lines, warnings;
    char last[1024];  /* the last progress line                           */
} watch;

static void on_message(void *ctx, ft_study_message kind, const char *line)
{
    watch *w = ctx;
    if (kind == FT_STUDY_WARNING) {
        w->warnings++;
        return;
    }
    if (strstr(line, "(resume)"))
        w->resume_lines++;
    else if (!strncmp(line, "couple: iteration ", 18))
        w->iteration_lines++;
    snprintf(w->last, sizeof w->last, "%s", line);
}

static int on_stop(void *ctx)
{
    watch *w = ctx;
    int stop = w->stop_after >= 0 && w->observed > w->stop_after;
    w->polls_stopped += stop;
    return stop;
}

static ft_status on_iteration(void *ctx, const ft_couple_iteration *it, const ft_kinematics *kin,
                              const ft_cycle_loads *hf, const ft_cycle_loads *qs,
                              const ft_delta *d, ft_error *err)
{
    watch *w = ctx;
    assert_int_equal(it->iteration, w->observed);
    w->observed++;
    return FT_OK;
}

static ft_study_hooks hooks_of(watch *w)
{
    return (ft_study_hooks){.ctx = w, .message = on_message, .stop_requested = on_stop,
                            .stop_hint = "a stop request"};
}

/* The hover case with the example program as its [coupling] external
 * solver, the synthetic model's flags. The command sleeps 0.2 s first so
 * that a stop request (polled every <= 50 ms while it runs) always finds
 * it running. */
static void external_case(fixture *fx)
{
    assert_int_equal(fixture_baseline(fx), 0);
    ft_coupling_options *o = &fx->c.coupling;
    o->solver = FT_HF_EXTERNAL;
    snprintf(o->command, sizeof o->command,
             "sleep 0.2; exec " FT_QS_EXTERNAL " --in {kinematics} --out {airloads}" SYNTHETIC_FLAGS);
    o->command_timeout = 60.0;
}

/* One coupled trim of fx in dir through the study API; returns its status. */
static ft_status couple_in(fixture *fx, const char *dir, int resume, watch *w,
                           ft_study_couple_log *log, ft_couple_result *r)
{
    ft_error err;
    ft_study_hooks h = hooks_of(w);
    ft_aero_model *qs = NULL, *hf = NULL;
    assert_int_equal(ft_mkdir_p(dir, &err), FT_OK);
    assert_int_equal(ft_qs_create(&fx->c.qs, &qs, &err), FT_OK);
    if (ft_study_hf_model_create(&fx->c, &fx->vehicle, dir, &h, &hf, &err) != FT_OK)
        fail_msg("ft_study_hf_model_create: %s", err.message);
    ft_status st = ft_study_couple(&fx->c, &fx->vehicle, dir, qs, hf, resume, NULL, NULL, &h,
                                   on_iteration, w, log, r, &err);
    if (st != FT_OK && st != FT_EINTERRUPT)
        fail_msg("ft_study_couple: %s", err.message);
    ft_aero_destroy(&qs);
    ft_aero_destroy(&hf);
    return st;
}

/* The file's bytes; done.json without its wall time (hf_seconds, the one
 * field that differs between two runs of the same iteration). */
static char *store_file(const char *dir, int k, const char *name)
{
    char path[FT_PATH_MAX];
    snprintf(path, sizeof path, "%s/iter_%d/%s", dir, k, name);
    char *data = NULL;
    size_t len = 0;
    ft_error err;
    if (ft_read_file(path, &data, &len, &err) != FT_OK)
        fail_msg("%s", err.message);
    if (strcmp(name, "done.json"))
        return data;
    cJSON *o = cJSON_Parse(data);
    assert_non_null(o);
    assert_true(cJSON_HasObjectItem(o, "hf_seconds"));
    cJSON_DeleteItemFromObjectCaseSensitive(o, "hf_seconds");
    char *text = cJSON_PrintUnformatted(o);
    cJSON_Delete(o);
    free(data);
    data = strdup(text);
    cJSON_free(text);
    return data;
}

/* Every recorded number of the loop but the wall times, bit for bit. */
static void same_result(const ft_couple_result *a, const ft_couple_result *b)
{
    assert_int_equal(a->status, b->status);
    assert_int_equal(a->converged, b->converged);
    assert_int_equal(a->iterations, b->iterations);
    for (int k = 0; k < a->iterations; k++) {
        const ft_couple_iteration *p = &a->history[k], *q = &b->history[k];
        assert_int_equal(p->n, q->n);
        assert_memory_equal(p->x, q->x, sizeof p->x);
        assert_memory_equal(&p->hf_mean, &q->hf_mean, sizeof p->hf_mean);
        assert_memory_equal(p->hf_residual, q->hf_residual, sizeof p->hf_residual);
        const double s[5][2] = {{p->qs_trim_residual, q->qs_trim_residual},
                                {p->hf_residual_norm, q->hf_residual_norm},
                                {p->delta_norm, q->delta_norm},
                                {p->delta_change, q->delta_change},
                                {p->variable_change, q->variable_change}};
        for (int j = 0; j < 5; j++)
            assert_memory_equal(&s[j][0], &s[j][1], sizeof(double));
    }
    assert_memory_equal(&a->kinematics, &b->kinematics, sizeof a->kinematics);
    assert_memory_equal(&a->flight, &b->flight, sizeof a->flight);
    assert_memory_equal(&a->hf_mean, &b->hf_mean, sizeof a->hf_mean);
}

/* Stopped during iteration 2's high-fidelity run (after iterations 0 and 1
 * were observed) and resumed, the coupling reuses the two finished
 * iterations from done.json without running the command, restarts
 * iteration 2 from its start.json, and ends as the uninterrupted run: the
 * same numbers, and the same bytes in every file of the store. */
static void test_stop_and_resume(void **state)
{
    (void)state;
    rm_rf(WORK);
    fixture fx;
    external_case(&fx);
    ft_couple_result *whole = calloc(1, sizeof *whole), *cut = calloc(1, sizeof *cut),
                     *resumed = calloc(1, sizeof *resumed);
    ft_study_couple_log lw, lc, lr;
    assert_true(whole && cut && resumed);

    watch w = {.stop_after = -1};
    assert_int_equal(couple_in(&fx, WORK "/whole", 0, &w, &lw, whole), FT_OK);
    assert_true(whole->converged);
    assert_true(whole->iterations >= 3); /* else there is nothing to resume into */
    assert_int_equal(w.observed, whole->iterations);
    assert_int_equal(w.iteration_lines, whole->iterations);
    assert_int_equal(lw.iterations, whole->iterations);
    assert_int_equal(lw.reused + w.resume_lines + w.polls_stopped + w.warnings, 0);

    watch s = {.stop_after = 1};
    assert_int_equal(couple_in(&fx, WORK "/cut", 0, &s, &lc, cut), FT_EINTERRUPT);
    assert_int_equal(s.observed, 2);
    assert_true(s.polls_stopped >= 1);
    assert_int_equal(lc.iterations, 2);
    char path[FT_PATH_MAX];
    snprintf(path, sizeof path, "%s/iter_2/done.json", WORK "/cut");
    assert_false(ft_file_exists(path)); /* the stopped iteration is not finished */
    snprintf(path, sizeof path, "%s/iter_2/start.json", WORK "/cut");
    assert_true(ft_file_exists(path));

    watch r = {.stop_after = -1};
    assert_int_equal(couple_in(&fx, WORK "/cut", 1, &r, &lr, resumed), FT_OK);
    same_result(whole, resumed);
    assert_int_equal(lr.reused, 2);
    assert_int_equal(r.resume_lines, 2);
    assert_true(lr.from_store[0] && lr.from_store[1] && !lr.from_store[2]);
    /* the reused iterations' recorded times are the stopped run's */
    for (int k = 0; k < 2; k++)
        assert_memory_equal(&lr.seconds[k], &lc.seconds[k], sizeof(double));
    static const char *const files[] = {"start.json", "hf_history.csv", "qs_history.csv",
                                        "delta.csv", "done.json"};
    for (int k = 0; k < whole->iterations; k++)
        for (size_t f = 0; f < sizeof files / sizeof *files; f++) {
            char *a = store_file(WORK "/whole", k, files[f]);
            char *b = store_file(WORK "/cut", k, files[f]);
            if (strcmp(a, b))
                fail_msg("iter_%d/%s differs between the uninterrupted and the resumed run", k,
                         files[f]);
            free(a);
            free(b);
        }
    free(whole);
    free(cut);
    free(resumed);
}

/* [coupling] solver = qs: the case's QS options with qs_coefficients, so
 * its loads equal those of ft_qs_create with that fit, bit for bit; on
 * several processes only the CFD may run (FT_EINVAL). */
static void test_qs_model(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    fx.c.coupling.solver = FT_HF_QS;
    fx.c.coupling.qs_fit = FT_COEF_WHITNEY2010;
    ft_error err;
    ft_aero_model *hf = NULL, *ref = NULL;
    ft_study_hooks h = {.ranks = 2};
    assert_int_equal(ft_study_hf_model_create(&fx.c, &fx.vehicle, WORK, &h, &hf, &err), FT_EINVAL);
    assert_null(hf);
    assert_non_null(strstr(err.message, "mpiexec"));
    assert_int_equal(ft_study_hf_model_create(&fx.c, &fx.vehicle, WORK, NULL, &hf, &err), FT_OK);
    ft_qs_options o = fx.c.qs;
    o.fit = FT_COEF_WHITNEY2010;
    assert_int_equal(ft_qs_create(&o, &ref, &err), FT_OK);
    ft_cycle_loads *a = NULL, *b = NULL;
    assert_int_equal(ft_cycle_loads_create(fx.c.trim.samples, &a, &err), FT_OK);
    assert_int_equal(ft_cycle_loads_create(fx.c.trim.samples, &b, &err), FT_OK);
    assert_int_equal(ft_aero_evaluate(hf, &fx.vehicle, &fx.c.flight, &fx.c.kinematics, a, &err), FT_OK);
    assert_int_equal(ft_aero_evaluate(ref, &fx.vehicle, &fx.c.flight, &fx.c.kinematics, b, &err), FT_OK);
    for (int i = 0; i < a->n; i++)
        for (int s = 0; s < FT_NWINGS; s++) {
            assert_memory_equal(a->wing[s][i].F_w, b->wing[s][i].F_w, sizeof a->wing[s][i].F_w);
            assert_memory_equal(a->wing[s][i].M_w, b->wing[s][i].M_w, sizeof a->wing[s][i].M_w);
        }
    ft_cycle_loads_destroy(&a);
    ft_cycle_loads_destroy(&b);
    ft_aero_destroy(&hf);
    ft_aero_destroy(&ref);
}

/* ft_study_cfd_prepare: run files under the directory (an absolute
 * checkpoint path kept), the hooks' progress, stop and the plan reported
 * as lines, the case hash the same wherever the case runs, a directory
 * too long for the paths refused. Nothing runs. */
static void test_cfd_prepare(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    watch w = {.stop_after = -1};
    ft_study_hooks h = hooks_of(&w);
    ft_error err;
    ft_case a = fx.c, b = fx.c, c = fx.c;
    if (ft_study_cfd_prepare(&a, &fx.vehicle, WORK "/a", 1, &h, &err) != FT_OK)
        fail_msg("%s", err.message);
    assert_string_equal(a.cfd.checkpoint_path, WORK "/a/checkpoint.h5");
    assert_string_equal(w.last, "cfd: checkpoints to " WORK "/a/checkpoint.h5 at the end of "
                                "every cycle; a stop request writes one and stops");
    assert_int_equal(a.cfd.resume, 1);
    assert_ptr_equal(a.cfd.stop_requested, on_stop);
    assert_ptr_equal(a.cfd.stop_ctx, &w);
    assert_null(a.cfd.comm);
    snprintf(b.cfd.checkpoint_path, sizeof b.cfd.checkpoint_path, "ck/run.h5");
    assert_int_equal(ft_study_cfd_prepare(&b, &fx.vehicle, WORK "/b", 0, NULL, &err), FT_OK);
    assert_string_equal(b.cfd.checkpoint_path, WORK "/b/ck/run.h5");
    assert_true(a.cfd.case_hash == b.cfd.case_hash);
    snprintf(c.cfd.checkpoint_path, sizeof c.cfd.checkpoint_path, "/elsewhere/run.h5");
    assert_int_equal(ft_study_cfd_prepare(&c, &fx.vehicle, WORK "/c", 0, NULL, &err), FT_OK);
    assert_string_equal(c.cfd.checkpoint_path, "/elsewhere/run.h5");
    char longdir[FT_PATH_MAX];
    memset(longdir, 'd', sizeof longdir - 8);
    longdir[sizeof longdir - 8] = '\0';
    ft_case d = fx.c;
    assert_int_equal(ft_study_cfd_prepare(&d, &fx.vehicle, longdir, 0, NULL, &err), FT_EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_stop_and_resume),
        cmocka_unit_test(test_qs_model),
        cmocka_unit_test(test_cfd_prepare),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
