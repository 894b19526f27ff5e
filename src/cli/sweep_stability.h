/* cli/sweep_stability.h — sweep --stability: the stability analysis at
 * every trimmed point of a QS sweep, its eigenvalues and a root locus. */
#ifndef FT_CLI_SWEEP_STABILITY_H
#define FT_CLI_SWEEP_STABILITY_H

#include "common.h"
#include "flaptrim/aero.h"
#include "flaptrim/stability.h"
#include "flaptrim/sweep.h"

/* The stability options of a case: the defaults, on the trim's own phases
 * (made even for the RK4 mid-steps), so the linearisation point is the
 * trim's equilibrium of the same cycle means. */
void cli_stability_options(const ft_case *c, ft_stability_options *opt);

/* For every converged point of `pts`: flaptrim stability with model `m`
 * at the point's trim; DIR/stability_sweep.csv (one row per mode and
 * point) and, with plots, DIR/root_locus.png (the eigenvalues of every
 * point in the complex plane, in s^-1, coloured by system). Returns EXIT_*. */
int sweep_stability(const cli_args *a, const ft_case *c, const ft_sweep_range *range,
                    const ft_sweep_point *pts, ft_aero_model *m);

#endif
