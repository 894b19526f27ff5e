/* The case-file key table and the typed parsers behind it (case/case_keys.h).
 *
 * To add a key: add one entry below. Its default text is the one home of the
 * default: ft_case_keys_defaults applies it as if it were written in a case
 * file, and ft_case_default and the modules' *_options_default take their
 * values from there. tests/case/test_case.c checks that the range text and the
 * enum choices agree with the code.
 */
#include "case/case_keys.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case/suggest.h"

#define DEG FT_UNITS_DEG
#define N_OF(a) ((int)(sizeof(a) / sizeof((a)[0])))

/* Longest list any key accepts (the chord table). */
enum { LIST_MAX = FT_CHORD_TABLE_MAX };

/* ---- storage helpers used by the table ------------------------------- */

/* Enum fields are stored through their own type (an enum's size and
 * signedness are implementation-defined), one accessor triple per enum. */
#define ENUM_ACCESS(tag, type, name_fn)                                           \
    static const char *tag##_choice(int i) { return name_fn((type)i); }            \
    static void tag##_put(void *field, int v) { *(type *)field = (type)v; }       \
    static int tag##_get(const void *field) { return (int)*(const type *)field; }

ENUM_ACCESS(planform, ft_planform_kind, ft_planform_name)
ENUM_ACCESS(law, ft_law_kind, ft_law_name)
ENUM_ACCESS(variant, ft_qs_variant, ft_qs_variant_name)
ENUM_ACCESS(fit, ft_coef_fit, ft_coef_fit_name)
ENUM_ACCESS(inflow, ft_inflow_model, ft_inflow_name)
ENUM_ACCESS(added_mass_form, ft_added_mass_form, ft_added_mass_form_name)
ENUM_ACCESS(equations, ft_trim_equations, ft_trim_equations_name)
ENUM_ACCESS(hf_solver, ft_hf_solver, ft_hf_solver_name)
ENUM_ACCESS(fft_plan, ft_ns_fft_effort, ft_ns_fft_effort_name)
ENUM_ACCESS(scheme, ft_ns_scheme, ft_ns_scheme_name)
ENUM_ACCESS(precision, ft_ns_precision, ft_ns_precision_name)
ENUM_ACCESS(symmetry, ft_cfd_symmetry, ft_cfd_symmetry_name)
ENUM_ACCESS(qref, ft_qref_mode, ft_qref_mode_name)
ENUM_ACCESS(eta_rule, ft_eta_rule, ft_eta_rule_name)

static const char *trim_var_choice(int i) { return ft_trim_var_name((ft_trim_var)i); }

static int leading_finite(const double *v, int cap)
{
    int n = 0;
    while (n < cap && isfinite(v[n]))
        n++;
    return n;
}

/* Chord table: unused entries are NaN so that ft_case_check can tell the
 * lengths of chord_eta and chord_values apart (both share table_n, which is
 * the longer of the two until the check has made them agree). */
static void put_chord_list(void *base, size_t offset, const double *v, int n)
{
    ft_case *c = base;
    double *a = (double *)((char *)base + offset);
    for (int i = 0; i < FT_CHORD_TABLE_MAX; i++)
        a[i] = i < n ? v[i] : NAN;
    ft_wing_spec *w = &c->vehicle.wing;
    int ne = leading_finite(w->table_eta, FT_CHORD_TABLE_MAX);
    int nc = leading_finite(w->table_chord, FT_CHORD_TABLE_MAX);
    w->table_n = ne > nc ? ne : nc;
}

/* Fourier coefficients: missing harmonics are zero, and n_harmonics is the
 * longest list given (all six default to one harmonic), so a shorter list
 * set later only pads with zeros. */
static void put_fourier_list(void *base, size_t offset, const double *v, int n)
{
    ft_wing_motion *m = base;
    double *a = (double *)((char *)base + offset);
    for (int i = 0; i < FT_FOURIER_MAX; i++)
        a[i] = i < n ? v[i] : 0.0;
    if (n > m->n_harmonics)
        m->n_harmonics = n;
}

/* [cfd] lists with their own counts: dst[0..cap) = v then zeros. */
static void put_counted(double *dst, int *count, int cap, const double *v, int n)
{
    for (int i = 0; i < cap; i++)
        dst[i] = i < n ? v[i] : 0.0;
    *count = n;
}

static void put_field_phases(void *base, size_t offset, const double *v, int n)
{
    ft_cfd_options *o = &((ft_case *)base)->cfd;
    (void)offset;
    put_counted(o->field_phases, &o->n_field_phases, FT_CFD_FIELD_PHASES_MAX, v, n);
}

static void put_inflow_planes(void *base, size_t offset, const double *v, int n)
{
    ft_cfd_options *o = &((ft_case *)base)->cfd;
    (void)offset;
    put_counted(o->inflow_planes, &o->n_inflow_planes, FT_CFD_INFLOW_PLANES_MAX, v, n);
}

static void put_trim_vars(ft_case *c, const int *choices, int n)
{
    c->trim.n_vars = n;
    for (int i = 0; i < n && i < FT_TRIM_MAX_VARS; i++)
        c->trim.vars[i] = (ft_trim_var)choices[i];
}

/* ---- the table --------------------------------------------------------- */

#define INFO(sec, key, unit, example, def, range, doc) \
    .info = {sec, key, unit, example, def, range, doc}
#define CASE_FIELD(f) .scope = FT_SCOPE_CASE, .offset = offsetof(ft_case, f)
#define WING_FIELD(f) .scope = FT_SCOPE_WING, .offset = offsetof(ft_wing_motion, f)
#define NUMBER(d) .type = FT_KEY_NUMBER, .dim = (d)
#define INTEGER .type = FT_KEY_INTEGER
#define BOOL .type = FT_KEY_BOOL
#define RANGE(lo, hi, op) .min = (lo), .max = (hi), .open = (op)
#define ENUM(tag, count)                                                             \
    .type = FT_KEY_ENUM, .n_choices = (count), .choice = tag##_choice, .put_enum = tag##_put, \
    .get_enum = tag##_get
#define CHORD_LIST(f)                                                                  \
    .type = FT_KEY_LIST, .dim = FT_DIM_NONE, CASE_FIELD(f), .capacity = FT_CHORD_TABLE_MAX, \
    .put_list = put_chord_list
#define FOURIER_LIST(d, f)                                                             \
    .type = FT_KEY_LIST, .dim = (d), WING_FIELD(f), .capacity = FT_FOURIER_MAX,           \
    .put_list = put_fourier_list

