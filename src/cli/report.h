/* cli/report.h — writing and printing one evaluated cycle (qs, trim, cfd):
 * the library writes the history CSV, summary JSON and plot
 * (flaptrim/loads_io.h); this prints the short table on stdout. */
#ifndef FT_CLI_REPORT_H
#define FT_CLI_REPORT_H

#include <cJSON.h>

#include "common.h"
#include "flaptrim/aero.h"
#include "flaptrim/output.h"
#include "flaptrim/trim.h"

typedef struct {
    const char *command;       /* "qs", "trim", ... */
    const ft_case *c;
    const ft_vehicle *vehicle;
    const ft_cycle_loads *loads;
    cJSON *extra;              /* merged into summary.json (owned by the caller) */
    /* optional: the history CSV from these samples instead of `loads`
     * (cfd: every step of the run) */
    const ft_cycle_loads *history;
    /* optional: more files for the same output set */
    ft_status (*more_outputs)(void *ctx, ft_output_set *set, const char *dir, ft_error *err);
    void *more_ctx;
} report_cycle;

/* Write DIR/<stem>.csv, DIR/<summary> and (if plots) DIR/<stem>.png
 * (ft_write_cycle_outputs, flaptrim/loads_io.h) and the more_outputs as one
 * output set, print the table (or JSON with --json). Returns EXIT_*. */
int report_write_cycle(const cli_args *a, const report_cycle *r, const char *stem,
                       const char *summary);

/* Print the short table of mean loads on stdout. */
void report_print_means(const ft_mean_loads *m, double weight);

#endif
