/* Private units on purpose (io/fsutil.h); otherwise the public API.
 * Tests for src/io: atomic files and output sets, mkdir -p, CSV, JSON, PNG
 * plots. Scratch files live under FT_BINARY_DIR/test_io_scratch. */
#define _POSIX_C_SOURCE 200809L

#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "flaptrim/csv.h"
#include "io/fsutil.h"
#include "flaptrim/json_file.h"
#include "flaptrim/plot.h"

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#ifndef FT_BINARY_DIR
#define FT_BINARY_DIR "."
#endif
#define SCRATCH FT_BINARY_DIR "/test_io_scratch"

static const double kTwoPi = 6.283185307179586;

#if defined(__SANITIZE_ADDRESS__)
/* fontconfig (through cairo/pango, under PLplot) keeps caches for the life
 * of the process by design; they are not our leaks. */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void)
{
    return "leak:libfontconfig.so\n";
}
#endif

/* ---- helpers ------------------------------------------------------------ */

static void scratch_path(char *buf, size_t cap, const char *name)
{
    snprintf(buf, cap, "%s/%s", SCRATCH, name);
    unlink(buf); /* leftovers from an earlier run */
}

static void write_text(const char *path, const char *text)
{
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    assert_int_equal(fputs(text, fp) >= 0, 1);
    assert_int_equal(fclose(fp), 0);
}

static char *slurp(const char *path)
{
    char *data = NULL;
    size_t len = 0;
    ft_error err;
    ft_error_clear(&err);
    assert_int_equal(ft_read_file(path, &data, &len, &err), FT_OK);
    return data;
}

static long file_size(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 ? (long)st.st_size : -1;
}

/* Number of entries in dir whose name contains `needle`. */
static int count_matching(const char *dir, const char *needle)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    int n = 0;
    for (struct dirent *e; (e = readdir(d)) != NULL;)
        n += strstr(e->d_name, needle) != NULL;
    closedir(d);
    return n;
}

static int setup_scratch(void **state)
{
    (void)state;
    ft_error err;
    return ft_mkdir_p(SCRATCH, &err) == FT_OK ? 0 : -1;
}

/* ---- inputs: regular files only, bounded ------------------------------- */

/* A FIFO without a writer, a character device and a directory are refused
 * at once (a blocking open or an endless read would hang the caller); a
 * regular file over FT_INPUT_MAX_BYTES too (sparse: no disk used). */
static void test_read_only_regular_files(void **state)
{
    (void)state;
    char fifo[512], big[512], link[512];
    scratch_path(fifo, sizeof fifo, "input.fifo");
    scratch_path(big, sizeof big, "input.big");
    scratch_path(link, sizeof link, "input.zero");
    assert_int_equal(mkfifo(fifo, 0600), 0);
    assert_int_equal(symlink("/dev/zero", link), 0);
    FILE *fp = fopen(big, "wb");
    assert_non_null(fp);
    assert_int_equal(fseek(fp, (long)FT_INPUT_MAX_BYTES, SEEK_SET), 0);
    assert_int_equal(fputc('x', fp), 'x');
    assert_int_equal(fclose(fp), 0);
    const struct {
        const char *path, *text;
    } refused[] = {{fifo, "FIFO"}, {link, "character device"}, {SCRATCH, "directory"},
                   {big, "MiB"}};
    for (size_t i = 0; i < sizeof refused / sizeof *refused; i++) {
        char *data = NULL;
        size_t len = 0;
        ft_error err;
        assert_int_equal(ft_read_file(refused[i].path, &data, &len, &err), FT_EIO);
        assert_null(data);
        assert_string_equal(err.file, refused[i].path);
        if (!strstr(err.message, refused[i].text))
            fail_msg("%s: '%s' lacks '%s'", refused[i].path, err.message, refused[i].text);
    }
    /* a link to a regular file is read */
    char target[512], good[512];
    scratch_path(target, sizeof target, "input.txt");
    scratch_path(good, sizeof good, "input.link");
    write_text(target, "abc");
    assert_int_equal(symlink("input.txt", good), 0);
    char *data = slurp(good);
    assert_string_equal(data, "abc");
    free(data);
    unlink(fifo);
    unlink(big);
    unlink(link);
    unlink(good);
    unlink(target);
}

/* One holder of an output directory at a time; the lock file names its pid
 * and goes with its holder; one left by a run that is gone is taken over. */