static const ft_case_key table[] = {
    /* [vehicle] */
    {INFO("vehicle", "mass", "kg", "1.11 mg", "1.11 mg", "(0, 10 kg]",
          "Total mass of the vehicle."),
     NUMBER(FT_DIM_MASS), CASE_FIELD(vehicle.mass), RANGE(0.0, 10.0, FT_LO_OPEN)},
    {INFO("vehicle", "gravity", "m/s^2", "9.81 m/s^2", "9.81 m/s^2", "(0, 100 m/s^2]",
          "Gravitational acceleration."),
     NUMBER(FT_DIM_ACCELERATION), CASE_FIELD(vehicle.gravity), RANGE(0.0, 100.0, FT_LO_OPEN)},
    {INFO("vehicle", "inertia_xx", "kg*m^2", "2.5e-12 kg*m^2", "0 kg*m^2", "[0, 1 kg*m^2]",
          "Roll moment of inertia about the CG; 0 derives it from the body ellipsoid."),
     NUMBER(FT_DIM_INERTIA), CASE_FIELD(vehicle.inertia[0]), RANGE(0.0, 1.0, 0)},
    {INFO("vehicle", "inertia_yy", "kg*m^2", "4.5e-12 kg*m^2", "0 kg*m^2", "[0, 1 kg*m^2]",
          "Pitch moment of inertia about the CG; 0 derives it from the body ellipsoid."),
     NUMBER(FT_DIM_INERTIA), CASE_FIELD(vehicle.inertia[1]), RANGE(0.0, 1.0, 0)},
    {INFO("vehicle", "inertia_zz", "kg*m^2", "4.5e-12 kg*m^2", "0 kg*m^2", "[0, 1 kg*m^2]",
          "Yaw moment of inertia about the CG; 0 derives it from the body ellipsoid."),
     NUMBER(FT_DIM_INERTIA), CASE_FIELD(vehicle.inertia[2]), RANGE(0.0, 1.0, 0)},

    /* [wing] */
    {INFO("wing", "planform", "", "blowfly", "drosophila",
          "drosophila|blowfly|ellipse|rectangle|table",
          "Chord distribution along the span; table takes chord_eta and chord_values."),
     ENUM(planform, FT_PLANFORM_COUNT), CASE_FIELD(vehicle.wing.kind)},
    {INFO("wing", "length", "m", "3 mm", "3 mm", "(0, 1 m]",
          "Wing length R from the hinge to the tip."),
     NUMBER(FT_DIM_LENGTH), CASE_FIELD(vehicle.wing.length), RANGE(0.0, 1.0, FT_LO_OPEN)},
    {INFO("wing", "aspect_ratio", "-", "2.8", "2.8", "[1, 30]",
          "Aspect ratio R / mean chord of one wing (R^2 / S)."),
     NUMBER(FT_DIM_NONE), CASE_FIELD(vehicle.wing.aspect_ratio), RANGE(1.0, 30.0, 0)},
    {INFO("wing", "root_offset", "m", "0.75 mm", "0 mm", "[0, 1 m)",
          "Distance r0 from the hinge to the wing root along the span; less than length."),
     NUMBER(FT_DIM_LENGTH), CASE_FIELD(vehicle.wing.root_offset), RANGE(0.0, 1.0, FT_HI_OPEN)},
    {INFO("wing", "pitch_axis", "-", "0.25", "0.25", "[0, 1]",
          "Pitch axis position as a fraction of the chord behind the leading edge."),
     NUMBER(FT_DIM_NONE), CASE_FIELD(vehicle.wing.pitch_axis), RANGE(0.0, 1.0, 0)},
    {INFO("wing", "thickness", "m", "0.02 mm", "0 mm", "[0, 0.1 m]",
          "Plate thickness for CFD masks; 0 lets the solver decide."),
     NUMBER(FT_DIM_LENGTH), CASE_FIELD(vehicle.wing.thickness), RANGE(0.0, 0.1, 0)},
    {INFO("wing", "chord_eta", "-", "0, 0.5, 1", "", "[0, 1]",
          "Table planform: span stations eta = (r - r0)/(R - r0), from 0 to 1, increasing."),
     CHORD_LIST(vehicle.wing.table_eta), RANGE(0.0, 1.0, 0)},
    {INFO("wing", "chord_values", "-", "0.6, 1, 0.4", "", "[0, inf)",
          "Table planform: relative chord at each chord_eta, scaled to meet aspect_ratio."),
     CHORD_LIST(vehicle.wing.table_chord), RANGE(0.0, HUGE_VAL, FT_HI_OPEN)},
    {INFO("wing", "hinge_x", "m", "0.3 mm", "0.3 mm", "[-1, 1 m]",
          "Right-wing hinge ahead of the CG (body x)."),
     NUMBER(FT_DIM_LENGTH), CASE_FIELD(vehicle.hinge[0]), RANGE(-1.0, 1.0, 0)},
    {INFO("wing", "hinge_y", "m", "1 mm", "1.0 mm", "[0, 1 m]",
          "Right-wing hinge to the right of the CG (body y); the left wing mirrors it."),
     NUMBER(FT_DIM_LENGTH), CASE_FIELD(vehicle.hinge[1]), RANGE(0.0, 1.0, 0)},
    {INFO("wing", "hinge_z", "m", "-0.4 mm", "-0.4 mm", "[-1, 1 m]",
          "Right-wing hinge below the CG (body z is down, so above the CG is negative)."),
     NUMBER(FT_DIM_LENGTH), CASE_FIELD(vehicle.hinge[2]), RANGE(-1.0, 1.0, 0)},

    /* [body] */
    {INFO("body", "length", "m", "3.2 mm", "3.2 mm", "(0, 1 m]",
          "Length of the ellipsoidal body along body x."),
     NUMBER(FT_DIM_LENGTH), CASE_FIELD(vehicle.body.length), RANGE(0.0, 1.0, FT_LO_OPEN)},
    {INFO("body", "diameter", "m", "1.28 mm", "1.28 mm", "(0, 1 m]",
          "Diameter of the ellipsoidal body."),
     NUMBER(FT_DIM_LENGTH), CASE_FIELD(vehicle.body.diameter), RANGE(0.0, 1.0, FT_LO_OPEN)},
    {INFO("body", "center_x", "m", "-0.2 mm", "0 mm", "[-1, 1 m]",
          "Body centre ahead of the CG (body x)."),
     NUMBER(FT_DIM_LENGTH), CASE_FIELD(vehicle.body.center[0]), RANGE(-1.0, 1.0, 0)},
    {INFO("body", "center_z", "m", "0.1 mm", "0 mm", "[-1, 1 m]",
          "Body centre below the CG (body z)."),
     NUMBER(FT_DIM_LENGTH), CASE_FIELD(vehicle.body.center[2]), RANGE(-1.0, 1.0, 0)},
    {INFO("body", "aerodynamics", "", "true", "false", "true|false",
          "Include the body's aerodynamic forces in the trim."),
     BOOL, CASE_FIELD(vehicle.body.aerodynamics), RANGE(0.0, 1.0, 0)},

    /* [kinematics]: frequency is vehicle-wide, the rest per wing */
    {INFO("kinematics", "frequency", "Hz", "200 Hz", "200 Hz", "(0, 100 kHz]",
          "Flapping frequency, shared by both wings."),
     NUMBER(FT_DIM_FREQUENCY), CASE_FIELD(kinematics.frequency), RANGE(0.0, 1e5, FT_LO_OPEN)},
    {INFO("kinematics", "law", "", "fourier", "standard", "standard|fourier|sweep",
          "Motion law: cosine flap with tanh pitch, Fourier series, or one constant-rate sweep."),
     ENUM(law, FT_LAW_COUNT), WING_FIELD(law)},
    {INFO("kinematics", "phi_max", "rad", "60 deg", "45 deg", "(0, 90 deg]",
          "Flap amplitude (half the stroke angle)."),
     NUMBER(FT_DIM_ANGLE), WING_FIELD(phi_max), RANGE(0.0, 90 * DEG, FT_LO_OPEN)},
    {INFO("kinematics", "phi_off", "rad", "5 deg", "0 deg", "[-90, 90 deg]",
          "Flap offset, positive toward the tail."),
     NUMBER(FT_DIM_ANGLE), WING_FIELD(phi_off), RANGE(-90 * DEG, 90 * DEG, 0)},
    {INFO("kinematics", "beta", "rad", "10 deg", "0 deg", "[-90, 90 deg]",
          "Stroke-plane angle, positive tilting the plane forward."),
     NUMBER(FT_DIM_ANGLE), WING_FIELD(beta), RANGE(-90 * DEG, 90 * DEG, 0)},
    {INFO("kinematics", "alpha_mid", "rad", "45 deg", "40 deg", "[0, 90 deg]",
          "Standard law: geometric angle of attack at mid-stroke."),
     NUMBER(FT_DIM_ANGLE), WING_FIELD(alpha_mid), RANGE(0.0, 90 * DEG, 0)},
    {INFO("kinematics", "pitch_sharpness", "-", "2.7", "2.7", "(0, 50]",
          "Standard law: C of the tanh pitch law; large values give quick rotations."),
     NUMBER(FT_DIM_NONE), WING_FIELD(pitch_sharpness), RANGE(0.0, 50.0, FT_LO_OPEN)},
    {INFO("kinematics", "flap_cos", "-", "1, 0, 0.1", "1", "[-10, 10]",
          "Fourier law: cosine coefficients of the flap angle in units of phi_max."),
     FOURIER_LIST(FT_DIM_NONE, flap_cos), RANGE(-10.0, 10.0, 0)},
    {INFO("kinematics", "flap_sin", "-", "0, 0.05", "0", "[-10, 10]",
          "Fourier law: sine coefficients of the flap angle in units of phi_max."),
     FOURIER_LIST(FT_DIM_NONE, flap_sin), RANGE(-10.0, 10.0, 0)},
    {INFO("kinematics", "pitch_mean", "rad", "90 deg", "90 deg", "[-180, 180 deg]",
          "Fourier law: mean signed pitch angle psi; sweep law: the constant pitch."),
     NUMBER(FT_DIM_ANGLE), WING_FIELD(pitch_mean), RANGE(-180 * DEG, 180 * DEG, 0)},
    {INFO("kinematics", "pitch_cos", "rad", "0, 5 deg", "0 deg", "[-180, 180 deg]",
          "Fourier law: cosine coefficients of the pitch angle."),
     FOURIER_LIST(FT_DIM_ANGLE, pitch_cos), RANGE(-180 * DEG, 180 * DEG, 0)},
    {INFO("kinematics", "pitch_sin", "rad", "-50, 0, -5 deg", "-50 deg", "[-180, 180 deg]",
          "Fourier law: sine coefficients of the pitch angle."),
     FOURIER_LIST(FT_DIM_ANGLE, pitch_sin), RANGE(-180 * DEG, 180 * DEG, 0)},
    {INFO("kinematics", "deviation_mean", "rad", "2 deg", "0 deg", "[-90, 90 deg]",
          "Fourier law: mean stroke deviation, positive above the stroke plane."),
     NUMBER(FT_DIM_ANGLE), WING_FIELD(dev_mean), RANGE(-90 * DEG, 90 * DEG, 0)},
    {INFO("kinematics", "deviation_cos", "rad", "0, 10 deg", "0 deg", "[-90, 90 deg]",
          "Fourier law: cosine coefficients of the stroke deviation."),
     FOURIER_LIST(FT_DIM_ANGLE, dev_cos), RANGE(-90 * DEG, 90 * DEG, 0)},
    {INFO("kinematics", "deviation_sin", "rad", "0, 5 deg", "0 deg", "[-90, 90 deg]",
          "Fourier law: sine coefficients of the stroke deviation."),
     FOURIER_LIST(FT_DIM_ANGLE, dev_sin), RANGE(-90 * DEG, 90 * DEG, 0)},

    /* [flight] */
    {INFO("flight", "speed", "m/s", "1.5 m/s", "0 m/s", "[0, 100 m/s]",
          "Flight speed relative to still air; 0 is hover."),
     NUMBER(FT_DIM_VELOCITY), CASE_FIELD(flight.speed), RANGE(0.0, 100.0, 0)},
    {INFO("flight", "path_angle", "rad", "5 deg", "0 deg", "[-90, 90 deg]",
          "Flight-path angle, positive climbing."),
     NUMBER(FT_DIM_ANGLE), CASE_FIELD(flight.path_angle), RANGE(-90 * DEG, 90 * DEG, 0)},
    {INFO("flight", "heading", "rad", "30 deg", "0 deg", "[-360, 360 deg]",
          "Heading at t = 0, clockwise from north."),
     NUMBER(FT_DIM_ANGLE), CASE_FIELD(flight.heading), RANGE(-360 * DEG, 360 * DEG, 0)},
    {INFO("flight", "turn_rate", "rad/s", "90 deg/s", "0 deg/s", "[-100000, 100000 deg/s]",
          "Turn rate about the vertical, positive turning right."),
     NUMBER(FT_DIM_ANGULAR_RATE), CASE_FIELD(flight.turn_rate),
     RANGE(-1e5 * DEG, 1e5 * DEG, 0)},
    {INFO("flight", "roll_fraction", "-", "0.5", "1", "[0, 1.5]",
          "Bank angle as a fraction of the coordinated-turn bank atan(V psi_dot / g)."),
     NUMBER(FT_DIM_NONE), CASE_FIELD(flight.roll_fraction), RANGE(0.0, 1.5, 0)},
    {INFO("flight", "body_pitch", "rad", "10 deg", "0 deg", "[-90, 90 deg]",
          "Body pitch angle (initial guess when it is a trim variable)."),
     NUMBER(FT_DIM_ANGLE), CASE_FIELD(flight.body_pitch), RANGE(-90 * DEG, 90 * DEG, 0)},

    /* [air] */
    {INFO("air", "density", "kg/m^3", "1.225 kg/m^3", "1.225 kg/m^3", "(0, 2000 kg/m^3]",
          "Air density."),
     NUMBER(FT_DIM_DENSITY), CASE_FIELD(flight.air.density), RANGE(0.0, 2000.0, FT_LO_OPEN)},
    {INFO("air", "viscosity", "m^2/s", "1.46e-5 m^2/s", "1.46e-5 m^2/s", "(0, 1 m^2/s]",
          "Kinematic viscosity of the air."),
     NUMBER(FT_DIM_KINEMATIC_VISCOSITY), CASE_FIELD(flight.air.kinematic_viscosity),
     RANGE(0.0, 1.0, FT_LO_OPEN)},
    {INFO("air", "sound_speed", "m/s", "343 m/s", "343 m/s", "(0, 10000 m/s]",
          "Speed of sound, for Mach numbers."),
     NUMBER(FT_DIM_VELOCITY), CASE_FIELD(flight.air.sound_speed),
     RANGE(0.0, 10000.0, FT_LO_OPEN)},

    /* [qs] */
    {INFO("qs", "model", "", "dissertation", "blade_element", "blade_element|dissertation",
          "Quasi-steady model: spanwise strips, or the dissertation's whole-wing model."),
     ENUM(variant, FT_QS_VARIANT_COUNT), CASE_FIELD(qs.variant)},
    {INFO("qs", "coefficients", "", "dickinson1999", "default",
          "default|dickinson1999|wang2004|whitney2010",
          "Fit of the translational lift and drag coefficients."),
     ENUM(fit, FT_COEF_COUNT), CASE_FIELD(qs.fit)},
    {INFO("qs", "translational", "", "true", "true", "true|false",
          "Include translational lift and drag."),
     BOOL, CASE_FIELD(qs.translational), RANGE(0.0, 1.0, 0)},
    {INFO("qs", "rotational", "", "false", "true", "true|false",
          "Include the rotational circulation force."),
     BOOL, CASE_FIELD(qs.rotational), RANGE(0.0, 1.0, 0)},
    {INFO("qs", "added_mass", "", "false", "true", "true|false", "Include added-mass forces."),
     BOOL, CASE_FIELD(qs.added_mass), RANGE(0.0, 1.0, 0)},
    {INFO("qs", "added_mass_form", "", "normal", "impulse", "impulse|normal",
          "Added mass as the full potential-flow impulse, or its normal part only."),
     ENUM(added_mass_form, FT_ADDED_MASS_COUNT), CASE_FIELD(qs.added_mass_form)},
    {INFO("qs", "inflow", "", "momentum", "none", "none|momentum",
          "Induced inflow model."),
     ENUM(inflow, FT_INFLOW_COUNT), CASE_FIELD(qs.inflow)},
    {INFO("qs", "induced_factor", "-", "1.15", "1", "[0.5, 3]",
          "Multiplier kappa of the momentum-theory induced velocity."),
     NUMBER(FT_DIM_NONE), CASE_FIELD(qs.induced_factor), RANGE(0.5, 3.0, 0)},
    {INFO("qs", "strips", "-", "40", "20", "[1, 1000]",
          "Number of spanwise strips (Gauss-Legendre points)."),
     INTEGER, CASE_FIELD(qs.strips), RANGE(1.0, 1000.0, 0)},

    /* [trim] */
    {INFO("trim", "equations", "", "full", "auto", "auto|longitudinal|full",
          "Equations to trim: longitudinal unless turning, three longitudinal, or all six."),
     ENUM(equations, FT_TRIM_EQ_COUNT), CASE_FIELD(trim.equations)},
    {INFO("trim", "variables", "", "phi_max, alpha_mid, beta", "phi_max, phi_off, beta",
          "3 of phi_max|phi_off|beta|alpha_mid|body_pitch",
          "Three distinct trim variables."),
     .type = FT_KEY_NAMES, .capacity = FT_TRIM_MAX_VARS, .n_choices = FT_TRIM_VAR_COUNT,
     .choice = trim_var_choice, .put_names = put_trim_vars},
    {INFO("trim", "samples", "-", "200", "100", "[8, 100000]",
          "Phases per flapping cycle for cycle averages."),
     INTEGER, CASE_FIELD(trim.samples), RANGE(8.0, 100000.0, 0)},
    {INFO("trim", "tolerance", "-", "1e-8", "1e-10", "(0, 1)",
          "Convergence tolerance on the largest normalised residual."),
     NUMBER(FT_DIM_NONE), CASE_FIELD(trim.tolerance), RANGE(0.0, 1.0, FT_LO_OPEN | FT_HI_OPEN)},
    {INFO("trim", "max_iterations", "-", "100", "50", "[1, 10000]",
          "Most Newton iterations before giving up."),
     INTEGER, CASE_FIELD(trim.max_iterations), RANGE(1.0, 10000.0, 0)},
    {INFO("trim", "fd_step", "rad", "0.001 deg", "0.01 deg", "(0, 5 deg]",
          "Forward-difference step of the Jacobian."),
     NUMBER(FT_DIM_ANGLE), CASE_FIELD(trim.fd_step), RANGE(0.0, 5 * DEG, FT_LO_OPEN)},
    {INFO("trim", "max_step", "rad", "5 deg", "10 deg", "(0, 90 deg]",
          "Largest Newton step per variable."),
     NUMBER(FT_DIM_ANGLE), CASE_FIELD(trim.max_step), RANGE(0.0, 90 * DEG, FT_LO_OPEN)},
    {INFO("trim", "phi_sum_limit", "rad", "80 deg", "90 deg", "(0, 180 deg]",
          "Bound on phi_max + |phi_off| during the trim."),
     NUMBER(FT_DIM_ANGLE), CASE_FIELD(trim.phi_sum_limit), RANGE(0.0, 180 * DEG, FT_LO_OPEN)},
    {INFO("trim", "beta_limit", "rad", "60 deg", "70 deg", "(0, 90 deg]",
          "Bound on |beta| during the trim."),
     NUMBER(FT_DIM_ANGLE), CASE_FIELD(trim.beta_limit), RANGE(0.0, 90 * DEG, FT_LO_OPEN)},
    {INFO("trim", "body_pitch_limit", "rad", "45 deg", "60 deg", "(0, 90 deg]",
          "Bound on |body_pitch| during the trim."),
     NUMBER(FT_DIM_ANGLE), CASE_FIELD(trim.body_pitch_limit),
     RANGE(0.0, 90 * DEG, FT_LO_OPEN)},

    /* [cfd] (units: wing length R, flapping period 1/f) */
    {INFO("cfd", "nx", "-", "128", "0", "[0, 4096]",
          "Grid points along body x (>= 8); 0: box length over c/points_per_chord, an FFT size."),
     INTEGER, CASE_FIELD(cfd.n[0]), RANGE(0.0, 4096.0, 0)},
    {INFO("cfd", "ny", "-", "128", "0", "[0, 4096]",
          "Grid points along body y (>= 8); 0: box length over c/points_per_chord, an FFT size."),
     INTEGER, CASE_FIELD(cfd.n[1]), RANGE(0.0, 4096.0, 0)},
    {INFO("cfd", "nz", "-", "128", "0", "[0, 4096]",
          "Grid points along body z (>= 8); 0: box length over c/points_per_chord, an FFT size."),
     INTEGER, CASE_FIELD(cfd.n[2]), RANGE(0.0, 4096.0, 0)},
    {INFO("cfd", "box_x", "-", "4", "0", "[0, 100]",
          "Box length along body x in wing lengths R; 0: from the swept volume and clearance."),
     NUMBER(FT_DIM_NONE), CASE_FIELD(cfd.box[0]), RANGE(0.0, 100.0, 0)},
    {INFO("cfd", "box_y", "-", "4", "0", "[0, 100]",
          "Box length along body y in wing lengths R; 0: from the swept volume and clearance."),
     NUMBER(FT_DIM_NONE), CASE_FIELD(cfd.box[1]), RANGE(0.0, 100.0, 0)},
    {INFO("cfd", "box_z", "-", "4", "0", "[0, 100]",
          "Box length along body z in wing lengths R; 0: from the swept volume and clearance."),
     NUMBER(FT_DIM_NONE), CASE_FIELD(cfd.box[2]), RANGE(0.0, 100.0, 0)},
    {INFO("cfd", "points_per_chord", "-", "10", "6.5", "(0, 200]",
          "Grid points per mean chord c of an automatic grid (nx = ny = nz = 0)."),
     NUMBER(FT_DIM_NONE), CASE_FIELD(cfd.points_per_chord), RANGE(0.0, 200.0, FT_LO_OPEN)},
    {INFO("cfd", "clearance", "-", "2", "1.5", "[0, 20]",
          "Automatic box: gap [R] from the volume the wings sweep to each sponge layer."),
     NUMBER(FT_DIM_NONE), CASE_FIELD(cfd.clearance), RANGE(0.0, 20.0, 0)},
    {INFO("cfd", "levels", "-", "3", "1", "[1, 3]",
          "Grids the case runs on, refined by level_ratio; >= 2: extrapolated loads and error bars."),
     INTEGER, CASE_FIELD(cfd_levels.levels), RANGE(1.0, 3.0, 0)},
    {INFO("cfd", "level_ratio", "-", "2", "1.5", "[1.5, 2]",
          "Refinement ratio between levels: 1.5 or 2."),
     NUMBER(FT_DIM_NONE), CASE_FIELD(cfd_levels.ratio), RANGE(1.5, 2.0, 0)},
    {INFO("cfd", "eta_rule", "", "fixed", "k_eta", "fixed|k_eta|linear",
          "C_eta on finer levels: fixed, k_eta (C_eta ~ dx^2, sqrt(nu C_eta)/dx fixed) or linear."),
     ENUM(eta_rule, FT_ETA_RULE_COUNT), CASE_FIELD(cfd_levels.eta_rule)},
    {INFO("cfd", "formal_order", "-", "2", "1", "(0, 4]",
          "Order assumed with two levels (1: the penalized plate's, docs/validation.md)."),
     NUMBER(FT_DIM_NONE), CASE_FIELD(cfd_levels.rich.p_formal), RANGE(0.0, 4.0, FT_LO_OPEN)},
    {INFO("cfd", "mask_thickness", "-", "2", "1", "(0, 8]",
          "Wing plate thickness in grid spacings, when wing.thickness is 0."),
     NUMBER(FT_DIM_NONE), CASE_FIELD(cfd.mask_thickness), RANGE(0.0, 8.0, FT_LO_OPEN)},
    {INFO("cfd", "mask_smoothing", "-", "1", "0.5", "(0, 4]",
          "Half-width of the smoothed edge of the wing and body masks, in grid spacings."),
     NUMBER(FT_DIM_NONE), CASE_FIELD(cfd.mask_smoothing), RANGE(0.0, 4.0, FT_LO_OPEN)},
    {INFO("cfd", "c_eta", "-", "1e-3", "0.002", "(0, 1]",
          "Penalization constant C_eta in flapping periods (smaller is stiffer); used when "
          "leak = 0, and giving it without leak sets leak = 0."),
     NUMBER(FT_DIM_NONE), CASE_FIELD(cfd.c_eta), RANGE(0.0, 1.0, FT_LO_OPEN)},
    {INFO("cfd", "leak", "-", "0.005", "0.01", "[0, 0.5]",
          "> 0: C_eta at each grid such that the wing plate leaks this fraction of the wing "
          "speed at r2 (w/U ~ C_eta U dC_p/2t, docs/theory.md 9), overriding c_eta; finer "
          "levels follow eta_rule from the coarsest. 0: c_eta as given. Not with c_eta."),
     NUMBER(FT_DIM_NONE), CASE_FIELD(cfd.leak), RANGE(0.0, 0.5, 0)},
    {INFO("cfd", "cfl", "-", "0.1", "0.2", "(0, 1]", "CFL number of the time step."),
     NUMBER(FT_DIM_NONE), CASE_FIELD(cfd.cfl), RANGE(0.0, 1.0, FT_LO_OPEN)},
    {INFO("cfd", "scheme", "", "ab2", "rk3_split", "ab2|ab2_split|rk3_split",
          "Time scheme: ab2 keeps the penalization explicit (dt <= 0.9 c_eta); ab2_split "
          "integrates it exactly, so dt is set by the CFL alone (first order); rk3_split "
          "splits it symmetrically around an RK3 step (second order, stable to CFL 0.6; "
          "docs/theory.md 10.4)."),
     ENUM(scheme, FT_NS_SCHEME_COUNT), CASE_FIELD(cfd.scheme)},
    {INFO("cfd", "precision", "", "single", "double", "double|single",
          "Floating point of the solver's fields and FFTs: single halves their memory; loads, "
          "sums and outputs stay double (docs/theory.md 10.11)."),
     ENUM(precision, FT_NS_PRECISION_COUNT), CASE_FIELD(cfd.precision)},
    {INFO("cfd", "symmetry", "", "none", "auto", "auto|none",
          "auto: a case mirror-symmetric about the body x-z plane (no turn, no sideslip, equal "
          "wing kinematics) runs on the half box at about half the cost (docs/theory.md 9); "
          "none: always the full box."),
     ENUM(symmetry, FT_CFD_SYMMETRY_COUNT), CASE_FIELD(cfd.symmetry)},
    {INFO("cfd", "sponge", "-", "0.5", "0.3", "[0, 10]",
          "Thickness of the vorticity sponge at the box faces in wing lengths; 0 is none."),
     NUMBER(FT_DIM_NONE), CASE_FIELD(cfd.sponge), RANGE(0.0, 10.0, 0)},
    {INFO("cfd", "c_sponge", "-", "0.1", "0.05", "(0, 10]",
          "Sponge time constant in flapping periods."),
     NUMBER(FT_DIM_NONE), CASE_FIELD(cfd.c_sponge), RANGE(0.0, 10.0, FT_LO_OPEN)},
    {INFO("cfd", "min_cycles", "-", "3", "2", "[1, 1000]",
          "Flapping cycles run before periodicity is judged."),
     INTEGER, CASE_FIELD(cfd.min_cycles), RANGE(1.0, 1000.0, 0)},
    {INFO("cfd", "max_cycles", "-", "8", "4", "[1, 1000]",
          "Most flapping cycles run; at least min_cycles."),
     INTEGER, CASE_FIELD(cfd.max_cycles), RANGE(1.0, 1000.0, 0)},
    {INFO("cfd", "warm_start", "", "false", "true", "true|false",
          "Start from checkpoint_path: resume this run's own, else take another run's flow field "
          "on the same grid and box."),
     BOOL, CASE_FIELD(cfd.warm_start), RANGE(0.0, 1.0, 0)},
    {INFO("cfd", "warm_min_cycles", "-", "3", "2", "[1, 1000]",
          "min_cycles of a run started from another run's flow field (at most max_cycles run)."),
     INTEGER, CASE_FIELD(cfd.warm_min_cycles), RANGE(1.0, 1000.0, 0)},
    {INFO("cfd", "periodic_tol", "-", "0.005", "0.01", "(0, 1)",
          "Periodic when cycle means change less than this (forces by W, moments by W R)."),
     NUMBER(FT_DIM_NONE), CASE_FIELD(cfd.periodic_tol), RANGE(0.0, 1.0, FT_LO_OPEN | FT_HI_OPEN)},
    {INFO("cfd", "body", "", "false", "true", "true|false",
          "Include the body ellipsoid as a solid part."),
     BOOL, CASE_FIELD(cfd.body), RANGE(0.0, 1.0, 0)},
    {INFO("cfd", "threads", "-", "2", "1", "[1, 256]", "Threads for FFTs and loops."),
     INTEGER, CASE_FIELD(cfd.threads), RANGE(1.0, 256.0, 0)},
    {INFO("cfd", "fft_plan", "", "measure", "estimate", "estimate|measure|patient",
          "FFTW planning: measure is ~5x faster at 256^3 but resumes agree to round-off only."),
     ENUM(fft_plan, FT_NS_FFT_EFFORT_COUNT), CASE_FIELD(cfd.fft_effort)},
    {INFO("cfd", "checkpoint_path", "", "run.ckpt.h5", "", "path",
          "Checkpoint file, relative to the output directory; empty: DIR/checkpoint.h5."),
     .type = FT_KEY_STRING, CASE_FIELD(cfd.checkpoint_path), .capacity = FT_CFD_PATH_MAX},
    {INFO("cfd", "checkpoint_every", "-", "500", "0", "[0, 1000000000]",
          "Steps between checkpoints; 0: only at the end of every cycle and when stopped."),
     INTEGER, CASE_FIELD(cfd.checkpoint_every), RANGE(0.0, 1e9, 0)},
    {INFO("cfd", "stop_after_steps", "-", "100", "0", "[0, 1000000000]",
          "Testing: stop as if interrupted once the run has this many steps (0: never)."),
     INTEGER, CASE_FIELD(cfd.stop_after_steps), RANGE(0.0, 1e9, 0)},
    {INFO("cfd", "field_phases", "-", "0, 0.25, 0.5", "", "[0, 1)",
          "Phases t/T of the last cycle at which flow fields go to DIR/fields; none by default."),
     .type = FT_KEY_LIST, .dim = FT_DIM_NONE, CASE_FIELD(cfd.field_phases),
     .capacity = FT_CFD_FIELD_PHASES_MAX, .put_list = put_field_phases,
     RANGE(0.0, 1.0, FT_HI_OPEN)},
    {INFO("cfd", "inflow_planes", "-", "0.25, 0.5", "0.5", "[-10, 10]",
          "Inflow-ratio planes parallel to the stroke plane, at these distances [R] below hinges."),
     .type = FT_KEY_LIST, .dim = FT_DIM_NONE, CASE_FIELD(cfd.inflow_planes),
     .capacity = FT_CFD_INFLOW_PLANES_MAX, .put_list = put_inflow_planes, RANGE(-10.0, 10.0, 0)},

    /* [coupling] */
    {INFO("coupling", "solver", "", "qs", "cfd", "cfd|qs|external",
          "High-fidelity model of the coupled trim: the Navier-Stokes solver, a second QS model, "
          "or an external program run through files (docs/coupling.md)."),
     ENUM(hf_solver, FT_HF_COUNT), CASE_FIELD(coupling.solver)},
    {INFO("coupling", "qs_coefficients", "", "wang2004", "whitney2010",
          "default|dickinson1999|wang2004|whitney2010",
          "Coefficient fit of the solver = qs high-fidelity model."),
     ENUM(fit, FT_COEF_COUNT), CASE_FIELD(coupling.qs_fit)},
    {INFO("coupling", "max_iterations", "-", "6", "8", "[1, 64]", "Most coupling iterations."),
     INTEGER, CASE_FIELD(coupling.opt.max_iterations), RANGE(1.0, 64.0, 0)},
    {INFO("coupling", "var_tol", "rad", "0.1 deg", "0.05 deg", "(0, 10 deg]",
          "Converged when no trim variable changes by more than this between iterations."),
     NUMBER(FT_DIM_ANGLE), CASE_FIELD(coupling.opt.var_tol), RANGE(0.0, 10 * DEG, FT_LO_OPEN)},
    {INFO("coupling", "force_tol", "-", "0.02", "0.01", "(0, 1)",
          "Converged when the high-fidelity mean forces trim within this fraction of W."),
     NUMBER(FT_DIM_NONE), CASE_FIELD(coupling.opt.force_tol),
     RANGE(0.0, 1.0, FT_LO_OPEN | FT_HI_OPEN)},
    {INFO("coupling", "moment_tol", "-", "0.02", "0.01", "(0, 1)",
          "Converged when the high-fidelity mean moments trim within this fraction of W R."),
     NUMBER(FT_DIM_NONE), CASE_FIELD(coupling.opt.moment_tol),
     RANGE(0.0, 1.0, FT_LO_OPEN | FT_HI_OPEN)},
    {INFO("coupling", "delta_tol", "-", "0.05", "0.02", "(0, 10]",
          "Converged when the delta's relative L2 change is below this."),
     NUMBER(FT_DIM_NONE), CASE_FIELD(coupling.opt.delta_tol), RANGE(0.0, 10.0, FT_LO_OPEN)},
    {INFO("coupling", "relaxation", "-", "0.7", "1", "(0, 1]",
          "Under-relaxation of the kinematics update (1: none)."),
     NUMBER(FT_DIM_NONE), CASE_FIELD(coupling.opt.relaxation), RANGE(0.0, 1.0, FT_LO_OPEN)},
    {INFO("coupling", "q_ref", "", "instantaneous", "cycle", "cycle|instantaneous",
          "Dynamic pressure of the delta coefficients: cycle-constant, or instantaneous with a floor."),
     ENUM(qref, FT_QREF_COUNT), CASE_FIELD(coupling.opt.qref)},
    {INFO("coupling", "q_floor", "-", "0.1", "0.05", "(0, 1]",
          "Floor of the instantaneous dynamic pressure, as a fraction of the cycle q_ref."),
     NUMBER(FT_DIM_NONE), CASE_FIELD(coupling.opt.q_floor), RANGE(0.0, 1.0, FT_LO_OPEN)},
    {INFO("coupling", "command", "", "./my_cfd --in {kinematics} --out {airloads}", "",
          "shell command",
          "solver = external: command run by /bin/sh for every evaluation; placeholders "
          "{kinematics} {airloads} {dir} {iteration} (docs/coupling.md)."),
     .type = FT_KEY_STRING, CASE_FIELD(coupling.command), .capacity = FT_COUPLING_COMMAND_MAX},
    {INFO("coupling", "command_timeout", "s", "600 s", "86400 s", "(0, 10000000 s]",
          "solver = external: the command is stopped and the coupling fails after this long."),
     NUMBER(FT_DIM_TIME), CASE_FIELD(coupling.command_timeout), RANGE(0.0, 1e7, FT_LO_OPEN)},
    {INFO("coupling", "external_samples", "-", "200", "0", "[0, 100000]",
          "solver = external: phases per cycle in the kinematics file (0: trim.samples; else "
          "at least 20)."),
     INTEGER, CASE_FIELD(coupling.external_samples), RANGE(0.0, 100000.0, 0)},
    {INFO("coupling", "hf_jacobian", "", "true", "false", "true|false",
          "Also the high-fidelity trim Jacobian at the final kinematics (n more HF runs)."),
     BOOL, CASE_FIELD(coupling.hf_jacobian), RANGE(0.0, 1.0, 0)},
    {INFO("coupling", "hf_jacobian_step", "rad", "2 deg", "1 deg", "(0, 10 deg]",
          "Forward-difference step of the high-fidelity Jacobian (above the CFD's noise)."),
     NUMBER(FT_DIM_ANGLE), CASE_FIELD(coupling.hf_jacobian_step),
     RANGE(0.0, 10 * DEG, FT_LO_OPEN)},

    /* [output] */
    {INFO("output", "directory", "", "results/hover", "out", "path",
          "Default output directory."),
     .type = FT_KEY_STRING, CASE_FIELD(output.directory), .capacity = FT_PATH_MAX},
    {INFO("output", "plots", "", "false", "true", "true|false", "Write PNG plots."),
     BOOL, CASE_FIELD(output.plots), RANGE(0.0, 1.0, 0)},
};

