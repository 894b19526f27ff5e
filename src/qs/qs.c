/* Quasi-steady blade-element airloads (flaptrim/qs.h, docs/theory.md §5).
 *
 * For each phase and wing, the velocity of the pitch-axis point at span r
 * relative to the air is affine in r, so the wing-frame components of the
 * air velocity U = u_air - v are precomputed as U(r) = A + r B and the strip
 * loop is a few dozen flops plus the coefficient fit. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_integration.h>

#include "core/linalg.h"
#include "core/option_check.h"
#include "flaptrim/qs.h"
#include "aero/aero_private.h"
#include "qs/body_aero.h"
#include "qs/coefficients.h"
#include "qs/simd_math.h"

static const char *const variant_names[FT_QS_VARIANT_COUNT] = {"blade_element", "dissertation"};
static const char *const inflow_names[FT_INFLOW_COUNT] = {"none", "momentum"};
static const char *const added_mass_names[FT_ADDED_MASS_COUNT] = {"impulse", "normal"};

const char *ft_added_mass_form_name(ft_added_mass_form f)
{
    return (f >= 0 && f < FT_ADDED_MASS_COUNT) ? added_mass_names[f] : NULL;
}

const char *ft_qs_variant_name(ft_qs_variant v)
{
    return (v >= 0 && v < FT_QS_VARIANT_COUNT) ? variant_names[v] : NULL;
}

const char *ft_inflow_name(ft_inflow_model m)
{
    return (m >= 0 && m < FT_INFLOW_COUNT) ? inflow_names[m] : NULL;
}

enum { QS_MAX_STRIPS = 1000, INFLOW_MAX_ITER = 100 };

/* Known model, fit, added-mass form and inflow; 1..QS_MAX_STRIPS strips; a
 * finite positive induced factor. */
ft_status ft_qs_options_check(const ft_qs_options *o, ft_error *err)
{
    if (!o)
        return ft_error_set(err, FT_EINVAL, "ft_qs_options_check: NULL options");
    ft_status st = ft_option_choice("qs", "model", (int)o->variant, FT_QS_VARIANT_COUNT, err);
    if (st == FT_OK)
        st = ft_option_choice("qs", "coefficients", (int)o->fit, FT_COEF_COUNT, err);
    if (st == FT_OK)
        st = ft_option_choice("qs", "added_mass_form", (int)o->added_mass_form,
                              FT_ADDED_MASS_COUNT, err);
    if (st == FT_OK)
        st = ft_option_choice("qs", "inflow", (int)o->inflow, FT_INFLOW_COUNT, err);
    if (st != FT_OK)
        return st;
    const ft_option_range r[] = {
        {"strips", o->strips, 1.0, QS_MAX_STRIPS, 0},
        {"induced_factor", o->induced_factor, 0.0, HUGE_VAL, FT_LO_OPEN | FT_HI_OPEN},
    };
    return ft_option_ranges("qs", r, (int)(sizeof r / sizeof *r), err);
}

typedef struct {
    ft_qs_options opt;
    /* strip cache, rebuilt when the planform changes (sweeps may vary it) */
    ft_planform planform;
    int have_strips;
    double *r, *c, *w; /* strip radius [m], chord [m], width [m] */
    /* strip sums of the added-mass distribution (see added_mass_loads):
     * S c^2 w, S c^2 w r, S c^2 w r^2, S c^3 w, S c^3 w r, S c^4 w */
    double A0, A1, A2, B0, B1, C0;
    double inflow;     /* induced velocity of the last evaluation [m/s] */
} qs_state;

/* Strips at Gauss-Legendre points in u, r = r0 + L (1 - cos pi u)/2, with
 * widths w = L (pi/2) sin(pi u) du: the map clusters strips at root and
 * tip, where rounded planforms have square-root behaviour. */
