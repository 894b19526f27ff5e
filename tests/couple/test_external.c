/* Private units on purpose (io/fsutil.h); otherwise the public API.
 * The external-solver model (flaptrim/external.h): the coupled trim through
 * files and a command equals the in-process coupling and the direct trim of
 * the command's model; malformed airloads files and failing commands are
 * rejected with messages naming the file, line and column. The command is
 * the worked example examples/external/qs_external.c (FT_QS_EXTERNAL). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "flaptrim/external.h"
#include "io/fsutil.h"
#include "synthetic_hf.h"

#define WORK FT_BINARY_DIR "/test_external.work"

static ft_couple_result ext_result, qs_result;
static ft_trim_result direct;

static void make_dir(const char *path)
{
    ft_error err;
    if (ft_mkdir_p(path, &err) != FT_OK)
        fail_msg("%s", err.message);
}

static ft_aero_model *external_model(const char *sub, const char *command, double timeout,
                                     int samples)
{
    ft_external_options o;
    ft_external_options_default(&o);
    snprintf(o.command, sizeof o.command, "%s", command);
    snprintf(o.work_dir, sizeof o.work_dir, "%s/%s", WORK, sub);
    o.timeout = timeout;
    o.samples = samples;
    ft_aero_model *m = NULL;
    ft_error err;
    if (ft_external_create(&o, &m, &err) != FT_OK)
        fail_msg("ft_external_create: %s", err.message);
    return m;
}

static double seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* ---- the coupled trim through the external path ---------------------------- */

/* Tolerance: the example rebuilds the vehicle, flight and kinematics from
 * 17-digit parameters and evaluates at the 17-digit phases of the file,
 * which read back exactly, and writes 17-digit loads, which read back
 * exactly; the resampling onto the same phases has weight 0. So the
 * external coupling must repeat the in-process one to the last bit
 * (asserted: 1e-12 rad per variable and iteration), and like
 * tests/couple/test_couple.c reach the direct trim of the model within 1e-8 rad
 * at tight coupling tolerances (measured there: 2e-10 rad), or 0.01 deg in
 * at most 6 iterations at the defaults. */
static void run_case(const char *sub, double speed, int tight)
{
    fixture fx;
    ft_aero_model *qs = NULL, *hf_in = NULL;
    synthetic_models(speed, &fx, &qs, &hf_in);
    ft_error err;
    ft_aero_model *hf = external_model(
        sub, FT_QS_EXTERNAL " --in {kinematics} --out {airloads}" SYNTHETIC_FLAGS, 60.0, 0);
    assert_int_equal(ft_trim_solve(hf_in, &fx.vehicle, &fx.c.flight, &fx.c.kinematics,
                                   &fx.c.trim, &direct, &err),
                     FT_OK);
    ft_couple_options co;
    synthetic_couple_options(tight, &co);
    double t0 = seconds();
    ft_status st = ft_couple_run(qs, hf, &fx.vehicle, &fx.c.flight, &fx.c.kinematics,
                                 &fx.c.trim, &co, NULL, NULL, NULL, &ext_result, &err);
    double wall = seconds() - t0;
    if (st != FT_OK)
        fail_msg("external coupling: %s", err.message);
    assert_int_equal(ft_couple_run(qs, hf_in, &fx.vehicle, &fx.c.flight, &fx.c.kinematics,
                                   &fx.c.trim, &co, NULL, NULL, NULL, &qs_result, &err),
                     FT_OK);
    assert_int_equal(ext_result.iterations, qs_result.iterations);
    assert_int_equal(ft_aero_evaluations(hf), ext_result.iterations);
    assert_int_equal(ft_external_next_index(hf), ext_result.iterations);
    for (int k = 0; k < ext_result.iterations; k++)
        for (int i = 0; i < 3; i++) {
            double d = fabs(ext_result.history[k].x[i] - qs_result.history[k].x[i]);
            if (d > 1e-12)
                fail_msg("iteration %d variable %d: external %.17g, in-process %.17g", k, i,
                         ext_result.history[k].x[i], qs_result.history[k].x[i]);
        }
    double worst = synthetic_check_direct(&ext_result, &direct, speed, tight);
    print_message("external coupling, speed %g m/s, %s tolerances: %d iterations, "
                  "max |K - K_direct| = %.2e rad, %.2f s\n",
                  speed, tight ? "tight" : "default", ext_result.iterations, worst, wall);
    ft_aero_destroy(&qs);
    ft_aero_destroy(&hf_in);
    ft_aero_destroy(&hf);
}

