/* The Navier–Stokes solver behind the aerodynamic-model contract
 * (flaptrim/cfd_model.h, docs/theory.md §9). */
#include "flaptrim/cfd_model.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "core/linalg.h"
#include "flaptrim/cfd_domain.h"
#include "flaptrim/cfd_masks.h"
#include "flaptrim/ns.h"
#include "flaptrim/ns_io.h"
#include "aero/aero_private.h"
#include "cfd/cfd_options.h"
#include "cfd/fields_output.h"
#include "cfd/model_checkpoint.h"
#include "cfd/symmetry.h"

enum { PART_RIGHT = 0, PART_LEFT = 1, PART_BODY = 2, NPARTS = 3 };
enum { SPAN_PHASES = 8, SPAN_BINS = 20 };
/* Arrays of the local grid for the span loads: the velocity u[0..2] and
 * the pressure and viscous force densities u[3..5], u[6..8]. */
enum { SPAN_WORK = 9 };

typedef struct {
    ft_cfd_options user; /* as given                                        */
    ft_cfd_options opt;  /* this evaluation's: the automatic box filled in  */
    ft_cfd_run run;
    long cap; /* steps the run arrays hold */
    int half_box; /* this evaluation's: the half box (cfd/symmetry.h) */
} cfd_state;

const char *ft_cfd_start_name(ft_cfd_start s)
{
    switch (s) {
    case FT_CFD_START_WARM:
        return "warm";
    case FT_CFD_START_RESUMED:
        return "resumed";
    default:
        return "cold";
    }
}

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static void run_free(ft_cfd_run *r)
{
    free(r->t);
    for (int p = 0; p < NPARTS; p++) {
        free(r->F[p]);
        free(r->M[p]);
    }
    for (int s = 0; s < 2; s++)
        free(r->P[s]);
    free(r->cycle_mean);
    free(r->span_r);
    free(r->span_F);
    free(r->span_P);
    free(r->split_F);
    free(r->split_P);
    memset(r, 0, sizeof *r);
}

/* Grow the per-step arrays to hold `need` steps. */
static ft_status run_reserve(cfd_state *q, long need, ft_error *err)
{
    if (need <= q->cap)
        return FT_OK;
    long cap = q->cap ? 2 * q->cap : 4096;
    while (cap < need)
        cap *= 2;
    ft_cfd_run *r = &q->run;
    double **arrays[] = {&r->t, &r->F[0], &r->F[1], &r->F[2], &r->M[0], &r->M[1],
                         &r->M[2], &r->P[0], &r->P[1]};
    const int width[] = {1, 3, 3, 3, 3, 3, 3, 1, 1};
    for (size_t a = 0; a < sizeof arrays / sizeof *arrays; a++) {
        double *p = realloc(*arrays[a], (size_t)cap * (size_t)width[a] * sizeof *p);
        if (!p)
            return ft_error_set(err, FT_ENOMEM, "cfd: out of memory for %ld steps of loads", cap);
        *arrays[a] = p;
    }
    double *cm = realloc(r->cycle_mean, (size_t)(q->opt.max_cycles + 1) * 7 * sizeof *cm);
    if (!cm)
        return ft_error_set(err, FT_ENOMEM, "cfd: out of memory");
    r->cycle_mean = cm;
    q->cap = cap;
    return FT_OK;
}

/* The CG in the solver's box: the half box's mirror plane is y = 0. */
static void origin_of(const cfd_state *q, double origin[3])
{
    for (int k = 0; k < 3; k++)
        origin[k] = q->opt.origin[k] >= 0.0 ? q->opt.origin[k] : 0.5 * q->opt.box[k];
    if (q->half_box)
        origin[1] = 0.0;
}

/* The right wing's part (w.side selects the wing). */
static void wing_of(const cfd_state *q, const ft_aero_input *in, ft_cfd_wing *wing)
{
    const ft_vehicle *v = in->vehicle;
    double dx = ft_cfd_grid_dx(&q->opt);
    double origin[3];
    origin_of(q, origin);
    ft_cfd_wing w;
    memset(&w, 0, sizeof w);
    w.planform = v->wing;
    w.frequency = in->kinematics->frequency;
    memcpy(w.hinge_right, v->hinge[0], sizeof w.hinge_right);
    memcpy(w.origin, origin, sizeof w.origin);
    w.thickness = ft_cfd_plate_thickness(&q->opt, dx);
    w.smoothing = q->opt.smoothing > 0.0 ? q->opt.smoothing : q->opt.mask_smoothing * dx;
    w.side = FT_WING_RIGHT;
    w.motion = in->kinematics->wing[FT_WING_RIGHT];
    *wing = w;
}

