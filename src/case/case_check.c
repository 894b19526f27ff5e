/* Cross-key checks of a case (flaptrim/case.h: ft_case_check, ft_case_blame):
 * what one key's range cannot say, and every module's *_options_check, with
 * the blame on the key, and the line, that set the value. */
#include "flaptrim/case.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case/case_report.h"
#include "core/units.h"
#include "flaptrim/external.h"

#define DEG FT_UNITS_DEG
#define MM 1e-3 /* the scale of core/units.c */

enum { SECTION_CAP = FT_CASE_SECTION_CAP, KEY_CAP = FT_CASE_KEY_CAP };

/* ---- cross-key checks ------------------------------------------------------ *
 * A check across keys blames one key, and names where that key was set:
 * "FILE:LINE: section.key: why", "--set section.key: why", or the file it
 * came from (--kinematics) — the line kept in ft_case_origin. `keys` is
 * "a|b|...": the keys the check involves, the one to blame first; the first
 * of them that was set (rather than left at its default) is named. */

static ft_status blame_text(ft_error *err, const ft_case *c, ft_status code, const char *keys,
                            const char *body)
{
    if (!err || !c || !keys)
        return code;
    /* the values applied last are the likeliest cause: --set, then the
     * --kinematics file, then the first key set in the case file */
    char key[FT_ERROR_KEY_LEN] = "", first[FT_ERROR_KEY_LEN] = "";
    int line = 0;
    for (int pass = 0; pass < 3 && !key[0]; pass++) {
        for (const char *p = keys; *p;) {
            size_t n = strcspn(p, "|");
            char one[FT_ERROR_KEY_LEN];
            snprintf(one, sizeof one, "%.*s", (int)(n < sizeof one ? n : sizeof one - 1), p);
            if (!first[0])
                snprintf(first, sizeof first, "%s", one);
            int at = ft_case_key_origin(c, one);
            if ((pass == 0 && at == FT_FROM_SET) || (pass == 1 && at == FT_FROM_OTHER) ||
                (pass == 2 && at > 0)) {
                snprintf(key, sizeof key, "%s", one);
                line = at;
                break;
            }
            p += n + (p[n] == '|');
        }
    }
    if (!key[0])
        snprintf(key, sizeof key, "%s", first);
    const char *file = c->source[0] ? c->source : NULL;
    if (line == FT_FROM_SET) {
        ft_error_set(err, code, "--set %s: %s", key, body);
        snprintf(err->file, sizeof err->file, "--set");
        snprintf(err->key, sizeof err->key, "%s", key);
        return code;
    }
    if (line == FT_FROM_OTHER)
        return ft_error_set_at(err, code, c->origin.other, 0, key, "%s", body);
    return ft_error_set_at(err, code, file, line > 0 ? line : 0, key, "%s", body);
}

ft_status ft_case_blame(const ft_case *c, ft_status code, const char *keys, ft_error *err,
                        const char *fmt, ...)
{
    char body[FT_ERROR_MSG_LEN];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(body, sizeof body, fmt, ap);
    va_end(ap);
    return blame_text(err, c, code, keys, body);
}

/* Number of chord-table entries before the first NaN (see case_keys.c). */
static int table_length(const double *v)
{
    int n = 0;
    while (n < FT_CHORD_TABLE_MAX && isfinite(v[n]))
        n++;
    return n;
}

/* planform = table: 2..64 points given in both lists, eta strictly
 * increasing from exactly 0 to exactly 1, chords >= 0 and not all zero. */