static void test_coupled_equals_direct_hover(void **state)
{
    (void)state;
    run_case("hover_tight", 0.0, 1);
    run_case("hover_default", 0.0, 0);
}

static void test_coupled_equals_direct_forward(void **state)
{
    (void)state;
    run_case("forward_tight", 0.6, 1);
}

/* external_samples = 50 against the caller's 100 phases: the even phases
 * are file phases (exact), the odd ones the mean of their neighbours
 * (linear interpolation at the midpoint). */
static void test_resampled_onto_caller_phases(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    ft_error err;
    ft_aero_model *qs = NULL;
    ft_qs_options ho;
    synthetic_options(&ho);
    assert_int_equal(ft_qs_create(&ho, &qs, &err), FT_OK);
    ft_aero_model *hf = external_model(
        "resample", FT_QS_EXTERNAL " --in {kinematics} --out {airloads}" SYNTHETIC_FLAGS, 60.0,
        50);
    ft_cycle_loads *a = NULL, *b = NULL;
    assert_int_equal(ft_cycle_loads_create(100, &a, &err), FT_OK);
    assert_int_equal(ft_cycle_loads_create(50, &b, &err), FT_OK);
    if (ft_aero_evaluate(hf, &fx.vehicle, &fx.c.flight, &fx.c.kinematics, a, &err) != FT_OK)
        fail_msg("%s", err.message);
    assert_int_equal(ft_aero_evaluate(qs, &fx.vehicle, &fx.c.flight, &fx.c.kinematics, b, &err),
                     FT_OK);
    for (int i = 0; i < 100; i++)
        for (int s = 0; s < FT_NWINGS; s++)
            for (int c = 0; c < 3; c++) {
                double want = (i % 2 == 0) ? b->wing[s][i / 2].F_w[c]
                                           : 0.5 * (b->wing[s][i / 2].F_w[c] +
                                                    b->wing[s][(i / 2 + 1) % 50].F_w[c]);
                double got = a->wing[s][i].F_w[c];
                if (fabs(got - want) > 1e-14 * fabs(want) + 1e-22)
                    fail_msg("phase %d wing %d F_w[%d]: %.17g, expected %.17g", i, s, c, got,
                             want);
            }
    /* the kinematics file lists the 50 phases */
    char *data = NULL;
    size_t len = 0;
    assert_int_equal(ft_read_file(WORK "/resample/iter_0/kinematics.csv", &data, &len, &err),
                     FT_OK);
    int rows = 0, hashes = 0;
    for (char *p = data; (p = strchr(p, '\n')) != NULL; p++)
        rows++;
    for (char *p = data; (p = strstr(p, "\n# ")) != NULL; p++)
        hashes++;
    assert_non_null(strstr(data, "# samples = 50\n"));
    assert_non_null(strstr(data, "# right_phi_max_rad = "));
    assert_non_null(strstr(data, "# left_hinge_y_m = -0.001\n"));
    assert_non_null(strstr(data, "\nphase,t_s,right_phi_rad,"));
    assert_int_equal(rows - (hashes + 1) - 1, 50); /* '#' lines, header, samples */
    free(data);
    ft_cycle_loads_destroy(&a);
    ft_cycle_loads_destroy(&b);
    ft_aero_destroy(&qs);
    ft_aero_destroy(&hf);
}

/* ---- malformed airloads files and failing commands --------------------------- */

