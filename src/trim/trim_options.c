/* Trim solver settings and their names (flaptrim/trim_options.h). */
#include "flaptrim/trim_options.h"

#include <math.h>
#include <stddef.h>

#include "core/option_check.h"
#include "flaptrim/status.h"
#include "flaptrim/trim.h"

static const char *const var_names[FT_TRIM_VAR_COUNT] = {"phi_max", "phi_off", "beta",
                                                         "alpha_mid", "body_pitch"};
static const char *const eq_names[FT_TRIM_EQ_COUNT] = {"auto", "longitudinal", "full"};

const char *ft_trim_var_name(ft_trim_var v)
{
    return (v >= 0 && v < FT_TRIM_VAR_COUNT) ? var_names[v] : NULL;
}

const char *ft_trim_equations_name(ft_trim_equations e)
{
    return (e >= 0 && e < FT_TRIM_EQ_COUNT) ? eq_names[e] : NULL;
}

/* What the solver needs (the case file's ranges are narrower): a known
 * equation set, at least one phase, iterations that fit the history,
 * positive tolerance, steps and bounds. */
ft_status ft_trim_options_check(const ft_trim_options *o, ft_error *err)
{
    if (!o)
        return ft_error_set(err, FT_EINVAL, "ft_trim_options_check: NULL options");
    ft_status st = ft_option_choice("trim", "equations", (int)o->equations, FT_TRIM_EQ_COUNT, err);
    if (st != FT_OK)
        return st;
    const ft_option_range r[] = {
        {"samples", o->samples, 1.0, HUGE_VAL, 0},
        {"max_iterations", o->max_iterations, 1.0, FT_TRIM_MAX_HISTORY, FT_HI_OPEN},
        {"tolerance", o->tolerance, 0.0, HUGE_VAL, FT_LO_OPEN},
        {"fd_step", o->fd_step, 0.0, HUGE_VAL, FT_LO_OPEN},
        {"max_step", o->max_step, 0.0, HUGE_VAL, FT_LO_OPEN},
        {"phi_sum_limit", o->phi_sum_limit, 0.0, HUGE_VAL, FT_LO_OPEN},
        {"beta_limit", o->beta_limit, 0.0, HUGE_VAL, FT_LO_OPEN},
        {"body_pitch_limit", o->body_pitch_limit, 0.0, HUGE_VAL, FT_LO_OPEN},
    };
    return ft_option_ranges("trim", r, (int)(sizeof r / sizeof *r), err);
}
