/* Status codes and error objects (flaptrim/status.h): message formats,
 * NULL handling, truncation, prefixing and the name/description tables. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <string.h>

#include "flaptrim/status.h"

/* An error object followed by a guard zone: writes past the end of
 * `message` (the last member) land in `guard` and are detected. */
typedef struct {
    ft_error e;
    unsigned char guard[256];
} guarded_error;

enum { GUARD_BYTE = 0xA5, FILL_BYTE = 0x7F };

static void guarded_init(guarded_error *g)
{
    /* Non-zero fill: a missing terminator is then visible to strnlen. */
    memset(&g->e, FILL_BYTE, sizeof g->e);
    memset(g->guard, GUARD_BYTE, sizeof g->guard);
}

static void assert_guard_intact(const guarded_error *g)
{
    for (size_t i = 0; i < sizeof g->guard; i++)
        if (g->guard[i] != GUARD_BYTE)
            fail_msg("write past the end of ft_error (guard byte %zu changed)", i);
}

/* The string in buf[cap] is NUL-terminated inside the buffer. */
static void assert_terminated(const char *buf, size_t cap)
{
    if (strnlen(buf, cap) >= cap)
        fail_msg("string not NUL-terminated within its %zu-byte buffer", cap);
}

static void assert_str(const char *got, const char *want)
{
    if (strcmp(got, want) != 0)
        fail_msg("got \"%s\", want \"%s\"", got, want);
}

/* A string of n copies of c. */
static char *repeat(char c, size_t n)
{
    char *s = test_malloc(n + 1);
    memset(s, c, n);
    s[n] = '\0';
    return s;
}

/* ------------------------------------------------------------ ft_error_set */

static void test_set_formats_and_clears_location(void **state)
{
    guarded_error g;
    guarded_init(&g);
    ft_status st = ft_error_set(&g.e, FT_ERANGE, "value %d out of [%g, %s]", 7, 0.5, "max");
    assert_int_equal(st, FT_ERANGE);
    assert_int_equal(g.e.code, FT_ERANGE);
    assert_str(g.e.message, "value 7 out of [0.5, max]");
    /* ft_error_set records no location: file and key empty, line 0. */
    assert_str(g.e.file, "");
    assert_str(g.e.key, "");
    assert_int_equal(g.e.line, 0);
    assert_guard_intact(&g);

    /* A location left by an earlier ft_error_set_at must not survive. */
    ft_error_set_at(&g.e, FT_EKEY, "case.ini", 3, "wing.kind", "unknown");
    ft_error_set(&g.e, FT_EINVAL, "plain");
    assert_int_equal(g.e.code, FT_EINVAL);
    assert_str(g.e.message, "plain");
    assert_str(g.e.file, "");
    assert_str(g.e.key, "");
    assert_int_equal(g.e.line, 0);
}

static void test_set_null_error_accepted(void **state)
{
    /* NULL err: the message is dropped and the code still returned. */
    assert_int_equal(ft_error_set(NULL, FT_EIO, "x %d", 1), FT_EIO);
    assert_int_equal(ft_error_set(NULL, FT_OK, "nothing"), FT_OK);
    assert_int_equal(ft_error_set_at(NULL, FT_EPARSE, "f.ini", 2, "k", "bad"), FT_EPARSE);
    ft_error_prefix(NULL, "context: ");
    ft_error_clear(NULL);
}

static void test_set_truncates_long_message(void **state)
{
    guarded_error g;
    guarded_init(&g);
    char *big = repeat('m', 5 * FT_ERROR_MSG_LEN);
    assert_int_equal(ft_error_set(&g.e, FT_EPARSE, "<%s>", big), FT_EPARSE);
    assert_terminated(g.e.message, FT_ERROR_MSG_LEN);
    /* Truncated to exactly the capacity minus the terminator, keeping the start. */
    assert_int_equal(strlen(g.e.message), FT_ERROR_MSG_LEN - 1);
    assert_int_equal(g.e.message[0], '<');
    assert_int_equal(g.e.message[FT_ERROR_MSG_LEN - 2], 'm');
    assert_guard_intact(&g);
    test_free(big);
}

/* --------------------------------------------------------- ft_error_set_at */