/* A valid airloads file of n rows at phases (i + shift) / n: the in-process
 * QS loads of the baseline, printed with 17 digits, into `buf`. */
static void valid_rows(char *buf, size_t cap, int n, int body)
{
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    ft_error err;
    ft_aero_model *qs = NULL;
    ft_cycle_loads *L = NULL;
    assert_int_equal(ft_qs_create(&fx.c.qs, &qs, &err), FT_OK);
    assert_int_equal(ft_cycle_loads_create(n, &L, &err), FT_OK);
    assert_int_equal(ft_aero_evaluate(qs, &fx.vehicle, &fx.c.flight, &fx.c.kinematics, L, &err),
                     FT_OK);
    size_t used = (size_t)snprintf(buf, cap,
                                   "phase,right_Fx_N,right_Fy_N,right_Fz_N,right_Mx_Nm,"
                                   "right_My_Nm,right_Mz_Nm,left_Fx_N,left_Fy_N,left_Fz_N,"
                                   "left_Mx_Nm,left_My_Nm,left_Mz_Nm%s\n",
                                   body ? ",body_Fx_N,body_Fy_N,body_Fz_N,body_Mx_Nm,"
                                          "body_My_Nm,body_Mz_Nm"
                                        : "");
    for (int i = 0; i < n; i++) {
        used += (size_t)snprintf(buf + used, cap - used, "%.17g", L->phase[i]);
        for (int s = 0; s < FT_NWINGS; s++)
            for (int c = 0; c < 6; c++)
                used += (size_t)snprintf(buf + used, cap - used, ",%.17g",
                                         c < 3 ? L->wing[s][i].F_w[c] : L->wing[s][i].M_w[c - 3]);
        for (int c = 0; body && c < 6; c++)
            used += (size_t)snprintf(buf + used, cap - used, ",%.6g", 1e-9 * c);
        used += (size_t)snprintf(buf + used, cap - used, "\n");
        assert_true(used < cap);
    }
    ft_cycle_loads_destroy(&L);
    ft_aero_destroy(&qs);
}

/* Start of line `line` (1-based) in buf, or NULL. */
static char *line_at(char *buf, int line)
{
    char *p = buf;
    for (int i = 1; i < line && p; i++) {
        p = strchr(p, '\n');
        p = p ? p + 1 : NULL;
    }
    return p;
}

/* Replace the text of line `line` (without its '\n') by `with`. */
static void replace_line(char *buf, size_t cap, int line, const char *with)
{
    char *p = line_at(buf, line), *e = strchr(p, '\n');
    size_t rest = strlen(e), n = strlen(with);
    assert_true((size_t)(p - buf) + n + rest < cap);
    memmove(p + n, e, rest + 1);
    memcpy(p, with, n);
}

/* Delete lines [from, to] (1-based, inclusive). */
static void delete_lines(char *buf, int from, int to)
{
    char *p = line_at(buf, from), *q = line_at(buf, to + 1);
    memmove(p, q, strlen(q) + 1);
}

/* Replace cell `col` (0-based) of line `line` by `with`. */
static void replace_cell(char *buf, size_t cap, int line, int col, const char *with)
{
    char *p = line_at(buf, line);
    for (int c = 0; c < col; c++)
        p = strchr(p, ',') + 1;
    char *e = p + strcspn(p, ",\n");
    size_t rest = strlen(e), n = strlen(with);
    assert_true((size_t)(p - buf) + n + rest < cap);
    memmove(p + n, e, rest + 1);
    memcpy(p, with, n);
}

typedef struct {
    const char *name;
    ft_status status;
    int line;          /* expected in "FILE:LINE:"; 0: not checked    */
    const char *column; /* expected in the message and err.key; NULL: none */
    const char *text;  /* expected in the message                      */
} bad_case;

enum { CAP = 1 << 16, ROWS = 40 };

