/* Sweeps with continuation and the flight envelope (flaptrim/sweep.h,
 * docs/theory.md §8.3-8.4). */
#include "flaptrim/sweep.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *skip_space(const char *s)
{
    while (*s && isspace((unsigned char)*s))
        s++;
    return s;
}

/* One number of START:STEP:STOP; the last may carry the unit. */
static ft_status parse_number(const char *text, const char **end, double *v, const char *what,
                              ft_error *err)
{
    char *e;
    *v = strtod(text, &e);
    if (e == text || !isfinite(*v))
        return ft_error_set_at(err, FT_EPARSE, "--vary", 0, NULL,
                               "expected a number for %s in SECTION.KEY=START:STEP:STOP[ UNIT], "
                               "got '%.40s'",
                               what, text);
    *end = e;
    return FT_OK;
}

ft_status ft_sweep_range_parse(const char *text, ft_sweep_range *r, ft_error *err)
{
    memset(r, 0, sizeof *r);
    const char *eq = text ? strchr(text, '=') : NULL;
    if (!eq || eq == text || (size_t)(eq - text) >= sizeof r->key)
        return ft_error_set_at(err, FT_EPARSE, "--vary", 0, NULL,
                               "expected SECTION.KEY=START:STEP:STOP[ UNIT], e.g. "
                               "flight.speed=0:0.1:1.8 m/s (got '%s')",
                               text ? text : "");
    memcpy(r->key, text, (size_t)(eq - text));
    const char *p = skip_space(eq + 1), *e = p;
    ft_status st = parse_number(p, &e, &r->start, "START", err);
    if (st == FT_OK && *(e = skip_space(e)) != ':')
        st = ft_error_set_at(err, FT_EPARSE, "--vary", 0, r->key, "expected ':' after START");
    if (st == FT_OK)
        st = parse_number(skip_space(e + 1), &e, &r->step, "STEP", err);
    if (st == FT_OK && *(e = skip_space(e)) != ':')
        st = ft_error_set_at(err, FT_EPARSE, "--vary", 0, r->key, "expected ':' after STEP");
    if (st == FT_OK)
        st = parse_number(skip_space(e + 1), &e, &r->stop, "STOP", err);
    if (st != FT_OK)
        return st;
    const char *unit = skip_space(e);
    size_t n = strlen(unit);
    while (n > 0 && isspace((unsigned char)unit[n - 1]))
        n--;
    if (n >= sizeof r->unit)
        return ft_error_set_at(err, FT_EPARSE, "--vary", 0, r->key, "unit '%s' too long", unit);
    memcpy(r->unit, unit, n);
    r->unit[n] = '\0';
    if (r->step == 0.0 || (r->stop - r->start) * r->step < 0.0)
        return ft_error_set_at(err, FT_ERANGE, "--vary", 0, r->key,
                               "STEP must be non-zero and lead from START to STOP");
    double count = floor((r->stop - r->start) / r->step + 1e-9) + 1.0;
    if (count > FT_SWEEP_MAX_POINTS)
        return ft_error_set_at(err, FT_ERANGE, "--vary", 0, r->key,
                               "%.0f points requested, at most %d", count, FT_SWEEP_MAX_POINTS);
    r->n = (int)count;
    return FT_OK;
}

double ft_sweep_value(const ft_sweep_range *r, int i) { return r->start + i * r->step; }

/* "key=VALUE UNIT" through the case parser, so every value is checked as
 * a --set would be. */
static ft_status set_value(ft_case *c, const char *key, double v, const char *unit, ft_error *err)
{
    char assign[256];
    snprintf(assign, sizeof assign, "%s=%.17g%s%s", key, v, unit[0] ? " " : "", unit);
    return ft_case_set(c, assign, err);
}

/* SI unit of a key from the key table ("" for dimensionless). */
static const char *si_unit(const char *section_key)
{
    const ft_case_key_info *k = ft_case_key_lookup(section_key);
    return (k && strcmp(k->unit, "-")) ? k->unit : "";
}

/* Continuation: start from the trim variables of the last converged point
 * (kinematics of both wings and the body pitch), everything else from the
 * case as set for this point. */
static void continue_from(ft_case *c, const ft_kinematics *kin, const ft_flight *flight,
                          const ft_trim_options *o)
{
    for (int v = 0; v < o->n_vars; v++)
        for (int s = 0; s < FT_NWINGS; s++) {
            ft_wing_motion *dst = &c->kinematics.wing[s];
            const ft_wing_motion *src = &kin->wing[s];
            switch (o->vars[v]) {
            case FT_TRIM_PHI_MAX:
                dst->phi_max = src->phi_max;
                break;
            case FT_TRIM_PHI_OFF:
                dst->phi_off = src->phi_off;
                break;
            case FT_TRIM_BETA:
                dst->beta = src->beta;
                break;
            case FT_TRIM_ALPHA_MID:
                dst->alpha_mid = src->alpha_mid;
                break;
            case FT_TRIM_BODY_PITCH:
                c->flight.body_pitch = flight->body_pitch;
                break;
            default:
                break;
            }
        }
}

ft_status ft_sweep_case_at(const ft_case *base, const ft_sweep_range *range, int i,
                           const ft_sweep_point *prev, ft_case *out, double *value_si,
                           ft_error *err)
{
    *out = *base;
    ft_status st = set_value(out, range->key, ft_sweep_value(range, i), range->unit, err);
    if (st != FT_OK)
        return st;
    if (value_si)
        ft_case_get_number(out, range->key, value_si, NULL);
    if (prev && prev->converged)
        continue_from(out, &prev->kinematics, &prev->flight, &out->trim);
    return FT_OK;
}

