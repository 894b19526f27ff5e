/* flaptrim/qs.h — quasi-steady blade-element airloads (docs/theory.md §5).
 *
 * Per spanwise strip at distance r from the hinge, with local air velocity U
 * relative to the strip (wing rotation, body translation and rotation,
 * optional induced inflow) projected on the plane normal to the span:
 *   translational: dF = q c [C_L(alpha) l + C_D(alpha) u] dr,  q = rho |U|^2 / 2
 *   rotational:    dF = -C_rot rho |U| omega_y c^2 dr z_w,     C_rot = pi (3/4 - x0)
 *   added mass:    dF = -d/dt(rho (pi/4) c^2 v_n z_w) dr at mid-chord
 *                  (or its normal part only, Sane & Dickinson 2002)
 * The dissertation's trim model (FT_QS_DISSERTATION) uses whole-wing
 * coefficients, L = 1/2 rho V_tip^2 S r2^2 C_L(alpha) at 75 % span,
 * translational forces only.
 */
#ifndef FLAPTRIM_QS_H
#define FLAPTRIM_QS_H

#include "flaptrim/aero.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    FT_COEF_DEFAULT = 0,   /* C_L = 1.58 sin(2.13 a), C_D = 1.92 - 1.55 cos(2.04 a)      */
    FT_COEF_DICKINSON1999, /* C_L = 0.225 + 1.58 sin(2.13 a - 7.20 deg),
                              C_D = 1.92 - 1.55 cos(2.04 a - 9.82 deg)                  */
    FT_COEF_WANG2004,      /* C_L = 1.2 sin 2a, C_D = 1.4 - cos 2a                        */
    FT_COEF_WHITNEY2010,   /* C_L = 1.8 sin 2a, C_D = 1.9 - 1.5 cos 2a                    */
    FT_COEF_COUNT
} ft_coef_fit;

const char *ft_coef_fit_name(ft_coef_fit fit);

/* Translational coefficients at angle of attack alpha [rad] in [0, pi/2]. */
void ft_coef_eval(ft_coef_fit fit, double alpha, double *cl, double *cd);

typedef enum {
    FT_QS_BLADE_ELEMENT = 0, /* strips, all selected terms           */
    FT_QS_DISSERTATION,      /* whole-wing, translational, 75 % span */
    FT_QS_VARIANT_COUNT
} ft_qs_variant;

const char *ft_qs_variant_name(ft_qs_variant v);

typedef enum { FT_INFLOW_NONE = 0, FT_INFLOW_MOMENTUM, FT_INFLOW_COUNT } ft_inflow_model;

/* Added-mass (non-circulatory) force of a strip, m' = rho pi c^2 / 4:
 * FT_ADDED_MASS_IMPULSE: the 2-D potential-flow result, force and couple
 *   minus the rate of change of the fluid impulse I = m' v_n z_w (and the
 *   angular impulse), so it averages to zero over any periodic cycle;
 * FT_ADDED_MASS_NORMAL: Sane & Dickinson (2002), the normal part
 *   -m' d(v_n)/dt only. */
typedef enum { FT_ADDED_MASS_IMPULSE = 0, FT_ADDED_MASS_NORMAL, FT_ADDED_MASS_COUNT } ft_added_mass_form;

const char *ft_added_mass_form_name(ft_added_mass_form f);

const char *ft_inflow_name(ft_inflow_model m);

typedef struct {
    ft_qs_variant variant;
    ft_coef_fit fit;
    int translational;      /* include translational lift and drag      */
    int rotational;         /* include rotational circulation           */
    int added_mass;         /* include added mass                        */
    ft_added_mass_form added_mass_form;
    ft_inflow_model inflow; /* induced inflow model                      */
    double induced_factor;  /* kappa: w_i multiplier (momentum theory) [-] */
    int strips;             /* spanwise strips (Gauss-Legendre points)   */
} ft_qs_options;

/* Defaults: blade element, default fit, all terms on (impulse added mass),
 * no inflow, 20 strips — the [qs] rows of the key table, their one home
 * (defined in the case layer, src/case/module_defaults.c). */
void ft_qs_options_default(ft_qs_options *opt);

/* What ft_qs_create needs of `opt`: FT_OK, or FT_ERANGE / FT_EINVAL with
 * the field's case-file key in err->key. */
ft_status ft_qs_options_check(const ft_qs_options *opt, ft_error *err);

/* Create a QS model (contract of flaptrim/aero.h); `opt` is required
 * (FT_EINVAL for NULL). */
ft_status ft_qs_create(const ft_qs_options *opt, ft_aero_model **out, ft_error *err);

/* Induced inflow of the last evaluation [m/s] (0 without inflow model). */
double ft_qs_last_inflow(const ft_aero_model *m);

#ifdef __cplusplus
}
#endif
#endif