/* Application order: [kinematics] before the one-wing sections, so they
 * override it whatever the order in the file. */
static const char *const sections[] = {"vehicle", "wing",   "body", "kinematics",
                                       "kinematics.right", "kinematics.left",
                                       "flight", "air", "qs", "trim", "cfd", "coupling", "output"};

int ft_case_keys_size(void) { return N_OF(table); }

/* Every entry's default text applied onto zeros, as if written in a case
 * file (unused chord-table entries are NaN, see put_chord_list); an entry
 * without one (the chord table, paths, the external command, field phases)
 * keeps its zero. The texts parse (tests/case/test_case.c), so no status. */
void ft_case_keys_defaults(ft_case *c)
{
    memset(c, 0, sizeof *c);
    for (int i = 0; i < FT_CHORD_TABLE_MAX; i++)
        c->vehicle.wing.table_eta[i] = c->vehicle.wing.table_chord[i] = NAN;
    char why[256];
    for (int i = 0; i < N_OF(table); i++)
        if (table[i].info.default_text[0])
            (void)ft_case_key_apply(&table[i], table[i].info.default_text, FT_WINGS_BOTH, c, why,
                                    sizeof why);
}

const ft_case_key *ft_case_keys_at(int i)
{
    return (i >= 0 && i < N_OF(table)) ? &table[i] : NULL;
}

