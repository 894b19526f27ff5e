/* core/option_check.h — the bounds of one option, for the modules'
 * *_options_check and the case-file key table (private).
 *
 * A module's check names the field it refuses by its case-file key (in
 * err->key, "field" or "a|b" for a rule across fields), so that
 * ft_case_check can blame the key and the line that set it. */
#ifndef FT_CORE_OPTION_CHECK_H
#define FT_CORE_OPTION_CHECK_H

#include "flaptrim/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Bounds flags: an open bound excludes the value itself. */
enum { FT_LO_OPEN = 1, FT_HI_OPEN = 2 };

/* lo <= v <= hi, a bound flagged in `open` excluded; NaN is outside. FT_OK,
 * or FT_ERANGE with "WHO: FIELD = V must lie in [LO, HI]" and err->key
 * FIELD. */
ft_status ft_option_in(const char *who, const char *field, double v, double lo, double hi,
                       unsigned open, ft_error *err);

/* One bound rule: lo <= v <= hi as in ft_option_in. */
typedef struct {
    const char *field;
    double v, lo, hi;
    unsigned open;
} ft_option_range;

/* ft_option_in of each rule in turn; the first refusal's status. */
ft_status ft_option_ranges(const char *who, const ft_option_range *r, int n, ft_error *err);

/* 0 <= v < count (an enum): FT_OK, or FT_EINVAL "WHO: unknown FIELD V". */
ft_status ft_option_choice(const char *who, const char *field, int v, int count, ft_error *err);

/* FT_ERANGE (or `code`) with "WHO: " and the message, and err->key `fields`. */
ft_status ft_option_refuse(ft_status code, const char *who, const char *fields, ft_error *err,
                           const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

#ifdef __cplusplus
}
#endif
#endif
