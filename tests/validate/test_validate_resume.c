/* Resuming a validation case through the library (flaptrim/validate.h,
 * run_dir): case 2 at the smoke level stopped by stop_after_steps and by the
 * stop_requested hook, then resumed, returns the same numbers bit for bit as
 * the run never stopped (the solver restart is exact at a fixed thread
 * count, docs/theory.md §9); a stopped run's history.csv is a whole CSV of
 * the samples so far; a finished run resumed is read back without a step;
 * without run_dir a stop is FT_EINTERRUPT and says it cannot resume; a
 * C_eta scale multiplies the case's C_eta exactly, is part of what a
 * resume must match, is refused when not > 0, and at a quarter of the
 * rule's C_eta the wing shows its LEV lift peak. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "flaptrim/output.h"
#include "flaptrim/validate.h"

static ft_validate_wing_result whole, got;

typedef struct {
    int notices, taken_whole, resumed;
    long step_calls; /* callbacks with steps > 0 */
} seen;

static void on_progress(void *ctx, const ft_validate_progress *p)
{
    seen *s = ctx;
    if (p->notice) {
        s->notices++;
        s->taken_whole += strstr(p->notice, "taken whole") != NULL;
        s->resumed += strstr(p->notice, "resumed at") != NULL;
    } else if (p->steps > 0) {
        s->step_calls++;
    }
}

static int stop_at_third_poll(void *ctx)
{
    int *n = ctx;
    return ++*n >= 3;
}