int ft_case_key_count(void) { return N_OF(table); }

const ft_case_key_info *ft_case_key_at(int i)
{
    return (i >= 0 && i < N_OF(table)) ? &table[i].info : NULL;
}

int ft_case_section_count(void) { return N_OF(sections); }

const char *ft_case_section_at(int i)
{
    return (i >= 0 && i < N_OF(sections)) ? sections[i] : NULL;
}

int ft_case_section_known(const char *section)
{
    for (int i = 0; section && i < N_OF(sections); i++)
        if (strcmp(section, sections[i]) == 0)
            return 1;
    return 0;
}

int ft_case_section_wings(const char *section)
{
    if (!section)
        return 0;
    if (strcmp(section, "kinematics") == 0)
        return FT_WINGS_BOTH;
    if (strcmp(section, "kinematics.right") == 0)
        return FT_WINGS_RIGHT;
    if (strcmp(section, "kinematics.left") == 0)
        return FT_WINGS_LEFT;
    return 0;
}

const ft_case_key *ft_case_key_find(const char *section, const char *key)
{
    if (!section || !key)
        return NULL;
    for (int i = 0; i < N_OF(table); i++) {
        const ft_case_key *k = &table[i];
        if (strcmp(k->info.key, key) != 0)
            continue;
        if (strcmp(k->info.section, section) == 0)
            return k;
        if (k->scope == FT_SCOPE_WING && ft_case_section_wings(section))
            return k;
    }
    return NULL;
}