static ft_status build_strips(qs_state *q, const ft_planform *pf, ft_error *err)
{
    if (q->have_strips && memcmp(&q->planform.spec, &pf->spec, sizeof pf->spec) == 0 &&
        q->planform.chord_scale == pf->chord_scale)
        return FT_OK;
    int n = q->opt.strips;
    gsl_integration_glfixed_table *gl = gsl_integration_glfixed_table_alloc((size_t)n);
    if (!gl)
        return ft_error_set(err, FT_ENOMEM, "out of memory for %d strips", n);
    double r0 = pf->spec.root_offset, L = pf->spec.length - r0;
    for (int i = 0; i < n; i++) {
        double u, wu;
        gsl_integration_glfixed_point(0.0, 1.0, (size_t)i, &u, &wu, gl);
        q->r[i] = r0 + L * 0.5 * (1.0 - cos(M_PI * u));
        q->w[i] = wu * L * 0.5 * M_PI * sin(M_PI * u);
        q->c[i] = ft_planform_chord(pf, q->r[i]);
    }
    q->A0 = q->A1 = q->A2 = q->B0 = q->B1 = q->C0 = 0.0;
    for (int i = 0; i < n; i++) {
        double r = q->r[i], c2w = q->c[i] * q->c[i] * q->w[i], c3w = c2w * q->c[i];
        q->A0 += c2w;
        q->A1 += c2w * r;
        q->A2 += c2w * r * r;
        q->B0 += c3w;
        q->B1 += c3w * r;
        q->C0 += c3w * q->c[i];
    }
    gsl_integration_glfixed_table_free(gl);
    q->planform = *pf;
    q->have_strips = 1;
    return FT_OK;
}

/* Everything about one wing at one phase that does not depend on the strip. */
typedef struct {
    double A[3], B[3];     /* air velocity in W at span r: U = A + r B   */
    double omega_y;        /* total pitch rate about the wing y axis     */
    double G0, Gs, Gx;     /* d(v_n)/dt = G0 + r Gs + (x offset) Gx      */
    double V0[3], Vs[3], Vx[3]; /* velocity of a wing point in W: V0 + r Vs + (x offset) Vx */
    double W[3];           /* total angular velocity in W                */
    double Wy_dot;         /* d(W . y_w)/dt = alpha . y_w                */
    double side;           /* +1 right, -1 left: span coordinate in W    */
} wing_phase;

/* g(d) = (alpha x d + W x (W x d)) . z + (W x d) . (W x z): the rate of
 * change of the normal velocity of a wing point at offset d from the hinge. */
static double normal_accel_coef(const double alpha[3], const double W[3], const double d[3],
                                const double z[3])
{
    double a1[3], Wd[3], a2[3], Wz[3];
    v3_cross(alpha, d, a1);
    v3_cross(W, d, Wd);
    v3_cross(W, Wd, a2);
    v3_cross(W, z, Wz);
    return v3_dot(a1, z) + v3_dot(a2, z) + v3_dot(Wd, Wz);
}

/* Per-phase coefficients (docs/theory.md §5.1):
 *   v(r) = v0 + r v1,  v0 = V_B + Omega_B x h,  v1 = (Omega_B + omega) x s
 *   U(r) = u_air - v(r), in W: A = R^T (u_air - v0), B = -R^T v1
 *   d(v_n)/dt = a . z + v . (W x z) for a wing point, with
 *   a = a_cg + Omega_B x (Omega_B x h) + alpha x d + W x (W x d),
 *   W = Omega_B + omega, alpha = omega_dot + Omega_B x omega. */
static void prepare_phase(const ft_flight_state *fs, const ft_wing_state *st, double inflow,
                          int side, wing_phase *wp)
{
    const double(*R)[3] = st->R_bw;
    double x[3] = {R[0][0], R[1][0], R[2][0]};
    double z[3] = {R[0][2], R[1][2], R[2][2]};
    double y[3] = {R[0][1], R[1][1], R[2][1]};
    double W[3], Oxh[3], v0[3], v1[3], u_air[3], rel[3];
    v3_add(fs->omega, st->omega, W);
    v3_cross(fs->omega, st->hinge, Oxh);
    v3_add(fs->velocity, Oxh, v0);
    v3_cross(W, st->span, v1);
    v3_set(u_air, inflow * st->R_bs[0][2], inflow * st->R_bs[1][2], inflow * st->R_bs[2][2]);
    v3_sub(u_air, v0, rel);
    m3_tmul_v(M3C(R), rel, wp->A);
    m3_tmul_v(M3C(R), v1, wp->B);
    v3_scale(-1.0, wp->B);
    wp->omega_y = v3_dot(W, y);
    wp->side = side == FT_WING_RIGHT ? 1.0 : -1.0;

    double Oxw[3], alpha[3], OOh[3], a_h[3], Wz[3];
    v3_cross(fs->omega, st->omega, Oxw);
    v3_add(st->omega_dot, Oxw, alpha);
    v3_cross(fs->omega, Oxh, OOh);
    v3_add(fs->accel, OOh, a_h);
    v3_cross(W, z, Wz);
    wp->G0 = v3_dot(a_h, z) + v3_dot(v0, Wz);
    wp->Gs = normal_accel_coef(alpha, W, st->span, z);
    wp->Gx = normal_accel_coef(alpha, W, x, z);

    /* v = v0 + W x d, d = r s + (x offset) x_w, in W components */
    double Ws[3], Wx[3];
    v3_cross(W, st->span, Ws);
    v3_cross(W, x, Wx);
    m3_tmul_v(R, v0, wp->V0);
    m3_tmul_v(R, Ws, wp->Vs);
    m3_tmul_v(R, Wx, wp->Vx);
    m3_tmul_v(R, W, wp->W);
    wp->Wy_dot = v3_dot(alpha, y);
}

