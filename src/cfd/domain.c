/* The computational box from the geometry (flaptrim/cfd_domain.h,
 * docs/theory.md §9). */
#include "flaptrim/cfd_domain.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/linalg.h"

enum { SWEEP_PHASES = 256, SWEEP_STATIONS = 65 };

static void grow(double lo[3], double hi[3], const double p[3])
{
    for (int k = 0; k < 3; k++) {
        lo[k] = fmin(lo[k], p[k]);
        hi[k] = fmax(hi[k], p[k]);
    }
}

/* A plate point at chordwise xi, span r, normal zeta (wing frame, [m])
 * in body axes [R]: hinge + R_bw (xi, ±r, zeta). */
static void plate_point(const ft_wing_state *st, double sign, double R, double xi, double r,
                        double zeta, double out[3])
{
    double q[3] = {xi, sign * r, zeta}, b[3];
    m3_mul_v(M3C(st->R_bw), q, b);
    for (int k = 0; k < 3; k++)
        out[k] = (st->hinge[k] + b[k]) / R;
}

ft_status ft_cfd_swept_bounds(const ft_vehicle *v, const ft_kinematics *k, int body, double pad,
                              double lo[3], double hi[3], ft_error *err)
{
    if (!v || !k || !lo || !hi)
        return ft_error_set(err, FT_EINVAL, "ft_cfd_swept_bounds: NULL argument");
    const ft_planform *pf = &v->wing;
    double R = pf->spec.length, r0 = pf->spec.root_offset, x0 = pf->spec.pitch_axis;
    double half = pad * R;
    if (!(R > 0.0) || !(k->frequency > 0.0))
        return ft_error_set(err, FT_ERANGE, "cfd domain: wing length and frequency must be > 0");
    for (int a = 0; a < 3; a++) {
        lo[a] = INFINITY;
        hi[a] = -INFINITY;
    }
    for (int side = 0; side < FT_NWINGS; side++) {
        double sign = side == FT_WING_RIGHT ? 1.0 : -1.0;
        for (int i = 0; i < SWEEP_PHASES; i++) {
            ft_wing_state st;
            ft_kinematics_state(k, (ft_wing_side)side, v->hinge[0],
                                (double)i / SWEEP_PHASES / k->frequency, &st);
            for (int j = 0; j < SWEEP_STATIONS; j++) {
                /* the outline, the root and tip edges padded outward */
                double r = r0 + (R - r0) * j / (SWEEP_STATIONS - 1);
                double c = ft_planform_chord(pf, fmin(fmax(r, r0), R));
                double rr = j == 0 ? r - pad * R : j == SWEEP_STATIONS - 1 ? r + pad * R : r;
                double xs[2] = {x0 * c + pad * R, -(1.0 - x0) * c - pad * R};
                for (int e = 0; e < 2; e++)
                    for (int f = -1; f <= 1; f += 2) {
                        double p[3];
                        plate_point(&st, sign, R, xs[e], rr, f * half, p);
                        grow(lo, hi, p);
                    }
            }
        }
    }
    if (body) {
        const ft_body_spec *b = &v->spec.body;
        double semi[3] = {0.5 * b->length, 0.5 * b->diameter, 0.5 * b->diameter};
        for (int a = 0; a < 3; a++) {
            lo[a] = fmin(lo[a], (b->center[a] - semi[a]) / R - pad);
            hi[a] = fmax(hi[a], (b->center[a] + semi[a]) / R + pad);
        }
    }
    for (int a = 0; a < 3; a++)
        if (!isfinite(lo[a]) || !isfinite(hi[a]))
            return ft_error_set(err, FT_ERANGE, "cfd domain: the swept volume is not finite");
    return FT_OK;
}

void ft_cfd_clearance_of(const double lo[3], const double hi[3], const double box[3],
                         const double origin[3], double sponge, ft_cfd_clearance *c)
{
    memset(c, 0, sizeof *c);
    c->min_gap = INFINITY;
    for (int k = 0; k < 3; k++) {
        c->lo[k] = origin[k] + lo[k];
        c->hi[k] = origin[k] + hi[k];
        c->gap[k][0] = c->lo[k] - sponge;
        c->gap[k][1] = box[k] - sponge - c->hi[k];
        c->image[k] = box[k] - (hi[k] - lo[k]);
        for (int s = 0; s < 2; s++)
            if (c->gap[k][s] < c->min_gap) {
                c->min_gap = c->gap[k][s];
                c->min_axis = k;
                c->min_side = s;
            }
    }
}