/* The wings (the right one only on the half box) and the body. */
static ft_status add_parts(const cfd_state *q, const ft_aero_input *in, ft_ns_solver *s,
                           ft_error *err)
{
    const ft_vehicle *v = in->vehicle;
    double R = v->wing.spec.length, origin[3];
    origin_of(q, origin);
    ft_cfd_wing w;
    wing_of(q, in, &w);
    for (int side = 0; side < (q->half_box ? 1 : FT_NWINGS); side++) {
        w.side = (ft_wing_side)side;
        w.motion = in->kinematics->wing[side];
        int id;
        ft_status st = ft_cfd_add_wing(s, &w, &id, err);
        if (st != FT_OK)
            return st;
    }
    if (!q->opt.body)
        return FT_OK;
    ft_ns_ellipsoid e;
    memset(&e, 0, sizeof e);
    ft_cfd_body_to_box(origin, R, v->spec.body.center, e.center);
    e.semi_axes[0] = 0.5 * v->spec.body.length / R;
    e.semi_axes[1] = e.semi_axes[2] = 0.5 * v->spec.body.diameter / R;
    e.smoothing = w.smoothing;
    int id;
    ft_status st = ft_ns_add_ellipsoid(s, &e, &id, err);
    if (st == FT_OK)
        st = ft_ns_set_moment_point(s, id, origin, err);
    return st;
}

/* The solver's part of model part p (PART_*): on the half box the left
 * wing is the right one's mirror image and the body is part 1. */
static int solver_part(const cfd_state *q, int p)
{
    return q->half_box ? (p == PART_BODY ? 1 : 0) : p;
}

/* Sign of component k of a force (axial: a moment) of the left wing from
 * the right one's on the half box: mirroring in y reverses F_y, M_x, M_z. */
static double mirror_sign(const cfd_state *q, int p, int k, int axial)
{
    return (q->half_box && p == PART_LEFT && ((k == 1) != axial)) ? -1.0 : 1.0;
}

/* Store the loads of the step just taken (SI: F rho R^4 f^2, M rho R^5 f^2)
 * and the wings' power P = -M_hinge . omega at the loads' time. */
static ft_status record_step(cfd_state *q, const ft_aero_input *in, ft_ns_solver *s,
                             ft_error *err)
{
    ft_cfd_run *r = &q->run;
    ft_status st = run_reserve(q, r->steps + 1, err);
    if (st != FT_OK)
        return st;
    double R = in->vehicle->wing.spec.length, f = in->kinematics->frequency;
    double rho = in->flight->air.density;
    double Fs = rho * R * R * R * R * f * f, Ms = Fs * R;
    long i = r->steps;
    int nparts = ft_ns_part_count(s);
    for (int p = 0; p < NPARTS; p++) {
        ft_ns_loads L;
        memset(&L, 0, sizeof L);
        int id = solver_part(q, p);
        if (id < nparts && (st = ft_ns_part_loads(s, id, &L, err)) != FT_OK)
            return st;
        if (p == 0)
            r->t[i] = L.t / f;
        for (int k = 0; k < 3; k++) {
            r->F[p][3 * i + k] = mirror_sign(q, p, k, 0) * L.force[k] * Fs;
            r->M[p][3 * i + k] = mirror_sign(q, p, k, 1) * L.moment[k] * Ms;
        }
    }
    for (int side = 0; side < FT_NWINGS; side++) {
        ft_wing_state ws;
        ft_kinematics_state(in->kinematics, (ft_wing_side)side, in->vehicle->hinge[0], r->t[i], &ws);
        r->P[side][i] = -v3_dot(&r->M[side][3 * i], ws.omega);
    }
    r->steps++;
    return FT_OK;
}

/* Spanwise loads of both wings now (phase slot k), in SI per unit span:
 * the penalization force and power of each strip, and their pressure and
 * viscous split (surface_split.c). u: the SPAN_WORK arrays. */
