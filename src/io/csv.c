/* Numeric CSV writer and strict reader (flaptrim/csv.h). */
#define _POSIX_C_SOURCE 200809L

#include "flaptrim/csv.h"
#include "io/fsutil.h"

#include <limits.h>
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static void free_names(char **names, size_t n)
{
    if (!names)
        return;
    for (size_t i = 0; i < n; i++)
        free(names[i]);
    free(names);
}

/* ---- cells -------------------------------------------------------------- */

typedef enum { CELL_OK, CELL_EMPTY, CELL_NOT_NUMBER, CELL_NONFINITE } cell_kind;

/* Strict decimal number: strtod alone would also take hex floats, and
 * "nan"/"inf" would pass as numbers. `s` is already trimmed. */
static cell_kind parse_cell(const char *s, double *v)
{
    if (!*s)
        return CELL_EMPTY;
    if (strpbrk(s, "xX"))
        return CELL_NOT_NUMBER;
    char *end = NULL;
    double d = strtod(s, &end);
    if (end == s || *end)
        return CELL_NOT_NUMBER;
    if (!isfinite(d)) /* nan, inf, or an overflow such as 1e999 */
        return CELL_NONFINITE;
    *v = d;
    return CELL_OK;
}

static bool looks_numeric(const char *s)
{
    double v;
    cell_kind k = parse_cell(s, &v);
    return k == CELL_OK || k == CELL_NONFINITE;
}

/* ---- writer ------------------------------------------------------------- */

struct ft_csv_writer {
    ft_atomic_file *file;
    size_t ncols;
    char **names; /* kept to name the column in row errors */
    unsigned flags;
    size_t rows;
};

static ft_status check_name(const char *path, const char *const *names, size_t i,
                            ft_error *err)
{
    const char *name = names[i];
    if (!name || !name[0])
        return ft_error_set_at(err, FT_EINVAL, path, 0, NULL, "column %zu has an empty name",
                               i + 1);
    if (strpbrk(name, ",\"\r\n"))
        return ft_error_set_at(err, FT_EINVAL, path, 0, name,
                               "column names cannot contain ',', '\"' or line breaks");
    size_t len = strlen(name);
    if (strchr(" \t", name[0]) || strchr(" \t", name[len - 1]))
        return ft_error_set_at(err, FT_EINVAL, path, 0, name,
                               "column names cannot start or end with blanks (the reader "
                               "trims them)");
    if (looks_numeric(name))
        return ft_error_set_at(err, FT_EINVAL, path, 0, name,
                               "a column name that is a number would read back as a "
                               "missing header");
    for (size_t j = 0; j < i; j++)
        if (strcmp(names[j], name) == 0)
            return ft_error_set_at(err, FT_EINVAL, path, 0, name,
                                   "columns %zu and %zu have the same name", j + 1, i + 1);
    return FT_OK;
}

static ft_status copy_names(const char *path, size_t ncols, const char *const *names,
                            char ***out, ft_error *err)
{
    for (size_t i = 0; i < ncols; i++) {
        ft_status st = check_name(path, names, i, err);
        if (st != FT_OK)
            return st;
    }
    char **copy = calloc(ncols, sizeof *copy);
    for (size_t i = 0; copy && i < ncols; i++) {
        copy[i] = ft_strdup(names[i]);
        if (!copy[i]) {
            free_names(copy, i);
            copy = NULL;
        }
    }
    if (!copy)
        return ft_error_set_at(err, FT_ENOMEM, path, 0, NULL, "out of memory");
    *out = copy;
    return FT_OK;
}

static ft_status write_header(ft_csv_writer *w, ft_error *err)
{
    ft_status st = FT_OK;
    for (size_t i = 0; i < w->ncols && st == FT_OK; i++)
        st = ft_atomic_printf(w->file, err, "%s%s", i ? "," : "", w->names[i]);
    if (st == FT_OK)
        st = ft_atomic_printf(w->file, err, "\n");
    return st;
}