/* Translational strip force per unit q c dr, in the W x-z plane, with
 * angle of attack a = atan2(|u_z|, |u_x|) in [0, pi/2]: drag along U, lift
 * normal to U toward the leeward side of the plate, also in reversed flow
 * (u_x > 0, trailing edge first). sin a = |u_z|/|U|, cos a = |u_x|/|U|
 * feed the trig-free fit. Branch-free (the comparisons are 0/1 factors) so
 * that the strip loop vectorises; inv = 1/|U| (any finite value if U = 0:
 * the caller's factor |U|^2 then zeroes the force). */
static inline void translational_dir(const ft_coef_fit_data *fit, double ux, double uz,
                                     double inv, double *fx, double *fz, double *alpha)
{
    double ax = fabs(ux), az = fabs(uz), a = atan2(az, ax), cl, cd;
    double sa = az * inv, ca = ax * inv;
    ft_coef_eval_fast(fit, a, 2.0 * sa * ca, ca * ca - sa * sa, &cl, &cd);
    double rev = (double)(ux > 0.0), below = (double)(uz < 0.0);
    double lx = sa - 2.0 * sa * rev, lz = ca - 2.0 * ca * below;
    *fx = cl * lx + cd * ux * inv;
    *fz = cl * lz + cd * uz * inv;
    *alpha = a;
}

/* Chordwise centre of pressure behind the leading edge, Dickinson et al.
 * (1999): x_cp/c = 0.05 + 0.82 a/pi; measured from the trailing edge when
 * the flow is reversed (u_x > 0). */
static inline double pressure_centre(double alpha, double ux)
{
    double x = 0.05 + 0.82 / M_PI * alpha;
    return x + (1.0 - 2.0 * x) * (double)(ux > 0.0);
}

/* Added mass summed over the strips. With m' = K c^2 w (K = rho pi / 4) and
 * the mid-chord offset x = e c ahead of the pitch axis (e = x0 - 1/2),
 * every wing-frame quantity of a strip is a polynomial of degree <= 2 in
 * (r, x): velocity v = V0 + r Vs + x Vx, v_n = v_z, dv_n/dt = G0 + r Gs + x Gx.
 * So the strip sums reduce to the planform moments A0..C0 of the state,
 *   S m' p          = K (p0 A0 + p1 A1 + e p2 B0)          (lin)
 *   S m' r p        = K (p0 A1 + p1 A2 + e p2 B1)          (rlin)
 *   S m' x p        = K e (p0 B0 + p1 B1 + e p2 C0)        (xlin)
 *   S m' p q        = K (p0 q0 A0 + (p0 q1 + p1 q0) A1 + p1 q1 A2
 *                        + e (p0 q2 + p2 q0) B0 + e (p1 q2 + p2 q1) B1 + e^2 p2 q2 C0)
 * and the loads cost O(1) per phase instead of O(strips). Impulse form,
 * per strip (reference point mid-chord, d = (x, side r, 0)):
 *   f = -m' [dv_n/dt z + v_n (W x z)] = m' (-v_n W_y, v_n W_x, -dv_n/dt)
 *   C = -I_a [dW_y/dt y + W_y (W x y)] - m' v_n (v x z),  I_a = rho pi c^4/128
 *   M = d x f + C;
 * normal form (Sane & Dickinson): f = (0, 0, -m' dv_n/dt), M = d x f. */