/* Build the malformed file of case `name` into buf. */
static void malformed(const char *name, char *buf)
{
    valid_rows(buf, CAP, ROWS, 0);
    if (strcmp(name, "missing_column") == 0) {
        /* drop the last column, left_Mz_Nm, from every line */
        for (char *p = buf; *p;) {
            char *nl = strchr(p, '\n'), *comma = nl - 1;
            while (*comma != ',')
                comma--;
            memmove(comma, nl, strlen(nl) + 1);
            p = comma + 1;
        }
    } else if (strcmp(name, "wrong_unit") == 0) {
        replace_cell(buf, CAP, 1, 1, "right_Fx_mN");
    } else if (strcmp(name, "no_unit") == 0) {
        replace_cell(buf, CAP, 1, 5, "right_My");
    } else if (strcmp(name, "duplicate_column") == 0) {
        replace_cell(buf, CAP, 1, 3, "right_Fy_N");
    } else if (strcmp(name, "unknown_column") == 0) {
        replace_cell(buf, CAP, 1, 12, "left_Mz_Nm,power_W");
        for (int l = 2; l <= ROWS + 1; l++) {
            char *e = strchr(line_at(buf, l), '\n');
            memmove(e + 2, e, strlen(e) + 1);
            memcpy(e, ",0", 2);
        }
    } else if (strcmp(name, "partial_body") == 0) {
        replace_cell(buf, CAP, 1, 12, "left_Mz_Nm,body_Fx_N");
        for (int l = 2; l <= ROWS + 1; l++) {
            char *e = strchr(line_at(buf, l), '\n');
            memmove(e + 2, e, strlen(e) + 1);
            memcpy(e, ",0", 2);
        }
    } else if (strcmp(name, "non_monotonic") == 0) {
        replace_cell(buf, CAP, 8, 0, "0.1"); /* row 6 (phase 0.15) after row 5 (0.125) */
    } else if (strcmp(name, "phase_range") == 0) {
        replace_cell(buf, CAP, ROWS + 1, 0, "1");
    } else if (strcmp(name, "gap") == 0) {
        delete_lines(buf, 12, 15); /* phases 0.25 .. 0.325 */
    } else if (strcmp(name, "coverage") == 0) {
        delete_lines(buf, ROWS - 2, ROWS + 1); /* the last 4 phases */
    } else if (strcmp(name, "too_few") == 0) {
        delete_lines(buf, 12, ROWS + 1);
    } else if (strcmp(name, "nan") == 0) {
        replace_cell(buf, CAP, 5, 3, "nan");
    } else if (strcmp(name, "inf") == 0) {
        replace_cell(buf, CAP, 6, 9, "-inf");
    } else if (strcmp(name, "not_a_number") == 0) {
        replace_cell(buf, CAP, 7, 2, "1.2e-6N");
    } else if (strcmp(name, "magnitude") == 0) {
        replace_cell(buf, CAP, 10, 4, "0.5"); /* 0.5 N m on a 3 mm wing */
    } else if (strcmp(name, "truncated") == 0) {
        size_t n = strlen(buf);
        buf[n - 1] = '\0';              /* no final line break ...        */
        char *last = strrchr(buf, ',');  /* ... and cut in the last column */
        last[4] = '\0';
    } else if (strcmp(name, "empty") == 0) {
        buf[0] = '\0';
    } else if (strcmp(name, "fields") == 0) {
        replace_line(buf, CAP, 20, "0.45,1,2,3");
    } else if (strcmp(name, "blank_line") == 0) {
        replace_line(buf, CAP, 20, "");
    } else if (strcmp(name, "header_missing") == 0) {
        delete_lines(buf, 1, 1);
    }
}

static void write_text(const char *path, const char *text)
{
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fputs(text, fp);
    assert_int_equal(fclose(fp), 0);
}

