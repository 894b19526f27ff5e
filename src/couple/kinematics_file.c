/* The kinematics file of an external evaluation (couple/kinematics_file.h). */
#include "couple/kinematics_file.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "io/fsutil.h"

/* Writes through one atomic file, remembering the first error. */
typedef struct {
    ft_atomic_file *f;
    ft_error *err;
    ft_status st;
} out;

static void put_number(out *o, const char *name, double v)
{
    if (o->st == FT_OK)
        o->st = ft_atomic_printf(o->f, o->err, "# %s = %.17g\n", name, v);
}

static void put_word(out *o, const char *name, const char *word)
{
    if (o->st == FT_OK)
        o->st = ft_atomic_printf(o->f, o->err, "# %s = %s\n", name, word);
}

/* "# NAME = a, b, c" (nothing after '=' for an empty list) */
static void put_list(out *o, const char *name, const double *v, int n)
{
    if (o->st == FT_OK)
        o->st = ft_atomic_printf(o->f, o->err, "# %s =", name);
    for (int i = 0; i < n && o->st == FT_OK; i++)
        o->st = ft_atomic_printf(o->f, o->err, "%s %.17g", i ? "," : "", v[i]);
    if (o->st == FT_OK)
        o->st = ft_atomic_printf(o->f, o->err, "\n");
}

/* "PREFIX_NAME" into a small buffer. */
static const char *named(char *buf, size_t cap, const char *prefix, const char *name)
{
    snprintf(buf, cap, "%s_%s", prefix, name);
    return buf;
}

static void put_vehicle(out *o, const ft_vehicle *veh)
{
    const ft_vehicle_spec *v = &veh->spec;
    const ft_wing_spec *w = &v->wing;
    put_number(o, "mass_kg", v->mass);
    put_number(o, "gravity_m_s2", v->gravity);
    put_number(o, "weight_N", veh->weight);
    put_word(o, "wing_planform", ft_planform_name(w->kind));
    put_number(o, "wing_length_m", w->length);
    put_number(o, "wing_root_offset_m", w->root_offset);
    put_number(o, "wing_aspect_ratio", w->aspect_ratio);
    put_number(o, "wing_pitch_axis", w->pitch_axis);
    put_number(o, "wing_thickness_m", w->thickness);
    put_number(o, "wing_area_m2", veh->wing.area);
    put_number(o, "wing_mean_chord_m", veh->wing.mean_chord);
    int nt = w->kind == FT_PLANFORM_TABLE ? w->table_n : 0;
    put_list(o, "wing_chord_eta", w->table_eta, nt);
    put_list(o, "wing_chord_values", w->table_chord, nt);
    static const char *const side[FT_NWINGS] = {"right", "left"};
    static const char *const axis[3] = {"x", "y", "z"};
    char name[64];
    for (int s = 0; s < FT_NWINGS; s++)
        for (int k = 0; k < 3; k++) {
            snprintf(name, sizeof name, "%s_hinge_%s_m", side[s], axis[k]);
            put_number(o, name, veh->hinge[s][k]);
        }
    put_number(o, "body_length_m", v->body.length);
    put_number(o, "body_diameter_m", v->body.diameter);
    for (int k = 0; k < 3; k++) {
        snprintf(name, sizeof name, "body_center_%s_m", axis[k]);
        put_number(o, name, v->body.center[k]);
    }
    put_number(o, "body_aerodynamics", v->body.aerodynamics ? 1 : 0);
}

static void put_flight(out *o, const ft_aero_input *in)
{
    const ft_flight *f = in->flight;
    const ft_flight_state *fs = in->flight_state;
    put_number(o, "flight_speed_m_s", f->speed);
    put_number(o, "flight_path_angle_rad", f->path_angle);
    put_number(o, "flight_heading_rad", f->heading);
    put_number(o, "flight_turn_rate_rad_s", f->turn_rate);
    put_number(o, "flight_roll_fraction", f->roll_fraction);
    put_number(o, "body_pitch_rad", f->body_pitch);
    put_number(o, "body_roll_rad", fs->roll);
    static const char *const axis[3] = {"x", "y", "z"};
    char name[64];
    for (int k = 0; k < 3; k++) {
        snprintf(name, sizeof name, "body_velocity_%s_m_s", axis[k]);
        put_number(o, name, fs->velocity[k]);
    }
    for (int k = 0; k < 3; k++) {
        snprintf(name, sizeof name, "body_omega_%s_rad_s", axis[k]);
        put_number(o, name, fs->omega[k]);
    }
    put_number(o, "air_density_kg_m3", f->air.density);
    put_number(o, "air_kinematic_viscosity_m2_s", f->air.kinematic_viscosity);
    put_number(o, "air_sound_speed_m_s", f->air.sound_speed);
}

