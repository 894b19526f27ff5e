/* Mask provider: a flapping wing, a thin plate of the planform moving with
 * the wing kinematics relative to the body (flaptrim/cfd_masks.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cfd/mask_step.h"
#include "cfd/parts.h"
#include "cfd/solver.h"
#include "cfd/symmetry.h"
#include "cfd/wing_strips.h"
#include "core/linalg.h"
#include "flaptrim/cfd_masks.h"

typedef struct {
    ft_cfd_wing w;
    double R;           /* wing length [m]: the length unit              */
    double sign;        /* +1 right wing, -1 left: r = sign * eta        */
    double le, te;      /* max chord ahead of / behind the pitch axis [R] */
} wing_part;

/* t = 1 dx, h = dx / 2: the thinnest plate the grid still sees whole (every
 * grid line through it meets a point with chi >= 1/2). Measured on the
 * baseline hover (docs/theory.md §9): the mean lift moves 3 % from 64^3 to
 * 96^3 with this plate, and 2.3x with the earlier t = 3 dx, h = 1.5 dx,
 * whose blunt edges grew with dx. */
void ft_cfd_wing_default_mask(double dx, double *thickness, double *smoothing)
{
    *thickness = dx;
    *smoothing = 0.5 * dx;
}

void ft_cfd_body_to_box(const double origin[3], double R, const double p[3], double x[3])
{
    for (int k = 0; k < 3; k++)
        x[k] = origin[k] + p[k] / R;
}

/* Wing state at solver time t (units of 1/f): phase t - t0. */
static void wing_state(const wing_part *wp, double t, ft_wing_state *st)
{
    ft_wing_angles a;
    ft_wing_angles_eval(&wp->w.motion, wp->w.frequency, (t - wp->w.t0) / wp->w.frequency, &a);
    ft_wing_state_eval(wp->w.side, wp->w.hinge_right, &a, st);
}

/* Box of the plate [-(1 - x0) c_max - h, x0 c_max + h] x [r0 - h, R + h] x
 * [-t/2 - h, t/2 + h] (wing frame, span along +-y), mapped to the box by
 * the wing's rotation: the axis-aligned box of its 8 corners. */
static ft_status wing_bounds(void *ctx, double t, double lo[3], double hi[3], ft_error *err)
{
    (void)err;
    const wing_part *wp = ctx;
    ft_wing_state st;
    wing_state(wp, t, &st);
    double h = wp->w.smoothing, half = 0.5 * wp->w.thickness + h;
    double r0 = wp->w.planform.spec.root_offset / wp->R - h, r1 = 1.0 + h;
    double xs[2] = {-wp->te - h, wp->le + h}, ys[2] = {wp->sign * r0, wp->sign * r1},
           zs[2] = {-half, half};
    double hinge[3];
    ft_cfd_body_to_box(wp->w.origin, wp->R, st.hinge, hinge);
    for (int k = 0; k < 3; k++) {
        lo[k] = INFINITY;
        hi[k] = -INFINITY;
    }
    for (int c = 0; c < 8; c++) {
        double q[3] = {xs[c & 1], ys[(c >> 1) & 1], zs[(c >> 2) & 1]}, b[3];
        m3_mul_v(M3C(st.R_bw), q, b);
        for (int k = 0; k < 3; k++) {
            lo[k] = fmin(lo[k], hinge[k] + b[k]);
            hi[k] = fmax(hi[k], hinge[k] + b[k]);
        }
    }
    return FT_OK;
}

static ft_status wing_fill(void *ctx, double t, const ft_ns_box *box, double *chi,
                           double *const us[3], ft_error *err)
{
    (void)err;
    const wing_part *wp = ctx;
    ft_wing_state st;
    wing_state(wp, t, &st);
    const double R = wp->R, h = wp->w.smoothing, half = 0.5 * wp->w.thickness;
    const double r0 = wp->w.planform.spec.root_offset / R, x0 = wp->w.planform.spec.pitch_axis;
    double hinge[3], omega[3];
    ft_cfd_body_to_box(wp->w.origin, R, st.hinge, hinge);
    for (int k = 0; k < 3; k++)
        omega[k] = st.omega[k] / wp->w.frequency; /* rad/s -> per period */
    size_t n = 0;
    for (int k = 0; k < box->count[2]; k++)
        for (int j = 0; j < box->count[1]; j++)
            for (int i = 0; i < box->count[0]; i++, n++) {
                double d[3] = {(box->lo[0] + i) * box->dx[0] - hinge[0],
                               (box->lo[1] + j) * box->dx[1] - hinge[1],
                               (box->lo[2] + k) * box->dx[2] - hinge[2]};
                double xi[3];
                m3_tmul_v(M3C(st.R_bw), d, xi);
                double r = wp->sign * xi[1];
                double c = ft_planform_chord(&wp->w.planform, r * R) / R;
                double d_chord = fmax(xi[0] - x0 * c, -(1.0 - x0) * c - xi[0]);
                double d_span = fmax(r0 - r, r - 1.0);
                double x = ft_smooth_step(fabs(xi[2]) - half, h) *
                           ft_smooth_step(fmax(d_chord, d_span), h);
                chi[n] = x;
                /* d in R, omega in rad per period: omega x d is in R f */
                double wd[3];
                v3_cross(omega, d, wd);
                for (int m = 0; m < 3; m++)
                    us[m][n] = x > 0.0 ? wd[m] : 0.0;
            }
    return FT_OK;
}

