/* Strict reader of external airloads files (io/airloads_file.h). */
#include "io/airloads_file.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flaptrim/csv.h"
#include "io/fsutil.h"

static const char *const names[FT_AIRLOADS_NQ] = {
    "right_Fx_N", "right_Fy_N", "right_Fz_N", "right_Mx_Nm", "right_My_Nm", "right_Mz_Nm",
    "left_Fx_N",  "left_Fy_N",  "left_Fz_N",  "left_Mx_Nm",  "left_My_Nm",  "left_Mz_Nm",
    "body_Fx_N",  "body_Fy_N",  "body_Fz_N",  "body_Mx_Nm",  "body_My_Nm",  "body_Mz_Nm"};

const char *ft_airloads_column_name(int q)
{
    if (q == -1)
        return "phase";
    return (q >= 0 && q < FT_AIRLOADS_NQ) ? names[q] : NULL;
}

/* The quantity a column name spells without its unit suffix ("right_Fx"). */
static size_t stem_length(const char *name)
{
    const char *u = strrchr(name, '_');
    return u ? (size_t)(u - name) : strlen(name);
}

static int is_force(int q) { return q % 6 < 3; }

/* A name that is a known quantity with another (or no) unit: the index
 * of the quantity (-1: "phase"), or -2. */
static int wrong_unit(const char *name)
{
    if (strncmp(name, "phase", 5) == 0 && (name[5] == '_' || name[5] == '\0'))
        return -1;
    for (int q = 0; q < FT_AIRLOADS_NQ; q++) {
        size_t n = stem_length(names[q]);
        if (strncmp(name, names[q], n) == 0 && (name[n] == '_' || name[n] == '\0'))
            return q;
    }
    return -2;
}

/* A file whose last line lacks its line break was cut short while being
 * written (the solver died or is still writing): say where. `buf` is the
 * whole file. */
static ft_status check_complete(const char *path, const char *buf, size_t len, ft_error *err)
{
    size_t end = len;
    while (end > 0 && (buf[end - 1] == ' ' || buf[end - 1] == '\t'))
        end--;
    if (end == 0 || buf[end - 1] == '\n' || buf[len - 1] == '\n')
        return FT_OK;
    int line = 1;
    size_t start = 0;
    for (size_t i = 0; i < len; i++)
        if (buf[i] == '\n') {
            line++;
            start = i + 1;
        }
    /* column the cut falls in: count the cells of the last line against
     * the header's */
    int cell = 0;
    for (size_t i = start; i < len; i++)
        cell += buf[i] == ',';
    char col[64] = "";
    if (line > 1) {
        const char *h = buf;
        for (int c = 0; c < cell && h; c++) {
            h = strchr(h, ',');
            h = h ? h + 1 : NULL;
        }
        if (h) {
            size_t n = strcspn(h, ",\r\n");
            while (n > 0 && (*h == ' ' || *h == '\t')) {
                h++;
                n--;
            }
            while (n > 0 && (h[n - 1] == ' ' || h[n - 1] == '\t'))
                n--;
            snprintf(col, sizeof col, "%.*s", (int)(n < 60 ? n : 60), h);
        }
    }
    return ft_error_set_at(err, FT_EPARSE, path, line, col[0] ? col : NULL,
                           "truncated file: the last line (cut in column %d) has no line "
                           "break; was the solver stopped while writing?",
                           cell + 1);
}

/* Map the header onto the quantities: col[q] is the table column of
 * quantity q (-1 if absent), *phase_col that of the phase. */
