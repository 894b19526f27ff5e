/* case/case_report.h — errors that say where, shared by the case-file
 * reader (case.c) and the cross-key checks (case_check.c); private.
 *
 * A file entry's error reads "FILE:LINE: section.key: why", an
 * override's "--set section.key=value: why"; unknown sections and keys
 * come with the closest known name. */
#ifndef FT_CASE_CASE_REPORT_H
#define FT_CASE_CASE_REPORT_H

#include <stdarg.h>
#include <stddef.h>

#include "case/case_keys.h"

#ifdef __cplusplus
extern "C" {
#endif

enum {
    FT_CASE_SECTION_CAP = 64,
    FT_CASE_KEY_CAP = 48 /* inih keeps 50 bytes of a name */
};

/* Where a value came from: a file line, or one --set assignment. */
typedef struct {
    const char *file;       /* case file, or NULL                 */
    int line;               /* 1-based, 0 if unknown              */
    const char *assignment; /* "section.key=value" for --set      */
} ft_case_where;

/* Record the error for `key` set at `o`; returns `code`. */
ft_status ft_case_report(ft_error *err, const ft_case_where *o, ft_status code, const char *key,
                         const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

/* ft_case_report with the arguments as a va_list. */
ft_status ft_case_vreport(ft_error *err, const ft_case_where *o, ft_status code, const char *key,
                          const char *fmt, va_list ap)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 0)))
#endif
    ;

/* FT_EKEY for an unknown section or key, suggesting the closest one. */
ft_status ft_case_unknown_section(ft_error *err, const ft_case_where *o, const char *section);
ft_status ft_case_unknown_key(ft_error *err, const ft_case_where *o, const char *section,
                              const char *key);

/* The ft_case_origin slot of a wing selection (0: both, 1: right, 2: left),
 * and recording that key `k` of those wings was set at `line`. */
int ft_case_origin_slot(int wings);
void ft_case_note_origin(ft_case *c, const ft_case_key *k, int wings, int line);

/* Where "section.key" was set: a line, FT_FROM_SET, FT_FROM_OTHER, or 0
 * when it keeps its default (or is unknown). */
int ft_case_key_origin(const ft_case *c, const char *section_key);

/* "section.key" into buf (for err->key). */
void ft_case_full_key(char *buf, size_t cap, const char *section, const char *key);

/* Split name[0, n) ("a.b.c", surrounding whitespace ignored) at its last
 * dot into section "a.b" and key "c"; 0 if it has no such form or a part
 * does not fit. */
int ft_case_split_name(const char *name, size_t n, char *section, size_t scap, char *key,
                       size_t kcap);

#ifdef __cplusplus
}
#endif
#endif
