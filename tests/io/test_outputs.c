/* The output side of the public API, with the public include path only (no
 * src/): a library user writes the files the program writes — one cycle's
 * history, summary and plot (flaptrim/loads_io.h), a sweep's table, JSON
 * and plot (flaptrim/sweep_output.h), the validation report
 * (flaptrim/validate_report.h) — through one output set that publishes
 * nothing before its commit. Scratch files: FT_BINARY_DIR/test_outputs_scratch. */
#define _POSIX_C_SOURCE 200809L

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cJSON.h>

#include "flaptrim/json_file.h"
#include "flaptrim/loads_io.h"
#include "flaptrim/output.h"
#include "flaptrim/qs.h"
#include "flaptrim/sweep_output.h"
#include "flaptrim/validate_report.h"

#ifndef FT_BINARY_DIR
#define FT_BINARY_DIR "."
#endif
#define SCRATCH FT_BINARY_DIR "/test_outputs_scratch"

#if defined(__SANITIZE_ADDRESS__)
/* fontconfig (through cairo/pango, under PLplot) keeps caches for the life
 * of the process by design; they are not our leaks. */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void)
{
    return "leak:libfontconfig.so\n";
}
#endif

/* Make `dir` and remove what an earlier run left of files[0..n). */
static void fresh_dir(const char *dir, const char *const *files, int n)
{
    ft_error err;
    assert_int_equal(ft_mkdir_p(dir, &err), FT_OK);
    for (int i = 0; i < n; i++) {
        char p[FT_PATH_MAX];
        snprintf(p, sizeof p, "%s/%s", dir, files[i]);
        remove(p);
    }
}

static int exists(const char *dir, const char *name)
{
    char p[FT_PATH_MAX];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    return ft_file_exists(p);
}

static cJSON *read_json(const char *dir, const char *name)
{
    char p[FT_PATH_MAX];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    cJSON *j = NULL;
    ft_error err;
    assert_int_equal(ft_json_read_file(p, &j, &err), FT_OK);
    return j;
}

/* qs_history.csv, summary.json (the shared keys, then the caller's) and the
 * plot appear together at the commit, not before. */
static void test_cycle_outputs(void **state)
{
    (void)state;
    const char *dir = SCRATCH "/cycle";
    static const char *const files[] = {"qs_history.csv", "summary.json", "qs_history.png"};
    fresh_dir(dir, files, 3);
    ft_error err;
    ft_case c;
    ft_case_default(&c);
    c.output.plots = 1;
    ft_vehicle v;
    ft_aero_model *m = NULL;
    ft_cycle_loads *L = NULL;
    assert_int_equal(ft_vehicle_init(&c.vehicle, &v, &err), FT_OK);
    assert_int_equal(ft_qs_create(&c.qs, &m, &err), FT_OK);
    assert_int_equal(ft_cycle_loads_create(c.trim.samples, &L, &err), FT_OK);
    assert_int_equal(ft_aero_evaluate(m, &v, &c.flight, &c.kinematics, L, &err), FT_OK);
    cJSON *extra = cJSON_CreateObject();
    cJSON_AddStringToObject(extra, "note", "from a test");
    const ft_cycle_output out = {"qs", &c, &v, L, NULL, extra, "qs_history", "summary.json"};
    ft_output_set *set = NULL;
    cJSON *summary = NULL;
    assert_int_equal(ft_output_set_create(&set, &err), FT_OK);
    assert_int_equal(ft_write_cycle_outputs(set, dir, &out, &summary, &err), FT_OK);
    assert_int_equal(ft_output_set_count(set), 3);
    assert_false(exists(dir, "summary.json"));
    assert_int_equal(ft_output_set_commit(&set, &err), FT_OK);
    assert_true(exists(dir, "qs_history.csv"));
    assert_true(exists(dir, "qs_history.png"));
    cJSON *file = read_json(dir, "summary.json");
    assert_true(cJSON_Compare(file, summary, 1));
    assert_string_equal(cJSON_GetObjectItem(file, "command")->valuestring, "qs");
    /* the caller's key comes last, after the shared ones */
    cJSON *last = file->child;
    while (last->next)
        last = last->next;
    assert_string_equal(last->string, "note");
    cJSON_Delete(file);
    cJSON_Delete(summary);
    cJSON_Delete(extra);
    ft_cycle_loads_destroy(&L);
    ft_aero_destroy(&m);
}

/* Two QS trims: sweep.csv holds a header and a row per point, sweep.json
 * is the text handed back. */