static ft_status record_span(cfd_state *q, const ft_aero_input *in, ft_ns_solver *s, int k,
                             double *const u[SPAN_WORK], ft_error *err)
{
    ft_cfd_run *r = &q->run;
    if (!r->span_F) {
        r->span_phases = SPAN_PHASES;
        r->span_bins = SPAN_BINS;
        r->span_r = calloc(SPAN_BINS, sizeof *r->span_r);
        r->span_F = calloc((size_t)SPAN_PHASES * 2 * SPAN_BINS * 3, sizeof *r->span_F);
        r->span_P = calloc((size_t)SPAN_PHASES * 2 * SPAN_BINS, sizeof *r->span_P);
        if (!r->span_r || !r->span_F || !r->span_P)
            return ft_error_set(err, FT_ENOMEM, "cfd: out of memory for span loads");
        const ft_planform *pf = &in->vehicle->wing;
        double r0 = pf->spec.root_offset, w = (pf->spec.length - r0) / SPAN_BINS;
        for (int j = 0; j < SPAN_BINS; j++)
            r->span_r[j] = r0 + (j + 0.5) * w;
    }
    if (!r->split_F) {
        r->split_F = calloc((size_t)SPAN_PHASES * 2 * SPAN_BINS * 6, sizeof *r->split_F);
        r->split_P = calloc((size_t)SPAN_PHASES * 2 * SPAN_BINS * 2, sizeof *r->split_P);
        if (!r->split_F || !r->split_P)
            return ft_error_set(err, FT_ENOMEM, "cfd: out of memory for span loads");
    }
    ft_status st = ft_ns_get_velocity(s, u, NULL, err);
    double R = in->vehicle->wing.spec.length, f = in->kinematics->frequency;
    double rho = in->flight->air.density, dr = (R - in->vehicle->wing.spec.root_offset) / SPAN_BINS;
    double Fs = rho * R * R * R * R * f * f / dr, Ps = Fs * R * f;
    for (int side = 0; st == FT_OK && side < FT_NWINGS; side++) {
        double *F = &r->span_F[(size_t)(k * 2 + side) * SPAN_BINS * 3];
        double *P = &r->span_P[(size_t)(k * 2 + side) * SPAN_BINS];
        st = ft_cfd_wing_span_loads(s, solver_part(q, side), (const double *const *)u, SPAN_BINS,
                                    F, P, err);
        for (int j = 0; st == FT_OK && j < SPAN_BINS; j++) {
            for (int c = 0; c < 3; c++)
                F[3 * j + c] *= mirror_sign(q, side, c, 0) * Fs;
            P[j] *= Ps;
        }
    }
    if (st == FT_OK)
        st = ft_ns_split_density(s, u + 3, u + 6, err);
    ft_ns_split_loads strips[SPAN_BINS];
    for (int side = 0; st == FT_OK && side < FT_NWINGS; side++) {
        st = ft_cfd_wing_span_split(s, solver_part(q, side), (const double *const *)(u + 3),
                                    (const double *const *)(u + 6), SPAN_BINS, strips, err);
        double *F = &r->split_F[(size_t)(k * 2 + side) * SPAN_BINS * 6];
        double *P = &r->split_P[(size_t)(k * 2 + side) * SPAN_BINS * 2];
        for (int j = 0; st == FT_OK && j < SPAN_BINS; j++) {
            for (int c = 0; c < 3; c++) {
                const double m = mirror_sign(q, side, c, 0);
                F[6 * j + c] = m * strips[j].force_pressure[c] * Fs;
                F[6 * j + 3 + c] = m * strips[j].force_viscous[c] * Fs;
            }
            P[2 * j] = strips[j].power_pressure * Ps;
            P[2 * j + 1] = strips[j].power_viscous * Ps;
        }
    }
    return st;
}

/* ---- the step history as time integrals ------------------------------------
 * The loads are known at the steps' times, linear in between. The history of
 * a run ends one step before its last cycle does (a step's loads are those at
 * its start), so a window reaching past the last step takes that part one
 * period earlier, where the periodic loads repeat it: every cycle then has its
 * whole period, and the cycle means of cycles.csv and the phase means of the
 * model's loads are one and the same integral. */

/* One quantity at step i: component k of a part's force or moment series
 * (series set), or, series NULL, the total's k-th of F (0-2), M about the
 * CG (3-5), P (6). */
typedef struct {
    const double *series;
    int k;
    const ft_vehicle *v;
} step_value;

static double value_at(const ft_cfd_run *r, const step_value *q, long j)
{
    if (q->series)
        return q->series[3 * j + q->k];
    if (q->k == 6)
        return r->P[0][j] + r->P[1][j];
    double x = 0.0;
    for (int p = 0; p < NPARTS; p++)
        x += q->k < 3 ? r->F[p][3 * j + q->k] : r->M[p][3 * j + q->k - 3];
    if (q->k >= 3) /* wing moments are about the hinges: move them to the CG */
        for (int side = 0; side < FT_NWINGS; side++) {
            double hxF[3];
            v3_cross(q->v->hinge[side], &r->F[side][3 * j], hxF);
            x += hxF[q->k - 3];
        }
    return x;
}

/* ∫ over [ta, tb] ∩ the history, the length integrated added to *covered. */
static double raw_integral(const ft_cfd_run *r, const step_value *q, double ta, double tb,
                           long *hint, double *covered)
{
    long i = *hint;
    while (i > 0 && r->t[i] > ta)
        i--;
    while (i + 1 < r->steps && r->t[i + 1] <= ta)
        i++;
    *hint = i;
    double sum = 0.0;
    for (; i + 1 < r->steps && r->t[i] < tb; i++) {
        double t0 = r->t[i], t1 = r->t[i + 1], a = fmax(t0, ta), b = fmin(t1, tb);
        if (!(b > a) || !(t1 > t0))
            continue;
        double y0 = value_at(r, q, i), y1 = value_at(r, q, i + 1);
        sum += 0.5 * (2.0 * y0 + (y1 - y0) * ((a - t0) + (b - t0)) / (t1 - t0)) * (b - a);
        *covered += b - a;
    }
    return sum;
}

/* ∫ over [ta, tb], the part past the last step taken one period T earlier. */
static double integral(const ft_cfd_run *r, const step_value *q, double ta, double tb, double T,
                       long *hint, double *covered)
{
    double last = r->t[r->steps - 1];
    double s = raw_integral(r, q, ta, fmin(tb, last), hint, covered);
    if (tb > last)
        s += raw_integral(r, q, fmax(ta, last) - T, tb - T, hint, covered);
    return s;
}