static void test_dir_lock(void **state)
{
    (void)state;
    char dir[512], lockfile[600];
    scratch_path(dir, sizeof dir, "locked");
    ft_error err;
    assert_int_equal(ft_mkdir_p(dir, &err), FT_OK);
    snprintf(lockfile, sizeof lockfile, "%s/%s", dir, FT_DIR_LOCK_NAME);
    ft_dir_lock *a = NULL, *b = NULL;
    int busy = -1;
    assert_int_equal(ft_dir_lock_acquire(dir, &a, &busy, &err), FT_OK);
    assert_int_equal(busy, 0);
    char *pid = slurp(lockfile);
    assert_int_equal(atol(pid), (long)getpid());
    free(pid);
    /* flock(2) locks belong to the open file: a second open, as a second
     * process would make, is refused */
    assert_int_equal(ft_dir_lock_acquire(dir, &b, &busy, &err), FT_EIO);
    assert_null(b);
    assert_int_equal(busy, 1);
    assert_non_null(strstr(err.message, "in use by another flaptrim run"));
    char want[64];
    snprintf(want, sizeof want, "pid %ld", (long)getpid());
    assert_non_null(strstr(err.message, want));
    ft_dir_lock_release(&a);
    assert_null(a);
    assert_false(ft_file_exists(lockfile));
    /* stale: a lock file nobody holds */
    write_text(lockfile, "999999\n");
    assert_int_equal(ft_dir_lock_acquire(dir, &b, &busy, &err), FT_OK);
    ft_dir_lock_release(&b);
    ft_dir_lock_release(&b); /* NULL is accepted */
    assert_int_equal(rmdir(dir), 0);
}

/* ---- atomic files and output sets --------------------------------------- */

static void test_atomic_commit(void **state)
{
    (void)state;
    char path[512];
    scratch_path(path, sizeof path, "atomic_commit.txt");
    ft_error err;
    ft_atomic_file *f = NULL;
    assert_int_equal(ft_atomic_open(path, &f, &err), FT_OK);
    assert_int_equal(ft_atomic_printf(f, &err, "hello %d\n", 42), FT_OK);
    assert_true(ft_file_exists(ft_atomic_temp_path(f)));
    assert_false(ft_file_exists(path)); /* nothing visible before commit */
    char tmp[600];
    snprintf(tmp, sizeof tmp, "%s", ft_atomic_temp_path(f));
    assert_int_equal(ft_atomic_commit(&f, &err), FT_OK);
    assert_null(f);
    assert_false(ft_file_exists(tmp));
    char *text = slurp(path);
    assert_string_equal(text, "hello 42\n");
    free(text);
}

static void test_atomic_abort(void **state)
{
    (void)state;
    char path[512];
    scratch_path(path, sizeof path, "atomic_abort.txt");
    ft_error err;
    ft_atomic_file *f = NULL;
    assert_int_equal(ft_atomic_open(path, &f, &err), FT_OK);
    assert_int_equal(ft_atomic_printf(f, &err, "partial"), FT_OK);
    ft_atomic_abort(&f);
    assert_null(f);
    assert_false(ft_file_exists(path));
    assert_int_equal(count_matching(SCRATCH, "atomic_abort.txt.tmp"), 0);
    ft_atomic_abort(&f); /* NULL is fine */
    ft_atomic_abort(NULL);
}

static void test_atomic_abort_keeps_old_file(void **state)
{
    (void)state;
    char path[512];
    scratch_path(path, sizeof path, "atomic_keep.txt");
    write_text(path, "old\n");
    ft_error err;
    ft_atomic_file *f = NULL;
    assert_int_equal(ft_atomic_open(path, &f, &err), FT_OK);
    assert_int_equal(ft_atomic_printf(f, &err, "new\n"), FT_OK);
    ft_atomic_abort(&f);
    char *text = slurp(path);
    assert_string_equal(text, "old\n");
    free(text);
    /* and a commit replaces it whole */
    assert_int_equal(ft_atomic_open(path, &f, &err), FT_OK);
    assert_int_equal(ft_atomic_printf(f, &err, "new\n"), FT_OK);
    assert_int_equal(ft_atomic_commit(&f, &err), FT_OK);
    text = slurp(path);
    assert_string_equal(text, "new\n");
    free(text);
}

static void test_atomic_same_path_twice(void **state)
{
    (void)state;
    char path[512];
    scratch_path(path, sizeof path, "atomic_twice.txt");
    ft_error err;
    ft_atomic_file *a = NULL, *b = NULL;
    assert_int_equal(ft_atomic_open(path, &a, &err), FT_OK);
    assert_int_equal(ft_atomic_open(path, &b, &err), FT_EIO);
    assert_null(b);
    assert_non_null(strstr(err.message, "already being written"));
    ft_atomic_abort(&a);
}