static void test_sweep_outputs(void **state)
{
    (void)state;
    const char *dir = SCRATCH "/sweep";
    static const char *const files[] = {"sweep.csv", "sweep.json", "sweep.png"};
    fresh_dir(dir, files, 3);
    ft_error err;
    ft_case c;
    ft_case_default(&c);
    c.output.plots = 1;
    ft_sweep_range r;
    assert_int_equal(ft_sweep_range_parse("flight.speed=0:0.5:0.5 m/s", &r, &err), FT_OK);
    assert_int_equal(r.n, 2);
    ft_sweep_point pts[2];
    ft_trim_result *scratch = calloc(1, sizeof *scratch);
    assert_non_null(scratch);
    ft_aero_model *m = NULL;
    assert_int_equal(ft_qs_create(&c.qs, &m, &err), FT_OK);
    assert_int_equal(ft_sweep_run(&c, m, &r, pts, scratch, NULL, NULL, &err), FT_OK);
    char *text = NULL;
    assert_int_equal(ft_sweep_write_outputs(NULL, dir, "sweep", &c, &r, pts, &text, &err), FT_OK);
    assert_non_null(text);
    cJSON *file = read_json(dir, "sweep.json");
    cJSON *back = cJSON_Parse(text);
    assert_true(cJSON_Compare(file, back, 1));
    assert_true(exists(dir, "sweep.png"));
    char p[FT_PATH_MAX];
    snprintf(p, sizeof p, "%s/sweep.csv", dir);
    FILE *fp = fopen(p, "r");
    assert_non_null(fp);
    int lines = 0;
    for (int ch; (ch = fgetc(fp)) != EOF;)
        lines += ch == '\n';
    fclose(fp);
    assert_int_equal(lines, 1 + r.n);
    cJSON_Delete(back);
    cJSON_Delete(file);
    free(text);
    free(scratch);
    ft_aero_destroy(&m);
}

/* The case table by name, and a report of no case run: report.md's
 * header, results.json passing with no cases, nothing before the commit. */
static void test_validate_report(void **state)
{
    (void)state;
    for (int k = 0; k < FT_VALIDATE_NCASES; k++)
        assert_int_equal(ft_validate_case_find(ft_validate_case_name(k)), k);
    assert_string_equal(ft_validate_case_name(3), "convergence");
    assert_null(ft_validate_case_name(FT_VALIDATE_NCASES));
    assert_int_equal(ft_validate_case_find("cylinder"), -1);
    const char *dir = SCRATCH "/validate";
    static const char *const files[] = {"report.md", "results.json"};
    fresh_dir(dir, files, 2);
    ft_error err;
    ft_validate_options o;
    ft_validate_options_default(&o);
    o.level = FT_VALIDATE_SMOKE;
    ft_validate_report *rep = NULL;
    assert_int_equal(ft_validate_report_create(&o, &rep, &err), FT_OK);
    assert_int_equal(ft_validate_report_run(rep, FT_VALIDATE_NCASES, &err), FT_EINVAL);
    assert_null(ft_validate_report_checks(rep, 0));
    ft_output_set *set = NULL;
    assert_int_equal(ft_output_set_create(&set, &err), FT_OK);
    int pass = 0;
    char *text = NULL;
    assert_int_equal(ft_validate_report_write(rep, set, dir, "a test", "0.0", &pass, &text, &err),
                     FT_OK);
    assert_false(exists(dir, "report.md"));
    assert_int_equal(ft_output_set_commit(&set, &err), FT_OK);
    assert_true(pass);
    cJSON *js = read_json(dir, "results.json");
    assert_string_equal(cJSON_GetObjectItem(js, "level")->valuestring, "smoke");
    assert_true(cJSON_IsTrue(cJSON_GetObjectItem(js, "pass")));
    cJSON *back = cJSON_Parse(text);
    assert_true(cJSON_Compare(js, back, 1));
    char p[FT_PATH_MAX];
    snprintf(p, sizeof p, "%s/report.md", dir);
    FILE *fp = fopen(p, "r");
    assert_non_null(fp);
    char md[4096];
    size_t n = fread(md, 1, sizeof md - 1, fp);
    md[n] = '\0';
    fclose(fp);
    assert_non_null(strstr(md, "# flaptrim validation report"));
    assert_non_null(strstr(md, "by `a test` (flaptrim 0.0, 1 solver thread)"));
    assert_non_null(strstr(md, "**0 of 0 checks passed**."));
    cJSON_Delete(back);
    cJSON_Delete(js);
    free(text);
    ft_validate_report_destroy(&rep);
    assert_null(rep);
}

int main(void)
{
    ft_error err;
    if (ft_mkdir_p(SCRATCH, &err) != FT_OK)
        return 1;
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_cycle_outputs),
                                       cmocka_unit_test(test_sweep_outputs),
                                       cmocka_unit_test(test_validate_report)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