static ft_status check_chord_table(const ft_case *c, ft_error *err)
{
    const ft_wing_spec *w = &c->vehicle.wing;
    int ne = table_length(w->table_eta), nc = table_length(w->table_chord);
    if (ne == 0 || nc == 0)
        return ft_case_blame(c, FT_EKEY,
                             ne == 0 ? "wing.planform|wing.chord_values"
                                     : "wing.planform|wing.chord_eta",
                             err,
                             "planform = table needs both wing.chord_eta and wing.chord_values");
    if (ne != nc)
        return ft_case_blame(c, FT_ERANGE, "wing.chord_values|wing.chord_eta", err,
                       "chord_eta has %d points but chord_values has %d; give one chord per "
                       "station",
                       ne, nc);
    if (ne < 2)
        return ft_case_blame(c, FT_ERANGE, "wing.chord_eta", err,
                       "a chord table needs at least 2 points (got %d)", ne);
    if (w->table_eta[0] != 0.0 || w->table_eta[ne - 1] != 1.0)
        return ft_case_blame(c, FT_ERANGE, "wing.chord_eta", err,
                       "chord_eta must start at 0 and end at 1 (got %g ... %g)", w->table_eta[0],
                       w->table_eta[ne - 1]);
    double sum = 0.0;
    for (int i = 0; i < ne; i++) {
        if (i > 0 && !(w->table_eta[i] > w->table_eta[i - 1]))
            return ft_case_blame(c, FT_ERANGE, "wing.chord_eta", err,
                           "chord_eta must increase strictly: element %d (%g) follows %g", i + 1,
                           w->table_eta[i], w->table_eta[i - 1]);
        if (w->table_chord[i] < 0.0)
            return ft_case_blame(c, FT_ERANGE, "wing.chord_values", err,
                           "chord_values must be >= 0: element %d is %g", i + 1,
                           w->table_chord[i]);
        sum += w->table_chord[i];
    }
    if (!(sum > 0.0))
        return ft_case_blame(c, FT_ERANGE, "wing.chord_values", err, "chord_values are all zero");
    return FT_OK;
}

/* Initial wing and body angles inside the bounds the trim keeps:
 * phi_max + |phi_off| <= phi_sum_limit, |beta| <= beta_limit,
 * |body_pitch| <= body_pitch_limit. */
static ft_status check_trim_bounds(const ft_case *c, ft_error *err)
{
    static const char *const section[FT_NWINGS] = {"kinematics.right", "kinematics.left"};
    const ft_trim_options *t = &c->trim;
    for (int w = 0; w < FT_NWINGS; w++) {
        const ft_wing_motion *m = &c->kinematics.wing[w];
        char keys[3 * FT_ERROR_KEY_LEN];
        double sum = m->phi_max + fabs(m->phi_off);
        if (sum > t->phi_sum_limit) {
            snprintf(keys, sizeof keys, "%s.phi_max|%s.phi_off|trim.phi_sum_limit", section[w],
                     section[w]);
            return ft_case_blame(c, FT_ERANGE, keys, err,
                           "phi_max + |phi_off| = %g deg exceeds trim.phi_sum_limit = %g deg",
                           sum / DEG, t->phi_sum_limit / DEG);
        }
        if (fabs(m->beta) > t->beta_limit) {
            snprintf(keys, sizeof keys, "%s.beta|trim.beta_limit", section[w]);
            return ft_case_blame(c, FT_ERANGE, keys, err,
                           "|beta| = %g deg exceeds trim.beta_limit = %g deg",
                           fabs(m->beta) / DEG, t->beta_limit / DEG);
        }
    }
    if (fabs(c->flight.body_pitch) > t->body_pitch_limit)
        return ft_case_blame(c, FT_ERANGE, "flight.body_pitch|trim.body_pitch_limit", err,
                       "|body_pitch| = %g deg exceeds trim.body_pitch_limit = %g deg",
                       fabs(c->flight.body_pitch) / DEG, t->body_pitch_limit / DEG);
    return FT_OK;
}

/* [coupling] solver = external needs a command; a command's placeholders
 * must be known ones; external_samples is 0 or enough for the reader. */