/* Evaluate the model with `command` once; returns its status and the error. */
static ft_status evaluate_once(const char *sub, const char *command, double timeout,
                               ft_error *err)
{
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    ft_aero_model *m = external_model(sub, command, timeout, 0);
    ft_cycle_loads *L = NULL;
    assert_int_equal(ft_cycle_loads_create(100, &L, err), FT_OK);
    ft_status st = ft_aero_evaluate(m, &fx.vehicle, &fx.c.flight, &fx.c.kinematics, L, err);
    ft_cycle_loads_destroy(&L);
    ft_aero_destroy(&m);
    return st;
}

static void expect_rejected(const bad_case *bc, ft_status st, const ft_error *err,
                            const char *file)
{
    if (st != bc->status)
        fail_msg("%s: status %s, expected %s: %s", bc->name, ft_status_name(st),
                 ft_status_name(bc->status), err->message);
    if (file && !strstr(err->message, file))
        fail_msg("%s: message does not name %s: %s", bc->name, file, err->message);
    if (bc->line > 0) {
        char where[64];
        snprintf(where, sizeof where, "airloads.csv:%d: ", bc->line);
        if (!strstr(err->message, where) || err->line != bc->line)
            fail_msg("%s: message does not name line %d: %s", bc->name, bc->line,
                     err->message);
    }
    if (bc->column) {
        char col[96];
        snprintf(col, sizeof col, ": %s: ", bc->column);
        if (!strstr(err->message, col) || strcmp(err->key, bc->column) != 0)
            fail_msg("%s: message does not name column %s: %s", bc->name, bc->column,
                     err->message);
    }
    if (!strstr(err->message, bc->text))
        fail_msg("%s: message lacks '%s': %s", bc->name, bc->text, err->message);
}

static void test_malformed_airloads_rejected(void **state)
{
    (void)state;
    static const bad_case cases[] = {
        {"missing_column", FT_EPARSE, 1, "left_Mz_Nm", "missing column 'left_Mz_Nm'"},
        {"wrong_unit", FT_EPARSE, 1, "right_Fx_mN", "wrong or missing unit: expected 'right_Fx_N'"},
        {"no_unit", FT_EPARSE, 1, "right_My", "expected 'right_My_Nm'"},
        {"duplicate_column", FT_EPARSE, 1, "right_Fy_N", "same name"},
        {"unknown_column", FT_EPARSE, 1, "power_W", "unknown column"},
        {"partial_body", FT_EPARSE, 1, "body_Fy_N", "all six body_ columns"},
        {"non_monotonic", FT_EPARSE, 8, "phase", "phases must increase strictly"},
        {"phase_range", FT_EPARSE, ROWS + 1, "phase", "outside [0, 1)"},
        {"gap", FT_EPARSE, 12, "phase", "gap in phase coverage: 0.125"},
        {"coverage", FT_EPARSE, ROWS - 4 + 1, "phase", "must cover the whole cycle"},
        {"too_few", FT_EPARSE, 11, "phase", "10 samples per cycle; at least 20"},
        {"nan", FT_EPARSE, 5, "right_Fz_N", "non-finite value 'nan'"},
        {"inf", FT_EPARSE, 6, "left_Fz_N", "non-finite value '-inf'"},
        {"not_a_number", FT_EPARSE, 7, "right_Fy_N", "not a number: '1.2e-6N'"},
        {"magnitude", FT_ERANGE, 10, "right_Mx_Nm", "exceeds the sanity limit"},
        {"truncated", FT_EPARSE, ROWS + 1, "left_Mz_Nm", "truncated file"},
        {"empty", FT_EPARSE, 1, NULL, "empty file"},
        {"fields", FT_EPARSE, 20, NULL, "expected 13 cells (as in the header), found 4"},
        {"blank_line", FT_EPARSE, 20, NULL, "blank line between data rows"},
        {"header_missing", FT_EPARSE, 1, NULL, "missing header row"},
    };
    static char buf[CAP];
    make_dir(WORK "/bad");
    /* the valid file itself is accepted (the table tests what it changes) */
    valid_rows(buf, CAP, ROWS, 1);
    write_text(WORK "/bad/valid.csv", buf);
    ft_error err;
    if (evaluate_once("bad_valid", "cp " WORK "/bad/valid.csv {airloads}", 30.0, &err) != FT_OK)
        fail_msg("valid file: %s", err.message);
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
        const bad_case *bc = &cases[i];
        char src[512], sub[128], cmd[1024], file[512];
        snprintf(src, sizeof src, "%s/bad/%s.csv", WORK, bc->name);
        snprintf(sub, sizeof sub, "bad_%s", bc->name);
        snprintf(cmd, sizeof cmd, "cp '%s' {airloads}", src);
        snprintf(file, sizeof file, "%s/%s/iter_0/airloads.csv", WORK, sub);
        malformed(bc->name, buf);
        write_text(src, buf);
        ft_status st = evaluate_once(sub, cmd, 30.0, &err);
        expect_rejected(bc, st, &err, file);
    }
}