/* Mean over the cell [ta, tb] of the cycle [c0, c0 + T], a cell reaching
 * past either end of the cycle wrapped to its other end. */
static double cell_mean(const ft_cfd_run *r, const step_value *q, double c0, double T,
                        double ta, double tb, long *hint)
{
    double s, w = 0.0;
    if (ta < c0)
        s = integral(r, q, ta + T, c0 + T, T, hint, &w) + integral(r, q, c0, tb, T, hint, &w);
    else if (tb > c0 + T)
        s = integral(r, q, ta, c0 + T, T, hint, &w) + integral(r, q, c0, tb - T, T, hint, &w);
    else
        s = integral(r, q, ta, tb, T, hint, &w);
    return w > 0.0 ? s / w : 0.0;
}

/* Cycle means over [ta, ta + T] (forces and moments about the CG of the
 * whole vehicle, wing power): F[3], M[3], P. */
static void cycle_mean(const ft_cfd_run *r, const ft_vehicle *v, double ta, double T,
                       double out[7])
{
    long hint = 0;
    for (int k = 0; k < 7; k++) {
        step_value q = {NULL, k, v};
        out[k] = cell_mean(r, &q, ta, T, ta, ta + T, &hint);
    }
}

/* Periodic when every cycle-mean component changed by less than tol times
 * the scale of its kind (W for forces, W R for moments, the mean power). */
static int is_periodic(const ft_cfd_run *r, const ft_vehicle *v, double tol)
{
    if (r->cycles < 2)
        return 0;
    const double *a = &r->cycle_mean[7 * (r->cycles - 1)], *b = &r->cycle_mean[7 * (r->cycles - 2)];
    double W = v->weight, WR = W * v->wing.spec.length;
    for (int k = 0; k < 7; k++) {
        double scale = k < 3 ? W : (k < 6 ? WR : fmax(fabs(a[6]), 1e-30));
        if (fabs(a[k] - b[k]) > tol * scale)
            return 0;
    }
    return 1;
}

/* The last complete cycle onto the caller's phases, each phase the mean
 * over its cell of width T/n centred on it (wrapping around the cycle):
 * for the equispaced phases i/n the cells tile the cycle, so the
 * phase-mean of the returned loads is the cycle mean, and the
 * step-to-step jitter of the loads (rk3_split: ~8 % of W in hover) is not
 * aliased into it as point samples would (±3 % of the lift at 100
 * phases). Wing loads into the wing frame at the phase, F_W = R_BW^T F_B,
 * M_W = R_BW^T M_hinge; body loads as they are. */
static void resample(const cfd_state *q, const ft_aero_input *in, ft_cycle_loads *L)
{
    const ft_cfd_run *r = &q->run;
    double f = in->kinematics->frequency, T = 1.0 / f, c0 = (r->cycles - 1) / f;
    long hint = 0;
    const double half = 0.5 * T / L->n;
    for (int i = 0; i < L->n; i++) {
        double tc = c0 + fmod(L->phase[i], 1.0) * T, ta = tc - half, tb = tc + half;
        for (int side = 0; side < FT_NWINGS; side++) {
            double Fb[3], Mb[3];
            for (int k = 0; k < 3; k++) {
                step_value qf = {r->F[side], k, NULL}, qm = {r->M[side], k, NULL};
                Fb[k] = cell_mean(r, &qf, c0, T, ta, tb, &hint);
                Mb[k] = cell_mean(r, &qm, c0, T, ta, tb, &hint);
            }
            const ft_wing_state *st = &L->state[side][i];
            m3_tmul_v(M3C(st->R_bw), Fb, L->wing[side][i].F_w);
            m3_tmul_v(M3C(st->R_bw), Mb, L->wing[side][i].M_w);
        }
        for (int k = 0; k < 3; k++) {
            step_value qf = {r->F[PART_BODY], k, NULL}, qm = {r->M[PART_BODY], k, NULL};
            L->body[i].F_b[k] = cell_mean(r, &qf, c0, T, ta, tb, &hint);
            L->body[i].M_cg[k] = cell_mean(r, &qm, c0, T, ta, tb, &hint);
        }
    }
}

static void report_progress(const cfd_state *q, ft_ns_solver *s, double t_start, int first)
{
    const ft_cfd_run *r = &q->run;
    ft_ns_stats ns;
    ft_ns_get_stats(s, &ns);
    long i = r->steps - 1;
    double lift = -(r->F[0][3 * i + 2] + r->F[1][3 * i + 2] + r->F[2][3 * i + 2]);
    const double t0 = r->resumed ? r->resumed_t : 0.0; /* this session's share */
    const double left = q->opt.max_cycles - t0;
    double done = left > 0.0 ? (ns.t - t0) / left : 1.0, el = now() - t_start;
    ft_cfd_progress_info pi = {r->cycles, ns.t - r->cycles, ns.t, ns.dt, ns.cfl, ns.steps, lift,
                               el, done > 0.0 ? el * (1.0 - done) / done : 0.0, NULL, NULL};
    if (first)
        pi.setup = r->symmetry;
    q->opt.progress(q->opt.progress_ctx, &pi);
}