ft_status ft_csv_writer_open(const char *path, size_t ncols, const char *const *names,
                             unsigned flags, ft_csv_writer **out, ft_error *err)
{
    if (!out)
        return ft_error_set(err, FT_EINVAL, "ft_csv_writer_open: NULL output handle");
    *out = NULL;
    if (!path || !names || ncols == 0)
        return ft_error_set(err, FT_EINVAL, "ft_csv_writer_open: need a path and >= 1 column");
    ft_csv_writer *w = calloc(1, sizeof *w);
    if (!w)
        return ft_error_set_at(err, FT_ENOMEM, path, 0, NULL, "out of memory");
    w->ncols = ncols;
    w->flags = flags;
    ft_status st = copy_names(path, ncols, names, &w->names, err);
    if (st == FT_OK)
        st = ft_atomic_open(path, &w->file, err);
    if (st == FT_OK)
        st = write_header(w, err);
    if (st != FT_OK) {
        ft_csv_writer_abort(&w);
        return st;
    }
    *out = w;
    return FT_OK;
}

/* Validate the whole row before writing any of it, so a rejected row leaves
 * the file as it was. */
static ft_status check_row(const ft_csv_writer *w, const double *values, ft_error *err)
{
    if (w->flags & FT_CSV_ALLOW_NONFINITE)
        return FT_OK;
    for (size_t c = 0; c < w->ncols; c++) {
        if (isfinite(values[c]))
            continue;
        /* Line of this row in the file: header is line 1. */
        int line = w->rows + 2 > INT_MAX ? INT_MAX : (int)(w->rows + 2);
        return ft_error_set_at(err, FT_ERANGE, ft_atomic_path(w->file), line, w->names[c],
                               "column %zu: refusing to write non-finite value %s", c + 1,
                               isnan(values[c]) ? "NaN" : "infinity");
    }
    return FT_OK;
}

/* printf's NaN spelling varies ("-nan"); write one spelling. */
static const char *nonfinite_text(double v)
{
    if (isnan(v))
        return "nan";
    return v > 0 ? "inf" : "-inf";
}

ft_status ft_csv_writer_row(ft_csv_writer *w, const double *values, ft_error *err)
{
    if (!w || !values)
        return ft_error_set(err, FT_EINVAL, "ft_csv_writer_row: NULL argument");
    ft_status st = check_row(w, values, err);
    for (size_t c = 0; c < w->ncols && st == FT_OK; c++) {
        const char *sep = c ? "," : "";
        if (isfinite(values[c]))
            st = ft_atomic_printf(w->file, err, "%s%.10g", sep, values[c]);
        else
            st = ft_atomic_printf(w->file, err, "%s%s", sep, nonfinite_text(values[c]));
    }
    if (st == FT_OK)
        st = ft_atomic_printf(w->file, err, "\n");
    if (st == FT_OK)
        w->rows++;
    return st;
}

size_t ft_csv_writer_rows(const ft_csv_writer *w)
{
    return w ? w->rows : 0;
}

static void writer_free(ft_csv_writer **wp)
{
    ft_csv_writer *w = *wp;
    free_names(w->names, w->ncols);
    free(w);
    *wp = NULL;
}

ft_status ft_csv_writer_commit(ft_csv_writer **wp, ft_error *err)
{
    if (!wp || !*wp)
        return ft_error_set(err, FT_EINVAL, "ft_csv_writer_commit: NULL writer");
    ft_status st = ft_atomic_commit(&(*wp)->file, err);
    writer_free(wp);
    return st;
}

ft_status ft_csv_writer_finish_into(ft_csv_writer **wp, ft_output_set *set, ft_error *err)
{
    if (!wp || !*wp)
        return ft_error_set(err, FT_EINVAL, "ft_csv_writer_finish_into: NULL writer");
    ft_status st = set ? ft_output_set_adopt(set, &(*wp)->file, err)
                       : ft_atomic_commit(&(*wp)->file, err);
    writer_free(wp);
    return st;
}

void ft_csv_writer_abort(ft_csv_writer **wp)
{
    if (!wp || !*wp)
        return;
    ft_atomic_abort(&(*wp)->file);
    writer_free(wp);
}

/* ---- reader ------------------------------------------------------------- */

/* Where we are in the file, for messages. */
typedef struct {
    const char *path;
    int line;
} csv_pos;

/* Cut the next line out of the buffer in place (NUL-terminated, without
 * "\n" or "\r\n"). Returns NULL at the end. */