static void fill_point(ft_sweep_point *p, const ft_trim_result *r)
{
    p->status = r->status;
    p->converged = r->converged;
    p->iterations = r->iterations;
    p->n = r->n;
    memcpy(p->x, r->x, sizeof p->x);
    p->residual_norm = r->residual_norm;
    snprintf(p->bound, sizeof p->bound, "%s", r->bound);
    p->mean = r->mean;
    p->kinematics = r->kinematics;
    p->flight = r->flight;
}

/* Trim the case at one value, continuing from `prev` when it converged. */
static ft_status trim_at(const ft_case *base, ft_aero_model *m, const char *key, double v,
                         const char *unit, const ft_trim_result *prev, int have_prev,
                         ft_trim_result *r, ft_error *err)
{
    ft_case c = *base;
    ft_status st = set_value(&c, key, v, unit, err);
    if (st != FT_OK)
        return st;
    if (have_prev)
        continue_from(&c, &prev->kinematics, &prev->flight, &c.trim);
    ft_vehicle veh;
    if ((st = ft_vehicle_init(&c.vehicle, &veh, err)) != FT_OK)
        return st;
    ft_error terr;
    ft_trim_solve(m, &veh, &c.flight, &c.kinematics, &c.trim, r, &terr);
    if (r->n == 0) { /* configuration error, not a failed trim */
        if (err)
            *err = terr;
        return terr.code;
    }
    if (!r->converged && !r->bound[0])
        snprintf(r->bound, sizeof r->bound, "%.*s", (int)sizeof r->bound - 1, terr.message);
    return FT_OK;
}

ft_status ft_sweep_run(const ft_case *base, ft_aero_model *m, const ft_sweep_range *range,
                       ft_sweep_point *points, ft_trim_result *r, ft_sweep_progress progress,
                       void *ctx, ft_error *err)
{
    /* validate every value first: a bad range fails before any work */
    for (int i = 0; i < range->n; i++) {
        ft_case c = *base;
        ft_status st = set_value(&c, range->key, ft_sweep_value(range, i), range->unit, err);
        if (st != FT_OK)
            return st;
    }
    ft_trim_result *prev = malloc(sizeof *prev);
    if (!prev)
        return ft_error_set(err, FT_ENOMEM, "out of memory for the sweep");
    int have_prev = 0;
    ft_status st = FT_OK;
    for (int i = 0; i < range->n && st == FT_OK; i++) {
        double v = ft_sweep_value(range, i);
        st = trim_at(base, m, range->key, v, range->unit, prev, have_prev, r, err);
        if (st != FT_OK)
            break;
        ft_sweep_point *p = &points[i];
        memset(p, 0, sizeof *p);
        p->value = v;
        ft_case c = *base;
        set_value(&c, range->key, v, range->unit, NULL);
        ft_case_get_number(&c, range->key, &p->value_si, NULL);
        fill_point(p, r);
        if (r->converged) {
            *prev = *r;
            have_prev = 1;
        }
        if (progress)
            progress(ctx, i, range->n, p);
    }
    free(prev);
    return st;
}

ft_status ft_envelope_search(const ft_case *base, ft_aero_model *m, const char *key,
                             double step, double max, double tol, ft_envelope_result *res,
                             ft_trim_result *r, ft_sweep_progress progress, void *ctx,
                             ft_error *err)
{
    memset(res, 0, sizeof *res);
    if (!(step > 0.0) || !(tol > 0.0) || !isfinite(max))
        return ft_error_set(err, FT_EINVAL, "envelope: step and tolerance must be > 0");
    const char *unit = si_unit(key);
    double v;
    ft_status st = ft_case_get_number(base, key, &v, err);
    if (st != FT_OK)
        return st;
    ft_trim_result *good = malloc(sizeof *good);
    if (!good)
        return ft_error_set(err, FT_ENOMEM, "out of memory for the envelope search");
    /* march up from the case's value with continuation */
    st = trim_at(base, m, key, v, unit, NULL, 0, r, err);
    res->trims++;
    if (st == FT_OK && !r->converged) {
        st = ft_error_set(err, FT_ENOCONV, "no trim at the starting %s = %g: %s", key, v,
                          r->bound);
        free(good);
        return st;
    }
    double lo = v, hi = NAN;
    *good = *r;
    while (st == FT_OK && lo < max) {
        double next = fmin(lo + step, max);
        st = trim_at(base, m, key, next, unit, good, 1, r, err);
        res->trims++;
        if (st != FT_OK)
            break;
        if (progress) {
            ft_sweep_point p = {0};
            p.value = p.value_si = next;
            fill_point(&p, r);
            progress(ctx, res->trims, 0, &p);
        }
        if (!r->converged) {
            hi = next;
            snprintf(res->why, sizeof res->why, "%s", r->bound);
            break;
        }
        *good = *r;
        lo = next;
    }
    /* bisect between the last trim and the first failure */
    while (st == FT_OK && isfinite(hi) && hi - lo > tol) {
        double mid = 0.5 * (lo + hi);
        st = trim_at(base, m, key, mid, unit, good, 1, r, err);
        res->trims++;
        if (st != FT_OK)
            break;
        if (r->converged) {
            *good = *r;
            lo = mid;
        } else {
            hi = mid;
            snprintf(res->why, sizeof res->why, "%s", r->bound);
        }
    }
    if (st == FT_OK) {
        res->value_si = lo;
        res->failed_si = hi;
        res->found_failure = isfinite(hi);
        res->last.value = res->last.value_si = lo;
        fill_point(&res->last, good);
    }
    free(good);
    return st;
}