static int always_stop(void *ctx)
{
    (void)ctx;
    return 1;
}

static void test_failing_commands_rejected(void **state)
{
    (void)state;
    ft_error err;
    /* non-zero exit: status, command and log named, stderr captured */
    ft_status st = evaluate_once("fail_exit", "echo solver-diverged-at-step-7 >&2; exit 3", 30.0,
                                 &err);
    bad_case exit_case = {"exit", FT_EMODEL, 0, NULL, "exited with status 3"};
    expect_rejected(&exit_case, st, &err, WORK "/fail_exit/iter_0/external.log");
    assert_non_null(strstr(err.message, "[echo solver-diverged-at-step-7 >&2; exit 3]"));
    assert_non_null(strstr(err.message, "it last said: solver-diverged-at-step-7"));
    char *log = NULL;
    size_t len = 0;
    assert_int_equal(ft_read_file(WORK "/fail_exit/iter_0/external.log", &log, &len, &err), FT_OK);
    assert_non_null(strstr(log, "solver-diverged-at-step-7\n"));
    free(log);
    /* killed by a signal */
    st = evaluate_once("fail_signal", "kill -9 $$", 30.0, &err);
    bad_case sig_case = {"signal", FT_EMODEL, 0, NULL, "was killed by signal 9"};
    expect_rejected(&sig_case, st, &err, WORK "/fail_signal/iter_0/external.log");
    /* exits 0 without writing the file; a stale file from an earlier run
     * does not count */
    make_dir(WORK "/fail_nofile/iter_0");
    write_text(WORK "/fail_nofile/iter_0/airloads.csv", "stale\n");
    st = evaluate_once("fail_nofile", "true", 30.0, &err);
    bad_case nofile = {"no file", FT_EMODEL, 0, NULL, "did not write the airloads file"};
    expect_rejected(&nofile, st, &err, WORK "/fail_nofile/iter_0/airloads.csv");
    /* timeout: the whole process group is stopped at once (sleep dies of
     * SIGTERM), not after the command's 30 s */
    double t0 = seconds();
    st = evaluate_once("fail_timeout", "sleep 30; sleep 30", 0.3, &err);
    double wall = seconds() - t0;
    bad_case timeout = {"timeout", FT_EMODEL, 0, NULL, "did not finish within 0.3 s"};
    expect_rejected(&timeout, st, &err, WORK "/fail_timeout/iter_0/external.log");
    if (wall > 5.0)
        fail_msg("the timed-out command took %.1f s to stop", wall);
    /* a stop request ends the command and the evaluation */
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    ft_external_options o;
    ft_external_options_default(&o);
    snprintf(o.command, sizeof o.command, "sleep 30");
    snprintf(o.work_dir, sizeof o.work_dir, "%s/stop", WORK);
    o.stop_requested = always_stop;
    ft_aero_model *m = NULL;
    ft_cycle_loads *L = NULL;
    assert_int_equal(ft_external_create(&o, &m, &err), FT_OK);
    assert_int_equal(ft_cycle_loads_create(100, &L, &err), FT_OK);
    t0 = seconds();
    assert_int_equal(ft_aero_evaluate(m, &fx.vehicle, &fx.c.flight, &fx.c.kinematics, L, &err),
                     FT_EINTERRUPT);
    assert_true(seconds() - t0 < 5.0);
    assert_non_null(strstr(err.message, "stopped on request"));
    ft_cycle_loads_destroy(&L);
    ft_aero_destroy(&m);
}