static void test_atomic_missing_dir(void **state)
{
    (void)state;
    ft_error err;
    ft_atomic_file *f = NULL;
    const char *path = SCRATCH "/no/such/dir/x.txt";
    assert_int_equal(ft_atomic_open(path, &f, &err), FT_EIO);
    assert_null(f);
    assert_non_null(strstr(err.message, path));
}

static void test_output_set_commit_and_abort(void **state)
{
    (void)state;
    char p1[512], p2[512];
    scratch_path(p1, sizeof p1, "set_a.txt");
    scratch_path(p2, sizeof p2, "set_b.txt");
    ft_error err;
    ft_output_set *set = NULL;
    ft_atomic_file *f = NULL;

    /* abort: nothing appears */
    assert_int_equal(ft_output_set_create(&set, &err), FT_OK);
    assert_int_equal(ft_output_set_open(set, p1, &f, &err), FT_OK);
    assert_int_equal(ft_atomic_printf(f, &err, "a\n"), FT_OK);
    assert_int_equal(ft_output_set_open(set, p2, &f, &err), FT_OK);
    assert_int_equal(ft_output_set_open(set, p2, &f, &err), FT_EINVAL); /* twice */
    assert_null(f);
    assert_int_equal(ft_output_set_count(set), 2);
    ft_output_set_abort(&set);
    assert_null(set);
    assert_false(ft_file_exists(p1));
    assert_false(ft_file_exists(p2));
    assert_int_equal(count_matching(SCRATCH, "set_"), 0);

    /* commit: both appear with their content */
    assert_int_equal(ft_output_set_create(&set, &err), FT_OK);
    assert_int_equal(ft_output_set_open(set, p1, &f, &err), FT_OK);
    assert_int_equal(ft_atomic_printf(f, &err, "a\n"), FT_OK);
    ft_atomic_file *own = NULL;
    assert_int_equal(ft_atomic_open(p2, &own, &err), FT_OK);
    assert_int_equal(ft_atomic_printf(own, &err, "b\n"), FT_OK);
    assert_int_equal(ft_output_set_adopt(set, &own, &err), FT_OK);
    assert_null(own);
    assert_false(ft_file_exists(p1));
    assert_int_equal(ft_output_set_commit(&set, &err), FT_OK);
    assert_null(set);
    char *a = slurp(p1), *b = slurp(p2);
    assert_string_equal(a, "a\n");
    assert_string_equal(b, "b\n");
    free(a);
    free(b);
    assert_int_equal(count_matching(SCRATCH, "set_a.txt.tmp"), 0);
}

static void test_mkdir_p(void **state)
{
    (void)state;
    ft_error err;
    const char *deep = SCRATCH "/mk/a/b//c/";
    assert_int_equal(ft_mkdir_p(deep, &err), FT_OK);
    struct stat st;
    assert_int_equal(stat(SCRATCH "/mk/a/b/c", &st), 0);
    assert_true(S_ISDIR(st.st_mode));
    assert_int_equal(ft_mkdir_p(deep, &err), FT_OK); /* exists: fine */

    char file[512];
    scratch_path(file, sizeof file, "mk/plainfile");
    write_text(file, "x");
    assert_int_equal(ft_mkdir_p(SCRATCH "/mk/plainfile/sub", &err), FT_EIO);
    assert_non_null(strstr(err.message, "plainfile"));
    assert_int_equal(ft_mkdir_p("", &err), FT_EINVAL);
}

/* ---- CSV ---------------------------------------------------------------- */

static const char *const kCols[] = {"phase", "t_s", "Fx_N", "Mz_Nm"};