static void test_set_at_formats(void **state)
{
    ft_error e;
    /* file, line and key: "FILE:LINE: KEY: msg" */
    assert_int_equal(ft_error_set_at(&e, FT_EUNIT, "case.ini", 12, "wing.length",
                                     "needs a unit (%s)", "mm"),
                     FT_EUNIT);
    assert_int_equal(e.code, FT_EUNIT);
    assert_str(e.message, "case.ini:12: wing.length: needs a unit (mm)");
    assert_str(e.file, "case.ini");
    assert_str(e.key, "wing.length");
    assert_int_equal(e.line, 12);

    /* file and line, no key */
    ft_error_set_at(&e, FT_EPARSE, "a/b.ini", 7, NULL, "bad line");
    assert_str(e.message, "a/b.ini:7: bad line");
    assert_str(e.key, "");
    ft_error_set_at(&e, FT_EPARSE, "a/b.ini", 7, "", "bad line");
    assert_str(e.message, "a/b.ini:7: bad line");

    /* file, line unknown (0): no line number */
    ft_error_set_at(&e, FT_EIO, "out.csv", 0, NULL, "cannot write");
    assert_str(e.message, "out.csv: cannot write");
    assert_int_equal(e.line, 0);

    /* file and key, line unknown */
    ft_error_set_at(&e, FT_EKEY, "case.ini", 0, "flight.speed", "missing");
    assert_str(e.message, "case.ini: flight.speed: missing");

    /* key only */
    ft_error_set_at(&e, FT_ERANGE, NULL, 0, "trim.tol", "must be > 0");
    assert_str(e.message, "trim.tol: must be > 0");
    assert_str(e.file, "");
    assert_str(e.key, "trim.tol");

    /* nothing known: the bare message */
    ft_error_set_at(&e, FT_ERANGE, NULL, 0, NULL, "just %s", "this");
    assert_str(e.message, "just this");
    assert_str(e.file, "");
    assert_str(e.key, "");
    ft_error_set_at(&e, FT_ERANGE, "", 5, "", "empty strings");
    assert_str(e.message, "empty strings");
}

static void test_set_at_truncation(void **state)
{
    guarded_error g;

    /* Very long body. */
    guarded_init(&g);
    char *big = repeat('b', 4 * FT_ERROR_MSG_LEN);
    ft_error_set_at(&g.e, FT_EPARSE, "f.ini", 99, "k", "%s", big);
    assert_terminated(g.e.message, FT_ERROR_MSG_LEN);
    assert_int_equal(strlen(g.e.message), FT_ERROR_MSG_LEN - 1);
    assert_true(strncmp(g.e.message, "f.ini:99: k: bbbb", 17) == 0);
    assert_str(g.e.file, "f.ini");
    assert_str(g.e.key, "k");
    assert_int_equal(g.e.line, 99);
    assert_guard_intact(&g);

    /* Very long file name and key: the fields truncate within their
     * buffers, neighbouring members are not overwritten, the message stays
     * terminated and starts with the (truncated) file name. */
    guarded_init(&g);
    char *longfile = repeat('F', 3 * FT_ERROR_WHERE_LEN);
    char *longkey = repeat('K', 3 * FT_ERROR_KEY_LEN);
    ft_error_set_at(&g.e, FT_EKEY, longfile, 123456, longkey, "%s", big);
    assert_int_equal(g.e.code, FT_EKEY);
    assert_terminated(g.e.file, FT_ERROR_WHERE_LEN);
    assert_terminated(g.e.key, FT_ERROR_KEY_LEN);
    assert_terminated(g.e.message, FT_ERROR_MSG_LEN);
    assert_int_equal(strlen(g.e.file), FT_ERROR_WHERE_LEN - 1);
    assert_int_equal(strlen(g.e.key), FT_ERROR_KEY_LEN - 1);
    assert_int_equal(g.e.line, 123456);
    assert_true(strlen(g.e.message) <= FT_ERROR_MSG_LEN - 1);
    assert_true(strncmp(g.e.message, longfile, 100) == 0);
    assert_guard_intact(&g);

    test_free(big);
    test_free(longfile);
    test_free(longkey);
}

/* ------------------------------------------------------------ ft_error_prefix */

static void test_prefix(void **state)
{
    ft_error e;
    ft_error_set_at(&e, FT_ENOCONV, "case.ini", 4, "trim", "no convergence");
    ft_error_prefix(&e, "while trimming case %d: ", 3);
    assert_str(e.message, "while trimming case 3: case.ini:4: trim: no convergence");
    /* the prefix changes only the message */
    assert_int_equal(e.code, FT_ENOCONV);
    assert_str(e.file, "case.ini");
    assert_str(e.key, "trim");
    assert_int_equal(e.line, 4);

    /* prefixes nest, the outermost first */
    ft_error_prefix(&e, "sweep: ");
    assert_str(e.message, "sweep: while trimming case 3: case.ini:4: trim: no convergence");

    /* the prefix may be formed from the message itself */
    ft_error_set(&e, FT_EIO, "ab");
    ft_error_prefix(&e, "%s", e.message);
    assert_str(e.message, "abab");

    /* an empty message just becomes the prefix */
    ft_error_clear(&e);
    ft_error_prefix(&e, "ctx");
    assert_str(e.message, "ctx");
}

