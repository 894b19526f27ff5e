/* flaptrim/validate_report.h — the validation cases of flaptrim/validate.h
 * run one by one and written up as `flaptrim validate` writes them:
 * DIR/report.md (every check against its reference and tolerance, each
 * case's own table, the plots), PNG plots and DIR/results.json
 * (docs/validation.md). The library prints nothing: between cases the
 * caller reports progress from ft_validate_report_checks. */
#ifndef FLAPTRIM_VALIDATE_REPORT_H
#define FLAPTRIM_VALIDATE_REPORT_H

#include "flaptrim/output.h"
#include "flaptrim/status.h"
#include "flaptrim/validate.h"

/* The cases, in report order: 0 "sphere", 1 "wing", 2 "hover",
 * 3 "convergence", 4 "insect". */
enum { FT_VALIDATE_NCASES = 5 };

/* Name of case k; NULL when k is out of range. */
const char *ft_validate_case_name(int k);

/* Index of the case called `name`, or -1. */
int ft_validate_case_find(const char *name);

typedef struct ft_validate_report ft_validate_report;

/* A report of cases run with options `o` (copied; its insect_case and
 * progress_ctx are borrowed for the report's life). FT_ENOMEM. */
ft_status ft_validate_report_create(const ft_validate_options *o, ft_validate_report **out,
                                    ft_error *err);

void ft_validate_report_destroy(ft_validate_report **r);

/* Run case k (its ft_validate_* function of flaptrim/validate.h) into the
 * report. Errors: FT_EINVAL (k out of range), those of the case. */
ft_status ft_validate_report_run(ft_validate_report *r, int k, ft_error *err);

/* Checks and wall time of case k; NULL and 0 when it has not run. */
const ft_validate_checks *ft_validate_report_checks(const ft_validate_report *r, int k);
double ft_validate_report_seconds(const ft_validate_report *r, int k);

/* Into `set`: the plots of the cases run, DIR/report.md and
 * DIR/results.json ({"level", "cases": {NAME: {"pass", "wall_time_s",
 * "checks"}}, "pass"}). `command` and `version` are quoted in report.md's
 * first lines ("Generated <UTC time> by `command` (flaptrim version ...").
 * *all_pass: every check of every case run passed. `json_text` (may be
 * NULL) receives the text of results.json (free() it). */
ft_status ft_validate_report_write(const ft_validate_report *r, ft_output_set *set, const char *dir,
                                   const char *command, const char *version, int *all_pass,
                                   char **json_text, ft_error *err);

#endif