static void test_csv_round_trip(void **state)
{
    (void)state;
    char path[512];
    scratch_path(path, sizeof path, "round.csv");
    ft_error err;
    ft_csv_writer *w = NULL;
    assert_int_equal(ft_csv_writer_open(path, 4, kCols, 0, &w, &err), FT_OK);
    enum { N = 200 };
    double want[N][4];
    for (int r = 0; r < N; r++) {
        double ph = r / (double)N;
        want[r][0] = ph;
        want[r][1] = ph * 0.0123456789012345;
        want[r][2] = -3.14159265358979 * sin(kTwoPi * ph) * pow(10.0, (r % 41) - 20);
        want[r][3] = (r % 7 == 0) ? 0.0 : 1.0 / 3.0 + r * 1e-13;
        assert_int_equal(ft_csv_writer_row(w, want[r], &err), FT_OK);
    }
    assert_int_equal(ft_csv_writer_rows(w), N);
    assert_int_equal(ft_csv_writer_commit(&w, &err), FT_OK);
    assert_null(w);

    ft_csv_table t;
    assert_int_equal(ft_csv_read(path, &t, &err), FT_OK);
    assert_int_equal(t.ncols, 4);
    assert_int_equal(t.nrows, N);
    for (size_t c = 0; c < 4; c++)
        assert_string_equal(t.names[c], kCols[c]);
    for (int r = 0; r < N; r++) {
        for (int c = 0; c < 4; c++) {
            /* Exactly what "%.10g" promises: the 10-digit rounding, which
             * is within half a unit in the 10th significant digit. */
            char text[64];
            snprintf(text, sizeof text, "%.10g", want[r][c]);
            double got = t.values[(size_t)r * 4 + (size_t)c];
            assert_true(got == strtod(text, NULL));
            assert_true(fabs(got - want[r][c]) <= 5e-10 * fabs(want[r][c]));
        }
    }
    size_t idx = 99;
    assert_int_equal(ft_csv_column(&t, "Fx_N", &idx, &err), FT_OK);
    assert_int_equal(idx, 2);
    assert_int_equal(ft_csv_column(&t, "Fy_N", &idx, &err), FT_EKEY);
    assert_non_null(strstr(err.message, "Fy_N"));
    ft_csv_table_free(&t);
    assert_null(t.values);
    ft_csv_table_free(NULL);
}

static void test_csv_writer_rejects_nonfinite(void **state)
{
    (void)state;
    char path[512];
    scratch_path(path, sizeof path, "nan_write.csv");
    ft_error err;
    ft_csv_writer *w = NULL;
    assert_int_equal(ft_csv_writer_open(path, 4, kCols, 0, &w, &err), FT_OK);
    const double good[4] = {0.0, 0.0, 1.5, 2.0};
    const double bad[4] = {0.1, 0.1, NAN, 2.0};
    assert_int_equal(ft_csv_writer_row(w, good, &err), FT_OK);
    assert_int_equal(ft_csv_writer_row(w, bad, &err), FT_ERANGE);
    assert_int_equal(err.line, 3); /* header is line 1, first row line 2 */
    assert_string_equal(err.key, "Fx_N");
    assert_non_null(strstr(err.message, ":3:"));
    assert_non_null(strstr(err.message, "NaN"));
    assert_int_equal(ft_csv_writer_row(w, good, &err), FT_OK); /* still usable */
    assert_int_equal(ft_csv_writer_commit(&w, &err), FT_OK);
    char *text = slurp(path);
    assert_string_equal(text, "phase,t_s,Fx_N,Mz_Nm\n0,0,1.5,2\n0,0,1.5,2\n");
    free(text);

    /* allowed on request, with one spelling */
    assert_int_equal(ft_csv_writer_open(path, 4, kCols, FT_CSV_ALLOW_NONFINITE, &w, &err), FT_OK);
    const double odd[4] = {-NAN, INFINITY, -INFINITY, 1.0};
    assert_int_equal(ft_csv_writer_row(w, odd, &err), FT_OK);
    assert_int_equal(ft_csv_writer_commit(&w, &err), FT_OK);
    text = slurp(path);
    assert_string_equal(text, "phase,t_s,Fx_N,Mz_Nm\nnan,inf,-inf,1\n");
    free(text);
}

static void test_csv_writer_bad_names(void **state)
{
    (void)state;
    char path[512];
    scratch_path(path, sizeof path, "badnames.csv");
    ft_error err;
    ft_csv_writer *w = NULL;
    const char *dup[] = {"a", "b", "a"};
    const char *comma[] = {"a,b"};
    const char *num[] = {"t_s", "1.5"};
    const char *blank[] = {"t_s "};
    assert_int_equal(ft_csv_writer_open(path, 1, blank, 0, &w, &err), FT_EINVAL);
    assert_int_equal(ft_csv_writer_open(path, 3, dup, 0, &w, &err), FT_EINVAL);
    assert_int_equal(ft_csv_writer_open(path, 1, comma, 0, &w, &err), FT_EINVAL);
    assert_int_equal(ft_csv_writer_open(path, 2, num, 0, &w, &err), FT_EINVAL);
    assert_null(w);
    assert_false(ft_file_exists(path));
    assert_int_equal(count_matching(SCRATCH, "badnames.csv"), 0);
}