const ft_case_key_info *ft_case_key_lookup(const char *section_key)
{
    const char *dot = section_key ? strrchr(section_key, '.') : NULL;
    char section[64];
    if (!dot || dot == section_key || (size_t)(dot - section_key) >= sizeof section)
        return NULL;
    memcpy(section, section_key, (size_t)(dot - section_key));
    section[dot - section_key] = '\0';
    const ft_case_key *k = ft_case_key_find(section, dot + 1);
    return k ? &k->info : NULL;
}

/* ---- parsing ----------------------------------------------------------- */



/* Copy [s, s + n) without surrounding whitespace into buf; 0 if too long. */
static int trim_copy(const char *s, size_t n, char *buf, size_t cap)
{
    while (n > 0 && isspace((unsigned char)*s)) {
        s++;
        n--;
    }
    while (n > 0 && isspace((unsigned char)s[n - 1]))
        n--;
    if (n >= cap)
        return 0;
    memcpy(buf, s, n);
    buf[n] = '\0';
    return 1;
}

static int equal_ci(const char *a, const char *b)
{
    for (; *a && *b; a++, b++)
        if (tolower((unsigned char)*a) != tolower((unsigned char)*b))
            return 0;
    return *a == *b;
}

static void choices_text(const ft_case_key *k, char *buf, size_t cap)
{
    size_t used = 0;
    buf[0] = '\0';
    for (int i = 0; i < k->n_choices; i++) {
        const char *name = k->choice(i);
        if (!name)
            continue;
        int w = snprintf(buf + used, cap - used, "%s%s", used ? ", " : "", name);
        if (w < 0 || (size_t)w >= cap - used)
            break;
        used += (size_t)w;
    }
}

