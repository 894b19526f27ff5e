/* Options of the CFD model (flaptrim/cfd_model.h): their defaults, whose
 * one home is the key table (case/case_keys.c), what the model needs of
 * them, and the solver options they give. */
#include "flaptrim/cfd_model.h"

#include <math.h>
#include <string.h>

#include "cfd/cfd_options.h"
#include "core/option_check.h"

/* Grid axes: 0 (automatic) or at least 8 points; box lengths >= 0. */
static ft_status check_box(const ft_cfd_options *o, ft_error *err)
{
    static const char *const n_key[3] = {"nx", "ny", "nz"};
    static const char *const box_key[3] = {"box_x", "box_y", "box_z"};
    for (int k = 0; k < 3; k++) {
        if (o->n[k] != 0 && o->n[k] < 8)
            return ft_option_refuse(FT_ERANGE, "cfd", n_key[k], err,
                                    "%s = %d: a grid needs at least 8 points (0: automatic)",
                                    n_key[k], o->n[k]);
        ft_status st = ft_option_in("cfd", box_key[k], o->box[k], 0.0, HUGE_VAL, 0, err);
        if (st != FT_OK)
            return st;
    }
    return FT_OK;
}

/* Cycle counts: 1 <= min_cycles <= max_cycles, warm_min_cycles >= 1 when
 * warm starts are on. */
static ft_status check_cycles(const ft_cfd_options *o, ft_error *err)
{
    ft_status st = ft_option_in("cfd", "min_cycles", o->min_cycles, 1.0, HUGE_VAL, 0, err);
    if (st != FT_OK)
        return st;
    if (o->max_cycles < o->min_cycles)
        return ft_option_refuse(FT_ERANGE, "cfd", "max_cycles|min_cycles", err,
                                "max_cycles (%d) must be at least min_cycles (%d)",
                                o->max_cycles, o->min_cycles);
    if (o->warm_start)
        return ft_option_in("cfd", "warm_min_cycles", o->warm_min_cycles, 1.0, HUGE_VAL, 0, err);
    return FT_OK;
}

/* Checkpoint, stop and field options: counts >= 0, paths that fit, at most
 * the arrays' phases and planes, phases in [0, 1) and distinct, finite
 * plane distances. */
static ft_status check_output(const ft_cfd_options *o, ft_error *err)
{
    const ft_option_range r[] = {
        {"checkpoint_every", o->checkpoint_every, 0.0, HUGE_VAL, 0},
        {"stop_after_steps", o->stop_after_steps, 0.0, HUGE_VAL, 0},
        {"field_phases", o->n_field_phases, 0.0, FT_CFD_FIELD_PHASES_MAX, 0},
        {"inflow_planes", o->n_inflow_planes, 0.0, FT_CFD_INFLOW_PLANES_MAX, 0},
    };
    ft_status st = ft_option_ranges("cfd", r, (int)(sizeof r / sizeof *r), err);
    if (st != FT_OK)
        return st;
    if (memchr(o->checkpoint_path, '\0', sizeof o->checkpoint_path) == NULL)
        return ft_option_refuse(FT_EINVAL, "cfd", "checkpoint_path", err,
                                "checkpoint_path is too long");
    if (memchr(o->fields_dir, '\0', sizeof o->fields_dir) == NULL)
        return ft_option_refuse(FT_EINVAL, "cfd", "fields_dir", err, "fields_dir is too long");
    for (int i = 0; i < o->n_field_phases; i++) {
        double p = o->field_phases[i];
        if (!(p >= 0.0 && p < 1.0))
            return ft_option_refuse(FT_ERANGE, "cfd", "field_phases", err,
                                    "field_phases has %g, not in [0, 1)", p);
        for (int j = 0; j < i; j++)
            if (o->field_phases[j] == p)
                return ft_option_refuse(FT_ERANGE, "cfd", "field_phases", err,
                                        "field_phases lists %g twice", p);
    }
    for (int i = 0; i < o->n_inflow_planes; i++)
        if (!isfinite(o->inflow_planes[i]))
            return ft_option_refuse(FT_ERANGE, "cfd", "inflow_planes", err,
                                    "inflow_planes has a distance that is not finite");
    return FT_OK;
}

ft_status ft_cfd_options_check(const ft_cfd_options *o, ft_error *err)
{
    if (!o)
        return ft_error_set(err, FT_EINVAL, "ft_cfd_options_check: NULL options");
    const ft_option_range r[] = {
        {"points_per_chord", o->points_per_chord, 0.0, HUGE_VAL, FT_LO_OPEN},
        {"clearance", o->clearance, 0.0, HUGE_VAL, 0},
        {"c_eta", o->c_eta, 0.0, HUGE_VAL, FT_LO_OPEN},
        {"mask_thickness", o->mask_thickness, 0.0, HUGE_VAL, FT_LO_OPEN},
        {"mask_smoothing", o->mask_smoothing, 0.0, HUGE_VAL, FT_LO_OPEN},
        {"cfl", o->cfl, 0.0, HUGE_VAL, FT_LO_OPEN},
        {"periodic_tol", o->periodic_tol, 0.0, HUGE_VAL, FT_LO_OPEN},
    };
    ft_status st = ft_option_ranges("cfd", r, (int)(sizeof r / sizeof *r), err);
    if (st == FT_OK && (o->precision < FT_NS_PRECISION_DOUBLE ||
                        o->precision >= FT_NS_PRECISION_COUNT))
        st = ft_option_refuse(FT_EINVAL, "cfd", "precision", err,
                              "precision = %d: must be double or single", (int)o->precision);
    if (st == FT_OK)
        st = check_cycles(o, err);
    if (st == FT_OK)
        st = check_box(o, err);
    if (st == FT_OK)
        st = check_output(o, err);
    return st;
}

/* Solver options from the model options: units R, 1/f; nu* = nu / (R^2 f). */
void ft_cfd_solver_options(const ft_cfd_options *o, const ft_aero_input *in, ft_ns_options *so)
{
    double R = in->vehicle->wing.spec.length, f = in->kinematics->frequency;
    ft_ns_options_default(so);
    for (int k = 0; k < 3; k++) {
        so->n[k] = o->n[k];
        so->length[k] = o->box[k];
        so->sponge_thickness[k] = o->sponge;
        so->mean_flow[k] = -in->flight_state->velocity[k] / (R * f);
    }
    /* a turn: the body frame rotates with Omega_B (rad per period) */
    for (int k = 0; k < 3; k++)
        so->frame_rotation[k] = in->flight_state->omega[k] / f;
    so->nu = in->flight->air.kinematic_viscosity / (R * R * f);
    so->c_eta = o->c_eta;
    so->cfl = o->cfl;
    so->scheme = o->scheme;
    so->precision = o->precision;
    so->c_sponge = o->c_sponge;
    so->impose_mean_flow = 1;
    so->threads = o->threads;
    so->memory_limit = o->memory_limit;
    so->comm = o->comm;
    so->fft_effort = o->fft_effort;
    so->dt_max = 0.01;
}
