/* Delta airloads and the QS + delta model (flaptrim/couple.h,
 * docs/theory.md §11). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/linalg.h"
#include "flaptrim/couple.h"
#include "aero/aero_private.h"

static const char *const qref_names[FT_QREF_COUNT] = {"cycle", "instantaneous"};

const char *ft_qref_mode_name(ft_qref_mode m)
{
    return (m >= 0 && m < FT_QREF_COUNT) ? qref_names[m] : NULL;
}

ft_status ft_delta_create(int n, ft_delta **out, ft_error *err)
{
    *out = NULL;
    if (n < 1)
        return ft_error_set(err, FT_EINVAL, "delta: need >= 1 phase");
    ft_delta *d = calloc(1, sizeof *d);
    if (!d)
        return ft_error_set(err, FT_ENOMEM, "out of memory for the delta");
    d->n = n;
    d->phase = calloc((size_t)n, sizeof *d->phase);
    d->dC[0] = calloc((size_t)n * 6, sizeof *d->dC[0]);
    d->dC[1] = calloc((size_t)n * 6, sizeof *d->dC[1]);
    d->dB = calloc((size_t)n * 6, sizeof *d->dB);
    if (!d->phase || !d->dC[0] || !d->dC[1] || !d->dB) {
        ft_delta_destroy(&d);
        return ft_error_set(err, FT_ENOMEM, "out of memory for the delta");
    }
    d->q_floor = 0.05;
    *out = d;
    return FT_OK;
}

void ft_delta_destroy(ft_delta **d)
{
    if (!d || !*d)
        return;
    free((*d)->phase);
    free((*d)->dC[0]);
    free((*d)->dC[1]);
    free((*d)->dB);
    free(*d);
    *d = NULL;
}

/* Reference pressure of wing s at sample i: the cycle-constant q_ref, or
 * the dynamic pressure of the 75 %-span point's velocity normal to the
 * span, q = 1/2 rho |v_perp|^2, floored at q_floor q_ref (it vanishes at
 * stroke reversal in hover). */
static double reference_q(const ft_delta *d, const ft_flight_state *fs, const ft_vehicle *veh,
                          double rho, const ft_cycle_loads *L, int s, int i)
{
    double q_ref = L->q_ref;
    if (d->qref == FT_QREF_CYCLE)
        return q_ref;
    const ft_wing_state *st = &L->state[s][i];
    double r = 0.75 * veh->wing.spec.length, p[3], W[3], v[3], wxp[3], Wxs[3];
    for (int k = 0; k < 3; k++)
        p[k] = st->hinge[k] + r * st->span[k];
    v3_cross(fs->omega, p, wxp);
    v3_cross(st->omega, st->span, Wxs);
    for (int k = 0; k < 3; k++)
        v[k] = fs->velocity[k] + wxp[k] + r * Wxs[k];
    double along = v3_dot(v, st->span);
    for (int k = 0; k < 3; k++)
        W[k] = v[k] - along * st->span[k];
    double q = 0.5 * rho * v3_dot(W, W);
    return fmax(q, d->q_floor * q_ref);
}

ft_status ft_delta_compute(const ft_vehicle *veh, const ft_flight *flight,
                           const ft_kinematics *kin, const ft_cycle_loads *hf,
                           const ft_cycle_loads *qs, ft_delta *d, ft_error *err)
{
    (void)kin;
    if (hf->n != qs->n || hf->n != d->n)
        return ft_error_set(err, FT_EINVAL, "delta: high-fidelity, QS and delta phases differ");
    ft_flight_state fs;
    ft_status st = ft_flight_state_eval(flight, veh->spec.gravity, &fs, err);
    if (st != FT_OK)
        return st;
    double S = veh->wing.area, R = veh->wing.spec.length;
    for (int i = 0; i < d->n; i++) {
        if (fabs(hf->phase[i] - qs->phase[i]) > 1e-12)
            return ft_error_set(err, FT_EINVAL, "delta: phase %d differs between models", i);
        d->phase[i] = hf->phase[i];
        for (int s = 0; s < FT_NWINGS; s++) {
            double q = reference_q(d, &fs, veh, flight->air.density, qs, s, i);
            double *c = &d->dC[s][6 * i];
            for (int k = 0; k < 3; k++) {
                c[k] = (hf->wing[s][i].F_w[k] - qs->wing[s][i].F_w[k]) / (q * S);
                c[3 + k] = (hf->wing[s][i].M_w[k] - qs->wing[s][i].M_w[k]) / (q * S * R);
            }
        }
        /* the body has no strip velocity: always the cycle q_ref */
        double *b = &d->dB[6 * i];
        for (int k = 0; k < 3; k++) {
            b[k] = (hf->body[i].F_b[k] - qs->body[i].F_b[k]) / (qs->q_ref * S);
            b[3 + k] = (hf->body[i].M_cg[k] - qs->body[i].M_cg[k]) / (qs->q_ref * S * R);
        }
    }
    return FT_OK;
}