static ft_status alloc_velocity(ft_ns_solver *s, double *u[SPAN_WORK], ft_error *err)
{
    ft_ns_grid_info g;
    ft_ns_get_grid(s, &g);
    size_t np = (size_t)g.n[0] * g.n[1] * g.nz_local;
    for (int c = 0; c < SPAN_WORK; c++)
        if (!(u[c] = malloc(np * sizeof *u[c])))
            return ft_error_set(err, FT_ENOMEM, "cfd: out of memory for the span-load fields");
    return FT_OK;
}

/* ---- checkpoints, field output, stopping (cfd/model_checkpoint.h,
 * cfd/fields_output.h) ---------------------------------------------------- */

/* A step ending within this of an event time has landed on it. */
static const double event_tol = 1e-12;

/* What one evaluation keeps besides the run. */
typedef struct {
    uint64_t hash;                /* checkpoint identity (ft_cfd_model_hash)   */
    double wall0;                 /* wall time before this evaluation (resumed) */
    int rank;
    ft_cfd_fields_geometry geo;
    ft_cfd_fields_out *fields;    /* writers of the cycle in progress          */
    ft_cfd_fields_state fs;
    char staging[FT_CFD_PATH_MAX + 16];
    int cycles0;                  /* cycles done when this evaluation began    */
    int judge_from;               /* cycles before periodicity is judged again */
    int have_ckpt;                /* a good checkpoint exists (written/read)   */
    long ckpt_step;
    double ckpt_t;
} run_control;

static int fields_on(const cfd_state *q)
{
    return q->opt.fields_dir[0] && q->opt.n_field_phases > 0;
}

/* Cycles before periodicity is judged: warm_min_cycles (at most
 * max_cycles) for a run that started from another run's flow field. */
static int min_cycles(const cfd_state *q)
{
    if (!q->run.warm)
        return q->opt.min_cycles;
    return q->opt.warm_min_cycles < q->opt.max_cycles ? q->opt.warm_min_cycles
                                                      : q->opt.max_cycles;
}

/* A cycle that may turn out to be the last one: it writes its fields. */
static int may_be_last(const cfd_state *q, int cycle)
{
    return cycle >= min_cycles(q) - 1 && cycle < q->opt.max_cycles;
}

static int finished(const cfd_state *q)
{
    return q->run.periodic || q->run.cycles >= q->opt.max_cycles;
}

static int has_phase0(const cfd_state *q)
{
    for (int j = 0; j < q->opt.n_field_phases; j++)
        if (q->opt.field_phases[j] == 0.0)
            return 1;
    return 0;
}

static int at(double t, double e) { return fabs(t - e) <= event_tol; }

/* The next time after t the run lands on exactly: the span phases k/8, the
 * field phases (in every cycle, so that the time steps do not depend on
 * which cycle turns out to be the last) and the cycle's end. */
static double next_event(const cfd_state *q, double t)
{
    const int c = q->run.cycles;
    double next = c + 1.0;
    for (int k = 1; k < SPAN_PHASES; k++) {
        double e = c + (double)k / SPAN_PHASES;
        if (e > t + event_tol && e < next)
            next = e;
    }
    for (int j = 0; j < q->opt.n_field_phases; j++) {
        double e = c + q->opt.field_phases[j];
        if (e > t + event_tol && e < next)
            next = e;
    }
    return next;
}

/* Append to an error message (the library's messages are sentences). */
static void append(ft_error *err, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

static void append(ft_error *err, const char *fmt, ...)
{
    if (!err)
        return;
    size_t n = strlen(err->message);
    if (n + 1 >= sizeof err->message)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->message + n, sizeof err->message - n, fmt, ap);
    va_end(ap);
}

static ft_status checkpoint(cfd_state *q, run_control *rc, ft_ns_solver *s, double t_start,
                            ft_error *err)
{
    if (!q->opt.checkpoint_path[0])
        return FT_OK;
    ft_status st = ft_cfd_checkpoint_write(q->opt.checkpoint_path, rc->hash, s, &q->run,
                                           rc->wall0 + now() - t_start, &rc->fs, err);
    if (st != FT_OK) {
        ft_error_prefix(err, "cfd: writing the checkpoint: ");
        return st;
    }
    rc->have_ckpt = 1;
    rc->ckpt_step = q->run.steps;
    rc->ckpt_t = ft_ns_time(s);
    return FT_OK;
}