static ft_status map_columns(const char *path, const ft_csv_table *t, int col[FT_AIRLOADS_NQ],
                             int *phase_col, ft_error *err)
{
    *phase_col = -1;
    for (int q = 0; q < FT_AIRLOADS_NQ; q++)
        col[q] = -1;
    for (size_t c = 0; c < t->ncols; c++) {
        const char *name = t->names[c];
        int found = 0;
        if (strcmp(name, "phase") == 0) {
            *phase_col = (int)c;
            found = 1;
        }
        for (int q = 0; q < FT_AIRLOADS_NQ && !found; q++)
            if (strcmp(name, names[q]) == 0) {
                col[q] = (int)c;
                found = 1;
            }
        if (found)
            continue;
        int w = wrong_unit(name);
        if (w == -1)
            return ft_error_set_at(err, FT_EPARSE, path, 1, name,
                                   "column %zu: the phase column is 'phase' (t/T, no unit)",
                                   c + 1);
        if (w >= 0)
            return ft_error_set_at(err, FT_EPARSE, path, 1, name,
                                   "column %zu: wrong or missing unit: expected '%s' (%s)",
                                   c + 1, names[w],
                                   is_force(w) ? "force in N" : "moment in N m");
        return ft_error_set_at(err, FT_EPARSE, path, 1, name,
                               "column %zu: unknown column (expected phase, right_Fx_N .. "
                               "right_Mz_Nm, left_Fx_N .. left_Mz_Nm and optionally "
                               "body_Fx_N .. body_Mz_Nm)",
                               c + 1);
    }
    if (*phase_col < 0)
        return ft_error_set_at(err, FT_EPARSE, path, 1, "phase", "missing column 'phase'");
    for (int q = 0; q < FT_AIRLOADS_BODY; q++)
        if (col[q] < 0)
            return ft_error_set_at(err, FT_EPARSE, path, 1, names[q], "missing column '%s'",
                                   names[q]);
    int nb = 0;
    for (int q = FT_AIRLOADS_BODY; q < FT_AIRLOADS_NQ; q++)
        nb += col[q] >= 0;
    for (int q = FT_AIRLOADS_BODY; nb > 0 && nb < 6 && q < FT_AIRLOADS_NQ; q++)
        if (col[q] < 0)
            return ft_error_set_at(err, FT_EPARSE, path, 1, names[q],
                                   "missing column '%s': body loads need all six body_ "
                                   "columns, or none",
                                   names[q]);
    return FT_OK;
}

/* Phases strictly increasing in [0, 1), then enough of them, then no gap
 * over the limit. Row r is on line r + 2. */
static ft_status check_phases(const char *path, const ft_airloads *a,
                              const ft_airloads_limits *lim, ft_error *err)
{
    const double slack = 1.0 + 1e-9; /* equispaced phases meet the gap exactly */
    for (int r = 0; r < a->n; r++) {
        double p = a->phase[r];
        if (!(p >= 0.0 && p < 1.0))
            return ft_error_set_at(err, FT_EPARSE, path, r + 2, "phase",
                                   "phase %.10g is outside [0, 1)", p);
        if (r > 0 && !(p > a->phase[r - 1]))
            return ft_error_set_at(err, FT_EPARSE, path, r + 2, "phase",
                                   "phases must increase strictly: %.10g follows %.10g "
                                   "(line %d)",
                                   p, a->phase[r - 1], r + 1);
    }
    if (a->n < lim->min_samples)
        return ft_error_set_at(err, FT_EPARSE, path, a->n + 1, "phase",
                               "%d samples per cycle; at least %d are needed", a->n,
                               lim->min_samples);
    for (int r = 1; r < a->n; r++) {
        double p = a->phase[r];
        if (p - a->phase[r - 1] > lim->max_gap * slack)
            return ft_error_set_at(err, FT_EPARSE, path, r + 2, "phase",
                                   "gap in phase coverage: %.6g of the period between phase "
                                   "%.10g (line %d) and %.10g exceeds %g",
                                   p - a->phase[r - 1], a->phase[r - 1], r + 1, p,
                                   lim->max_gap);
    }
    double wrap = a->phase[0] + 1.0 - a->phase[a->n - 1];
    if (wrap > lim->max_gap * slack)
        return ft_error_set_at(err, FT_EPARSE, path, a->n + 1, "phase",
                               "gap in phase coverage: %.6g of the period from the last phase "
                               "%.10g to the first %.10g (+1) exceeds %g: the file must cover "
                               "the whole cycle",
                               wrap, a->phase[a->n - 1], a->phase[0], lim->max_gap);
    return FT_OK;
}

