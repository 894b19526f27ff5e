/* cli/couple_run.h — one coupled trim written to a directory, shared by
 * `flaptrim couple` and `flaptrim sweep --coupled`. */
#ifndef FT_CLI_COUPLE_RUN_H
#define FT_CLI_COUPLE_RUN_H

#include "common.h"
#include "flaptrim/couple.h"

typedef struct {
    ft_couple_result result;
    int cached;            /* HF runs reused from an earlier run (--resume) */
    int hf_cycles;         /* CFD cycles over all iterations (0: not CFD)   */
} cli_couple_outcome;

/* Run the coupling for case `c` (QS model `qs`, high-fidelity `hf`),
 * starting from QS + delta0 when given (ft_couple_continue), and write
 * DIR/couple.csv, DIR/summary.json (with the QS and QS + delta trim
 * Jacobians at the final kinematics), DIR/iter_K/ and the plots. With
 * `resume`, iterations finished in DIR at the same kinematics are reused.
 * The final delta goes to delta_out (may be NULL). Returns EXIT_OK when
 * converged, EXIT_NO_CONVERGENCE when not (outputs written), another
 * EXIT_* (message printed) when it could not run. */
int cli_couple_point(const cli_args *a, const ft_case *c, const ft_vehicle *v, const char *dir,
                     ft_aero_model *qs, ft_aero_model *hf, int resume, const ft_delta *delta0,
                     ft_delta *delta_out, cli_couple_outcome *out);

#endif