/* One frame of every field series now, in cycle `cycle`'s set. */
static ft_status field_frame(cfd_state *q, run_control *rc, ft_ns_solver *s, int cycle,
                             ft_error *err)
{
    if (!fields_on(q) || !may_be_last(q, cycle))
        return FT_OK;
    ft_status st = FT_OK;
    if (!rc->fields || rc->fs.fields_cycle != cycle) {
        /* a new cycle starts again at frame 0; a resumed one adopts the
         * frames written before its checkpoint */
        unsigned first = rc->fs.fields_cycle == cycle ? rc->fs.fields_next : 0;
        ft_cfd_fields_close(&rc->fields);
        if ((st = ft_cfd_fields_open(s, rc->staging, first, &rc->geo, &rc->fields, err)) != FT_OK)
            return st;
        rc->fs.fields_cycle = cycle;
        rc->fs.fields_next = first;
    }
    if ((st = ft_cfd_fields_write(rc->fields, s, err)) == FT_OK)
        rc->fs.fields_next = ft_cfd_fields_next_index(rc->fields);
    return st;
}

static void notify(const cfd_state *q, ft_ns_solver *s, const char *text)
{
    if (!q->opt.progress || !text[0])
        return;
    ft_cfd_progress_info pi;
    memset(&pi, 0, sizeof pi);
    pi.cycle = q->run.cycles;
    pi.t = ft_ns_time(s);
    pi.phase = pi.t - q->run.cycles;
    pi.steps = q->run.steps;
    pi.notice = text;
    q->opt.progress(q->opt.progress_ctx, &pi);
}

static ft_status reserve_cb(void *ctx, long steps, ft_error *err)
{
    return run_reserve(ctx, steps, err);
}

/* Identity, field geometry, and where the run starts: a checkpoint of
 * its own (resume, or warm start case a), another run's flow field (warm
 * start case b) or rest. */
static ft_status control_init(cfd_state *q, run_control *rc, const ft_aero_input *in,
                              const ft_ns_options *so, ft_ns_solver *s, ft_error *err)
{
    memset(rc, 0, sizeof *rc);
    rc->fs.fields_cycle = -1;
    rc->fs.max_cycles = q->opt.max_cycles;
    ft_ns_grid_info g;
    ft_ns_get_grid(s, &g);
    rc->rank = g.rank;
    rc->hash = ft_cfd_model_hash(&q->opt, so, in, ft_ns_part_count(s));
    ft_cfd_run *r = &q->run;
    char notice[FT_ERROR_MSG_LEN + 2 * FT_CFD_PATH_MAX];
    notice[0] = '\0';
    ft_cfd_start kind = q->opt.resume ? FT_CFD_START_RESUMED : FT_CFD_START_COLD;
    ft_status st = FT_OK;
    if (!q->opt.resume && q->opt.warm_start && q->opt.checkpoint_path[0] &&
        (st = ft_cfd_checkpoint_warm(q->opt.checkpoint_path, rc->hash, q->opt.max_cycles, s,
                                     &kind, notice, sizeof notice, err)) != FT_OK)
        return st;
    const int resuming = kind == FT_CFD_START_RESUMED;
    if (fields_on(q)) {
        double origin[3];
        origin_of(q, origin);
        ft_cfd_fields_geometry_of(in, &q->opt, origin, &rc->geo);
        snprintf(rc->staging, sizeof rc->staging, "%s.partial", q->opt.fields_dir);
        if (!resuming && rc->rank == 0)
            ft_cfd_fields_discard(rc->staging); /* an abandoned run's frames */
    }
    if (!resuming) {
        r->start = kind;
        r->warm = kind == FT_CFD_START_WARM;
        notify(q, s, notice);
        return FT_OK;
    }
    if (!q->opt.checkpoint_path[0])
        return ft_error_set(err, FT_EINVAL, "cfd: resuming needs a checkpoint_path");
    st = ft_cfd_checkpoint_read(q->opt.checkpoint_path, rc->hash, q->opt.max_cycles, s, r,
                                reserve_cb, q, &rc->fs, notice, sizeof notice, err);
    if (st == FT_OK && r->span_F && (r->span_phases != SPAN_PHASES || r->span_bins != SPAN_BINS))
        st = ft_error_set(err, FT_EINVAL,
                          "--resume: the checkpoint's span loads have %d phases x %d strips, "
                          "this program %d x %d",
                          r->span_phases, r->span_bins, SPAN_PHASES, SPAN_BINS);
    if (st != FT_OK)
        return st;
    rc->wall0 = r->wall_seconds;
    r->resumed = 1;
    r->resumed_t = ft_ns_time(s);
    r->start = FT_CFD_START_RESUMED;
    rc->cycles0 = r->cycles;
    /* a finished run resumed under other limits runs on (docs/cli.md):
     * with a larger max_cycles than it ran under, one that stopped
     * periodic runs the extra cycles; otherwise periodicity is judged
     * again with this periodic_tol */
    if (r->periodic && rc->fs.max_cycles > 0 && q->opt.max_cycles > rc->fs.max_cycles) {
        r->periodic = 0;
        rc->judge_from = q->opt.max_cycles;
    } else if (r->periodic) {
        r->periodic = r->cycles >= min_cycles(q) && is_periodic(r, in->vehicle, q->opt.periodic_tol);
    }
    rc->fs.max_cycles = q->opt.max_cycles;
    rc->have_ckpt = 1;
    rc->ckpt_step = r->steps;
    rc->ckpt_t = r->resumed_t;
    size_t n = strlen(notice);
    snprintf(notice + n, sizeof notice - n, " at t = %.6g periods (step %ld, %d cycles done%s)",
             r->resumed_t, r->steps, r->cycles, r->warm ? ", a warm-started run" : "");
    notify(q, s, notice);
    return FT_OK;
}