/* Index of choice `word` (ASCII case ignored), or -1 with `why` listing the
 * choices and the closest one. */
static int find_choice(const ft_case_key *k, const char *word, char *why, size_t why_len)
{
    ft_suggest sg;
    ft_suggest_init(&sg, word);
    for (int i = 0; i < k->n_choices; i++) {
        const char *name = k->choice(i);
        if (name && equal_ci(word, name))
            return i;
        ft_suggest_consider(&sg, name);
    }
    char list[256];
    choices_text(k, list, sizeof list);
    const char *best = ft_suggest_best(&sg);
    if (!word[0])
        ft_say(why, why_len, "empty value: choose one of %s", list);
    else if (best)
        ft_say(why, why_len, "unknown value '%s'; did you mean '%s'? (choices: %s)", word, best,
            list);
    else
        ft_say(why, why_len, "unknown value '%s'; choose one of %s", word, list);
    return -1;
}

/* Range rule: min <= v <= max, with '(' or ')' excluding that bound. A
 * closed bound also takes values within 1e-12 (relative) of it and snaps
 * them onto it, so "100 mm" meets "0.1 m]" however the unit conversion
 * rounds. */
static int in_range(const ft_case_key *k, double *v)
{
    const double slack = 1e-12;
    if (k->open & FT_LO_OPEN) {
        if (!(*v > k->min))
            return 0;
    } else if (*v < k->min) {
        if (k->min - *v > slack * fabs(k->min))
            return 0;
        *v = k->min;
    }
    if (k->open & FT_HI_OPEN) {
        if (!(*v < k->max))
            return 0;
    } else if (*v > k->max) {
        if (*v - k->max > slack * fabs(k->max))
            return 0;
        *v = k->max;
    }
    return 1;
}