static double lin(const qs_state *q, double e, const double p[3])
{
    return p[0] * q->A0 + p[1] * q->A1 + e * p[2] * q->B0;
}
static double rlin(const qs_state *q, double e, const double p[3])
{
    return p[0] * q->A1 + p[1] * q->A2 + e * p[2] * q->B1;
}
static double xlin(const qs_state *q, double e, const double p[3])
{
    return e * (p[0] * q->B0 + p[1] * q->B1 + e * p[2] * q->C0);
}
static double quad(const qs_state *q, double e, const double p[3], const double r[3])
{
    return p[0] * r[0] * q->A0 + (p[0] * r[1] + p[1] * r[0]) * q->A1 + p[1] * r[1] * q->A2 +
           e * (p[0] * r[2] + p[2] * r[0]) * q->B0 + e * (p[1] * r[2] + p[2] * r[1]) * q->B1 +
           e * e * p[2] * r[2] * q->C0;
}

static void added_mass_loads(const qs_state *q, const wing_phase *wp, double rho, double x0,
                             double F[3], double M[3])
{
    double K = 0.25 * M_PI * rho, e = x0 - 0.5, side = wp->side;
    double g[3] = {wp->G0, wp->Gs, wp->Gx};
    F[0] = F[1] = 0.0;
    F[2] = -K * lin(q, e, g);
    M[0] = -side * K * rlin(q, e, g);
    M[1] = K * xlin(q, e, g);
    M[2] = 0.0;
    if (q->opt.added_mass_form == FT_ADDED_MASS_NORMAL)
        return;
    const double *W = wp->W;
    double a[3] = {wp->V0[2], wp->Vs[2], wp->Vx[2]};  /* v_n   */
    double bx[3] = {wp->V0[0], wp->Vs[0], wp->Vx[0]}; /* v_x   */
    double by[3] = {wp->V0[1], wp->Vs[1], wp->Vx[1]}; /* v_y   */
    double Ia = rho * M_PI / 128.0 * q->C0, mvn = K * lin(q, e, a);
    F[0] = -W[1] * mvn;
    F[1] = W[0] * mvn;
    M[0] += Ia * W[1] * W[2] - K * quad(q, e, a, by);
    M[1] += -Ia * wp->Wy_dot + K * quad(q, e, a, bx);
    M[2] = K * (W[0] * xlin(q, e, a) + side * W[1] * rlin(q, e, a)) - Ia * W[1] * W[0];
}

/* The strip loop, vectorisable (with libmvec's atan2 where available):
 * translational q c dr [C_L l + C_D u] at the centre of pressure and
 * rotational -C_rot rho |U| omega_y c^2 dr z_w at the quarter chord. */
static void blade_element(const qs_state *q, const wing_phase *wp, double rho, double x0,
                          ft_wing_loads *out)
{
    const ft_qs_options *o = &q->opt;
    const ft_coef_fit_data *fit = &ft_coef_fits[o->fit];
    const double tr = o->translational ? 0.5 * rho : 0.0;
    const double rot = o->rotational ? -M_PI * (0.75 - x0) * rho * wp->omega_y : 0.0;
    const double Ax = wp->A[0], Az = wp->A[2], Bx = wp->B[0], Bz = wp->B[2], side = wp->side;
    const double *R = q->r, *C = q->c, *Wt = q->w;
    double Fx = 0.0, Fz = 0.0, Mx = 0.0, My = 0.0, Mz = 0.0;
#pragma omp simd reduction(+ : Fx, Fz, Mx, My, Mz)
    for (int j = 0; j < o->strips; j++) {
        double r = R[j], c = C[j], cw = c * Wt[j], y = side * r;
        double ux = Ax + r * Bx, uz = Az + r * Bz;
        double U2 = ux * ux + uz * uz, Um = sqrt(U2), ex, ez, a;
        /* + DBL_MIN: 1/|U| stays finite at U = 0 and is exact for |U| > 1e-292 */
        translational_dir(fit, ux, uz, 1.0 / (Um + DBL_MIN), &ex, &ez, &a);
        double qcw = tr * U2 * cw, fx = qcw * ex, fz = qcw * ez;
        double frot = rot * Um * c * cw;
        Fx += fx;
        Fz += fz + frot;
        Mx += y * (fz + frot);
        My -= (x0 - pressure_centre(a, ux)) * c * fz + (x0 - 0.25) * c * frot;
        Mz -= y * fx;
    }
    double F_am[3] = {0, 0, 0}, M_am[3] = {0, 0, 0};
    if (o->added_mass)
        added_mass_loads(q, wp, rho, x0, F_am, M_am);
    v3_set(out->F_w, Fx + F_am[0], F_am[1], Fz + F_am[2]);
    v3_set(out->M_w, Mx + M_am[0], My + M_am[1], Mz + M_am[2]);
}