/* Everything due at the time a step landed on: span loads, fields, the end
 * of a cycle, a checkpoint, a stop. The checkpoint comes last, so a
 * resumed run starts after every event of its first time. */
static ft_status after_step(cfd_state *q, run_control *rc, const ft_aero_input *in,
                            ft_ns_solver *s, double *u[SPAN_WORK], double t_start,
                            ft_error *err)
{
    ft_cfd_run *r = &q->run;
    const double t = ft_ns_time(s), f = in->kinematics->frequency;
    const int c = r->cycles;
    ft_status st = FT_OK;
    for (int k = 1; st == FT_OK && k <= SPAN_PHASES; k++)
        if (at(t, c + (double)k / SPAN_PHASES) &&
            (u[0] || (st = alloc_velocity(s, u, err)) == FT_OK))
            st = record_span(q, in, s, k % SPAN_PHASES, u, err);
    for (int j = 0; st == FT_OK && j < q->opt.n_field_phases; j++)
        if (q->opt.field_phases[j] > 0.0 && at(t, c + q->opt.field_phases[j]))
            st = field_frame(q, rc, s, c, err);
    const int cycle_end = at(t, c + 1.0);
    if (st == FT_OK && cycle_end) {
        cycle_mean(r, in->vehicle, c / f, 1.0 / f, &r->cycle_mean[7 * c]);
        r->cycles++;
        if (r->cycles >= min_cycles(q) && r->cycles >= rc->judge_from &&
            is_periodic(r, in->vehicle, q->opt.periodic_tol))
            r->periodic = 1;
        if (!finished(q) && has_phase0(q))
            st = field_frame(q, rc, s, r->cycles, err);
    }
    if (st != FT_OK)
        return st;
    int stop = !finished(q) &&
               ((q->opt.stop_requested && q->opt.stop_requested(q->opt.stop_ctx)) ||
                (q->opt.stop_after_steps > 0 && r->steps >= q->opt.stop_after_steps));
    stop = ft_cfd_agree_flag(s, stop); /* a signal may reach one rank only */
    const int every = q->opt.checkpoint_every > 0 && r->steps % q->opt.checkpoint_every == 0;
    if (cycle_end || stop || every)
        st = checkpoint(q, rc, s, t_start, err);
    if (st != FT_OK || !stop)
        return st;
    if (!q->opt.checkpoint_path[0])
        return ft_error_set(err, FT_EINTERRUPT,
                            "cfd: stopped at t = %.6g periods (step %ld); without a "
                            "checkpoint_path the run cannot be resumed",
                            t, r->steps);
    return ft_error_set(err, FT_EINTERRUPT,
                        "cfd: stopped at t = %.6g periods (step %ld, cycle %d); the state is in "
                        "the checkpoint %s, from which --resume continues",
                        t, r->steps, r->cycles + 1, q->opt.checkpoint_path);
}

