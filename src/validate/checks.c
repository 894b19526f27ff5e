/* Check records and options of the validation cases (flaptrim/validate.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "flaptrim/validate.h"
#include "validate/internal.h"

const char *ft_validate_level_name(ft_validate_level level)
{
    switch (level) {
    case FT_VALIDATE_SMOKE:
        return "smoke";
    case FT_VALIDATE_QUICK:
        return "quick";
    case FT_VALIDATE_FULL:
        return "full";
    }
    return "?";
}

void ft_validate_options_default(ft_validate_options *o)
{
    memset(o, 0, sizeof *o);
    o->level = FT_VALIDATE_QUICK;
    o->threads = 1;
    o->c_eta_scale = 1.0;
}

ft_status ft_val_options_check(const ft_validate_options *o, ft_error *err)
{
    if (!(o->c_eta_scale > 0.0 && o->c_eta_scale <= 1e3))
        return ft_error_set(err, FT_EINVAL,
                            "validate: the C_eta scale must be a number in (0, 1000] (got %g)",
                            o->c_eta_scale);
    return FT_OK;
}

/* RELATIVE: e = c/r − 1, pass |e| <= tol; ABSOLUTE: e = c − r, pass
 * |e| <= tol; BELOW / ABOVE: e = c − r, pass c < r / c > r. A NaN
 * computed value never passes. */
void ft_validate_add_check(ft_validate_checks *list, ft_check_kind kind, const char *quantity,
                           const char *source, double reference, double computed, double tolerance)
{
    if (list->n >= FT_VALIDATE_MAX_CHECKS)
        return;
    ft_validate_check *c = &list->c[list->n++];
    memset(c, 0, sizeof *c);
    snprintf(c->quantity, sizeof c->quantity, "%s", quantity);
    snprintf(c->source, sizeof c->source, "%s", source);
    c->kind = kind;
    c->reference = reference;
    c->computed = computed;
    c->tolerance = tolerance;
    switch (kind) {
    case FT_CHECK_RELATIVE:
        c->error = computed / reference - 1.0;
        c->pass = fabs(c->error) <= tolerance;
        break;
    case FT_CHECK_ABSOLUTE:
        c->error = computed - reference;
        c->pass = fabs(c->error) <= tolerance;
        break;
    case FT_CHECK_BELOW:
        c->error = computed - reference;
        c->pass = computed < reference;
        break;
    case FT_CHECK_ABOVE:
        c->error = computed - reference;
        c->pass = computed > reference;
        break;
    }
    if (!isfinite(computed) || !isfinite(c->error))
        c->pass = 0;
}

int ft_validate_all_pass(const ft_validate_checks *list)
{
    if (list->n == 0)
        return 0;
    for (int i = 0; i < list->n; i++)
        if (!list->c[i].pass)
            return 0;
    return 1;
}