static char *next_line(char **cursor, char *end)
{
    char *s = *cursor;
    if (s >= end)
        return NULL;
    char *nl = memchr(s, '\n', (size_t)(end - s));
    char *stop = nl ? nl : end;
    *cursor = nl ? nl + 1 : end;
    if (stop > s && stop[-1] == '\r')
        stop--;
    *stop = '\0';
    return s;
}

static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t')
        s++;
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t'))
        s[--n] = '\0';
    return s;
}

static bool is_blank(const char *s)
{
    return s[strspn(s, " \t")] == '\0';
}

static size_t count_cells(const char *line)
{
    size_t n = 1;
    for (; *line; line++)
        n += *line == ',';
    return n;
}

/* Next comma-separated cell of `*line` (trimmed, NUL-terminated in place). */
static char *next_cell(char **line)
{
    char *s = *line;
    char *comma = strchr(s, ',');
    if (comma) {
        *comma = '\0';
        *line = comma + 1;
    } else {
        *line = s + strlen(s);
    }
    return trim(s);
}

/* Header names may come quoted from other tools: "t_s" is t_s. */
static char *unquote(char *s)
{
    size_t n = strlen(s);
    if (n >= 2 && s[0] == '"' && s[n - 1] == '"') {
        s[n - 1] = '\0';
        return s + 1;
    }
    return s;
}

static ft_status check_header_cell(const csv_pos *pos, char **names, size_t i,
                                   const char *name, ft_error *err)
{
    if (!name[0])
        return ft_error_set_at(err, FT_EPARSE, pos->path, pos->line, NULL,
                               "header: column %zu has an empty name", i + 1);
    if (looks_numeric(name))
        return ft_error_set_at(err, FT_EPARSE, pos->path, pos->line, NULL,
                               "missing header row: column %zu of the first line is the "
                               "number '%.40s', expected a column name",
                               i + 1, name);
    for (size_t j = 0; j < i; j++)
        if (strcmp(names[j], name) == 0)
            return ft_error_set_at(err, FT_EPARSE, pos->path, pos->line, name,
                                   "header: columns %zu and %zu have the same name", j + 1,
                                   i + 1);
    return FT_OK;
}

static ft_status parse_header(const csv_pos *pos, char *line, ft_csv_table *t, ft_error *err)
{
    size_t n = count_cells(line);
    t->names = calloc(n, sizeof *t->names);
    if (!t->names)
        return ft_error_set_at(err, FT_ENOMEM, pos->path, 0, NULL, "out of memory");
    for (size_t i = 0; i < n; i++) {
        char *name = unquote(next_cell(&line));
        ft_status st = check_header_cell(pos, t->names, i, name, err);
        if (st != FT_OK)
            return st;
        t->names[i] = ft_strdup(name);
        if (!t->names[i])
            return ft_error_set_at(err, FT_ENOMEM, pos->path, 0, NULL, "out of memory");
        t->ncols = i + 1; /* names[0..ncols) are the ones to free */
    }
    return FT_OK;
}

/* Room for one more row in t->values. */
static ft_status reserve_row(const csv_pos *pos, ft_csv_table *t, size_t *cap_rows,
                             ft_error *err)
{
    if (t->nrows < *cap_rows)
        return FT_OK;
    size_t cap = *cap_rows ? *cap_rows * 2 : 64;
    if (cap > SIZE_MAX / sizeof(double) / t->ncols)
        return ft_error_set_at(err, FT_ENOMEM, pos->path, pos->line, NULL, "table too large");
    double *bigger = realloc(t->values, cap * t->ncols * sizeof *bigger);
    if (!bigger)
        return ft_error_set_at(err, FT_ENOMEM, pos->path, pos->line, NULL, "out of memory");
    t->values = bigger;
    *cap_rows = cap;
    return FT_OK;
}

static ft_status cell_error(const csv_pos *pos, const ft_csv_table *t, size_t c,
                            cell_kind kind, const char *text, ft_error *err)
{
    const char *name = t->names[c];
    switch (kind) {
    case CELL_EMPTY:
        return ft_error_set_at(err, FT_EPARSE, pos->path, pos->line, name,
                               "column %zu: empty cell", c + 1);
    case CELL_NONFINITE:
        return ft_error_set_at(err, FT_EPARSE, pos->path, pos->line, name,
                               "column %zu: non-finite value '%.40s' (NaN, infinity and "
                               "overflowing numbers are not accepted)",
                               c + 1, text);
    default:
        return ft_error_set_at(err, FT_EPARSE, pos->path, pos->line, name,
                               "column %zu: not a number: '%.40s'", c + 1, text);
    }
}