/* Placeholders: unknown ones refused, ${VAR} left to the shell, values
 * shell-quoted (a work directory with a blank and a quote); the index
 * can be set. */
static void test_placeholders(void **state)
{
    (void)state;
    ft_error err;
    assert_int_equal(ft_external_check_command("run {kinematics} {airloads} {dir} {iteration}",
                                               &err),
                     FT_OK);
    assert_int_equal(ft_external_check_command("run ${HOME} {a b} { x; }", &err), FT_OK);
    assert_int_equal(ft_external_check_command("run {kinematic}", &err), FT_EKEY);
    assert_non_null(strstr(err.message, "unknown placeholder '{kinematic}'"));
    assert_int_equal(ft_external_check_command("", &err), FT_EINVAL);
    ft_external_options o;
    ft_external_options_default(&o);
    snprintf(o.work_dir, sizeof o.work_dir, "%s", WORK);
    snprintf(o.command, sizeof o.command, "x {out}");
    ft_aero_model *m = NULL;
    assert_int_equal(ft_external_create(&o, &m, &err), FT_EKEY);
    assert_null(m);
    snprintf(o.command, sizeof o.command, "true");
    o.samples = 10;
    assert_int_equal(ft_external_create(&o, &m, &err), FT_EINVAL);
    o.samples = 0;
    o.timeout = 0.0;
    assert_int_equal(ft_external_create(&o, &m, &err), FT_EINVAL);

    /* quoting: {dir} holds a blank and a single quote */
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    ft_external_options_default(&o);
    snprintf(o.work_dir, sizeof o.work_dir, "%s/it's a dir", WORK);
    snprintf(o.command, sizeof o.command,
             "test -f {dir}/kinematics.csv && test \"$(basename {dir})\" = iter_{iteration} && "
             "%s --in {kinematics} --out {airloads}",
             FT_QS_EXTERNAL);
    o.first_index = 3;
    assert_int_equal(ft_external_create(&o, &m, &err), FT_OK);
    assert_int_equal(ft_external_next_index(m), 3);
    ft_cycle_loads *L = NULL;
    assert_int_equal(ft_cycle_loads_create(100, &L, &err), FT_OK);
    if (ft_aero_evaluate(m, &fx.vehicle, &fx.c.flight, &fx.c.kinematics, L, &err) != FT_OK)
        fail_msg("%s", err.message);
    struct stat sb;
    assert_int_equal(stat(WORK "/it's a dir/iter_3/airloads.csv", &sb), 0);
    assert_int_equal(ft_external_set_index(m, 7, &err), FT_OK);
    if (ft_aero_evaluate(m, &fx.vehicle, &fx.c.flight, &fx.c.kinematics, L, &err) != FT_OK)
        fail_msg("%s", err.message);
    assert_int_equal(stat(WORK "/it's a dir/iter_7/airloads.csv", &sb), 0);
    assert_int_equal(ft_external_next_index(m), 8);
    assert_int_equal(ft_external_set_work_dir(m, WORK "/it's a dir/point_1", &err), FT_OK);
    if (ft_aero_evaluate(m, &fx.vehicle, &fx.c.flight, &fx.c.kinematics, L, &err) != FT_OK)
        fail_msg("%s", err.message);
    assert_int_equal(stat(WORK "/it's a dir/point_1/iter_8/airloads.csv", &sb), 0);
    assert_int_equal(ft_external_set_work_dir(m, "", &err), FT_EINVAL);
    /* not an external model */
    ft_aero_model *qs = NULL;
    assert_int_equal(ft_qs_create(&fx.c.qs, &qs, &err), FT_OK);
    assert_int_equal(ft_external_set_index(qs, 0, &err), FT_EINVAL);
    assert_int_equal(ft_external_set_work_dir(qs, WORK, &err), FT_EINVAL);
    assert_int_equal(ft_external_next_index(qs), -1);
    ft_aero_destroy(&qs);
    ft_cycle_loads_destroy(&L);
    ft_aero_destroy(&m);
}

