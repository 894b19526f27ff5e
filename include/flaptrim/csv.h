/* flaptrim/csv.h — numeric CSV tables (time histories, sweeps, external
 * solver files).
 *
 * Format, written and accepted: one header row of column names, then rows
 * of the same number of comma-separated decimal numbers; "\n" or "\r\n"
 * line ends; no quoting (names cannot contain ',', '"' or line breaks).
 * Numbers are written with "%.10g" (10 significant digits) and parsed with
 * strtod, so both assume the "C" numeric locale, which the flaptrim program
 * never changes.
 */
#ifndef FLAPTRIM_CSV_H
#define FLAPTRIM_CSV_H

#include "flaptrim/status.h"
#include "flaptrim/output.h"

#include <stddef.h>

/* ---- writer ------------------------------------------------------------- */

typedef struct ft_csv_writer ft_csv_writer;

enum {
    /* Accept NaN/inf in rows (written "nan", "inf", "-inf"). Off by default:
     * a non-finite load is a bug to report, not a value to store, and
     * ft_csv_read() rejects such files anyway. */
    FT_CSV_ALLOW_NONFINITE = 1u << 0
};

/* Open an atomic CSV file at `path` and write the header row from
 * `names[0..ncols)` (copied; the caller's strings need not outlive the
 * call). Names must be non-empty, unique, not numbers, free of ',', '"',
 * CR and LF, and not start or end with a blank. Errors: FT_EINVAL (bad
 * names, ncols 0), FT_EIO, FT_ENOMEM. */
ft_status ft_csv_writer_open(const char *path, size_t ncols, const char *const *names,
                             unsigned flags, ft_csv_writer **out, ft_error *err);

/* Append one row of `ncols` values. A rejected row (non-finite value without
 * FT_CSV_ALLOW_NONFINITE: FT_ERANGE naming file, line and column) writes
 * nothing, and the writer stays usable. */
ft_status ft_csv_writer_row(ft_csv_writer *w, const double *values, ft_error *err);

/* Number of data rows written so far. */
size_t ft_csv_writer_rows(const ft_csv_writer *w);

/* Finish and publish the file now. Always frees `*w` and sets it to NULL;
 * on failure nothing appears at the path. */
ft_status ft_csv_writer_commit(ft_csv_writer **w, ft_error *err);

/* Finish writing and hand the (still unpublished) file to `set`, to be
 * committed with the command's other outputs by ft_output_set_commit(); a
 * NULL `set` commits now. Frees `*w` and sets it to NULL. */
ft_status ft_csv_writer_finish_into(ft_csv_writer **w, ft_output_set *set, ft_error *err);

/* Drop the file; nothing appears at the path. NULL or *NULL is accepted. */
void ft_csv_writer_abort(ft_csv_writer **w);

/* The end of a write: ft_csv_writer_finish_into when `st` (the status of the
 * rows) is FT_OK, else ft_csv_writer_abort; returns the finish's status, or
 * `st`. */
ft_status ft_csv_writer_end_into(ft_csv_writer **w, ft_output_set *set, ft_status st,
                                 ft_error *err);

/* ---- reader ------------------------------------------------------------- */

/* A numeric table: `names[ncols]` and `values[nrows * ncols]`, row-major
 * (value of row r, column c at values[r * ncols + c]). Owned by the table. */
typedef struct ft_csv_table {
    size_t ncols;
    size_t nrows;
    char **names;
    double *values;
} ft_csv_table;

/* Read `path` strictly into `*table` (overwritten; free with
 * ft_csv_table_free). FT_EPARSE, with the file and line in the message and
 * in err->file/err->line and the column name in err->key, for: an empty
 * file, a missing header (numeric or empty names), duplicate names, no
 * data rows, a row with the wrong number of cells, an empty, non-numeric,
 * hexadecimal or non-finite (nan, inf, overflow) cell, and a blank line
 * followed by more data. Trailing blank lines are allowed. FT_EIO if the
 * file cannot be read. On failure `*table` is left empty. */
ft_status ft_csv_read(const char *path, ft_csv_table *table, ft_error *err);

/* Index of column `name`; FT_EKEY (naming the column) if absent. */
ft_status ft_csv_column(const ft_csv_table *table, const char *name, size_t *index,
                        ft_error *err);

/* Free the table's arrays and zero it; NULL is accepted. */
void ft_csv_table_free(ft_csv_table *table);

#endif