static ft_status check_magnitudes(const char *path, const ft_airloads *a,
                                  const ft_airloads_limits *lim, ft_error *err)
{
    int nq = a->has_body ? FT_AIRLOADS_NQ : FT_AIRLOADS_BODY;
    for (int r = 0; r < a->n; r++)
        for (int q = 0; q < nq; q++) {
            double v = a->v[(size_t)r * FT_AIRLOADS_NQ + q];
            double limit = is_force(q) ? lim->force_scale : lim->moment_scale;
            if (fabs(v) > limit)
                return ft_error_set_at(err, FT_ERANGE, path, r + 2, names[q],
                                       "|%.6g| %s exceeds the sanity limit %.3g %s: wrong "
                                       "units or a diverged solution?",
                                       v, is_force(q) ? "N" : "N m", limit,
                                       is_force(q) ? "N" : "N m");
        }
    return FT_OK;
}

ft_status ft_airloads_file_read(const char *path, const ft_airloads_limits *lim, ft_airloads *a,
                                ft_error *err)
{
    if (!path || !lim || !a)
        return ft_error_set(err, FT_EINVAL, "ft_airloads_file_read: NULL argument");
    memset(a, 0, sizeof *a);
    char *buf = NULL;
    size_t len = 0;
    ft_csv_table t;
    memset(&t, 0, sizeof t);
    ft_status st = ft_read_file(path, &buf, &len, err);
    if (st == FT_OK)
        st = check_complete(path, buf, len, err);
    free(buf);
    if (st == FT_OK)
        st = ft_csv_read(path, &t, err);
    int col[FT_AIRLOADS_NQ], pc = -1;
    if (st == FT_OK)
        st = map_columns(path, &t, col, &pc, err);
    if (st == FT_OK) {
        a->n = (int)t.nrows;
        a->has_body = col[FT_AIRLOADS_BODY] >= 0;
        a->phase = malloc((size_t)a->n * sizeof *a->phase);
        a->v = calloc((size_t)a->n * FT_AIRLOADS_NQ, sizeof *a->v);
        if (!a->phase || !a->v)
            st = ft_error_set_at(err, FT_ENOMEM, path, 0, NULL, "out of memory");
    }
    for (int r = 0; st == FT_OK && r < a->n; r++) {
        const double *row = t.values + (size_t)r * t.ncols;
        a->phase[r] = row[pc];
        for (int q = 0; q < FT_AIRLOADS_NQ; q++)
            a->v[(size_t)r * FT_AIRLOADS_NQ + q] = col[q] >= 0 ? row[col[q]] : 0.0;
    }
    if (st == FT_OK)
        st = check_phases(path, a, lim, err);
    if (st == FT_OK)
        st = check_magnitudes(path, a, lim, err);
    ft_csv_table_free(&t);
    if (st != FT_OK)
        ft_airloads_free(a);
    return st;
}

void ft_airloads_at(const ft_airloads *a, double ph, double out[FT_AIRLOADS_NQ])
{
    int n = a->n, lo = 0, hi = n - 1;
    ph -= floor(ph);
    if (ph < a->phase[0] || ph >= a->phase[n - 1]) {
        lo = n - 1; /* between the last sample and the first one + 1 */
        hi = 0;
    } else {
        while (hi - lo > 1) { /* bisection: phase[lo] <= ph < phase[hi] */
            int mid = (lo + hi) / 2;
            if (a->phase[mid] <= ph)
                lo = mid;
            else
                hi = mid;
        }
    }
    double p0 = a->phase[lo], p1 = a->phase[hi];
    if (p1 <= p0)
        p1 += 1.0;
    double x = ph < p0 ? ph + 1.0 : ph;
    double w = p1 > p0 ? (x - p0) / (p1 - p0) : 0.0;
    const double *v0 = a->v + (size_t)lo * FT_AIRLOADS_NQ, *v1 = a->v + (size_t)hi * FT_AIRLOADS_NQ;
    for (int q = 0; q < FT_AIRLOADS_NQ; q++)
        out[q] = (1.0 - w) * v0[q] + w * v1[q];
}

void ft_airloads_free(ft_airloads *a)
{
    if (!a)
        return;
    free(a->phase);
    free(a->v);
    memset(a, 0, sizeof *a);
}