/* Write `text` to a scratch file, read it, expect FT_EPARSE at `line`, with
 * `needle` in the message. */
static void expect_csv_error(const char *name, const char *text, int line, const char *needle)
{
    char path[512];
    scratch_path(path, sizeof path, name);
    write_text(path, text);
    ft_error err;
    ft_error_clear(&err);
    ft_csv_table t;
    assert_int_equal(ft_csv_read(path, &t, &err), FT_EPARSE);
    assert_null(t.values);
    assert_null(t.names);
    assert_int_equal(err.line, line);
    char where[600];
    snprintf(where, sizeof where, "%s:%d:", path, line);
    if (!strstr(err.message, where) || !strstr(err.message, needle))
        fail_msg("message '%s' lacks '%s' or '%s'", err.message, where, needle);
}

static void test_csv_reader_errors(void **state)
{
    (void)state;
    expect_csv_error("ragged.csv", "a,b,c\n1,2,3\n4,5,6\n7,8\n", 4, "expected 3 cells");
    expect_csv_error("ragged_long.csv", "a,b\n1,2,3\n", 2, "found 3");
    expect_csv_error("text.csv", "a,b\n1,2\n3,abc\n", 3, "not a number: 'abc'");
    expect_csv_error("text_col.csv", "t_s,Fx_N\n1,2\n3,abc\n", 3, "Fx_N");
    expect_csv_error("nan.csv", "a,b\n1,2\n3,4\n5,nan\n", 4, "non-finite");
    expect_csv_error("inf.csv", "a,b\n1,-inf\n", 2, "non-finite");
    expect_csv_error("overflow.csv", "a,b\n1,1e999\n", 2, "non-finite");
    expect_csv_error("hex.csv", "a,b\n1,0x10\n", 2, "not a number");
    expect_csv_error("emptycell.csv", "a,b\n1,\n", 2, "empty cell");
    expect_csv_error("empty.csv", "", 1, "empty file");
    expect_csv_error("blank.csv", "  \n\n", 1, "empty file");
    expect_csv_error("header_only.csv", "a,b\n", 2, "no data rows");
    expect_csv_error("no_header.csv", "1,2\n3,4\n", 1, "missing header");
    expect_csv_error("dup_header.csv", "a,a\n1,2\n", 1, "same name");
    expect_csv_error("gap.csv", "a,b\n1,2\n\n3,4\n", 3, "blank line");
}

static void test_csv_reader_accepts(void **state)
{
    (void)state;
    char path[512];
    scratch_path(path, sizeof path, "crlf.csv");
    /* CRLF, spaces, quoted header names, no final newline, trailing blanks */
    write_text(path, "\"t_s\", Fx_N \r\n 0.5 ,-1e-3\r\n1,2\r\n\r\n");
    ft_error err;
    ft_csv_table t;
    assert_int_equal(ft_csv_read(path, &t, &err), FT_OK);
    assert_int_equal(t.nrows, 2);
    assert_string_equal(t.names[0], "t_s");
    assert_string_equal(t.names[1], "Fx_N");
    assert_true(t.values[1] == -1e-3);
    assert_true(t.values[3] == 2.0);
    ft_csv_table_free(&t);

    write_text(path, "a\n7");
    assert_int_equal(ft_csv_read(path, &t, &err), FT_OK);
    assert_int_equal(t.nrows, 1);
    assert_true(t.values[0] == 7.0);
    ft_csv_table_free(&t);

    assert_int_equal(ft_csv_read(SCRATCH "/does_not_exist.csv", &t, &err), FT_EIO);
    assert_non_null(strstr(err.message, "does_not_exist.csv"));
}

/* ---- JSON --------------------------------------------------------------- */

static cJSON *sample_tree(void)
{
    ft_error err;
    cJSON *root = cJSON_CreateObject();
    cJSON *trim = cJSON_AddObjectToObject(root, "trim");
    cJSON *res = cJSON_AddObjectToObject(trim, "residual");
    assert_int_equal(ft_json_add_number(res, "Fx", -1.25e-9, &err), FT_OK);
    assert_int_equal(ft_json_add_number(trim, "iterations", 7, &err), FT_OK);
    const double k[4] = {0.1, 0.2, 1.0 / 3.0, -4e10};
    assert_int_equal(ft_json_add_array(trim, "K", k, 4, &err), FT_OK);
    const double v[3] = {1.0, -2.0, 0.5};
    assert_int_equal(ft_json_add_vec3(root, "force_N", v, &err), FT_OK);
    assert_int_equal(ft_json_add_array(root, "empty", NULL, 0, &err), FT_OK);
    cJSON_AddBoolToObject(trim, "converged", 1);
    cJSON_AddStringToObject(root, "case", "hover \"quoted\"");
    return root;
}