double ft_delta_relative_change(const ft_delta *a, const ft_delta *b)
{
    double num = 0.0, den = 0.0;
    for (int s = 0; s <= FT_NWINGS; s++) {
        const double *x = s < FT_NWINGS ? a->dC[s] : a->dB, *y = s < FT_NWINGS ? b->dC[s] : b->dB;
        for (int i = 0; i < 6 * a->n && i < 6 * b->n; i++) {
            num += (x[i] - y[i]) * (x[i] - y[i]);
            den += y[i] * y[i];
        }
    }
    return den > 0.0 ? sqrt(num / den) : (num > 0.0 ? INFINITY : 0.0);
}

/* Coefficients `coef` (a wing's dC or the body's dB) at phase ph by periodic
 * linear interpolation between the stored phases (sorted, in [0, 1)). */
static void delta_at(const ft_delta *d, const double *coef, double ph, double out[6])
{
    int n = d->n, j = 0;
    ph -= floor(ph);
    while (j < n && d->phase[j] <= ph)
        j++;
    int lo = (j - 1 + n) % n, hi = j % n;
    double p0 = d->phase[lo], p1 = d->phase[hi];
    if (p1 <= p0)
        p1 += 1.0;
    double x = ph < p0 ? ph + 1.0 : ph;
    double w = p1 > p0 ? (x - p0) / (p1 - p0) : 0.0;
    for (int c = 0; c < 6; c++)
        out[c] = (1.0 - w) * coef[6 * lo + c] + w * coef[6 * hi + c];
}

ft_status ft_delta_resample(const ft_delta *src, ft_delta *dst, ft_error *err)
{
    if (!src || !dst || src->n < 1 || dst->n < 1)
        return ft_error_set(err, FT_EINVAL, "ft_delta_resample: bad argument");
    for (int i = 0; i < dst->n; i++) {
        for (int s = 0; s < FT_NWINGS; s++)
            delta_at(src, src->dC[s], dst->phase[i], &dst->dC[s][6 * i]);
        delta_at(src, src->dB, dst->phase[i], &dst->dB[6 * i]);
    }
    dst->qref = src->qref;
    dst->q_floor = src->q_floor;
    return FT_OK;
}

typedef struct {
    ft_aero_model *qs;
    const ft_delta *delta;
} qs_delta_state;

static ft_status qs_delta_evaluate(void *state, const ft_aero_input *in, ft_cycle_loads *L,
                                   ft_error *err)
{
    qs_delta_state *q = state;
    const ft_aero_model_type *t = ft_aero_type_of(q->qs);
    ft_status st = t->evaluate(ft_aero_state_of(q->qs), in, L, err);
    if (st != FT_OK)
        return st;
    double S = in->vehicle->wing.area, R = in->vehicle->wing.spec.length;
    for (int i = 0; i < L->n; i++) {
        double b[6];
        delta_at(q->delta, q->delta->dB, L->phase[i], b);
        for (int k = 0; k < 3; k++) {
            L->body[i].F_b[k] += L->q_ref * S * b[k];
            L->body[i].M_cg[k] += L->q_ref * S * R * b[3 + k];
        }
        for (int s = 0; s < FT_NWINGS; s++) {
            double c[6];
            delta_at(q->delta, q->delta->dC[s], L->phase[i], c);
            double qq = reference_q(q->delta, in->flight_state, in->vehicle,
                                    in->flight->air.density, L, s, i);
            for (int k = 0; k < 3; k++) {
                L->wing[s][i].F_w[k] += qq * S * c[k];
                L->wing[s][i].M_w[k] += qq * S * R * c[3 + k];
            }
        }
    }
    return FT_OK;
}

static void qs_delta_destroy(void *state) { free(state); }

/* The QS part sees the body motion; the frozen delta is a function of phase. */
static const ft_aero_model_type qs_delta_type = {"qs+delta", qs_delta_evaluate, qs_delta_destroy,
                                                 1};

ft_status ft_qs_delta_create(ft_aero_model *qs, const ft_delta *delta, ft_aero_model **out,
                             ft_error *err)
{
    if (!qs || !delta || !out)
        return ft_error_set(err, FT_EINVAL, "ft_qs_delta_create: NULL argument");
    qs_delta_state *q = calloc(1, sizeof *q);
    if (!q)
        return ft_error_set(err, FT_ENOMEM, "out of memory");
    q->qs = qs;
    q->delta = delta;
    return ft_aero_create(&qs_delta_type, q, out, err);
}
