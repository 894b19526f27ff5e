/* flaptrim/loads_io.h — one cycle of airloads to CSV, JSON and plots.
 * Every aerodynamic model's output goes through these, so qs, trim, cfd and
 * couple write the same column and key names (docs/cli.md "Output files").
 * The JSON builders return cJSON trees (flaptrim/json_file.h says why). */
#ifndef FLAPTRIM_LOADS_IO_H
#define FLAPTRIM_LOADS_IO_H

#include <cJSON.h>

#include "flaptrim/aero.h"
#include "flaptrim/case.h"
#include "flaptrim/output.h"

/* Time history, one row per phase: phase,t_s, total body-frame loads about
 * the CG (Fx_N..Mz_Nm, P_W), inertial-frame total force, then per wing
 * (prefix right_/left_) body-frame loads about the CG, hinge moments,
 * wing-frame force, moment and coefficients, angles; then the body. */
ft_status ft_write_history_csv(ft_output_set *set, const char *path, const ft_cycle_loads *loads,
                               ft_error *err);

/* The same table in memory: an object of the CSV's columns in order, each
 * {"NAME": [value per phase]}. NULL on allocation failure. */
cJSON *ft_history_json(const ft_cycle_loads *loads);

/* {"Fx_N", "Fy_N", "Fz_N", "Mx_Nm", "My_Nm", "Mz_Nm", "P_W"} of a mean. */
cJSON *ft_mean_loads_json(const ft_mean_loads *mean);

/* Summary object shared by qs/cfd/trim: "mean", "wings" {right, left},
 * "lift_N", "drag_N", "lift_to_drag", "lift_to_power_N_per_W", "weight_N",
 * and "trim_residual" (normalised, forces by W, moments by W R). NULL on
 * allocation failure. `residual` may be NULL. */
cJSON *ft_summary_json(const ft_mean_loads *mean, double weight, const double residual[6]);

/* Kinematics as degrees: {"frequency_Hz", "right": {...}, "left": {...}}. */
cJSON *ft_kinematics_json(const ft_kinematics *kin);

/* Four stacked panels over one cycle: vertical force -Fz, horizontal
 * force Fx, pitching moment My and power, totals and per wing. */
ft_status ft_plot_history(ft_output_set *set, const char *path, const char *title,
                          const ft_cycle_loads *loads, ft_error *err);

/* The files of one evaluated cycle, as the qs, trim, cfd and optimize
 * commands write them (docs/cli.md "Output files"). */
typedef struct ft_cycle_output {
    const char *command;          /* "qs", "trim", ...: summary's "command" */
    const ft_case *c;
    const ft_vehicle *vehicle;
    const ft_cycle_loads *loads;  /* the cycle: summary and plot */
    const ft_cycle_loads *history; /* the CSV's samples; NULL: `loads` (cfd: every step) */
    const cJSON *extra;           /* members appended to the summary; may be NULL */
    const char *stem;             /* "trim_history": <stem>.csv, <stem>.png */
    const char *summary_name;     /* "summary.json", "trim.json" */
} ft_cycle_output;

/* Into `set`: DIR/<stem>.csv (ft_write_history_csv), DIR/<summary_name>
 * (ft_cycle_summary_json of flaptrim/results_json.h, then a copy of each
 * member of `extra`) and, when the case asks for plots, DIR/<stem>.png
 * (ft_plot_history, titled "<command>: one cycle of airloads"). On success
 * `*summary` is the summary tree (cJSON_Delete it), else NULL. Errors:
 * FT_EINVAL (a path longer than FT_PATH_MAX), those of the writers. */
ft_status ft_write_cycle_outputs(ft_output_set *set, const char *dir, const ft_cycle_output *o,
                                 cJSON **summary, ft_error *err);

#endif
