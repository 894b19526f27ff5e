/* Time steps shared by the schemes' files: stepper.c (AB2, AB2_SPLIT and
 * the dispatch ft_ns_step), stepper_strang.c (RK3_SPLIT). */
#ifndef FT_CFD_STEPPER_H
#define FT_CFD_STEPPER_H

#include "cfd/solver.h"

/* The step Δt from the CFL basis umax (max |u_a|) and the options' bounds
 * (dt_max, C_η with the explicit penalization, C_sp with a sponge, the
 * growth limit, or dt_fixed with its checks), capped by dt_cap > 0; *cfl_out
 * the CFL number of that step. FT_ERANGE / FT_EDIVERGE as stepper.c says. */
ft_status ft_ns_choose_dt(const ft_ns_solver *s, const double umax[3], double dt_cap,
                          double *dt_out, double *cfl_out, ft_error *err);

/* One RK3_SPLIT step from s->t (docs/theory.md §10.4): the relaxation of
 * the time s->t, then IF-RK3 on the rest. Leaves s->t, steps, dt_prev to
 * ft_ns_step. Collective. */
ft_status ft_ns_strang_step(ft_ns_solver *s, double dt_cap, double *dt_out, double *cfl_out,
                            ft_error *err);

#endif