static void test_json_round_trip(void **state)
{
    (void)state;
    char path[512];
    scratch_path(path, sizeof path, "summary.json");
    ft_error err;
    cJSON *root = sample_tree();
    assert_int_equal(ft_json_write_file(path, root, &err), FT_OK);
    cJSON_Delete(root);
    char *text = slurp(path);
    size_t len = strlen(text);
    assert_true(len > 2 && text[len - 1] == '\n');
    assert_non_null(strchr(text, '\t')); /* pretty-printed */
    free(text);

    cJSON *back = NULL;
    assert_int_equal(ft_json_read_file(path, &back, &err), FT_OK);
    double d = 0.0;
    bool b = false;
    const char *s = NULL;
    assert_int_equal(ft_json_get_number(back, "trim.residual.Fx", &d, &err), FT_OK);
    assert_true(d == -1.25e-9);
    assert_int_equal(ft_json_get_number(back, "trim.K.2", &d, &err), FT_OK);
    assert_true(d == 1.0 / 3.0); /* cJSON prints 17 digits when needed */
    assert_int_equal(ft_json_get_number(back, "trim.K.3", &d, &err), FT_OK);
    assert_true(d == -4e10);
    assert_int_equal(ft_json_get_number(back, "force_N.1", &d, &err), FT_OK);
    assert_true(d == -2.0);
    assert_int_equal(ft_json_get_bool(back, "trim.converged", &b, &err), FT_OK);
    assert_true(b);
    assert_int_equal(ft_json_get_string(back, "case", &s, &err), FT_OK);
    assert_string_equal(s, "hover \"quoted\"");
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(back, "empty")), 0);

    /* failures name the key path */
    d = 42.0;
    assert_int_equal(ft_json_get_number(back, "trim.residual.Mz", &d, &err), FT_EKEY);
    assert_true(d == 42.0);
    assert_non_null(strstr(err.message, "trim.residual.Mz"));
    assert_non_null(strstr(err.message, "'Mz'"));
    assert_string_equal(err.key, "trim.residual.Mz");
    assert_int_equal(ft_json_get_number(back, "nothing", &d, &err), FT_EKEY);
    assert_non_null(strstr(err.message, "nothing"));
    assert_int_equal(ft_json_get_number(back, "case.x", &d, &err), FT_EKEY);
    assert_non_null(strstr(err.message, "case.x"));
    assert_int_equal(ft_json_get_number(back, "trim.K.9", &d, &err), FT_EKEY);
    assert_non_null(strstr(err.message, "trim.K.9"));
    assert_int_equal(ft_json_get_number(back, "case", &d, &err), FT_EPARSE);
    assert_non_null(strstr(err.message, "a string"));
    assert_int_equal(ft_json_get_bool(back, "trim.iterations", &b, &err), FT_EPARSE);
    assert_int_equal(ft_json_get_string(back, "trim", &s, &err), FT_EPARSE);
    cJSON_Delete(back);
}

static void test_json_rejects_nonfinite(void **state)
{
    (void)state;
    char path[512];
    scratch_path(path, sizeof path, "nan.json");
    ft_error err;
    cJSON *root = cJSON_CreateObject();
    assert_int_equal(ft_json_add_number(root, "x", NAN, &err), FT_ERANGE);
    const double v[3] = {1.0, INFINITY, 0.0};
    assert_int_equal(ft_json_add_vec3(root, "v", v, &err), FT_ERANGE);
    assert_non_null(strstr(err.message, "element 1"));
    assert_int_equal(ft_json_add_number(root, "y", 1.0, &err), FT_OK);
    assert_int_equal(ft_json_add_number(root, "y", 2.0, &err), FT_EINVAL); /* duplicate */
    /* a NaN put in directly is caught when writing, with its path */
    cJSON *inner = cJSON_AddObjectToObject(root, "trim");
    cJSON_AddNumberToObject(inner, "residual", NAN);
    assert_int_equal(ft_json_write_file(path, root, &err), FT_ERANGE);
    assert_non_null(strstr(err.message, "trim.residual"));
    assert_false(ft_file_exists(path));
    assert_int_equal(count_matching(SCRATCH, "nan.json"), 0);
    cJSON_Delete(root);
}