static ft_status parse_row(const csv_pos *pos, char *line, ft_csv_table *t, ft_error *err)
{
    size_t n = count_cells(line);
    if (n != t->ncols)
        return ft_error_set_at(err, FT_EPARSE, pos->path, pos->line, NULL,
                               "expected %zu cells (as in the header), found %zu", t->ncols, n);
    double *row = t->values + t->nrows * t->ncols;
    for (size_t c = 0; c < n; c++) {
        char *text = next_cell(&line);
        cell_kind kind = parse_cell(text, &row[c]);
        if (kind != CELL_OK)
            return cell_error(pos, t, c, kind, text, err);
    }
    t->nrows++;
    return FT_OK;
}

static ft_status parse_body(csv_pos *pos, char **cursor, char *end, ft_csv_table *t,
                            ft_error *err)
{
    size_t cap_rows = 0;
    int blank_line = 0; /* first blank line seen, 0 if none */
    char *line;
    while ((line = next_line(cursor, end)) != NULL) {
        pos->line++;
        if (is_blank(line)) {
            if (!blank_line)
                blank_line = pos->line;
            continue;
        }
        if (blank_line) {
            pos->line = blank_line;
            return ft_error_set_at(err, FT_EPARSE, pos->path, pos->line, NULL,
                                   "blank line between data rows");
        }
        ft_status st = reserve_row(pos, t, &cap_rows, err);
        if (st == FT_OK)
            st = parse_row(pos, line, t, err);
        if (st != FT_OK)
            return st;
    }
    return FT_OK;
}

static ft_status parse_table(const char *path, char *buf, size_t len, ft_csv_table *t,
                             ft_error *err)
{
    csv_pos pos = {path, 1};
    if (memchr(buf, '\0', len))
        return ft_error_set_at(err, FT_EPARSE, path, 0, NULL, "binary data (NUL byte) in CSV");
    if (buf[strspn(buf, " \t\r\n")] == '\0')
        return ft_error_set_at(err, FT_EPARSE, path, 1, NULL,
                               "empty file: expected a header row of column names");
    char *cursor = buf, *end = buf + len;
    ft_status st = parse_header(&pos, next_line(&cursor, end), t, err);
    if (st == FT_OK)
        st = parse_body(&pos, &cursor, end, t, err);
    if (st == FT_OK && t->nrows == 0)
        st = ft_error_set_at(err, FT_EPARSE, path, 2, NULL,
                             "no data rows after the header");
    return st;
}

ft_status ft_csv_read(const char *path, ft_csv_table *table, ft_error *err)
{
    if (!path || !table)
        return ft_error_set(err, FT_EINVAL, "ft_csv_read: NULL argument");
    memset(table, 0, sizeof *table);
    char *buf = NULL;
    size_t len = 0;
    ft_status st = ft_read_file(path, &buf, &len, err);
    if (st == FT_OK)
        st = parse_table(path, buf, len, table, err);
    free(buf);
    if (st != FT_OK)
        ft_csv_table_free(table);
    return st;
}

ft_status ft_csv_column(const ft_csv_table *table, const char *name, size_t *index,
                        ft_error *err)
{
    if (!table || !name || !index)
        return ft_error_set(err, FT_EINVAL, "ft_csv_column: NULL argument");
    for (size_t c = 0; c < table->ncols; c++) {
        if (strcmp(table->names[c], name) == 0) {
            *index = c;
            return FT_OK;
        }
    }
    return ft_error_set_at(err, FT_EKEY, NULL, 0, name, "no such column in the table");
}

void ft_csv_table_free(ft_csv_table *table)
{
    if (!table)
        return;
    free_names(table->names, table->ncols);
    free(table->values);
    memset(table, 0, sizeof *table);
}

ft_status ft_csv_writer_end_into(ft_csv_writer **w, ft_output_set *set, ft_status st,
                                 ft_error *err)
{
    if (st == FT_OK)
        return ft_csv_writer_finish_into(w, set, err);
    ft_csv_writer_abort(w);
    return st;
}
