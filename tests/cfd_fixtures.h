/* Shared set-ups of the CFD tests: the fixed sphere in a uniform stream,
 * the wing box of the insect tests, a CFD model evaluated on the baseline,
 * and the bit-for-bit comparison of two model runs. Include after
 * <cmocka.h> (the helpers assert). */
#ifndef FT_TESTS_CFD_FIXTURES_H
#define FT_TESTS_CFD_FIXTURES_H

#include <stdio.h>
#include <string.h>

#include "fixtures.h"
#include "flaptrim/ns.h"
#include "flaptrim/cfd_masks.h"
#include "flaptrim/cfd_model.h"

/* ---- the solver ----------------------------------------------------------- */

/* Fixed sphere in a uniform stream (D = U = 1 along +x, ν = 1/re) at the
 * centre of a periodic n³ box of side len: sponge 0.5 D on every face
 * (C_sp = 0.1), the stream imposed as the box mean, CFL 0.2, Δt <= 0.05,
 * mask edge h = Δx, C_η = (K Δx)²/ν. Returns the solver, the sphere's
 * part index in *id. */
static inline ft_ns_solver *cfd_sphere_solver(int n, double len, double re, double K, int threads,
                                              int *id)
{
    ft_ns_options o;
    ft_ns_options_default(&o);
    const double dx = len / n;
    o.n[0] = o.n[1] = o.n[2] = n;
    for (int a = 0; a < 3; a++) {
        o.length[a] = len;
        o.sponge_thickness[a] = 0.5;
    }
    o.nu = 1.0 / re;
    o.c_eta = K * K * dx * dx / o.nu;
    o.c_sponge = 0.1;
    o.cfl = 0.2;
    o.dt_max = 0.05;
    o.impose_mean_flow = 1;
    o.mean_flow[0] = 1.0;
    o.threads = threads;
    ft_ns_solver *s = NULL;
    ft_error err;
    if (ft_ns_create(&o, &s, &err) != FT_OK)
        fail_msg("create: %s", err.message);
    ft_ns_ellipsoid e;
    memset(&e, 0, sizeof e);
    for (int a = 0; a < 3; a++) {
        e.center[a] = 0.5 * len;
        e.semi_axes[a] = 0.5;
    }
    e.smoothing = dx;
    if (ft_ns_add_ellipsoid(s, &e, id, &err) != FT_OK)
        fail_msg("add_ellipsoid: %s", err.message);
    return s;
}

/* The wing box: n³ points, side box [R], ν = 0.01, C_η = 0.01, fixed
 * Δt = 1e-4, no stream and no sponge. */
static inline ft_ns_solver *cfd_wing_box(int n, double box)
{
    ft_ns_options o;
    ft_ns_options_default(&o);
    for (int k = 0; k < 3; k++) {
        o.n[k] = n;
        o.length[k] = box;
    }
    o.nu = 0.01;
    o.c_eta = 1e-2;
    o.dt_fixed = 1e-4;
    ft_ns_solver *s = NULL;
    ft_error err;
    if (ft_ns_create(&o, &s, &err) != FT_OK)
        fail_msg("%s", err.message);
    return s;
}

/* The baseline's wing `side` for that box: hinge at (1.5, 1.5, 1.5) R,
 * plate 0.12 c̄ thick, edge h = 1.5 dx, t0 = −0.3 (phase 0.3: mid-stroke,
 * the wing pitched and flapped). */
static inline ft_cfd_wing cfd_wing_desc(const fixture *fx, ft_wing_side side, double dx)
{
    ft_cfd_wing w;
    memset(&w, 0, sizeof w);
    w.planform = fx->vehicle.wing;
    w.motion = fx->c.kinematics.wing[side];
    w.frequency = fx->c.kinematics.frequency;
    w.side = side;
    memcpy(w.hinge_right, fx->vehicle.hinge[0], sizeof w.hinge_right);
    for (int k = 0; k < 3; k++)
        w.origin[k] = 1.5;
    w.thickness = 0.12;
    w.smoothing = 1.5 * dx;
    w.t0 = -0.3;
    return w;
}