static void test_json_syntax_error_line(void **state)
{
    (void)state;
    char path[512];
    scratch_path(path, sizeof path, "broken.json");
    write_text(path, "{\n  \"a\": 1,\n  \"b\": ]\n}\n");
    ft_error err;
    cJSON *root = NULL;
    assert_int_equal(ft_json_read_file(path, &root, &err), FT_EPARSE);
    assert_null(root);
    assert_int_equal(err.line, 3);
    char where[600];
    snprintf(where, sizeof where, "%s:3:", path);
    assert_non_null(strstr(err.message, where));
    assert_non_null(strstr(err.message, "column 8"));

    write_text(path, "{\"a\": 1}\ntrailing");
    assert_int_equal(ft_json_read_file(path, &root, &err), FT_EPARSE);
    assert_int_equal(err.line, 2);

    write_text(path, "{\"a\": [1, 2,\n");
    assert_int_equal(ft_json_read_file(path, &root, &err), FT_EPARSE);
    assert_non_null(strstr(err.message, path));

    write_text(path, "\n");
    assert_int_equal(ft_json_read_file(path, &root, &err), FT_EPARSE);
    assert_non_null(strstr(err.message, "empty"));

    assert_int_equal(ft_json_read_file(SCRATCH "/missing.json", &root, &err), FT_EIO);
    assert_non_null(strstr(err.message, "missing.json"));
}

/* A command's JSON summary and CSV history wait for each other. */
static void test_json_and_csv_into_output_set(void **state)
{
    (void)state;
    char jpath[512], cpath[512];
    scratch_path(jpath, sizeof jpath, "set.json");
    scratch_path(cpath, sizeof cpath, "set.csv");
    ft_error err;
    ft_output_set *set = NULL;
    assert_int_equal(ft_output_set_create(&set, &err), FT_OK);
    cJSON *root = sample_tree();
    assert_int_equal(ft_json_write_into(set, jpath, root, &err), FT_OK);
    cJSON_Delete(root);
    ft_csv_writer *w = NULL;
    const double row[4] = {0.0, 1.0, 2.0, 3.0};
    assert_int_equal(ft_csv_writer_open(cpath, 4, kCols, 0, &w, &err), FT_OK);
    assert_int_equal(ft_csv_writer_row(w, row, &err), FT_OK);
    assert_int_equal(ft_csv_writer_finish_into(&w, set, &err), FT_OK);
    assert_null(w);
    assert_false(ft_file_exists(jpath));
    assert_false(ft_file_exists(cpath));
    assert_int_equal(ft_output_set_count(set), 2);
    assert_int_equal(ft_output_set_commit(&set, &err), FT_OK);
    assert_true(ft_file_exists(jpath));
    ft_csv_table t;
    assert_int_equal(ft_csv_read(cpath, &t, &err), FT_OK);
    assert_int_equal(t.nrows, 1);
    ft_csv_table_free(&t);
}

/* ---- plots -------------------------------------------------------------- */

enum { NPT = 101 };

typedef struct {
    double x[NPT], y1[NPT], y2[NPT], y3[NPT];
    ft_plot_series s[3];
} plot_data;

static void make_plot_data(plot_data *d)
{
    for (int i = 0; i < NPT; i++) {
        d->x[i] = i / (double)(NPT - 1);
        d->y1[i] = sin(kTwoPi * d->x[i]);
        d->y2[i] = 0.5 * cos(kTwoPi * d->x[i]);
        d->y3[i] = d->x[i] * d->x[i];
    }
    d->s[0] = (ft_plot_series){d->x, d->y1, NPT, "lift L_N", FT_MARKER_NONE, FT_LINE_SOLID};
    d->s[1] = (ft_plot_series){d->x, d->y2, NPT, "drag #gw", FT_MARKER_CIRCLE, FT_LINE_DASHED};
    d->s[2] = (ft_plot_series){d->x, d->y3, NPT, NULL, FT_MARKER_SQUARE, FT_LINE_NONE};
}

static void assert_png(const char *path)
{
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    FILE *fp = fopen(path, "rb");
    assert_non_null(fp);
    unsigned char head[8] = {0};
    assert_int_equal(fread(head, 1, 8, fp), 8);
    fclose(fp);
    assert_memory_equal(head, sig, 8);
    assert_true(file_size(path) > 1000);
}

