/* flaptrim/sweep_output.h — the files of a trim sweep, as `flaptrim sweep`
 * and `flaptrim envelope` write them (docs/cli.md "Output files"). */
#ifndef FLAPTRIM_SWEEP_OUTPUT_H
#define FLAPTRIM_SWEEP_OUTPUT_H

#include "flaptrim/case.h"
#include "flaptrim/output.h"
#include "flaptrim/sweep.h"

/* DIR/<stem>.csv (the table of flaptrim/results_json.h, ft_sweep_header_make
 * and ft_sweep_row; NaN where a point did not trim), DIR/<stem>.json
 * (ft_sweep_result_json) and, when the case asks for plots, DIR/<stem>.png
 * (trim variables, power and L/P of the converged points against the swept
 * value). The files join `set`; a NULL `set`: they are published together
 * before the return, or none on failure. `json_text` (may be NULL) receives
 * the text of <stem>.json (free() it). Errors: FT_EINVAL (a path longer than
 * FT_PATH_MAX), FT_ENOMEM, those of the writers. */
ft_status ft_sweep_write_outputs(ft_output_set *set, const char *dir, const char *stem,
                                 const ft_case *c, const ft_sweep_range *r,
                                 const ft_sweep_point *pts, char **json_text, ft_error *err);

#endif