/* The dissertation's trim model (section 3.1.1): translational forces only,
 * whole-wing coefficients at the flow direction of 75 % span and the
 * dynamic pressure of the tip speed, L = 1/2 rho V_tip^2 S r2^2 C_L(a),
 * acting on the pitch axis at 75 % span. */
static void dissertation_model(const qs_state *q, const wing_phase *wp, double rho,
                               const ft_planform *pf, ft_wing_loads *out)
{
    double R = pf->spec.length, r75 = 0.75 * R;
    double ux = wp->A[0] + r75 * wp->B[0], uz = wp->A[2] + r75 * wp->B[2];
    double tx = wp->A[0] + R * wp->B[0], tz = wp->A[2] + R * wp->B[2];
    double Um = hypot(ux, uz), V2 = tx * tx + tz * tz;
    memset(out->F_w, 0, sizeof out->F_w);
    memset(out->M_w, 0, sizeof out->M_w);
    if (!(Um > 0.0))
        return;
    double ex, ez, a;
    translational_dir(&ft_coef_fits[q->opt.fit], ux, uz, 1.0 / Um, &ex, &ez, &a);
    double qS = 0.5 * rho * V2 * pf->area * pf->r2_hat * pf->r2_hat;
    double fx = qS * ex, fz = qS * ez, y = wp->side * r75;
    v3_set(out->F_w, fx, 0.0, fz);
    v3_set(out->M_w, y * fz, 0.0, -y * fx);
}

static void evaluate_once(const qs_state *q, const ft_aero_input *in, ft_cycle_loads *L,
                          double inflow)
{
    if (in->vehicle->spec.body.aerodynamics) {
        double F[3], M[3];
        ft_body_aero_loads(in->vehicle, in->flight, in->flight_state, F, M);
        for (int i = 0; i < L->n; i++) {
            v3_copy(L->body[i].F_b, F);
            v3_copy(L->body[i].M_cg, M);
        }
    }
    const ft_planform *pf = &in->vehicle->wing;
    double rho = in->flight->air.density, x0 = pf->spec.pitch_axis;
    for (int i = 0; i < L->n; i++)
        for (int s = 0; s < FT_NWINGS; s++) {
            wing_phase wp;
            prepare_phase(in->flight_state, &L->state[s][i], inflow, s, &wp);
            if (q->opt.variant == FT_QS_DISSERTATION)
                dissertation_model(q, &wp, rho, pf, &L->wing[s][i]);
            else
                blade_element(q, &wp, rho, x0, &L->wing[s][i]);
        }
}

/* Mean force along the mean stroke-plane normal (upward positive) and the
 * free-stream components normal to (V_n, along the induced flow) and in
 * the plane (V_t) of the mean stroke plane. */
static void disk_loads(const ft_aero_input *in, const ft_cycle_loads *L, double *T,
                       double *Vn, double *Vt)
{
    double n[3] = {0, 0, 0}, F[3] = {0, 0, 0};
    for (int s = 0; s < FT_NWINGS; s++)
        for (int c = 0; c < 3; c++)
            n[c] += 0.5 * L->state[s][0].R_bs[c][2];
    double nn = v3_norm(n);
    v3_scale(1.0 / nn, n);
    for (int i = 0; i < L->n; i++)
        for (int s = 0; s < FT_NWINGS; s++) {
            double Fb[3];
            m3_mul_v(M3C(L->state[s][i].R_bw), L->wing[s][i].F_w, Fb);
            v3_axpy(1.0 / L->n, Fb, F);
        }
    *T = -v3_dot(F, n);
    const double *V = in->flight_state->velocity;
    *Vn = -v3_dot(V, n);
    double t2 = v3_dot(V, V) - (*Vn) * (*Vn);
    *Vt = t2 > 0.0 ? sqrt(t2) : 0.0;
}