static void test_plot_lines(void **state)
{
    (void)state;
    char path[512];
    scratch_path(path, sizeof path, "lines.png");
    plot_data d;
    make_plot_data(&d);
    ft_plot_spec spec = {.path = path,
                         .title = "Cycle loads",
                         .xlabel = "phase t/T",
                         .ylabel = "force [N]",
                         .series = d.s,
                         .nseries = 3,
                         .legend = true,
                         .ref_line = true,
                         .ref_y = 0.25};
    ft_error err;
    ft_error_clear(&err);
    assert_int_equal(ft_plot_lines(&spec, &err), FT_OK);
    assert_png(path);
    assert_int_equal(count_matching(SCRATCH, ".tmp."), 0);
    /* twice in a row: each call has its own stream, nothing leaks over */
    assert_int_equal(ft_plot_lines(&spec, &err), FT_OK);
    assert_png(path);
}

static void test_plot_panels(void **state)
{
    (void)state;
    char path[512];
    scratch_path(path, sizeof path, "panels.png");
    plot_data d;
    make_plot_data(&d);
    /* the last panel has a single point: a flat range must still plot */
    const ft_plot_series one = {d.x, d.x, 1, "one point", FT_MARKER_DOT, FT_LINE_NONE};
    ft_plot_panel panels[3] = {
        {.ylabel = "F#dx#u [N]", .series = &d.s[0], .nseries = 1, .legend = true},
        {.ylabel = "F#dz#u [N]", .series = &d.s[1], .nseries = 2, .ref_line = true, .ref_y = 0},
        {.ylabel = "constant", .series = &one, .nseries = 1, .legend = true},
    };
    ft_output_set *set = NULL;
    ft_error err;
    assert_int_equal(ft_output_set_create(&set, &err), FT_OK);
    ft_plot_panels_spec spec = {.path = path,
                                .title = "Three panels",
                                .xlabel = "t/T",
                                .panels = panels,
                                .npanels = 3,
                                .width_px = 800,
                                .height_px = 900,
                                .outputs = set};
    assert_int_equal(ft_plot_panels(&spec, &err), FT_OK);
    assert_false(ft_file_exists(path)); /* waits for the set */
    assert_int_equal(ft_output_set_commit(&set, &err), FT_OK);
    assert_png(path);
    assert_int_equal(count_matching(SCRATCH, ".tmp."), 0);
}

static void test_plot_failures(void **state)
{
    (void)state;
    plot_data d;
    make_plot_data(&d);
    ft_error err;
    const char *nodir = SCRATCH "/no_such_dir/p.png";
    ft_plot_spec spec = {.path = nodir, .series = d.s, .nseries = 1};
    assert_int_equal(ft_plot_lines(&spec, &err), FT_EIO);
    assert_non_null(strstr(err.message, nodir));
    assert_false(ft_file_exists(SCRATCH "/no_such_dir"));

    char path[512];
    scratch_path(path, sizeof path, "bad.png");
    spec.path = path;
    d.y1[10] = NAN;
    assert_int_equal(ft_plot_lines(&spec, &err), FT_EINVAL);
    assert_non_null(strstr(err.message, "point 10"));
    spec.nseries = 0;
    assert_int_equal(ft_plot_lines(&spec, &err), FT_EINVAL);
    spec.nseries = 1;
    d.y1[10] = 0.0;
    spec.width_px = 10;
    assert_int_equal(ft_plot_lines(&spec, &err), FT_EINVAL);
    assert_false(ft_file_exists(path));
    assert_int_equal(count_matching(SCRATCH, "bad.png"), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_read_only_regular_files),
        cmocka_unit_test(test_dir_lock),
        cmocka_unit_test(test_atomic_commit),
        cmocka_unit_test(test_atomic_abort),
        cmocka_unit_test(test_atomic_abort_keeps_old_file),
        cmocka_unit_test(test_atomic_same_path_twice),
        cmocka_unit_test(test_atomic_missing_dir),
        cmocka_unit_test(test_output_set_commit_and_abort),
        cmocka_unit_test(test_mkdir_p),
        cmocka_unit_test(test_csv_round_trip),
        cmocka_unit_test(test_csv_writer_rejects_nonfinite),
        cmocka_unit_test(test_csv_writer_bad_names),
        cmocka_unit_test(test_csv_reader_errors),
        cmocka_unit_test(test_csv_reader_accepts),
        cmocka_unit_test(test_json_round_trip),
        cmocka_unit_test(test_json_rejects_nonfinite),
        cmocka_unit_test(test_json_syntax_error_line),
        cmocka_unit_test(test_json_and_csv_into_output_set),
        cmocka_unit_test(test_plot_lines),
        cmocka_unit_test(test_plot_panels),
        cmocka_unit_test(test_plot_failures),
    };
    return cmocka_run_group_tests(tests, setup_scratch, NULL);
}