static ft_status check_external(const ft_case *c, ft_error *err)
{
    const ft_coupling_options *cp = &c->coupling;
    if (cp->solver == FT_HF_EXTERNAL && !cp->command[0])
        return ft_case_blame(c, FT_EKEY, "coupling.solver|coupling.command", err,
                       "solver = external needs a command, e.g. command = ./my_cfd --in "
                       "{kinematics} --out {airloads} (docs/coupling.md)");
    if (cp->command[0]) {
        ft_error e;
        ft_status st = ft_external_check_command(cp->command, &e);
        if (st != FT_OK)
            return ft_case_blame(c, st, "coupling.command", err, "%s", e.message);
    }
    if (cp->external_samples != 0 && cp->external_samples < FT_EXTERNAL_MIN_SAMPLES)
        return ft_case_blame(c, FT_ERANGE, "coupling.external_samples", err,
                       "external_samples = %d: give 0 (trim.samples) or at least %d",
                       cp->external_samples, FT_EXTERNAL_MIN_SAMPLES);
    return FT_OK;
}

/* Derived quantities must be representable: 0, or a magnitude between
 * FT_UNITS_TINY and FT_UNITS_HUGE (core/units.h), the range in which the
 * models' products and ratios of two such numbers stay normal doubles. */
static int representable(double v)
{
    return v == 0.0 || (fabs(v) >= FT_UNITS_TINY && fabs(v) <= FT_UNITS_HUGE);
}

static ft_status check_derived(const ft_case *c, const ft_vehicle *veh, ft_error *err)
{
    const ft_flight *f = &c->flight;
    double U = ft_reference_velocity(veh, &c->kinematics);
    double q = ft_reference_pressure(veh, f, &c->kinematics);
    double Re = f->air.kinematic_viscosity > 0.0
                    ? U * veh->wing.mean_chord / f->air.kinematic_viscosity
                    : 0.0;
    const struct {
        const char *name, *keys;
        double v;
    } d[] = {
        {"weight", "vehicle.mass|vehicle.gravity", veh->weight},
        {"wing area", "wing.length|wing.aspect_ratio", veh->wing.area},
        {"mean chord", "wing.length|wing.aspect_ratio", veh->wing.mean_chord},
        {"roll inertia", "vehicle.mass|body.diameter", veh->inertia[0]},
        {"pitch inertia", "vehicle.mass|body.length", veh->inertia[1]},
        {"reference velocity", "kinematics.frequency|wing.length", U},
        {"reference pressure", "air.density|kinematics.frequency", q},
        {"Reynolds number", "air.kinematic_viscosity|wing.length", Re},
    };
    for (size_t i = 0; i < sizeof d / sizeof *d; i++)
        if (!isfinite(d[i].v) || !representable(d[i].v))
            return ft_case_blame(c, FT_ERANGE, d[i].keys, err,
                           "the %s derived from this value is %g, outside the range flaptrim "
                           "computes with (0 or %g to %g in SI units)",
                           d[i].name, d[i].v, FT_UNITS_TINY, FT_UNITS_HUGE);
    return FT_OK;
}

/* Each module's own check (the *_options_check the module's create or
 * solve also runs), blamed on the keys it names in err->key ("field" or
 * "a|b" of its section); its message loses the "section: " it starts with,
 * which the key says. */
static ft_status check_modules(const ft_case *c, ft_error *err)
{
    ft_error e;
    ft_error_clear(&e);
    const char *section = NULL;
    ft_status st;
    if ((st = ft_qs_options_check(&c->qs, &e)) != FT_OK)
        section = "qs";
    else if ((st = ft_trim_options_check(&c->trim, &e)) != FT_OK)
        section = "trim";
    else if ((st = ft_cfd_options_check(&c->cfd, &e)) != FT_OK ||
             (st = ft_cfd_levels_options_check(&c->cfd_levels, &e)) != FT_OK)
        section = "cfd";
    else if ((st = ft_coupling_options_check(&c->coupling, &e)) != FT_OK)
        section = "coupling";
    if (!section)
        return FT_OK;
    char keys[2 * FT_ERROR_KEY_LEN] = "";
    for (const char *p = e.key; *p;) {
        size_t n = strcspn(p, "|"), used = strlen(keys);
        snprintf(keys + used, sizeof keys - used, "%s%s.%.*s", used ? "|" : "", section, (int)n,
                 p);
        p += n + (p[n] == '|');
    }
    const char *why = e.message;
    size_t ns = strlen(section);
    if (strncmp(why, section, ns) == 0 && strncmp(why + ns, ": ", 2) == 0)
        why += ns + 2;
    return ft_case_blame(c, st, keys[0] ? keys : section, err, "%s", why);
}

