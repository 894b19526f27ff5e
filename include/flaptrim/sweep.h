/* flaptrim/sweep.h — trim sweeps with continuation and the flight envelope
 * (docs/theory.md §8.3-8.4).
 *
 * A sweep varies one numeric case-file key over a range; each point is
 * trimmed starting from the previous converged solution (continuation), so
 * the sweep follows one continuous family of trims. Part of the study
 * layer above the case (src/study/, flaptrim/study.h). */
#ifndef FLAPTRIM_SWEEP_H
#define FLAPTRIM_SWEEP_H

#include "flaptrim/case.h"
#include "flaptrim/trim.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { FT_SWEEP_MAX_POINTS = 10000 };

/* "section.key=START:STEP:STOP[ UNIT]" parsed. */
typedef struct {
    char key[128];  /* "flight.speed"            */
    char unit[32];  /* "m/s", or "" (dimensionless) */
    double start, step, stop;
    int n;          /* number of points          */
} ft_sweep_range;

/* Parse a --vary argument; n = floor((stop - start)/step) + 1 (the stop is
 * included when it lies on the grid). FT_EPARSE / FT_ERANGE with a message. */
ft_status ft_sweep_range_parse(const char *text, ft_sweep_range *range, ft_error *err);

/* Value of point i in the range's own unit. */
double ft_sweep_value(const ft_sweep_range *range, int i);

/* One trimmed point, compact. */
typedef struct {
    double value;       /* swept value in the range's unit */
    double value_si;    /* the same in SI (radians for angles) */
    ft_status status;
    int converged, iterations;
    int n;              /* unknowns */
    double x[FT_TRIM_MAX_UNKNOWNS];
    double residual_norm;
    char bound[128];
    ft_mean_loads mean;
    ft_kinematics kinematics;
    ft_flight flight;
} ft_sweep_point;

/* Reports progress: point i of n done (may be NULL). */
typedef void (*ft_sweep_progress)(void *ctx, int i, int n, const ft_sweep_point *p);

/* Trim `base` with `model` at every value of `range` (each applied with
 * ft_case_set, so the same validation as --set; all values are validated
 * before any trim runs). points[] must hold range->n entries. Returns FT_OK
 * when the sweep ran (points may individually fail: see their status), or
 * the error that stopped it. `scratch` is space for one
 * trim (large; the caller allocates it). */
ft_status ft_sweep_run(const ft_case *base, ft_aero_model *model, const ft_sweep_range *range,
                       ft_sweep_point *points, ft_trim_result *scratch,
                       ft_sweep_progress progress, void *progress_ctx, ft_error *err);

/* The case at point i of `range`: `base` with the value set (checked as a
 * --set is) and, when `prev` is a converged point, its trim variables as
 * the starting guess (continuation). `value_si` (may be NULL) receives the
 * value in SI. For sweeps whose points another solver trims (coupled). */
ft_status ft_sweep_case_at(const ft_case *base, const ft_sweep_range *range, int i,
                           const ft_sweep_point *prev, ft_case *out, double *value_si,
                           ft_error *err);

/* Largest value of `key` (starting at the case's value, increasing by
 * `step` SI units until a trim fails, then bisecting to `tolerance`) at which
 * the vehicle trims within the kinematic limits. `last` receives the trim at
 * the largest value; `why` the reason the next value failed (the binding
 * limit, or the solver's message). */
typedef struct {
    double value_si;       /* largest trimmable value (SI)            */
    double failed_si;      /* smallest failing value found (SI)       */
    int found_failure;     /* 0 if the search reached `max` trimmed   */
    int trims;             /* trims run                               */
    char why[512];
    ft_sweep_point last;
} ft_envelope_result;

ft_status ft_envelope_search(const ft_case *base, ft_aero_model *model, const char *key,
                             double step_si, double max_si, double tolerance_si,
                             ft_envelope_result *result, ft_trim_result *scratch,
                             ft_sweep_progress progress, void *progress_ctx, ft_error *err);

#ifdef __cplusplus
}
#endif
#endif