/* Momentum theory for the actuator disk swept by both wings,
 * A = 2 phi_max R^2:  T = 2 rho A w sqrt(V_t^2 + (V_n + w)^2),
 * solved for w >= 0 by Newton from the hover value; w_i = kappa w. */
static double momentum_inflow(double T, double rho, double A, double Vn, double Vt)
{
    if (!(T > 0.0))
        return 0.0;
    double w = sqrt(T / (2.0 * rho * A));
    for (int it = 0; it < 50; it++) {
        double s = sqrt(Vt * Vt + (Vn + w) * (Vn + w));
        double g = 2.0 * rho * A * w * s - T;
        double dg = 2.0 * rho * A * (s + w * (Vn + w) / s);
        double step = g / dg;
        w -= step;
        if (w < 0.0)
            w = 0.0;
        if (fabs(step) < 1e-14 * (1.0 + w))
            break;
    }
    return w;
}

static ft_status qs_evaluate(void *state, const ft_aero_input *in, ft_cycle_loads *L,
                             ft_error *err)
{
    qs_state *q = state;
    ft_status st = build_strips(q, &in->vehicle->wing, err);
    if (st != FT_OK)
        return st;
    if (q->opt.inflow == FT_INFLOW_NONE) {
        q->inflow = 0.0;
        evaluate_once(q, in, L, 0.0);
        return FT_OK;
    }
    /* Fixed point w <- kappa w_momentum(T(w)), under-relaxed: T falls as w
     * grows, so the iteration contracts. */
    const ft_kinematics *k = in->kinematics;
    double R = in->vehicle->wing.spec.length;
    double A = (k->wing[0].phi_max + k->wing[1].phi_max) * R * R;
    double rho = in->flight->air.density, w = 0.0;
    double uref = ft_reference_velocity(in->vehicle, k) + v3_norm(in->flight_state->velocity);
    for (int it = 0; it < INFLOW_MAX_ITER; it++) {
        evaluate_once(q, in, L, w);
        double T, Vn, Vt;
        disk_loads(in, L, &T, &Vn, &Vt);
        double target = q->opt.induced_factor * momentum_inflow(T, rho, A, Vn, Vt);
        double dw = target - w;
        w += 0.7 * dw;
        if (fabs(dw) <= 1e-13 * uref) {
            q->inflow = w;
            evaluate_once(q, in, L, w);
            return FT_OK;
        }
    }
    return ft_error_set(err, FT_ENOCONV,
                        "momentum inflow did not converge in %d iterations (last w_i = %g m/s)",
                        INFLOW_MAX_ITER, w);
}

static void qs_destroy(void *state)
{
    qs_state *q = state;
    if (!q)
        return;
    free(q->r);
    free(q->c);
    free(q->w);
    free(q);
}

/* QS reads the body motion from the flight state alone: any body rate goes. */
static const ft_aero_model_type qs_type = {"qs", qs_evaluate, qs_destroy, 1};

ft_status ft_qs_create(const ft_qs_options *opt, ft_aero_model **out, ft_error *err)
{
    if (!out)
        return ft_error_set(err, FT_EINVAL, "ft_qs_create: NULL output");
    *out = NULL;
    if (!opt)
        return ft_error_set(err, FT_EINVAL,
                            "ft_qs_create: NULL options (ft_qs_options_default gives the defaults)");
    ft_qs_options o = *opt;
    ft_status st = ft_qs_options_check(&o, err);
    if (st != FT_OK)
        return st;
    qs_state *q = calloc(1, sizeof *q);
    if (!q)
        return ft_error_set(err, FT_ENOMEM, "out of memory creating the QS model");
    q->opt = o;
    q->r = malloc((size_t)o.strips * sizeof *q->r);
    q->c = malloc((size_t)o.strips * sizeof *q->c);
    q->w = malloc((size_t)o.strips * sizeof *q->w);
    if (!q->r || !q->c || !q->w) {
        qs_destroy(q);
        return ft_error_set(err, FT_ENOMEM, "out of memory creating the QS model");
    }
    return ft_aero_create(&qs_type, q, out, err);
}

double ft_qs_last_inflow(const ft_aero_model *m)
{
    if (ft_aero_type_of(m) != &qs_type)
        return NAN;
    return ((const qs_state *)ft_aero_state_of(m))->inflow;
}