static ft_status cfd_evaluate(void *state, const ft_aero_input *in, ft_cycle_loads *L,
                              ft_error *err)
{
    double *u[SPAN_WORK] = {NULL};
    cfd_state *q = state;
    run_free(&q->run);
    q->cap = 0;
    ft_cfd_clearance clear;
    ft_status st = ft_cfd_domain_resolve(&q->user, in->vehicle, in->kinematics, 1, &q->opt,
                                         &clear, err);
    if (st != FT_OK)
        return st;
    ft_cfd_apply_leak(&q->opt, in->vehicle, in->kinematics, in->flight->speed);
    q->run.min_clearance = clear.min_gap;
    memcpy(q->run.clearance, clear.gap, sizeof clear.gap);
    memcpy(q->run.image_gap, clear.image, sizeof clear.image);
    memcpy(q->run.origin, q->opt.origin, sizeof q->run.origin);
    /* an automatic box is this evaluation's own: say which (a given one
     * the caller knows) */
    if (q->opt.progress && (q->user.box[0] == 0.0 || q->user.n[0] == 0)) {
        char line[512];
        ft_cfd_domain_describe(&q->opt, &clear,
                               in->vehicle->wing.mean_chord / in->vehicle->wing.spec.length,
                               line, sizeof line);
        ft_cfd_progress_info pi;
        memset(&pi, 0, sizeof pi);
        pi.notice = line;
        q->opt.progress(q->opt.progress_ctx, &pi);
    }
    /* the half box when the case is mirror-symmetric (cfd/symmetry.h) */
    ft_cfd_wing right;
    q->half_box = 0;
    wing_of(q, in, &right);
    q->half_box = q->run.half_box = ft_cfd_symmetry_half_box(&q->opt, in, &right, q->run.symmetry,
                                                             sizeof q->run.symmetry);
    ft_ns_options so;
    ft_cfd_solver_options(&q->opt, in, &so);
    so.mirror_y = q->half_box;
    q->run.precision = so.precision;
    q->run.c_eta = q->opt.c_eta;
    q->run.leak = ft_cfd_leak_estimate(&q->opt, in->vehicle, in->kinematics, in->flight->speed,
                                       NULL);
    q->run.scheme = q->opt.scheme;
    q->run.sponge = q->opt.sponge;
    q->run.c_sponge = q->opt.c_sponge;
    ft_ns_solver *s = NULL;
    run_control rc;
    memset(&rc, 0, sizeof rc);
    double t_start = now();
    st = ft_ns_create(&so, &s, err);
    if (st == FT_OK)
        st = add_parts(q, in, s, err);
    if (st == FT_OK)
        st = run_reserve(q, 1, err);
    if (st == FT_OK)
        st = control_init(q, &rc, in, &so, s, err);
    ft_cfd_run *r = &q->run;
    /* a fresh run's phase-0 frame, when its first cycle may be the last */
    if (st == FT_OK && !r->resumed && has_phase0(q))
        st = field_frame(q, &rc, s, 0, err);
    /* step onto every event (next_event), then do what it asks */
    int first_step = 1;
    while (st == FT_OK && !finished(q)) {
        double t = ft_ns_time(s);
        st = ft_ns_step(s, next_event(q, t) - t, err);
        if (st == FT_EDIVERGE) {
            if (rc.have_ckpt)
                append(err, "; the last good checkpoint, %s (step %ld, t = %.6g periods), is kept",
                       q->opt.checkpoint_path, rc.ckpt_step, rc.ckpt_t);
            else
                append(err, "; no checkpoint had been written yet");
        }
        if (st == FT_OK)
            st = record_step(q, in, s, err);
        if (st == FT_OK && q->opt.progress)
            report_progress(q, s, t_start, first_step);
        first_step = 0;
        if (st == FT_OK)
            st = after_step(q, &rc, in, s, u, t_start, err);
    }
    ft_cfd_fields_close(&rc.fields);
    if (st == FT_OK && fields_on(q)) {
        if (rc.rank == 0)
            st = ft_cfd_fields_publish(rc.staging, q->opt.fields_dir, err);
        st = ft_cfd_agree(s, st, err);
        if (st == FT_OK)
            r->field_frames = q->opt.n_field_phases;
    }
    r->cycles_run = r->cycles - rc.cycles0;
    if (st == FT_OK) {
        resample(q, in, L);
        ft_ns_get_grid(s, &r->grid);
        ft_ns_get_stats(s, &r->stats);
    }
    r->wall_seconds = rc.wall0 + now() - t_start;
    ft_ns_destroy(&s);
    for (int c = 0; c < SPAN_WORK; c++)
        free(u[c]);
    return st;
}

static void cfd_destroy(void *state)
{
    cfd_state *q = state;
    if (!q)
        return;
    run_free(&q->run);
    free(q);
}

/* body_motion 0: warm starts and checkpoints are keyed on the steady flight */
static const ft_aero_model_type cfd_type = {"cfd", cfd_evaluate, cfd_destroy, 0};

/* Field phases in increasing order (insertion sort; a handful). */
static void sort_phases(ft_cfd_options *o)
{
    for (int i = 1; i < o->n_field_phases; i++)
        for (int j = i; j > 0 && o->field_phases[j] < o->field_phases[j - 1]; j--) {
            double t = o->field_phases[j];
            o->field_phases[j] = o->field_phases[j - 1];
            o->field_phases[j - 1] = t;
        }
}

ft_status ft_cfd_create(const ft_cfd_options *opt, ft_aero_model **out, ft_error *err)
{
    if (!out)
        return ft_error_set(err, FT_EINVAL, "ft_cfd_create: NULL output");
    *out = NULL;
    if (!opt)
        return ft_error_set(err, FT_EINVAL,
                            "ft_cfd_create: NULL options (ft_cfd_options_default gives the defaults)");
    ft_cfd_options o = *opt;
    ft_status st = ft_cfd_options_check(&o, err);
    if (st != FT_OK)
        return st;
    sort_phases(&o);
    cfd_state *q = calloc(1, sizeof *q);
    if (!q)
        return ft_error_set(err, FT_ENOMEM, "cfd: out of memory");
    q->user = o;
    q->opt = o;
    return ft_aero_create(&cfd_type, q, out, err);
}

const ft_cfd_run *ft_cfd_last_run(const ft_aero_model *m)
{
    if (ft_aero_type_of(m) != &cfd_type)
        return NULL;
    const cfd_state *q = ft_aero_state_of(m);
    return q->run.steps > 0 ? &q->run : NULL;
}