static void wing_destroy(void *ctx) { free(ctx); }

static const ft_ns_part_type wing_type = {"wing", 0, wing_bounds, wing_fill, wing_destroy};

ft_status ft_cfd_add_wing(ft_ns_solver *s, const ft_cfd_wing *w, int *part_id, ft_error *err)
{
    if (!s || !w)
        return ft_error_set(err, FT_EINVAL, "ft_cfd_add_wing: NULL argument");
    if (!(w->thickness > 0.0) || !(w->smoothing > 0.0) || !(w->frequency > 0.0))
        return ft_error_set(err, FT_ERANGE,
                            "cfd wing: thickness, smoothing and frequency must be > 0");
    ft_status st = ft_wing_motion_check(&w->motion, err);
    if (st != FT_OK)
        return st;
    wing_part *wp = calloc(1, sizeof *wp);
    if (!wp)
        return ft_error_set(err, FT_ENOMEM, "cfd: out of memory for a wing");
    wp->w = *w;
    wp->R = w->planform.spec.length;
    wp->sign = w->side == FT_WING_RIGHT ? 1.0 : -1.0;
    double cmax = w->planform.max_chord / wp->R, x0 = w->planform.spec.pitch_axis;
    wp->le = x0 * cmax;
    wp->te = (1.0 - x0) * cmax;
    /* the wing turns about its hinge: its box always fits in the cube of
     * the sphere through the farthest corner of the plate box */
    double h = w->smoothing, far_x = fmax(wp->le, wp->te) + h, far_z = 0.5 * w->thickness + h;
    double radius = sqrt((1.0 + h) * (1.0 + h) + far_x * far_x + far_z * far_z);
    double extent[3] = {2.0 * radius, 2.0 * radius, 2.0 * radius};
    int id;
    st = ft_ns_add_part(s, &wing_type, wp, extent, &id, err);
    if (st != FT_OK)
        return st;
    /* moment point: the hinge, fixed in the body frame (box) */
    double hinge[3], hb[3];
    memcpy(hb, w->hinge_right, sizeof hb);
    if (w->side == FT_WING_LEFT)
        hb[1] = -hb[1];
    ft_cfd_body_to_box(w->origin, wp->R, hb, hinge);
    st = ft_ns_set_moment_point(s, id, hinge, err);
    if (st == FT_OK && part_id)
        *part_id = id;
    return st;
}

/* The strip frame of wing `wp` at time t: hinge in the box, R_BW, the
 * root r0 and the strip width. */
typedef struct {
    ft_wing_state ws;
    double hinge[3], r0, width, sign;
    int nbins;
} strip_frame;

static void strip_frame_of(const wing_part *wp, double t, int nbins, strip_frame *f)
{
    wing_state(wp, t, &f->ws);
    ft_cfd_body_to_box(wp->w.origin, wp->R, f->ws.hinge, f->hinge);
    f->r0 = wp->w.planform.spec.root_offset / wp->R;
    f->width = (1.0 - f->r0) / nbins;
    f->sign = wp->sign;
    f->nbins = nbins;
}

/* Strip of the grid point x [R]: of its span coordinate r = +-eta,
 * clamped to [0, nbins) (the smoothed edges and the root). */
static int strip_index(const strip_frame *f, const double x[3])
{
    double d[3] = {x[0] - f->hinge[0], x[1] - f->hinge[1], x[2] - f->hinge[2]}, xi[3];
    m3_tmul_v(M3C(f->ws.R_bw), d, xi);
    int bin = (int)floor((f->sign * xi[1] - f->r0) / f->width);
    return bin < 0 ? 0 : (bin >= f->nbins ? f->nbins - 1 : bin);
}

ft_status ft_cfd_wing_strips(const ft_ns_solver *s, int part, int nbins, int *bin, ft_error *err)
{
    if (!s || part < 0 || part >= s->nparts || s->parts[part].type != &wing_type || nbins < 1)
        return ft_error_set(err, FT_EINVAL, "cfd: span strips need a wing part and >= 1 strip");
    const ft_ns_part *p = &s->parts[part];
    strip_frame f;
    strip_frame_of(p->ctx, ft_ns_time(s), nbins, &f);
    const ft_ns_box *b = &p->box;
    size_t n = 0;
    for (int k = 0; k < b->count[2]; k++)
        for (int j = 0; j < b->count[1]; j++)
            for (int i = 0; i < b->count[0]; i++, n++) {
                double x[3] = {(b->lo[0] + i) * b->dx[0], (b->lo[1] + j) * b->dx[1],
                               (b->lo[2] + k) * b->dx[2]};
                bin[n] = strip_index(&f, x);
            }
    return FT_OK;
}

