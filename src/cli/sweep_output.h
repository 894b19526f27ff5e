/* cli/sweep_output.h — a sweep's files (the library's, flaptrim/sweep_output.h)
 * and its table on stdout (sweep, envelope). */
#ifndef FT_CLI_SWEEP_OUTPUT_H
#define FT_CLI_SWEEP_OUTPUT_H

#include "common.h"
#include "flaptrim/sweep.h"

/* DIR/<stem>.csv, DIR/<stem>.json and (plots) DIR/<stem>.png, one output
 * set. Returns EXIT_*. */
int sweep_write(const cli_args *a, const ft_case *c, const ft_sweep_range *range,
                const ft_sweep_point *pts, const char *stem);

/* Table of the points on stdout. */
void sweep_print(const ft_case *c, const ft_sweep_range *range, const ft_sweep_point *pts);

#endif
