/* The bounds of one option (core/option_check.h). */
#include "core/option_check.h"

#include <stdarg.h>
#include <stdio.h>

ft_status ft_option_refuse(ft_status code, const char *who, const char *fields, ft_error *err,
                           const char *fmt, ...)
{
    if (!err)
        return code;
    va_list ap;
    va_start(ap, fmt);
    ft_error_vset_at(err, code, NULL, 0, who, fmt, ap); /* "WHO: message" */
    va_end(ap);
    snprintf(err->key, sizeof err->key, "%s", fields);
    return code;
}

/* The range rule of the key table (case_keys.c), without its snapping:
 * a module takes what it is given. */
ft_status ft_option_in(const char *who, const char *field, double v, double lo, double hi,
                       unsigned open, ft_error *err)
{
    int lo_ok = (open & FT_LO_OPEN) ? v > lo : v >= lo;
    int hi_ok = (open & FT_HI_OPEN) ? v < hi : v <= hi;
    if (lo_ok && hi_ok)
        return FT_OK;
    return ft_option_refuse(FT_ERANGE, who, field, err, "%s = %.6g must lie in %c%.6g, %.6g%c",
                            field, v, (open & FT_LO_OPEN) ? '(' : '[', lo, hi,
                            (open & FT_HI_OPEN) ? ')' : ']');
}

ft_status ft_option_ranges(const char *who, const ft_option_range *r, int n, ft_error *err)
{
    for (int i = 0; i < n; i++) {
        ft_status st = ft_option_in(who, r[i].field, r[i].v, r[i].lo, r[i].hi, r[i].open, err);
        if (st != FT_OK)
            return st;
    }
    return FT_OK;
}

ft_status ft_option_choice(const char *who, const char *field, int v, int count, ft_error *err)
{
    if (v >= 0 && v < count)
        return FT_OK;
    return ft_option_refuse(FT_EINVAL, who, field, err, "unknown %s %d", field, v);
}
