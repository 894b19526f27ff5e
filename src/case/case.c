/* Case files (flaptrim/case.h): defaults, INI reading, --set overrides and
 * lookups. What each key means, its default and how its text is parsed
 * live in the key table (case/case_keys.c); errors that say where in
 * case_report.c, the cross-key checks in case_check.c.
 *
 * Loading is three steps, so that a failure leaves the caller's case alone:
 *  1. read: inih parses the file through our line reader; every entry is
 *     collected with its line number; unknown sections and keys, duplicates
 *     and syntax errors are found here, in file order;
 *  2. apply, into a copy of the defaults: all sections except
 *     [kinematics.right] / [kinematics.left] first, then those two, so a
 *     one-wing section overrides [kinematics] wherever it stands in the file;
 *     then the overrides, in the order given;
 *  3. ft_case_check, then copy the result out.
 */
#include "flaptrim/case.h"

#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case/case_keys.h"
#include "case/case_report.h"
#include "io/fsutil.h"

enum {
    LINE_CAP = 8192, /* longest physical line (chord tables can be long) */
    SECTION_CAP = FT_CASE_SECTION_CAP,
    KEY_CAP = FT_CASE_KEY_CAP,
    WHY_CAP = 768
};

/* ---- reading: a line reader in front of inih ------------------------------- *
 * inih reads lines of at most ini_max_line (200) bytes and treats indented
 * lines as continuations of the previous value. Our reader hands it one
 * cleaned physical line at a time: leading whitespace removed (so indented
 * keys are keys), comments removed, syntax checked (with a message naming
 * the line), and lines too long for inih split into continuation chunks
 * that the handler joins again. It also knows the physical line number,
 * which inih's handler interface does not pass. */

typedef struct {
    char section[SECTION_CAP];
    char key[KEY_CAP + 1];
    char *value;
    int line;
    const ft_case_key *k;
    int wings;
} entry;

typedef struct {
    FILE *fp;
    const char *path;
    ft_error *err;
    ft_status failed; /* status of the first error (in err), FT_OK if none */
    int oom;
    /* current physical line */
    int line;
    long long bytes; /* read so far */
    char text[LINE_CAP];
    size_t len, pos; /* delivered up to pos; pos < len: chunks left */
    size_t sep;      /* index of '=' or ':' in a key line           */
    int chunk;       /* index of the chunk just delivered           */
    size_t gap_at, gap_len;   /* whitespace before the chunk just delivered */
    size_t next_gap_at;       /* where the gap before the next chunk starts */
    int section_ok;  /* keys of the current section are collected   */
    char section[SECTION_CAP]; /* name of the current section       */
    /* physical line of every reader call, to map inih's error line */
    int *call_line;
    size_t n_calls, cap_calls;
    entry *entries;
    size_t n_entries, cap_entries;
    int last_valid; /* the last entry may take continuation chunks */
} reader;

