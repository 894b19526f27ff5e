/* The modules' option defaults, read from the key table (case_keys.c), the
 * one home of every default. They are declared in the modules' public
 * headers (flaptrim/qs.h, trim_options.h, couple.h, cfd_model.h,
 * cfd_levels.h) and defined here, in the case layer, so that the modules
 * below never call up into it: a module takes its options from its caller
 * and only checks them (*_options_check). Each one fills a whole case and
 * keeps its part (≈ 0.1–0.3 ms: once per case load or model set-up). */
#include "case/case_keys.h"
#include "flaptrim/case.h"

void ft_qs_options_default(ft_qs_options *opt)
{
    ft_case c;
    ft_case_keys_defaults(&c);
    *opt = c.qs;
}

void ft_trim_options_default(ft_trim_options *opt)
{
    ft_case c;
    ft_case_keys_defaults(&c);
    *opt = c.trim;
}

void ft_coupling_options_default(ft_coupling_options *o)
{
    ft_case c;
    ft_case_keys_defaults(&c);
    *o = c.coupling;
}

void ft_couple_options_default(ft_couple_options *o)
{
    ft_case c;
    ft_case_keys_defaults(&c);
    *o = c.coupling.opt;
}

/* The [cfd] keys' defaults, and the CG placed by the box (origin < 0),
 * which no key sets. */
void ft_cfd_options_default(ft_cfd_options *o)
{
    ft_case c;
    ft_case_keys_defaults(&c);
    *o = c.cfd;
    o->origin[0] = o->origin[1] = o->origin[2] = -1.0;
}

/* The keys' defaults; the order band and floor, which no key sets, are
 * Richardson's (flaptrim/richardson.h). */
void ft_cfd_levels_options_default(ft_cfd_levels_options *o)
{
    ft_case c;
    ft_case_keys_defaults(&c);
    *o = c.cfd_levels;
    ft_rich_options_default(&o->rich);
    o->rich.p_formal = c.cfd_levels.rich.p_formal;
}