/* Spanwise distribution of the penalization force on a wing at the
 * solver's current time t: with f = (chi/C_eta)(u - u_s) the force density
 * of the fluid on the plate, each grid point of the wing's box goes to the
 * strip of its span coordinate r = +-eta (docs/theory.md §9),
 *   F_j = sum_{r in strip j} f dV,   P_j = -sum f . u_s dV,
 * strips of equal width on [r0, R]. The masks are refreshed at t first
 * (exactly what the next step does), so f pairs u(t) with chi(t). The
 * unsteady correction d/dt \int chi u_s is not distributed. */
ft_status ft_cfd_wing_span_loads(ft_ns_solver *s, int part, const double *const u[3], int nbins,
                                 double *force, double *power, ft_error *err)
{
    if (!s || part < 0 || part >= s->nparts || s->parts[part].type != &wing_type || nbins < 1)
        return ft_error_set(err, FT_EINVAL, "cfd: span loads need a wing part and >= 1 strip");
    double t = ft_ns_time(s);
    ft_status st = ft_ns_parts_update(s, t, err);
    if (st != FT_OK)
        return st;
    memset(force, 0, (size_t)nbins * 3 * sizeof *force);
    memset(power, 0, (size_t)nbins * sizeof *power);
    /* With MPI each rank sums its own z-planes of the box (none when the
     * box misses them: a count is 0), then the strips are summed. */
    const ft_ns_part *p = &s->parts[part];
    strip_frame sf;
    strip_frame_of(p->ctx, t, nbins, &sf);
    const double inv_eta = 1.0 / s->opt.c_eta, dV = s->grid.dV;
    const ft_ns_box *b = &p->box;
    const int nx = s->layout->n[0], ny = s->layout->n[1];
    size_t n = 0;
    for (int k = 0; k < b->count[2]; k++)
        for (int j = 0; j < b->count[1]; j++)
            for (int i = 0; i < b->count[0]; i++, n++) {
                double chi = p->chi[n];
                if (chi <= 0.0)
                    continue;
                double x[3] = {(b->lo[0] + i) * b->dx[0], (b->lo[1] + j) * b->dx[1],
                               (b->lo[2] + k) * b->dx[2]};
                int bin = strip_index(&sf, x);
                /* ft_ns_get_velocity layout: local z-plane, x fastest */
                size_t g = ((size_t)(b->lo[2] + k - s->layout->z0) * ny + (size_t)(b->lo[1] + j)) *
                               (size_t)nx + (size_t)(b->lo[0] + i);
                double fp = 0.0;
                for (int c = 0; c < 3; c++) {
                    double f = chi * inv_eta * (u[c][g] - p->us[c][n]) * dV;
                    force[3 * bin + c] += f;
                    fp += f * p->us[c][n];
                }
                power[bin] -= fp;
            }
    ft_fft_sum(s->fft, force, 3 * nbins);
    ft_fft_sum(s->fft, power, nbins);
    return FT_OK;
}

double ft_cfd_wing_mirror_gap(const ft_cfd_wing *right, int phases)
{
    enum { STATIONS = 64 };
    wing_part wp;
    memset(&wp, 0, sizeof wp);
    wp.w = *right;
    wp.w.side = FT_WING_RIGHT;
    wp.R = right->planform.spec.length;
    wp.sign = 1.0;
    const double h = wp.w.smoothing, zmax = 0.5 * wp.w.thickness + h;
    const double r0 = wp.w.planform.spec.root_offset / wp.R, x0 = wp.w.planform.spec.pitch_axis;
    double gap = INFINITY;
    for (int i = 0; i < phases; i++) {
        ft_wing_state st;
        wing_state(&wp, wp.w.t0 + (double)i / phases, &st);
        /* y = hinge_y + a ξ + b r + c ζ, (a, b, c) the body-y row of R_BW */
        const double a = st.R_bw[1][0], b = st.R_bw[1][1], c = st.R_bw[1][2];
        for (int k = 0; k <= STATIONS; k++) {
            double r = (r0 - h) + (1.0 + 2.0 * h - r0) * k / STATIONS;
            double chord = ft_planform_chord(&wp.w.planform, r * wp.R) / wp.R;
            double xlo = -(1.0 - x0) * chord - h, xhi = x0 * chord + h;
            double y = st.hinge[1] / wp.R + b * r + fmin(a * xlo, a * xhi) - fabs(c) * zmax;
            gap = fmin(gap, y);
        }
    }
    return gap;
}