static void put_motion(out *o, const char *side, const ft_wing_motion *m)
{
    char b[64];
    int h = m->n_harmonics;
    put_word(o, named(b, sizeof b, side, "law"), ft_law_name(m->law));
    put_number(o, named(b, sizeof b, side, "phi_max_rad"), m->phi_max);
    put_number(o, named(b, sizeof b, side, "phi_off_rad"), m->phi_off);
    put_number(o, named(b, sizeof b, side, "beta_rad"), m->beta);
    put_number(o, named(b, sizeof b, side, "alpha_mid_rad"), m->alpha_mid);
    put_number(o, named(b, sizeof b, side, "pitch_sharpness"), m->pitch_sharpness);
    put_number(o, named(b, sizeof b, side, "n_harmonics"), h);
    put_list(o, named(b, sizeof b, side, "flap_cos"), m->flap_cos, h);
    put_list(o, named(b, sizeof b, side, "flap_sin"), m->flap_sin, h);
    put_number(o, named(b, sizeof b, side, "pitch_mean_rad"), m->pitch_mean);
    put_list(o, named(b, sizeof b, side, "pitch_cos_rad"), m->pitch_cos, h);
    put_list(o, named(b, sizeof b, side, "pitch_sin_rad"), m->pitch_sin, h);
    put_number(o, named(b, sizeof b, side, "deviation_mean_rad"), m->dev_mean);
    put_list(o, named(b, sizeof b, side, "deviation_cos_rad"), m->dev_cos, h);
    put_list(o, named(b, sizeof b, side, "deviation_sin_rad"), m->dev_sin, h);
}

/* The sample columns after phase and t_s, per wing. */
static const char *const angle_cols[9] = {
    "phi_rad",   "phi_dot_rad_s",   "phi_ddot_rad_s2",   "psi_rad",  "psi_dot_rad_s",
    "psi_ddot_rad_s2", "theta_rad", "theta_dot_rad_s", "theta_ddot_rad_s2"};

static void put_samples(out *o, const ft_aero_input *in, int n, const double *phase)
{
    static const char *const side[FT_NWINGS] = {"right", "left"};
    if (o->st == FT_OK)
        o->st = ft_atomic_printf(o->f, o->err, "phase,t_s");
    for (int s = 0; s < FT_NWINGS; s++)
        for (int c = 0; c < 9 && o->st == FT_OK; c++)
            o->st = ft_atomic_printf(o->f, o->err, ",%s_%s", side[s], angle_cols[c]);
    if (o->st == FT_OK)
        o->st = ft_atomic_printf(o->f, o->err, "\n");
    const ft_kinematics *kin = in->kinematics;
    for (int i = 0; i < n && o->st == FT_OK; i++) {
        double t = phase[i] / kin->frequency;
        o->st = ft_atomic_printf(o->f, o->err, "%.17g,%.17g", phase[i], t);
        for (int s = 0; s < FT_NWINGS && o->st == FT_OK; s++) {
            ft_wing_state ws;
            ft_kinematics_state(kin, (ft_wing_side)s, in->vehicle->hinge[0], t, &ws);
            const ft_wing_angles *a = &ws.angles;
            const double v[9] = {a->phi,   a->phi_dot,   a->phi_ddot,   a->psi,  a->psi_dot,
                                 a->psi_ddot, a->theta, a->theta_dot, a->theta_ddot};
            for (int c = 0; c < 9 && o->st == FT_OK; c++)
                o->st = ft_atomic_printf(o->f, o->err, ",%.17g", v[c]);
        }
        if (o->st == FT_OK)
            o->st = ft_atomic_printf(o->f, o->err, "\n");
    }
}

ft_status ft_kinematics_file_write(const char *path, const ft_aero_input *in, int iteration,
                                   int n, const double *phase, ft_error *err)
{
    if (!path || !in || !phase || n < 1)
        return ft_error_set(err, FT_EINVAL, "ft_kinematics_file_write: bad argument");
    for (int i = 0; i < n; i++)
        if (!(phase[i] >= 0.0 && phase[i] < 1.0))
            return ft_error_set(err, FT_EINVAL, "kinematics file: phase %d (%g) not in [0, 1)",
                                i, phase[i]);
    out o = {NULL, err, FT_OK};
    o.st = ft_atomic_open(path, &o.f, err);
    if (o.st == FT_OK)
        o.st = ft_atomic_printf(o.f, err,
                                "# flaptrim kinematics, format %d (docs/coupling.md)\n",
                                FT_KINEMATICS_FILE_FORMAT);
    const ft_kinematics *kin = in->kinematics;
    put_number(&o, "iteration", iteration);
    put_number(&o, "samples", n);
    put_number(&o, "frequency_Hz", kin->frequency);
    put_number(&o, "period_s", 1.0 / kin->frequency);
    put_number(&o, "reference_velocity_m_s", ft_reference_velocity(in->vehicle, kin));
    put_number(&o, "reference_pressure_Pa",
               ft_reference_pressure(in->vehicle, in->flight, kin));
    if (o.st == FT_OK)
        put_vehicle(&o, in->vehicle);
    if (o.st == FT_OK)
        put_flight(&o, in);
    if (o.st == FT_OK)
        put_motion(&o, "right", &kin->wing[FT_WING_RIGHT]);
    if (o.st == FT_OK)
        put_motion(&o, "left", &kin->wing[FT_WING_LEFT]);
    if (o.st == FT_OK)
        put_samples(&o, in, n, phase);
    if (o.st == FT_OK)
        return ft_atomic_commit(&o.f, err);
    ft_atomic_abort(&o.f);
    return o.st;
}