static int smooth(int m)
{
    static const int primes[] = {2, 3, 5, 7};
    for (int i = 0; i < 4; i++)
        while (m % primes[i] == 0)
            m /= primes[i];
    return m == 1;
}

int ft_cfd_fft_size(int n, int multiple)
{
    if (multiple < 1)
        multiple = 1;
    int m = n < multiple ? multiple : n;
    m = (m + multiple - 1) / multiple * multiple;
    while (!smooth(m))
        m += multiple;
    return m;
}

ft_status ft_cfd_domain_plan(const double lo[3], const double hi[3], double mean_chord_R,
                             double points_per_chord, double sponge, double clearance,
                             int multiple, int n[3], double box[3], double origin[3],
                             ft_error *err)
{
    if (!(clearance >= 0.0) || !(sponge >= 0.0) || !(mean_chord_R > 0.0))
        return ft_error_set(err, FT_ERANGE, "cfd domain: clearance and sponge must be >= 0");
    double need[3], dx = 0.0;
    int given = n[0] > 0 && n[1] > 0 && n[2] > 0;
    for (int k = 0; k < 3; k++) {
        need[k] = hi[k] - lo[k] + 2.0 * (sponge + clearance);
        if (given)
            dx = fmax(dx, need[k] / n[k]);
    }
    /* a given grid: dx raised to the next power of 1.01 (in R), so that
     * kinematics a little apart (trim and coupling iterations) get the
     * very same box and keep their warm starts; at most 1 % coarser */
    if (given)
        dx = pow(1.01, ceil(log(dx) / log(1.01) - 1e-9));
    if (!given) {
        if (!(points_per_chord > 0.0))
            return ft_error_set(err, FT_ERANGE, "cfd domain: points_per_chord must be > 0");
        dx = mean_chord_R / points_per_chord;
        for (int k = 0; k < 3; k++) {
            double m = ceil(need[k] / dx - 1e-9);
            if (!(m < 65536.0))
                return ft_error_set(err, FT_ERANGE,
                                    "cfd domain: %.0f points along axis %d is too many", m, k);
            n[k] = ft_cfd_fft_size(m < 8.0 ? 8 : (int)m, multiple);
        }
    }
    for (int k = 0; k < 3; k++) {
        box[k] = n[k] * dx;
        origin[k] = 0.5 * box[k] - 0.5 * (lo[k] + hi[k]);
    }
    return FT_OK;
}

/* 0 on every axis: automatic; > 0 on every axis: given; else -1. */
static int all_zero_d(const double a[3])
{
    int z = (a[0] == 0.0) + (a[1] == 0.0) + (a[2] == 0.0);
    return z == 3 ? 1 : z == 0 ? 0 : -1;
}

static int all_zero_i(const int a[3])
{
    int z = (a[0] == 0) + (a[1] == 0) + (a[2] == 0);
    return z == 3 ? 1 : z == 0 ? 0 : -1;
}

static const char *const axis_name = "xyz";

