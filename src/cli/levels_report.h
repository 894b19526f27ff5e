/* cli/levels_report.h — what the CLI reports of the grid study of a CFD
 * levels model (ft_study_cfd_model_create with [cfd] levels):
 * the convergence table on stderr, "convergence" in summary.json and
 * DIR/convergence.csv (docs/cli.md, "Grid levels"). */
#ifndef FT_CLI_LEVELS_REPORT_H
#define FT_CLI_LEVELS_REPORT_H

#include <cJSON.h>

#include "flaptrim/case.h"
#include "flaptrim/cfd_levels.h"

/* For a levels model after a run: the "convergence" object (per level the
 * grid, dx, C_eta and cycle means; per quantity order, extrapolated value,
 * error bar, status); NULL otherwise. */
cJSON *cli_levels_json(const ft_aero_model *m);

/* The table, forces by W and moments by W R (stderr). No-op for a plain
 * CFD model. */
void cli_levels_print(const ft_aero_model *m, double weight, double length);

/* DIR/convergence.csv: one row per quantity. 0, or -1 with errno. */
int cli_levels_write_csv(const ft_aero_model *m, const char *dir);

#endif