/* ---- the CFD model -------------------------------------------------------- */

/* What a progress and a stop callback saw: the last notice; stop after
 * stop_at calls of the stop callback (0: never). */
typedef struct {
    int calls, stop_at;
    char notice[2048];
} cfd_probe;

static inline int cfd_stop_probe(void *ctx)
{
    cfd_probe *p = ctx;
    return p->stop_at > 0 && ++p->calls >= p->stop_at;
}

static inline void cfd_progress_probe(void *ctx, const ft_cfd_progress_info *pi)
{
    cfd_probe *p = ctx;
    if (pi->notice)
        snprintf(p->notice, sizeof p->notice, "%s", pi->notice);
}

/* Both callbacks of o report to p. */
static inline void cfd_probe_attach(ft_cfd_options *o, cfd_probe *p)
{
    o->progress = cfd_progress_probe;
    o->progress_ctx = p;
    o->stop_requested = cfd_stop_probe;
    o->stop_ctx = p;
}

/* The CFD model's defaults on an n³ grid, min_cycles to max_cycles cycles,
 * with the leaky explicit plate these tests were sized on (C_η 0.002 T as
 * given, ab2): they test the model's mechanics, and the default leak-set
 * C_η with rk3_split costs ~6× a cycle (its own tests: test_cfd_domain,
 * test_cfd_scheme, cli_cfd_basic). */
static inline ft_cfd_options cfd_options(int n, int min_cycles, int max_cycles)
{
    ft_cfd_options o;
    ft_cfd_options_default(&o);
    o.leak = 0.0;
    o.c_eta = 0.002;
    o.scheme = FT_NS_SCHEME_AB2;
    o.n[0] = o.n[1] = o.n[2] = n;
    o.box[0] = o.box[1] = o.box[2] = 3.5; /* the solver tests' box, given */
    o.min_cycles = min_cycles;
    o.max_cycles = max_cycles;
    return o;
}

typedef struct {
    ft_aero_model *m;
    ft_cycle_loads *L;
    const ft_cfd_run *r; /* the model's last run, NULL before one */
} cfd_model_run;

/* A new CFD model of options o evaluated on fx's vehicle, flight and
 * kinematics at nphases phases; free with cfd_model_run_free. */
static inline ft_status cfd_model_evaluate(const ft_cfd_options *o, const fixture *fx,
                                           int nphases, cfd_model_run *mr, ft_error *err)
{
    memset(mr, 0, sizeof *mr);
    assert_int_equal(ft_cfd_create(o, &mr->m, err), FT_OK);
    assert_int_equal(ft_cycle_loads_create(nphases, &mr->L, err), FT_OK);
    ft_error_clear(err);
    ft_status st =
        ft_aero_evaluate(mr->m, &fx->vehicle, &fx->c.flight, &fx->c.kinematics, mr->L, err);
    mr->r = ft_cfd_last_run(mr->m);
    return st;
}

/* cfd_model_evaluate on the baseline, its status returned. */
static inline ft_status cfd_model_evaluate_baseline(const ft_cfd_options *o, int nphases,
                                                    cfd_model_run *mr, ft_error *err)
{
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    return cfd_model_evaluate(o, &fx, nphases, mr, err);
}

/* The same on the baseline (filled into *fx), failing the test on an
 * error. */
static inline void cfd_model_run_baseline(const ft_cfd_options *o, int nphases, fixture *fx,
                                          cfd_model_run *mr)
{
    assert_int_equal(fixture_baseline(fx), 0);
    ft_error err;
    if (cfd_model_evaluate(o, fx, nphases, mr, &err) != FT_OK)
        fail_msg("%s", err.message);
}

static inline void cfd_model_run_free(cfd_model_run *mr)
{
    ft_cycle_loads_destroy(&mr->L);
    ft_aero_destroy(&mr->m);
}