static ft_status parse_integer(const ft_case_key *k, const char *text, int *out, char *why,
                               size_t why_len)
{
    char buf[64];
    if (!trim_copy(text, strlen(text), buf, sizeof buf)) {
        ft_say(why, why_len, "expected an integer such as '%s', got a %zu-character value",
            k->info.example, strlen(text));
        return FT_EPARSE;
    }
    const char *p = buf + (buf[0] == '+' || buf[0] == '-');
    int digits = 0;
    while (isdigit((unsigned char)p[digits]))
        digits++;
    if (digits == 0 || p[digits] != '\0') {
        ft_say(why, why_len, "expected an integer such as '%s', got '%s'", k->info.example, buf);
        return FT_EPARSE;
    }
    errno = 0;
    long long v = strtoll(buf, NULL, 10);
    double d = (double)v;
    if (errno == ERANGE || !in_range(k, &d)) {
        ft_say(why, why_len, "%s is outside the allowed range %s", buf, k->info.range_text);
        return FT_ERANGE;
    }
    *out = (int)v;
    return FT_OK;
}

static ft_status parse_bool(const char *text, int *out, char *why, size_t why_len)
{
    static const char *const yes[] = {"true", "yes", "on", "1"};
    static const char *const no[] = {"false", "no", "off", "0"};
    char buf[32];
    if (trim_copy(text, strlen(text), buf, sizeof buf)) {
        for (int i = 0; i < N_OF(yes); i++) {
            if (equal_ci(buf, yes[i])) {
                *out = 1;
                return FT_OK;
            }
            if (equal_ci(buf, no[i])) {
                *out = 0;
                return FT_OK;
            }
        }
    }
    ft_say(why, why_len, "expected a boolean (true/false, yes/no, on/off, 1/0), got '%s'", text);
    return FT_EPARSE;
}

/* Element i (0-based) of a comma-separated list, trimmed, for messages. */
static void list_element(const char *text, int i, char *buf, size_t cap)
{
    const char *p = text;
    for (; i > 0 && p; i--) {
        p = strchr(p, ',');
        p = p ? p + 1 : NULL;
    }
    const char *comma = p ? strchr(p, ',') : NULL;
    size_t n = p ? (comma ? (size_t)(comma - p) : strlen(p)) : 0;
    if (!p || !trim_copy(p, n, buf, cap))
        snprintf(buf, cap, "?");
}