static void scratch(char *dir, size_t n, const char *name)
{
    snprintf(dir, n, "%s/test_validate_resume_%s_%ld", FT_BINARY_DIR, name, (long)getpid());
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

static void assert_same(const ft_validate_wing_result *a, const ft_validate_wing_result *b)
{
    assert_int_equal(a->n, b->n);
    assert_true(a->n > 0);
    assert_memory_equal(a->tc, b->tc, (size_t)a->n * sizeof *a->tc);
    assert_memory_equal(a->cl, b->cl, (size_t)a->n * sizeof *a->cl);
    assert_memory_equal(a->cd, b->cd, (size_t)a->n * sizeof *a->cd);
    assert_memory_equal(&a->peak_cl, &b->peak_cl, sizeof a->peak_cl);
    assert_memory_equal(&a->cl_late, &b->cl_late, sizeof a->cl_late);
    assert_int_equal(a->checks.n, b->checks.n);
    for (int i = 0; i < a->checks.n; i++)
        assert_memory_equal(&a->checks.c[i].computed, &b->checks.c[i].computed, sizeof(double));
}

static int setup(void **state)
{
    (void)state;
    ft_validate_options o;
    ft_validate_options_default(&o);
    o.level = FT_VALIDATE_SMOKE;
    ft_error err;
    ft_error_clear(&err);
    return ft_validate_impulsive_wing(&o, &whole, &err) == FT_OK ? 0 : -1;
}

/* Rows of a CSV file past its header, and the first field of the last. */
static int csv_rows(const char *path, const char *header, double *last_t)
{
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[512];
    assert_non_null(fgets(line, sizeof line, f));
    line[strcspn(line, "\n")] = '\0';
    assert_string_equal(line, header);
    int n = 0;
    while (fgets(line, sizeof line, f)) {
        assert_non_null(strchr(line, '\n')); /* whole rows only */
        *last_t = strtod(line, NULL);
        n++;
    }
    fclose(f);
    return n;
}

static void test_stop_and_resume(void **state)
{
    (void)state;
    char dir[1024], hist[1100];
    scratch(dir, sizeof dir, "knob");
    snprintf(hist, sizeof hist, "%s/wing_36x24x24/history.csv", dir);
    ft_validate_options o;
    ft_validate_options_default(&o);
    o.level = FT_VALIDATE_SMOKE;
    o.run_dir = dir;
    o.checkpoint_every = 25;
    o.stop_after_steps = 60;
    ft_error err;
    ft_error_clear(&err);
    assert_int_equal(ft_validate_impulsive_wing(&o, &got, &err), FT_EINTERRUPT);
    assert_non_null(strstr(err.message, "--resume continues"));
    /* the partial history: the samples up to the stop, a whole file */
    double last = 0.0;
    int rows = csv_rows(hist, "t_U_over_c,C_L,C_D", &last);
    assert_true(rows > 0 && rows < whole.n);
    /* "%.10g": ten significant digits, within 5e-10 relative */
    assert_true(fabs(last - whole.tc[rows - 1]) <= 5e-10 * fabs(whole.tc[rows - 1]));
    /* stopped again by the hook, then to the end */
    int polls = 0;
    o.stop_after_steps = 0;
    o.resume = 1;
    o.stop_requested = stop_at_third_poll;
    o.stop_ctx = &polls;
    seen s = {0};
    o.progress = on_progress;
    o.progress_ctx = &s;
    assert_int_equal(ft_validate_impulsive_wing(&o, &got, &err), FT_EINTERRUPT);
    assert_int_equal(polls, 3);
    assert_int_equal(s.resumed, 1);
    o.stop_requested = NULL;
    assert_int_equal(ft_validate_impulsive_wing(&o, &got, &err), FT_OK);
    assert_same(&whole, &got);
    assert_int_equal(csv_rows(hist, "t_U_over_c,C_L,C_D", &last), whole.n);
    /* finished: read back whole, no step taken */
    memset(&s, 0, sizeof s);
    memset(&got, 0, sizeof got);
    assert_int_equal(ft_validate_impulsive_wing(&o, &got, &err), FT_OK);
    assert_int_equal(s.taken_whole, 1);
    assert_int_equal(s.step_calls, 0);
    assert_same(&whole, &got);
    char prev[1200];
    snprintf(prev, sizeof prev, "%s/wing_36x24x24/checkpoint.h5.prev", dir);
    assert_false(ft_file_exists(prev));
}

static void test_no_run_dir(void **state)
{
    (void)state;
    ft_validate_options o;
    ft_validate_options_default(&o);
    o.level = FT_VALIDATE_SMOKE;
    o.stop_after_steps = 10;
    ft_error err;
    ft_error_clear(&err);
    assert_int_equal(ft_validate_impulsive_wing(&o, &got, &err), FT_EINTERRUPT);
    assert_non_null(strstr(err.message, "cannot be resumed"));
    /* resume with nothing to resume from: a fresh run, the same numbers */
    char dir[1024];
    scratch(dir, sizeof dir, "fresh");
    o.stop_after_steps = 0;
    o.run_dir = dir;
    o.resume = 1;
    assert_int_equal(ft_validate_impulsive_wing(&o, &got, &err), FT_OK);
    assert_same(&whole, &got);
}

static void test_c_eta_scale(void **state)
{
    (void)state;
    char dir[1024];
    scratch(dir, sizeof dir, "scale");
    ft_validate_options o;
    ft_validate_options_default(&o);
    o.level = FT_VALIDATE_SMOKE;
    o.run_dir = dir;
    o.stop_after_steps = 20;
    ft_error err;
    ft_error_clear(&err);
    assert_int_equal(ft_validate_impulsive_wing(&o, &got, &err), FT_EINTERRUPT);
    /* the checkpoint of the default C_eta is not resumed with another */
    o.stop_after_steps = 0;
    o.resume = 1;
    o.c_eta_scale = 0.5;
    ft_error_clear(&err);
    ft_status st = ft_validate_impulsive_wing(&o, &got, &err);
    assert_int_not_equal(st, FT_OK);
    assert_true(err.message[0] != '\0');
    /* a fresh run at a quarter of the C_eta: the constant is exactly a
     * quarter (a power of 2), and with the plate's leak at ~3 % instead of
     * ~11 % (docs/validation.md, case 2, "The leak hypothesis") the lift
     * has its LEV maximum: after the trough that follows the impulsive
     * start it rises to a peak inside t U/c = 2 +- 1 (the band of the full
     * level's check: Taira & Colonius 2009 1.7, the dissertation 2) that
     * stands at least 5 % above the trough (measured 18 %: 1.098 at 1.66
     * over 0.93). */
    o.run_dir = NULL;
    o.resume = 0;
    o.c_eta_scale = 0.25;
    ft_error_clear(&err);
    assert_int_equal(ft_validate_impulsive_wing(&o, &got, &err), FT_OK);
    assert_true(got.c_eta == 0.25 * whole.c_eta);
    assert_true(got.n == whole.n && isfinite(got.cl_late) && isfinite(got.cd_late));
    assert_true(got.peak_tc >= 1.0 && got.peak_tc <= 3.0);
    double trough = HUGE_VAL;
    for (int i = 0; i < got.n && got.tc[i] <= got.peak_tc; i++)
        if (got.tc[i] >= 0.5 && got.cl[i] < trough)
            trough = got.cl[i];
    assert_true(got.peak_cl >= 1.05 * trough);
    for (int i = 0; i < 4; i++) {
        static const double bad[] = {0.0, -1.0, NAN, 2e3};
        o.c_eta_scale = bad[i];
        ft_error_clear(&err);
        assert_int_equal(ft_validate_impulsive_wing(&o, &got, &err), FT_EINVAL);
        assert_non_null(strstr(err.message, "C_eta scale"));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_stop_and_resume),
        cmocka_unit_test(test_no_run_dir),
        cmocka_unit_test(test_c_eta_scale),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
