/* flaptrim/results_json.h — what the commands write, as JSON trees and
 * table rows: `info --json`, the cycle summary (summary.json), trim.json,
 * sweep.csv and sweep.json, stability.json, optimize.json and
 * optimize_history.csv (docs/cli.md), built in the library so that the C
 * entry layer (flaptrim/capi.h) returns what the program writes: the
 * program's commands call these, and a library user writes the same files
 * with them (flaptrim/loads_io.h: ft_write_cycle_outputs, the summary of qs,
 * trim and cfd). Every builder returns NULL only when an allocation failed.
 * cJSON is part of this interface: flaptrim/json_file.h says why. */
#ifndef FLAPTRIM_RESULTS_JSON_H
#define FLAPTRIM_RESULTS_JSON_H

#include <cJSON.h>

#include "flaptrim/case.h"
#include "flaptrim/optimize.h"
#include "flaptrim/stability.h"
#include "flaptrim/sweep.h"
#include "flaptrim/trim.h"

/* `flaptrim info --json`: "case", "planform", "length_m",
 * "root_offset_m", "area_m2", "mean_chord_m", "aspect_ratio", "r1_hat" ..
 * "r3_hat", "mass_kg", "weight_N", "inertia_kg_m2", "U_flap_mps",
 * "U_ref_mps", "Re", "Re_flap", "Mach", "q_ref_Pa", "kinematics". */
cJSON *ft_info_json(const ft_case *c, const ft_vehicle *v);

/* summary.json of one evaluated cycle of case `c` (qs; the start of
 * trim.json): the keys of ft_summary_json (flaptrim/loads_io.h) with the
 * normalised trim residual of the case's flight, then "command", "case",
 * "samples", "kinematics". */
cJSON *ft_cycle_summary_json(const char *command, const ft_case *c, const ft_vehicle *v,
                             const ft_cycle_loads *loads);

/* {"rows": equations, "columns": unknowns, "SI_per_deg": the matrix} of a
 * trim result's Jacobian (trim.json, the coupled summary). */
cJSON *ft_trim_jacobian_json(const ft_trim_result *r);

/* trim.json's own keys: "converged", "status", "iterations", "evaluations",
 * "residual_norm", "residual", "residual_history", "binding_limit" (when a
 * limit binds), "variables" (degrees; per wing in six-equation trims),
 * "jacobian" {"rows", "columns", "SI_per_deg"}, "body_pitch_deg". */
cJSON *ft_trim_result_json(const ft_trim_result *r);

/* sweep.csv's header: the swept key with its unit, each trim variable in
 * degrees (right wing; "left_" the left; body pitch once), "P_W",
 * "lift_N", "lift_to_power_N_per_W", "lift_to_drag", "converged",
 * "residual", "iterations". */
enum { FT_SWEEP_MAX_COLUMNS = 40, FT_SWEEP_NAME_LEN = 64 };
typedef struct {
    char names[FT_SWEEP_MAX_COLUMNS][FT_SWEEP_NAME_LEN];
    const char *ptr[FT_SWEEP_MAX_COLUMNS];
    size_t n;
} ft_sweep_header;
void ft_sweep_header_make(const ft_case *c, const ft_sweep_range *r, ft_sweep_header *h);

/* Point `p`'s row under that header; a point that did not trim has NaN
 * trim values and converged 0. */
void ft_sweep_row(const ft_case *c, const ft_sweep_point *p, double *row);

/* Trim variable v of point p in degrees, for wing `side` (body pitch is the
 * vehicle's). */
double ft_sweep_var_value(const ft_sweep_point *p, ft_trim_var v, int side);

/* sweep.json: "case", "key", "unit", "points", "converged", "failures"
 * [{"value", "status", "reason"}]. */
cJSON *ft_sweep_result_json(const ft_case *c, const ft_sweep_range *r, const ft_sweep_point *pts);

/* The sweep.csv table as {"COLUMN": [value per point]} (NaN: null). */
cJSON *ft_sweep_table_json(const ft_case *c, const ft_sweep_range *r, const ft_sweep_point *pts);

/* stability.json's "adequacy_threshold": the averaged model counts as
 * adequate when the Floquet exponents differ from the averaged eigenvalues
 * by less than this fraction (docs/theory.md §13; cli/cmd_stability.c). */
#define FT_STABILITY_ADEQUATE_DIFFERENCE 0.1

/* stability.json: "case", "model", "evaluations", "kinematics",
 * "references", "trim_state", "equilibrium_residual", "perturbation",
 * "derivatives" {X_u ...: {"SI", "unit", "nondim"}}, "system" {"states",
 * "A", "A_longitudinal", "A_lateral", "longitudinal_lateral_coupling"},
 * "eigenvalues", "modes" {"longitudinal", "lateral"}, "floquet". */
cJSON *ft_stability_result_json(const ft_case *c, const char *model, const ft_stability_result *r);
/* The averaged model is adequate for system sys (0 longitudinal, 1
 * lateral, -1 both): Floquet ran and every exponent lies within
 * FT_STABILITY_ADEQUATE_DIFFERENCE of its averaged eigenvalue's modulus. */
int ft_stability_adequate(const ft_stability_result *r, int sys);

/* optimize.json: "status", "objective", "method", "free", "active_bounds",
 * "active", "why", "plain_trim", "P_W", "lift_to_power_N_per_W",
 * "power_saving", "set", "evaluations", "trims", "model_evaluations",
 * "wall_s", "from_couple" (when `from_couple` is not NULL). */
cJSON *ft_optimize_result_json(const ft_opt_options *o, const ft_case *c, const ft_opt_result *r,
                               double wall_s, const char *from_couple, int couple_iteration);

/* The free kinematics keys that trim.json's "variables" carries, so that
 * --kinematics reads them back: alpha_mid and the trim-variable names. */
void ft_optimize_free_variables(const ft_opt_options *o, const ft_opt_result *r, cJSON *trim);
/* The free values as --set options ("--set=KEY=VALUEUNIT": no blanks, so
 * $(cat optimum.set) passes each on whole); n < 0 when they do not apply. */
int ft_optimize_set_options(const ft_opt_options *o, const ft_case *c, const ft_opt_result *r,
                            char out[][FT_OPT_ASSIGN_LEN + 8]);
/* Whether trim.json's "variables" carries free key `key` to --kinematics
 * (the kinematics angles phi_max, phi_off, beta, alpha_mid, body pitch). */
int ft_optimize_carried(const char *key);

/* optimize_history.csv's columns: "evaluation", each free key with its SI
 * unit, each trim unknown in degrees, "P_W", "lift_to_power_N_per_W",
 * "objective", "limit_excess_deg", "trim_residual", "trimmed"; an object
 * {"COLUMN": [value per evaluation]}. */
cJSON *ft_optimize_history_json(const ft_opt_options *o, const ft_opt_result *r);
/* optimize_history's columns (evaluation, the free keys with their units,
 * the trim variables in degrees, P_W, lift_to_power_N_per_W, objective,
 * limit_excess_deg, trim_residual, trimmed) and row e: what the CSV file
 * and the JSON table both hold. Returns the column count. */
enum { FT_OPT_HISTORY_COLUMNS = 1 + FT_OPT_MAX_FREE + FT_TRIM_MAX_UNKNOWNS + 6,
       FT_OPT_HISTORY_NAME = 128 };
int ft_optimize_history_columns(const ft_opt_options *o, const ft_opt_result *r,
                                char names[][FT_OPT_HISTORY_NAME]);
void ft_optimize_history_row(const ft_opt_options *o, const ft_opt_result *r, int e, double *row);

#endif