static ft_status parse_list(const ft_case_key *k, const char *text, double *v, int *n,
                            char *why, size_t why_len)
{
    if (k->capacity < 1 || k->capacity > LIST_MAX) {
        ft_say(why, why_len, "internal error: list capacity %d", k->capacity);
        return FT_EINVAL;
    }
    ft_status st = ft_unit_parse_list(text, k->dim, v, k->capacity, n, why, why_len);
    if (st != FT_OK)
        return st;
    for (int i = 0; i < *n; i++) {
        if (!in_range(k, &v[i])) {
            char elem[64];
            list_element(text, i, elem, sizeof elem);
            ft_say(why, why_len, "element %d ('%s') is outside the allowed range %s", i + 1, elem,
                k->info.range_text);
            return FT_ERANGE;
        }
    }
    return FT_OK;
}

static ft_status parse_names(const ft_case_key *k, const char *text, int *idx, char *why,
                             size_t why_len)
{
    int n = 0;
    const char *p = text;
    char list[256];
    choices_text(k, list, sizeof list);
    for (;;) {
        const char *comma = strchr(p, ',');
        size_t len = comma ? (size_t)(comma - p) : strlen(p);
        char word[64];
        if (n == k->capacity) {
            ft_say(why, why_len, "expected exactly %d names separated by commas (choices: %s)",
                k->capacity, list);
            return FT_EPARSE;
        }
        char sub[384];
        if (!trim_copy(p, len, word, sizeof word)) {
            ft_say(why, why_len, "element %d is too long", n + 1);
            return FT_EPARSE;
        }
        int c = find_choice(k, word, sub, sizeof sub);
        if (c < 0) {
            ft_say(why, why_len, "element %d: %s", n + 1, sub);
            return FT_EPARSE;
        }
        for (int j = 0; j < n; j++) {
            if (idx[j] == c) {
                ft_say(why, why_len, "'%s' is listed twice; give %d distinct names", word,
                    k->capacity);
                return FT_EPARSE;
            }
        }
        idx[n++] = c;
        if (!comma)
            break;
        p = comma + 1;
    }
    if (n != k->capacity) {
        ft_say(why, why_len, "expected exactly %d names separated by commas, got %d (choices: %s)",
            k->capacity, n, list);
        return FT_EPARSE;
    }
    return FT_OK;
}

static ft_status parse_string(const ft_case_key *k, const char *text, char *buf, size_t cap,
                              char *why, size_t why_len)
{
    size_t n = strlen(text);
    if (!trim_copy(text, n, buf, cap)) {
        ft_say(why, why_len, "value is too long (%zu characters, at most %d)", n,
            k->capacity - 1);
        return FT_ERANGE;
    }
    size_t len = strlen(buf);
    if (len >= 2 && buf[0] == '"' && buf[len - 1] == '"') {
        memmove(buf, buf + 1, len - 2);
        buf[len - 2] = '\0';
    }
    if (!buf[0]) {
        ft_say(why, why_len, "empty value: expected a %s such as '%s'", k->info.range_text,
            k->info.example);
        return FT_EPARSE;
    }
    return FT_OK;
}

/* ---- storing ------------------------------------------------------------ */

/* The struct a key's offset is relative to: the case, or wing `w`. */
static void *base_of(const ft_case_key *k, ft_case *c, int w)
{
    return k->scope == FT_SCOPE_WING ? (void *)&c->kinematics.wing[w] : (void *)c;
}

typedef struct {
    double number;
    int integer;
    int n;
    double list[LIST_MAX];
    int names[FT_TRIM_MAX_VARS];
    char string[FT_PATH_MAX];
} parsed_value;

static void store(const ft_case_key *k, const parsed_value *pv, void *base)
{
    void *field = (char *)base + k->offset;
    switch (k->type) {
    case FT_KEY_NUMBER:
        *(double *)field = pv->number;
        break;
    case FT_KEY_INTEGER:
    case FT_KEY_BOOL:
        *(int *)field = pv->integer;
        break;
    case FT_KEY_ENUM:
        k->put_enum(field, pv->integer);
        break;
    case FT_KEY_STRING:
        snprintf((char *)field, (size_t)k->capacity, "%s", pv->string);
        break;
    case FT_KEY_LIST:
        k->put_list(base, k->offset, pv->list, pv->n);
        break;
    case FT_KEY_NAMES:
        k->put_names((ft_case *)base, pv->names, k->capacity);
        break;
    }
}

static ft_status parse(const ft_case_key *k, const char *text, parsed_value *pv, char *why,
                       size_t why_len)
{
    switch (k->type) {
    case FT_KEY_NUMBER: {
        ft_status st = ft_unit_parse(text, k->dim, &pv->number, why, why_len);
        if (st != FT_OK)
            return st;
        if (!in_range(k, &pv->number)) {
            char shown[64];
            trim_copy(text, strlen(text), shown, sizeof shown);
            ft_say(why, why_len, "%s is outside the allowed range %s", shown, k->info.range_text);
            return FT_ERANGE;
        }
        return FT_OK;
    }
    case FT_KEY_INTEGER:
        return parse_integer(k, text, &pv->integer, why, why_len);
    case FT_KEY_BOOL:
        return parse_bool(text, &pv->integer, why, why_len);
    case FT_KEY_ENUM: {
        char word[64];
        if (!trim_copy(text, strlen(text), word, sizeof word))
            word[0] = '?', word[1] = '\0';
        pv->integer = find_choice(k, word, why, why_len);
        return pv->integer < 0 ? FT_EPARSE : FT_OK;
    }
    case FT_KEY_STRING:
        return parse_string(k, text, pv->string, sizeof pv->string, why, why_len);
    case FT_KEY_LIST:
        return parse_list(k, text, pv->list, &pv->n, why, why_len);
    case FT_KEY_NAMES:
        return parse_names(k, text, pv->names, why, why_len);
    }
    ft_say(why, why_len, "internal error: key type %d", (int)k->type);
    return FT_EINVAL;
}

ft_status ft_case_key_apply(const ft_case_key *k, const char *text, int wings, ft_case *c,
                            char *why, size_t why_len)
{
    if (!k || !text || !c) {
        ft_say(why, why_len, "internal error: NULL argument");
        return FT_EINVAL;
    }
    if (k->scope == FT_SCOPE_WING && (wings & FT_WINGS_BOTH) == 0) {
        ft_say(why, why_len, "internal error: no wing selected");
        return FT_EINVAL;
    }
    parsed_value pv;
    memset(&pv, 0, sizeof pv);
    ft_status st = parse(k, text, &pv, why, why_len);
    if (st != FT_OK)
        return st;
    if (k->scope == FT_SCOPE_CASE) {
        store(k, &pv, c);
        return FT_OK;
    }
    for (int w = 0; w < FT_NWINGS; w++)
        if (wings & (1 << w))
            store(k, &pv, base_of(k, c, w));
    return FT_OK;
}

ft_status ft_case_key_number(const ft_case_key *k, const ft_case *c, ft_wing_side wing,
                             double *value)
{
    if (!k || !c || !value || wing < 0 || wing >= FT_NWINGS)
        return FT_EINVAL;
    const void *base = k->scope == FT_SCOPE_WING ? (const void *)&c->kinematics.wing[wing]
                                                  : (const void *)c;
    const void *field = (const char *)base + k->offset;
    switch (k->type) {
    case FT_KEY_NUMBER:
        *value = *(const double *)field;
        return FT_OK;
    case FT_KEY_INTEGER:
    case FT_KEY_BOOL:
        *value = *(const int *)field;
        return FT_OK;
    default:
        return FT_EINVAL;
    }
}
