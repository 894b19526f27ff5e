/* The defaults of a case and of the modules' options, read from the key
 * table (case_keys.c), the one home of every default. The module defaults
 * are declared in the modules' public headers (flaptrim/qs.h,
 * trim_options.h, couple.h, cfd_model.h, cfd_levels.h) and defined here, in
 * the case layer, so that the modules below never call up into it: a module
 * takes its options from its caller and only checks them (*_options_check).
 * Each call parses the table once (≈ 0.1–0.3 ms: once per case load or
 * model set-up). */
#include "case/case_keys.h"
#include "flaptrim/case.h"

/* The key table's defaults, then what no key sets: the CG placed by the
 * box (cfd origin < 0) and Richardson's order band and floor
 * (flaptrim/richardson.h), keeping the table's formal order. */
void ft_case_default(ft_case *c)
{
    if (!c)
        return;
    ft_case_keys_defaults(c);
    c->cfd.origin[0] = c->cfd.origin[1] = c->cfd.origin[2] = -1.0;
    double p_formal = c->cfd_levels.rich.p_formal;
    ft_rich_options_default(&c->cfd_levels.rich);
    c->cfd_levels.rich.p_formal = p_formal;
}

void ft_qs_options_default(ft_qs_options *opt)
{
    ft_case c;
    ft_case_default(&c);
    *opt = c.qs;
}

void ft_trim_options_default(ft_trim_options *opt)
{
    ft_case c;
    ft_case_default(&c);
    *opt = c.trim;
}

void ft_coupling_options_default(ft_coupling_options *o)
{
    ft_case c;
    ft_case_default(&c);
    *o = c.coupling;
}

void ft_couple_options_default(ft_couple_options *o)
{
    ft_case c;
    ft_case_default(&c);
    *o = c.coupling.opt;
}

void ft_cfd_options_default(ft_cfd_options *o)
{
    ft_case c;
    ft_case_default(&c);
    *o = c.cfd;
}

void ft_cfd_levels_options_default(ft_cfd_levels_options *o)
{
    ft_case c;
    ft_case_default(&c);
    *o = c.cfd_levels;
}