/* A message from the model code, prefixed with the case file name. */
static ft_status with_file(ft_error *err, ft_status st, const char *file, const char *what)
{
    if (!err)
        return st;
    if (file) {
        ft_error_prefix(err, "%s: %s", file, what);
        if (!err->file[0])
            snprintf(err->file, sizeof err->file, "%.*s", (int)sizeof err->file - 1, file);
    } else if (what[0]) {
        ft_error_prefix(err, "%s", what);
    }
    return st;
}

ft_status ft_case_check(const ft_case *c, ft_error *err)
{
    if (!c)
        return ft_error_set(err, FT_EINVAL, "ft_case_check: NULL case");
    const char *file = c->source[0] ? c->source : NULL;
    const ft_wing_spec *w = &c->vehicle.wing;
    if (!(w->root_offset < w->length))
        return ft_case_blame(c, FT_ERANGE, "wing.root_offset|wing.length", err,
                       "root_offset (%g mm) must be less than the wing length (%g mm)",
                       w->root_offset / MM, w->length / MM);
    if (w->kind == FT_PLANFORM_TABLE) {
        ft_status st = check_chord_table(c, err);
        if (st != FT_OK)
            return st;
    }
    if (c->vehicle.body.diameter > c->vehicle.body.length)
        return ft_case_blame(c, FT_ERANGE, "body.diameter|body.length", err,
                       "body diameter (%g mm) exceeds its length (%g mm): the body is a prolate "
                       "ellipsoid along x",
                       c->vehicle.body.diameter / MM, c->vehicle.body.length / MM);
    ft_status st = check_trim_bounds(c, err);
    if (st != FT_OK)
        return st;
    static const char *const n_key[3] = {"cfd.nx", "cfd.ny", "cfd.nz"};
    for (int a = 0; a < 3; a++)
        if (c->cfd.n[a] > 0 && c->cfd.n[a] < 8)
            return ft_case_blame(c, FT_ERANGE, n_key[a], err,
                           "%s = %d: a grid needs at least 8 points (0: from "
                           "cfd.points_per_chord)",
                           n_key[a], c->cfd.n[a]);
    if (c->cfd.leak > 0.0 && ft_case_key_origin(c, "cfd.c_eta") != 0 &&
        ft_case_key_origin(c, "cfd.leak") != 0)
        return ft_case_blame(c, FT_ERANGE, "cfd.c_eta|cfd.leak", err,
                             "cfd.c_eta and cfd.leak = %g are both given, and a leak > 0 sets "
                             "C_eta at each grid: give one (cfd.leak = 0 runs the c_eta given)",
                             c->cfd.leak);
    st = check_external(c, err);
    if (st != FT_OK)
        return st;
    ft_vehicle *veh = malloc(sizeof *veh);
    if (!veh)
        return ft_error_set(err, FT_ENOMEM, "out of memory");
    st = ft_vehicle_init(&c->vehicle, veh, err);
    if (st == FT_OK)
        st = check_derived(c, veh, err);
    else
        with_file(err, st, file, "");
    free(veh);
    if (st != FT_OK)
        return st;
    static const char *const wing_name[FT_NWINGS] = {"right wing: ", "left wing: "};
    for (int i = 0; i < FT_NWINGS; i++) {
        st = ft_wing_motion_check(&c->kinematics.wing[i], err);
        if (st != FT_OK)
            return with_file(err, st, file, wing_name[i]);
    }
    return check_modules(c, err);
}