/* Body loads from the optional columns; interpolation is periodic for a
 * file that does not start at phase 0. */
static void test_body_columns_and_wrap(void **state)
{
    (void)state;
    static char buf[CAP];
    make_dir(WORK "/wrap");
    /* 40 phases (i + 0.5) / 40, loads linear in i so the expected value at
     * any phase is the periodic piecewise-linear interpolant */
    size_t used = (size_t)snprintf(buf, CAP,
                                   "right_Fx_N,phase,right_Fy_N,right_Fz_N,right_Mx_Nm,"
                                   "right_My_Nm,right_Mz_Nm,left_Fx_N,left_Fy_N,left_Fz_N,"
                                   "left_Mx_Nm,left_My_Nm,left_Mz_Nm,body_Fx_N,body_Fy_N,"
                                   "body_Fz_N,body_Mx_Nm,body_My_Nm,body_Mz_Nm\n");
    for (int i = 0; i < 40; i++) {
        double v = 1e-6 * cos(2.0 * M_PI * (i + 0.5) / 40.0);
        used += (size_t)snprintf(buf + used, CAP - used, "%.17g,%.17g", v, (i + 0.5) / 40.0);
        for (int c = 2; c < 19; c++) { /* cells 4-6, 10-12, 16-18 are moments */
            int moment = (c - 1) % 6 >= 3; /* quantity c - 1 */
            used += (size_t)snprintf(buf + used, CAP - used, ",%.17g",
                                     c * v * (moment ? 1e-3 : 1.0));
        }
        used += (size_t)snprintf(buf + used, CAP - used, "\n");
    }
    write_text(WORK "/wrap/loads.csv", buf);
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    ft_aero_model *m = external_model("wrap", "cp " WORK "/wrap/loads.csv {airloads}", 30.0, 0);
    ft_cycle_loads *L = NULL;
    ft_error err;
    assert_int_equal(ft_cycle_loads_create(100, &L, &err), FT_OK);
    if (ft_aero_evaluate(m, &fx.vehicle, &fx.c.flight, &fx.c.kinematics, L, &err) != FT_OK)
        fail_msg("%s", err.message);
    for (int i = 0; i < 100; i++) {
        double x = L->phase[i] * 40.0 - 0.5; /* position in samples */
        int j = (int)floor(x);
        double w = x - j;
        double v0 = 1e-6 * cos(2.0 * M_PI * (((j % 40) + 40) % 40 + 0.5) / 40.0);
        double v1 = 1e-6 * cos(2.0 * M_PI * (((j + 1) % 40) + 0.5) / 40.0);
        double want = (1.0 - w) * v0 + w * v1;
        assert_true(fabs(L->wing[0][i].F_w[0] - want) < 1e-18);
        assert_true(fabs(L->body[i].F_b[2] - 15.0 * want) < 15e-18); /* cell 15 */
        assert_true(fabs(L->body[i].M_cg[2] - 18.0e-3 * want) < 18e-21);
        assert_true(isfinite(L->wing[1][i].F_b[0]) && isfinite(L->wing[1][i].power));
    }
    ft_cycle_loads_destroy(&L);
    ft_aero_destroy(&m);
}

int main(void)
{
    make_dir(WORK);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_placeholders),
        cmocka_unit_test(test_malformed_airloads_rejected),
        cmocka_unit_test(test_failing_commands_rejected),
        cmocka_unit_test(test_body_columns_and_wrap),
        cmocka_unit_test(test_resampled_onto_caller_phases),
        cmocka_unit_test(test_coupled_equals_direct_hover),
        cmocka_unit_test(test_coupled_equals_direct_forward),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