/* The symmetric forward flight of the half-box and backend tests: wings
 * of the baseline (identical kinematics) in mid-stroke, the body an
 * ellipsoid on the mirror plane, a sponge, u_∞ along −x, Ω along y: every
 * term of the solver, on n³ in a box of 3.6 (wings clear of the faces).
 * cfd_symmetric_options fills the options (the caller may change more
 * before ft_ns_create); cfd_symmetric_parts adds the right wing, on the full
 * box the left one, and the body, their indices into id[0..2] (id[1] = −1
 * on the half box). Full box: the CG at y = Ly/2; half box: on y = 0. */
static inline void cfd_symmetric_options(ft_ns_options *o, int n, int half, ft_ns_scheme scheme)
{
    ft_ns_options_default(o);
    for (int k = 0; k < 3; k++) {
        o->n[k] = n;
        o->length[k] = 3.6;
        o->sponge_thickness[k] = 0.3;
    }
    o->nu = 0.02;
    o->c_eta = 1e-2;
    o->c_sponge = 0.05;
    o->cfl = 0.2;
    o->dt_max = 0.01;
    o->scheme = scheme;
    o->impose_mean_flow = 1;
    o->mean_flow[0] = -0.3;
    o->frame_rotation[1] = 0.2;
    o->mirror_y = half;
}

static inline void cfd_symmetric_parts(ft_ns_solver *s, const fixture *fx, int n, int half,
                                       int id[3])
{
    const double dx = 3.6 / n;
    ft_error err;
    const double origin[3] = {1.8, half ? 0.0 : 1.8, 1.8};
    id[1] = -1;
    for (int side = 0; side < (half ? 1 : 2); side++) {
        ft_cfd_wing w = cfd_wing_desc(fx, (ft_wing_side)side, dx);
        memcpy(w.origin, origin, sizeof w.origin);
        ft_cfd_wing_default_mask(dx, &w.thickness, &w.smoothing); /* clear of y = 0 */
        if (ft_cfd_add_wing(s, &w, &id[side], &err) != FT_OK)
            fail_msg("wing: %s", err.message);
    }
    ft_ns_ellipsoid e;
    memset(&e, 0, sizeof e);
    memcpy(e.center, origin, sizeof e.center);
    /* semi-axes > h: χ = 1 at the centre, whose point is on the plane (for
     * a < h the first-order distance there depends on the direction of a
     * round-off offset, and so would the full box's mask) */
    e.semi_axes[0] = 0.4;
    e.semi_axes[1] = e.semi_axes[2] = 0.2;
    e.smoothing = dx;
    if (ft_ns_add_ellipsoid(s, &e, &id[2], &err) != FT_OK ||
        ft_ns_set_moment_point(s, id[2], origin, &err) != FT_OK)
        fail_msg("body: %s", err.message);
}

/* ---- comparisons ---------------------------------------------------------- */

/* How many of the n doubles differ (!=: a NaN differs from everything). */
static inline long cfd_doubles_differ(const double *a, const double *b, size_t n)
{
    long d = 0;
    for (size_t i = 0; i < n; i++)
        d += a[i] != b[i];
    return d;
}

/* How many values of two model runs' arrays differ; −1 when their step
 * or cycle counts or periodic flags do. */
static inline long cfd_runs_differ(const ft_cfd_run *a, const ft_cfd_run *b)
{
    if (a->steps != b->steps || a->cycles != b->cycles || a->periodic != b->periodic)
        return -1;
    size_t ns = (size_t)a->steps;
    long d = cfd_doubles_differ(a->t, b->t, ns);
    for (int p = 0; p < 3; p++)
        d += cfd_doubles_differ(a->F[p], b->F[p], 3 * ns) +
             cfd_doubles_differ(a->M[p], b->M[p], 3 * ns);
    for (int w = 0; w < 2; w++)
        d += cfd_doubles_differ(a->P[w], b->P[w], ns);
    d += cfd_doubles_differ(a->cycle_mean, b->cycle_mean, 7 * (size_t)a->cycles);
    size_t nsp = (size_t)a->span_phases * 2 * (size_t)a->span_bins;
    d += cfd_doubles_differ(a->span_F, b->span_F, 3 * nsp) +
         cfd_doubles_differ(a->span_P, b->span_P, nsp);
    return d;
}

#endif
