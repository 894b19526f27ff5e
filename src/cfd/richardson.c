/* Observed order, Richardson extrapolation and the grid convergence index
 * (flaptrim/richardson.h; Celik et al. 2008, Roache 1994). */
#include "flaptrim/richardson.h"

#include <math.h>
#include <string.h>

const char *ft_rich_status_name(ft_rich_status s)
{
    static const char *const names[FT_RICH_STATUS_COUNT] = {
        "single", "three-grid", "two-grid", "converged", "oscillatory", "order-out-of-band",
        "unsettled"};
    return s >= 0 && s < FT_RICH_STATUS_COUNT ? names[s] : "?";
}

void ft_rich_options_default(ft_rich_options *o)
{
    o->p_formal = 1.0;
    o->p_lo = 0.5;
    o->p_hi = 3.0;
    o->floor = 0.0;
    o->unsettled = 0;
}

double ft_gci_apply(double h1, double h2, double phi1, double phi2, double p)
{
    double rp = pow(h2 / h1, p);
    return phi1 + (phi1 - phi2) / (rp - 1.0);
}

/* Finest value, the coarse-to-fine difference as the error bar. */
static void fall_back(ft_rich_result *r, ft_rich_status why)
{
    r->value = r->phi[0];
    r->extrapolated = NAN;
    r->error_bar = fabs(r->phi[0] - r->phi[1]);
    r->safety = 0.0;
    r->status = why;
}

/* p = |ln|e32/e21| + q(p)| / ln r21, q(p) = ln((r21^p - s)/(r32^p - s)),
 * by fixed-point iteration from q = 0 (exact for a constant ratio). NaN
 * when it does not settle in 100 iterations. The outer |.| of Celik's
 * formula would also give a positive order to differences that grow under
 * refinement (|e21| > |e32|: not converging); those return the negative
 * first estimate, which no band admits. */
static double observed_order(double r21, double r32, double e21, double e32, double s)
{
    double ratio = fabs(e32 / e21), p = log(ratio) / log(r21);
    if (!(p > 0.0))
        return p;
    for (int it = 0; it < 100; it++) {
        double a = pow(r21, p) - s, b = pow(r32, p) - s;
        if (!(a > 0.0) || !(b > 0.0))
            return NAN;
        double next = fabs(log(ratio) + log(a / b)) / log(r21);
        if (fabs(next - p) < 1e-12 * fmax(1.0, p))
            return next;
        p = next;
    }
    return NAN;
}

ft_status ft_gci(int n, const double *h, const double *phi, const ft_rich_options *o,
                        ft_rich_result *out, ft_error *err)
{
    if (!h || !phi || !out || n < 1 || n > FT_RICH_MAX)
        return ft_error_set(err, FT_EINVAL, "ft_gci: need 1 to %d grids", FT_RICH_MAX);
    ft_rich_options def;
    if (!o) {
        ft_rich_options_default(&def);
        o = &def;
    }
    memset(out, 0, sizeof *out);
    out->n = n;
    for (int i = 0; i < n; i++) {
        if (!(h[i] > 0.0) || (i > 0 && !(h[i] > h[i - 1])) || !isfinite(phi[i]))
            return ft_error_set(err, FT_EINVAL,
                                "ft_gci: spacings must increase from the finest grid and "
                                "values be finite");
        out->h[i] = h[i];
        out->phi[i] = phi[i];
    }
    out->order = NAN;
    out->extrapolated = NAN;
    out->value = phi[0];
    out->error_bar = NAN;
    if (n == 1) {
        out->status = FT_RICH_SINGLE;
        return FT_OK;
    }
    double e21 = phi[1] - phi[0], r21 = h[1] / h[0];
    double scale = fmax(fabs(phi[0]), fmax(fabs(phi[1]), n > 2 ? fabs(phi[2]) : 0.0));
    double tiny = fmax(1e-13 * scale, o->floor);
    if (fabs(e21) <= tiny && (n == 2 || fabs(phi[2] - phi[1]) <= tiny)) {
        out->error_bar = 0.0;
        out->status = FT_RICH_CONVERGED;
        return FT_OK;
    }
    if (o->unsettled) {
        fall_back(out, FT_RICH_UNSETTLED);
        return FT_OK;
    }
    double p, fs;
    if (n == 2) {
        p = o->p_formal;
        fs = 3.0;
        out->status = FT_RICH_TWO_GRID;
    } else {
        double e32 = phi[2] - phi[1], r32 = h[2] / h[1];
        if (fabs(e21) <= tiny || e32 * e21 < 0.0) {
            fall_back(out, FT_RICH_OSCILLATORY);
            return FT_OK;
        }
        p = observed_order(r21, r32, e21, e32, 1.0);
        out->order = p;
        if (!isfinite(p) || p < o->p_lo || p > o->p_hi) {
            fall_back(out, FT_RICH_ORDER_OUT);
            return FT_OK;
        }
        fs = 1.25;
        out->status = FT_RICH_THREE_GRID;
    }
    double rp = pow(r21, p);
    out->order = p;
    out->extrapolated = (rp * phi[0] - phi[1]) / (rp - 1.0);
    out->value = out->extrapolated;
    out->error_bar = fs * fabs(e21) / (rp - 1.0);
    out->safety = fs;
    return FT_OK;
}