static void test_prefix_truncation(void **state)
{
    guarded_error g;
    char *big = repeat('o', 2 * FT_ERROR_MSG_LEN);
    char *bigp = repeat('p', 2 * FT_ERROR_MSG_LEN);

    /* full-length message + short prefix: the prefix is kept, the old tail dropped */
    guarded_init(&g);
    ft_error_set(&g.e, FT_EIO, "%s", big);
    ft_error_prefix(&g.e, "ctx: ");
    assert_terminated(g.e.message, FT_ERROR_MSG_LEN);
    assert_int_equal(strlen(g.e.message), FT_ERROR_MSG_LEN - 1);
    assert_true(strncmp(g.e.message, "ctx: oooo", 9) == 0);
    assert_guard_intact(&g);

    /* prefix longer than the buffer */
    guarded_init(&g);
    ft_error_set(&g.e, FT_EIO, "old");
    ft_error_prefix(&g.e, "%s", bigp);
    assert_terminated(g.e.message, FT_ERROR_MSG_LEN);
    assert_int_equal(strlen(g.e.message), FT_ERROR_MSG_LEN - 1);
    assert_int_equal(g.e.message[0], 'p');
    assert_int_equal(g.e.message[FT_ERROR_MSG_LEN - 2], 'p');
    assert_int_equal(g.e.code, FT_EIO);
    assert_guard_intact(&g);

    test_free(big);
    test_free(bigp);
}

static void test_clear(void **state)
{
    guarded_error g;
    guarded_init(&g);
    ft_error_set_at(&g.e, FT_EKEY, "x.ini", 2, "k", "m");
    ft_error_clear(&g.e);
    assert_int_equal(g.e.code, FT_OK);
    assert_str(g.e.message, "");
    assert_str(g.e.file, "");
    assert_str(g.e.key, "");
    assert_int_equal(g.e.line, 0);
    assert_guard_intact(&g);
}

/* ------------------------------------------------------- names, descriptions */

/* Written out independently of FT_STATUS_LIST. */
static const struct {
    int value;
    const char *name, *text;
} expected_codes[] = {
    {0, "FT_OK", "success"},
    {1, "FT_EINVAL", "invalid argument"},
    {2, "FT_ENOMEM", "out of memory"},
    {3, "FT_EIO", "input/output error"},
    {4, "FT_EPARSE", "malformed input"},
    {5, "FT_EUNIT", "missing or wrong unit"},
    {6, "FT_ERANGE", "value out of range"},
    {7, "FT_EKEY", "unknown or missing key"},
    {8, "FT_EMAXITER", "iteration limit reached without convergence"},
    {9, "FT_ENOCONV", "did not converge"},
    {10, "FT_EBOUND", "solution ended on a bound"},
    {11, "FT_ESING", "singular matrix"},
    {12, "FT_EDIVERGE", "diverged"},
    {13, "FT_EMODEL", "aerodynamic model failed"},
    {14, "FT_EINTERRUPT", "interrupted"},
};
enum { N_EXPECTED = (int)(sizeof expected_codes / sizeof *expected_codes) };

static void test_status_names(void **state)
{
    /* the table above covers every code of the X-macro, in order */
    int n = 0;
#define COUNT_CODE(code_, value_, text_)                    \
    assert_int_equal((int)(code_), expected_codes[n].value); \
    n++;
    FT_STATUS_LIST(COUNT_CODE)
#undef COUNT_CODE
    assert_int_equal(n, N_EXPECTED);

    for (int i = 0; i < N_EXPECTED; i++) {
        ft_status s = (ft_status)expected_codes[i].value;
        const char *name = ft_status_name(s), *text = ft_status_describe(s);
        assert_non_null(name);
        assert_non_null(text);
        assert_str(name, expected_codes[i].name);
        assert_str(text, expected_codes[i].text);
    }
}

static void test_status_invalid(void **state)
{
    const int bad[] = {N_EXPECTED, 15, 99, 1000, 0x7fffffff};
    for (size_t b = 0; b < sizeof bad / sizeof *bad; b++) {
        ft_status s = (ft_status)bad[b];
        const char *name = ft_status_name(s), *text = ft_status_describe(s);
        assert_non_null(name);
        assert_non_null(text);
        assert_true(name[0] != '\0');
        assert_true(text[0] != '\0');
        /* not mistaken for a valid code */
        for (int i = 0; i < N_EXPECTED; i++) {
            assert_true(strcmp(name, expected_codes[i].name) != 0);
            assert_true(strcmp(text, expected_codes[i].text) != 0);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_set_formats_and_clears_location),
        cmocka_unit_test(test_set_null_error_accepted),
        cmocka_unit_test(test_set_truncates_long_message),
        cmocka_unit_test(test_set_at_formats),
        cmocka_unit_test(test_set_at_truncation),
        cmocka_unit_test(test_prefix),
        cmocka_unit_test(test_prefix_truncation),
        cmocka_unit_test(test_clear),
        cmocka_unit_test(test_status_names),
        cmocka_unit_test(test_status_invalid),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
