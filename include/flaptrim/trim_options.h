/* flaptrim/trim_options.h — settings of the trim solver (docs/case-file.md [trim]). */
#ifndef FLAPTRIM_TRIM_OPTIONS_H
#define FLAPTRIM_TRIM_OPTIONS_H

#include "flaptrim/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Trim variables. In symmetric (longitudinal) trim a wing variable is shared
 * by both wings; in full six-equation trim each wing has its own. */
typedef enum {
    FT_TRIM_PHI_MAX = 0, /* flap amplitude            */
    FT_TRIM_PHI_OFF,     /* flap offset               */
    FT_TRIM_BETA,        /* stroke-plane angle        */
    FT_TRIM_ALPHA_MID,   /* mid-stroke angle of attack */
    FT_TRIM_BODY_PITCH,  /* body pitch theta_B (vehicle-wide) */
    FT_TRIM_VAR_COUNT
} ft_trim_var;

const char *ft_trim_var_name(ft_trim_var v); /* "phi_max", ...; NULL if out of range */

typedef enum {
    FT_TRIM_EQ_AUTO = 0,     /* longitudinal unless turning */
    FT_TRIM_EQ_LONGITUDINAL, /* Fx, Fz, My; symmetric wings */
    FT_TRIM_EQ_FULL,         /* all six; per-wing variables */
    FT_TRIM_EQ_COUNT
} ft_trim_equations;

const char *ft_trim_equations_name(ft_trim_equations e);

enum { FT_TRIM_MAX_VARS = 3 };

typedef struct {
    ft_trim_equations equations;
    int n_vars;                        /* always 3 per wing set           */
    ft_trim_var vars[FT_TRIM_MAX_VARS];/* default phi_max, phi_off, beta  */
    int samples;                       /* phases per cycle (default 100)  */
    double tolerance;                  /* on max |normalised residual|    */
    int max_iterations;
    double fd_step;                    /* forward-difference step [rad]   */
    double max_step;                   /* largest Newton step per variable [rad] */
    double phi_sum_limit;              /* phi_max + |phi_off| <= this [rad] */
    double beta_limit;                 /* |beta| <= this [rad]             */
    double body_pitch_limit;           /* |theta_B| <= this [rad]          */
} ft_trim_options;

/* The defaults: the [trim] rows of the key table, their one home (defined
 * in the case layer, src/case/module_defaults.c). */
void ft_trim_options_default(ft_trim_options *opt);

/* What ft_trim_solve and ft_trim_jacobian need of `opt`: FT_OK, or
 * FT_ERANGE / FT_EINVAL with the field's case-file key in err->key. */
ft_status ft_trim_options_check(const ft_trim_options *opt, ft_error *err);

#ifdef __cplusplus
}
#endif
#endif