ft_status ft_cfd_domain_resolve(const ft_cfd_options *o, const ft_vehicle *v,
                                const ft_kinematics *k, int multiple, ft_cfd_options *out,
                                ft_cfd_clearance *c, ft_error *err)
{
    if (!o || !v || !k || !out || !c)
        return ft_error_set(err, FT_EINVAL, "ft_cfd_domain_resolve: NULL argument");
    *out = *o;
    int auto_box = all_zero_d(o->box), auto_n = all_zero_i(o->n);
    if (auto_box < 0)
        return ft_error_set(err, FT_ERANGE,
                            "cfd.box_x, cfd.box_y, cfd.box_z: give all three, or none (0: "
                            "the box from the geometry)");
    if (auto_n < 0)
        return ft_error_set(err, FT_ERANGE,
                            "cfd.nx, cfd.ny, cfd.nz: give all three, or none (0: from "
                            "cfd.points_per_chord)");
    double R = v->wing.spec.length, cbar = v->wing.mean_chord / R;
    /* the plate the mask will draw (cfd_model.c wing_of) */
    double dx_guess = auto_n ? cbar / o->points_per_chord
                      : auto_box ? 0.0
                                 : ft_cfd_grid_dx(o);
    double t = ft_cfd_plate_thickness(o, dx_guess);
    double h = o->smoothing > 0.0 ? o->smoothing : o->mask_smoothing * dx_guess;
    double lo[3], hi[3];
    ft_status st = ft_cfd_swept_bounds(v, k, o->body, 0.5 * t + h, lo, hi, err);
    if (st != FT_OK)
        return st;
    if (auto_box) {
        if (!auto_n)
            memcpy(out->n, o->n, sizeof out->n);
        st = ft_cfd_domain_plan(lo, hi, cbar, o->points_per_chord, o->sponge, o->clearance,
                                multiple, out->n, out->box, out->origin, err);
        if (st != FT_OK)
            return st;
        if (o->origin[0] >= 0.0) /* a user origin: keep it */
            memcpy(out->origin, o->origin, sizeof out->origin);
    } else {
        if (auto_n) {
            double dx = cbar / o->points_per_chord;
            for (int a = 0; a < 3; a++)
                out->n[a] = ft_cfd_fft_size((int)ceil(o->box[a] / dx - 1e-9), multiple);
        }
        for (int a = 0; a < 3; a++)
            out->origin[a] = o->origin[a] >= 0.0 ? o->origin[a] : 0.5 * o->box[a];
    }
    ft_cfd_clearance_of(lo, hi, out->box, out->origin, o->sponge, c);
    /* refused when the sponge reaches the wings themselves (the plates
     * without the mask's numerical pad, which is wider on coarse grids);
     * the padded volume is what the clearance reports */
    double glo[3], ghi[3];
    ft_cfd_clearance g;
    st = ft_cfd_swept_bounds(v, k, o->body, 0.0, glo, ghi, err);
    if (st != FT_OK)
        return st;
    ft_cfd_clearance_of(glo, ghi, out->box, out->origin, o->sponge, &g);
    if (g.min_gap <= 0.0) {
        int a = g.min_axis;
        c->min_axis = g.min_axis;
        c->min_side = g.min_side;
        double need = hi[a] - lo[a] + 2.0 * (o->sponge + o->clearance);
        return ft_error_set(err, FT_ERANGE,
                            "cfd.box_%c, cfd.sponge: the sponge at the %s %c face reaches %.3g R "
                            "into the volume the wings sweep; the box needs box_%c >= %.3g R "
                            "for the clearance %.3g R (or box_x = box_y = box_z = 0: the box "
                            "from the geometry)",
                            axis_name[a], g.min_side ? "high" : "low", axis_name[a], -g.min_gap,
                            axis_name[a], need, o->clearance);
    }
    return FT_OK;
}

double ft_cfd_grid_dx(const ft_cfd_options *o)
{
    return fmax(o->box[0] / o->n[0], fmax(o->box[1] / o->n[1], o->box[2] / o->n[2]));
}

int ft_cfd_placement_sensitive(double mean_chord_R, double dx)
{
    return mean_chord_R / dx < FT_CFD_PLACEMENT_PPC * (1.0 - 1e-9);
}

double ft_cfd_plate_thickness(const ft_cfd_options *o, double dx)
{
    return o->thickness > 0.0 ? o->thickness : o->mask_thickness * dx;
}

void ft_cfd_domain_describe(const ft_cfd_options *o, const ft_cfd_clearance *c,
                            double mean_chord_R, char *buf, size_t size)
{
    double dx = ft_cfd_grid_dx(o);
    snprintf(buf, size,
             "box %.3f x %.3f x %.3f R, grid %d x %d x %d, dx = %.4g R (c/dx = %.2f), sponge "
             "%.3g R; clearance to the sponge (low/high face) x %.2f/%.2f, y %.2f/%.2f, z %.2f/%.2f R; "
             "periodic images %.2f, %.2f, %.2f R apart",
             o->box[0], o->box[1], o->box[2], o->n[0], o->n[1], o->n[2], dx, mean_chord_R / dx,
             o->sponge, c->gap[0][0], c->gap[0][1], c->gap[1][0], c->gap[1][1], c->gap[2][0],
             c->gap[2][1], c->image[0], c->image[1], c->image[2]);
}