static void fail(reader *r, ft_status code, const char *key, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

static void fail(reader *r, ft_status code, const char *key, const char *fmt, ...)
{
    if (r->failed)
        return;
    ft_case_where o = {r->path, r->line, NULL};
    va_list ap;
    va_start(ap, fmt);
    r->failed = ft_case_vreport(r->err, &o, code, key, fmt, ap);
    va_end(ap);
}

/* Read one physical line into r->text (without its end). A line ends at
 * "\n", "\r\n" or a lone "\r" (classic Mac files: read as lines, not as one
 * long line whose first comment would hide every key). Returns 0 at end of
 * file. */
static int read_physical(reader *r, int *too_long)
{
    size_t n = 0;
    int ch, any = 0;
    *too_long = 0;
    while ((ch = fgetc(r->fp)) != EOF) {
        any = 1;
        if (++r->bytes > FT_INPUT_MAX_BYTES) { /* it grew after it was opened */
            fail(r, FT_EIO, NULL, "the case file grew past the %lld MiB flaptrim reads",
                 FT_INPUT_MAX_BYTES >> 20);
            return 0;
        }
        if (ch == '\n')
            break;
        if (ch == '\r') {
            int next = fgetc(r->fp);
            if (next != '\n' && next != EOF)
                ungetc(next, r->fp);
            break;
        }
        if (n + 1 < sizeof r->text)
            r->text[n++] = (char)ch;
        else
            *too_long = 1;
    }
    if (!any)
        return 0;
    r->text[n] = '\0';
    r->len = n;
    r->line++;
    return 1;
}

static int is_space(char c) { return isspace((unsigned char)c) != 0; }

/* Clean r->text in place: UTF-8 BOM on line 1, comments (';' or '#' at the
 * start or after whitespace, to the end of the line) and surrounding
 * whitespace. */
static void clean_line(reader *r)
{
    char *s = r->text;
    size_t n = r->len;
    if (r->line == 1 && n >= 3 && memcmp(s, "\xEF\xBB\xBF", 3) == 0) {
        memmove(s, s + 3, n - 2);
        n -= 3;
    }
    for (size_t i = 0; i < n; i++) {
        if ((s[i] == ';' || s[i] == '#') && (i == 0 || is_space(s[i - 1]))) {
            n = i;
            break;
        }
    }
    while (n > 0 && is_space(s[n - 1]))
        n--;
    size_t start = 0;
    while (start < n && is_space(s[start]))
        start++;
    memmove(s, s + start, n - start);
    n -= start;
    s[n] = '\0';
    r->len = n;
}

/* Check the syntax of a cleaned line and track the section; 0 if the line
 * is to be skipped (error recorded or nothing for inih to see). */
static int check_syntax(reader *r)
{
    char *s = r->text;
    if (r->len == 0)
        return 0;
    if (s[0] == '[') {
        char *close = strchr(s, ']');
        if (!close || close[1] != '\0') {
            fail(r, FT_EPARSE, NULL,
                 close ? "syntax error: unexpected text after ']' in section header '%s'"
                       : "syntax error: section header '%s' lacks the closing ']'",
                 s);
            return 0;
        }
        char name[SECTION_CAP];
        size_t a = 1, b = (size_t)(close - s);
        while (a < b && is_space(s[a]))
            a++;
        while (b > a && is_space(s[b - 1]))
            b--;
        if (b - a >= sizeof name || b == a) {
            fail(r, FT_EPARSE, NULL, "syntax error: bad section header '%s'", s);
            return 0;
        }
        memcpy(name, s + a, b - a);
        name[b - a] = '\0';
        r->section_ok = ft_case_section_known(name);
        snprintf(r->section, sizeof r->section, "%s", name);
        if (!r->section_ok && !r->failed) {
            ft_case_where o = {r->path, r->line, NULL};
            r->failed = ft_case_unknown_section(r->err, &o, name);
        }
        r->len = (size_t)snprintf(s, sizeof r->text, "[%s]", name);
        return 1;
    }
    size_t sep = strcspn(s, "=:");
    if (s[sep] == '\0') {
        fail(r, FT_EPARSE, NULL,
             "syntax error: expected 'key = value', '[section]' or a comment, got '%.80s'", s);
        return 0;
    }
    size_t klen = sep;
    while (klen > 0 && is_space(s[klen - 1]))
        klen--;
    if (klen == 0) {
        fail(r, FT_EPARSE, NULL, "syntax error: missing key name before '%c'", s[sep]);
        return 0;
    }
    if (klen > KEY_CAP) {
        fail(r, FT_EKEY, NULL, "unknown key '%.*s...' (too long)", 24, s);
        return 0;
    }
    if (sep > 150) {
        fail(r, FT_EPARSE, NULL, "syntax error: more than 150 characters before '%c'", s[sep]);
        return 0;
    }
    r->sep = sep;
    return 1;
}

/* Where to end the chunk that starts at `start` with at most `room` bytes
 * (and after `lo`, so that a first chunk keeps its '='): after a comma or
 * at whitespace if possible, else anywhere; never so that the next chunk
 * starts with ';' or '#', which inih would take for a comment. Returns the
 * end; *next is where the next chunk starts. inih strips the whitespace
 * [end, *next) between the two, so the handler puts it back. */
static size_t split_at(const char *s, size_t len, size_t start, size_t lo, size_t room,
                       size_t *next)
{
    size_t hard = 0;
    for (size_t e = start + room; e > lo; e--) {
        if (e >= len)
            continue;
        size_t n = e;
        while (n < len && is_space(s[n]))
            n++;
        if (s[n] == ';' || s[n] == '#')
            continue;
        if (s[e - 1] == ',' || is_space(s[e])) {
            while (e > start + 1 && is_space(s[e - 1]))
                e--;
            *next = n;
            return e;
        }
        if (!hard)
            hard = e;
    }
    if (!hard)
        hard = start + room;
    *next = hard;
    return hard;
}

static int remember_call(reader *r)
{
    if (r->n_calls == r->cap_calls) {
        size_t cap = r->cap_calls ? 2 * r->cap_calls : 256;
        int *p = realloc(r->call_line, cap * sizeof *p);
        if (!p) {
            r->oom = 1;
            return 0;
        }
        r->call_line = p;
        r->cap_calls = cap;
    }
    r->call_line[r->n_calls++] = r->line;
    return 1;
}

/* "section.key" of the (cleaned) start of a line too long to keep: the key
 * before its '=' or ':' in the current section; "" if it has none. */
static void long_line_key(const reader *r, char *buf, size_t cap)
{
    buf[0] = '\0';
    const char *s = r->text;
    size_t sep = strcspn(s, "=:");
    if (s[sep] == '\0' || s[0] == '[')
        return;
    size_t klen = sep;
    while (klen > 0 && is_space(s[klen - 1]))
        klen--;
    if (klen == 0 || klen > KEY_CAP)
        return;
    snprintf(buf, cap, "%s%s%.*s", r->section, r->section[0] ? "." : "", (int)klen, s);
}

/* fgets-style reader for ini_parse_stream. */
static char *read_for_inih(char *str, int num, void *stream)
{
    reader *r = stream;
    if (num < 8) { /* inih's line buffer is 200 bytes unless rebuilt otherwise */
        fail(r, FT_EIO, NULL, "inih line buffer of %d bytes is too small", num);
        return NULL;
    }
    size_t room = (size_t)num - 2; /* text, '\n', '\0' */
    if (r->pos < r->len) {         /* next chunk of a long line: a continuation */
        size_t next = r->len;
        size_t end = r->len - r->pos <= room - 1
                         ? r->len
                         : split_at(r->text, r->len, r->pos, r->pos, room - 1, &next);
        str[0] = ' ';
        memcpy(str + 1, r->text + r->pos, end - r->pos);
        str[1 + end - r->pos] = '\n';
        str[2 + end - r->pos] = '\0';
        r->gap_at = r->next_gap_at;
        r->gap_len = r->pos - r->next_gap_at;
        r->next_gap_at = end;
        r->chunk++;
        r->pos = next;
        return remember_call(r) ? str : NULL;
    }
    int too_long = 0;
    if (!read_physical(r, &too_long))
        return NULL;
    r->chunk = 0;
    clean_line(r);
    int ok = 1;
    if (too_long) {
        char fk[FT_ERROR_KEY_LEN] = "";
        long_line_key(r, fk, sizeof fk);
        fail(r, FT_EPARSE, fk[0] ? fk : NULL, "line is longer than %d characters%s",
             LINE_CAP - 1, fk[0] ? "" : " (no key on it)");
        ok = 0;
    } else {
        ok = check_syntax(r);
    }
    if (!ok) {
        r->len = r->pos = 0;
        r->text[0] = '\0';
        str[0] = '\n';
        str[1] = '\0';
        return remember_call(r) ? str : NULL;
    }
    size_t next = r->len;
    size_t end = r->len <= room ? r->len : split_at(r->text, r->len, 0, r->sep + 1, room, &next);
    memcpy(str, r->text, end);
    str[end] = '\n';
    str[end + 1] = '\0';
    r->next_gap_at = end;
    r->pos = next;
    return remember_call(r) ? str : NULL;
}

static int add_entry(reader *r, const char *section, const char *key, const char *value,
                     const ft_case_key *k)
{
    if (r->n_entries == r->cap_entries) {
        size_t cap = r->cap_entries ? 2 * r->cap_entries : 64;
        entry *p = realloc(r->entries, cap * sizeof *p);
        if (!p)
            return 0;
        r->entries = p;
        r->cap_entries = cap;
    }
    size_t n = strlen(value);
    char *copy = malloc(n + 1);
    if (!copy)
        return 0;
    memcpy(copy, value, n + 1);
    entry *e = &r->entries[r->n_entries++];
    snprintf(e->section, sizeof e->section, "%s", section);
    snprintf(e->key, sizeof e->key, "%s", key);
    e->value = copy;
    e->line = r->line;
    e->k = k;
    e->wings = ft_case_section_wings(section);
    return 1;
}

/* A continuation chunk of the last entry's line (see read_for_inih). */
static int append_chunk(reader *r, const char *value)
{
    entry *e = &r->entries[r->n_entries - 1];
    size_t old = strlen(e->value), add = strlen(value);
    size_t gap = old > 0 ? r->gap_len : 0; /* inih strips a value's leading space */
    char *p = realloc(e->value, old + gap + add + 1);
    if (!p)
        return 0;
    memcpy(p + old, r->text + r->gap_at, gap);
    memcpy(p + old + gap, value, add + 1);
    e->value = p;
    return 1;
}

/* inih handler: collect entries; unknown keys and duplicates are errors. It
 * always returns 1 so that inih goes on; the first error is ours. */
static int on_entry(void *user, const char *section, const char *name, const char *value)
{
    reader *r = user;
    if (r->oom)
        return 1;
    if (r->chunk > 0) {
        if (r->last_valid && !append_chunk(r, value))
            r->oom = 1;
        return 1;
    }
    r->last_valid = 0;
    if (r->failed)
        return 1;
    if (!section[0]) {
        fail(r, FT_EKEY, name, "key '%s' comes before any [section] header", name);
        return 1;
    }
    if (!r->section_ok)
        return 1; /* unknown section: reported at its header */
    const ft_case_key *k = ft_case_key_find(section, name);
    if (!k) {
        ft_case_where o = {r->path, r->line, NULL};
        r->failed = ft_case_unknown_key(r->err, &o, section, name);
        return 1;
    }
    for (size_t i = 0; i < r->n_entries; i++) {
        const entry *e = &r->entries[i];
        if (e->k == k && strcmp(e->section, section) == 0) {
            char fk[FT_ERROR_KEY_LEN];
            ft_case_full_key(fk, sizeof fk, section, name);
            fail(r, FT_EKEY, fk, "duplicate key '%s' in [%s] (first set on line %d)", name,
                 section, e->line);
            return 1;
        }
    }
    if (!add_entry(r, section, name, value ? value : "", k))
        r->oom = 1;
    else
        r->last_valid = 1;
    return 1;
}

static void reader_free(reader *r)
{
    for (size_t i = 0; i < r->n_entries; i++)
        free(r->entries[i].value);
    free(r->entries);
    free(r->call_line);
}

/* Step 1: read and check the structure of `path` into r->entries. */
static ft_status read_file(const char *path, reader *r, ft_error *err)
{
    r->path = path;
    r->err = err;
    ft_status st = ft_open_input(path, "case file", &r->fp, err);
    if (st != FT_OK)
        return st;
    int rc = ini_parse_stream(read_for_inih, r, on_entry, r);
    int read_failed = ferror(r->fp), read_errno = errno;
    fclose(r->fp);
    r->fp = NULL;
    if (r->oom || rc == -2)
        return ft_error_set_at(err, FT_ENOMEM, path, 0, NULL, "out of memory reading the file");
    if (read_failed)
        return ft_error_set_at(err, FT_EIO, path, 0, NULL, "read error: %s",
                               strerror(read_errno));
    if (r->failed)
        return r->failed;
    if (rc != 0) { /* inih found what our line checks did not */
        int line = (rc > 0 && (size_t)rc <= r->n_calls) ? r->call_line[rc - 1] : 0;
        return ft_error_set_at(err, FT_EPARSE, path, line, NULL, "syntax error");
    }
    return FT_OK;
}

/* Step 2: apply the collected entries, shared sections first. */
static ft_status apply_entries(const reader *r, ft_case *c, ft_error *err)
{
    for (int pass = 0; pass < 2; pass++) {
        for (size_t i = 0; i < r->n_entries; i++) {
            const entry *e = &r->entries[i];
            int one_wing = e->wings == FT_WINGS_RIGHT || e->wings == FT_WINGS_LEFT;
            if (one_wing != pass)
                continue;
            char why[WHY_CAP];
            ft_status st = ft_case_key_apply(e->k, e->value, e->wings, c, why, sizeof why);
            if (st == FT_OK)
                ft_case_note_origin(c, e->k, e->wings, e->line);
            if (st != FT_OK) {
                char fk[FT_ERROR_KEY_LEN];
                ft_case_full_key(fk, sizeof fk, e->section, e->key);
                ft_case_where o = {r->path, e->line, NULL};
                return ft_case_report(err, &o, st, fk, "%s", why);
            }
        }
    }
    return FT_OK;
}

/* cfd.leak (default 0.01) sets C_eta unless C_eta is given: a case that
 * gives cfd.c_eta and leaves cfd.leak at its default runs the C_eta it
 * gave. Giving both with leak > 0 is refused by ft_case_check. */
static void given_c_eta_turns_off_leak(ft_case *c)
{
    if (ft_case_key_origin(c, "cfd.c_eta") != 0 && ft_case_key_origin(c, "cfd.leak") == 0)
        c->cfd.leak = 0.0;
}

/* "section.key=value" into `c` (unchecked across keys), from --set or, when
 * `file` is given, from that file at `where`. */
static ft_status apply_assignment_from(ft_case *c, const char *assignment, const char *file,
                                       const char *where, ft_error *err)
{
    ft_case_where o = {"--set", 0, assignment ? assignment : "(null)"};
    const char *eq = assignment ? strchr(assignment, '=') : NULL;
    char section[SECTION_CAP], key[KEY_CAP + 1];
    if (!eq || !ft_case_split_name(assignment, (size_t)(eq - assignment), section,
                                   sizeof section, key, sizeof key))
        return ft_case_report(err, &o, FT_EPARSE, NULL,
                              "expected section.key=value, e.g. --set wing.length=3mm or "
                              "--set kinematics.left.phi_max=50deg");
    char fk[FT_ERROR_KEY_LEN];
    ft_case_full_key(fk, sizeof fk, section, key);
    if (!ft_case_section_known(section)) {
        ft_status st = ft_case_unknown_section(err, &o, section);
        if (err)
            snprintf(err->key, sizeof err->key, "%s", fk);
        return st;
    }
    const ft_case_key *k = ft_case_key_find(section, key);
    if (!k)
        return ft_case_unknown_key(err, &o, section, key);
    char why[WHY_CAP];
    int wings = ft_case_section_wings(section);
    ft_status st = ft_case_key_apply(k, eq + 1, wings, c, why, sizeof why);
    if (st != FT_OK && file)
        return ft_error_set_at(err, st, file, 0, where, "%s (%s)", why, fk);
    if (st != FT_OK)
        return ft_case_report(err, &o, st, fk, "%s", why);
    ft_case_note_origin(c, k, wings, file ? FT_FROM_OTHER : FT_FROM_SET);
    given_c_eta_turns_off_leak(c);
    return FT_OK;
}

static ft_status apply_assignment(ft_case *c, const char *assignment, ft_error *err)
{
    return apply_assignment_from(c, assignment, NULL, NULL, err);
}

ft_status ft_case_set_from(ft_case *c, const char *assignment, const char *file,
                           const char *where, ft_error *err)
{
    if (!c || !assignment || !file || !where)
        return ft_error_set(err, FT_EINVAL, "ft_case_set_from: NULL argument");
    ft_case *tmp = malloc(sizeof *tmp);
    if (!tmp)
        return ft_error_set(err, FT_ENOMEM, "out of memory");
    *tmp = *c;
    ft_status st = apply_assignment_from(tmp, assignment, file, where, err);
    if (st == FT_OK) {
        snprintf(tmp->origin.other, sizeof tmp->origin.other, "%s", file);
        *c = *tmp;
    }
    free(tmp);
    return st;
}

ft_status ft_case_load(const char *path, const char *const *overrides, int n_overrides,
                       ft_case *out, ft_error *err)
{
    if (!path || !out || n_overrides < 0 || (n_overrides > 0 && !overrides))
        return ft_error_set(err, FT_EINVAL, "ft_case_load: bad argument");
    ft_error_clear(err);
    ft_case *tmp = malloc(sizeof *tmp);
    reader *r = calloc(1, sizeof *r);
    ft_status st = FT_ENOMEM;
    if (!tmp || !r) {
        ft_error_set(err, FT_ENOMEM, "out of memory loading '%s'", path);
        goto cleanup;
    }
    st = read_file(path, r, err);
    if (st != FT_OK)
        goto cleanup;
    ft_case_default(tmp);
    snprintf(tmp->source, sizeof tmp->source, "%s", path);
    st = apply_entries(r, tmp, err);
    if (st == FT_OK)
        given_c_eta_turns_off_leak(tmp);
    for (int i = 0; st == FT_OK && i < n_overrides; i++)
        st = apply_assignment(tmp, overrides[i], err);
    if (st == FT_OK)
        st = ft_case_check(tmp, err);
    if (st == FT_OK)
        *out = *tmp;
cleanup:
    if (r)
        reader_free(r);
    free(r);
    free(tmp);
    return st;
}

ft_status ft_case_set(ft_case *c, const char *assignment, ft_error *err)
{
    if (!c || !assignment)
        return ft_error_set(err, FT_EINVAL, "ft_case_set: NULL argument");
    ft_case *tmp = malloc(sizeof *tmp);
    if (!tmp)
        return ft_error_set(err, FT_ENOMEM, "out of memory");
    *tmp = *c;
    ft_status st = apply_assignment(tmp, assignment, err);
    if (st == FT_OK)
        st = ft_case_check(tmp, err);
    if (st == FT_OK)
        *c = *tmp;
    free(tmp);
    return st;
}

ft_status ft_case_get_number(const ft_case *c, const char *section_key, double *value,
                             ft_error *err)
{
    if (!c || !section_key || !value)
        return ft_error_set(err, FT_EINVAL, "ft_case_get_number: NULL argument");
    char section[SECTION_CAP], key[KEY_CAP + 1];
    ft_case_where o = {NULL, 0, NULL};
    if (!ft_case_split_name(section_key, strlen(section_key), section, sizeof section, key,
                            sizeof key))
        return ft_case_report(err, &o, FT_EKEY, section_key,
                              "expected section.key, e.g. wing.length");
    if (!ft_case_section_known(section))
        return ft_case_unknown_section(err, &o, section);
    const ft_case_key *k = ft_case_key_find(section, key);
    if (!k)
        return ft_case_unknown_key(err, &o, section, key);
    ft_wing_side side = ft_case_section_wings(section) == FT_WINGS_LEFT ? FT_WING_LEFT
                                                                        : FT_WING_RIGHT;
    if (ft_case_key_number(k, c, side, value) != FT_OK)
        return ft_case_report(err, &o, FT_EINVAL, section_key, "not a numeric key");
    return FT_OK;
}
