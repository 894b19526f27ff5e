/* Navier–Stokes solver without and with a moving body: exact decaying
 * solutions, the nonlinear term against its analytic value, time order,
 * energy budget and conservation, divergence, Galilean consistency, and
 * the error paths (divergence, memory, options).
 *
 * Every check states its tolerance and why; the measured values are
 * printed (ctest --output-on-failure -V shows them). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "flaptrim/ns.h"

static ft_ns_solver *make_solver(const ft_ns_options *o)
{
    ft_ns_solver *s = NULL;
    ft_error err;
    if (ft_ns_create(o, &s, &err) != FT_OK)
        fail_msg("ft_ns_create: %s", err.message);
    return s;
}

static void set_velocity(ft_ns_solver *s, ft_ns_velocity_fn fn, void *ctx)
{
    ft_error err;
    if (ft_ns_set_velocity(s, fn, ctx, &err) != FT_OK)
        fail_msg("ft_ns_set_velocity: %s", err.message);
}

static void step(ft_ns_solver *s, double dt_cap)
{
    ft_error err;
    if (ft_ns_step(s, dt_cap, &err) != FT_OK)
        fail_msg("ft_ns_step: %s", err.message);
}

static void advance(ft_ns_solver *s, double t_end)
{
    ft_error err;
    if (ft_ns_advance(s, t_end, 0, NULL, &err) != FT_OK)
        fail_msg("ft_ns_advance: %s", err.message);
}

static double max_divergence(ft_ns_solver *s)
{
    double d;
    ft_error err;
    assert_int_equal(ft_ns_max_divergence(s, &d, &err), FT_OK);
    return d;
}

/* ------------------------------------------------------------------ */
/* 2-D cellular flows: exact decaying Navier–Stokes solutions           */
/* ------------------------------------------------------------------ */

/* Stream function ψ = sin(a x1) sin(b x2) in the plane of axes (p, q):
 * u_p = b sin(a x_p) cos(b x_q), u_q = −a cos(a x_p) sin(b x_q). Its
 * vorticity is (a² + b²) ψ, a function of ψ, so u·∇u is a gradient and
 * u(t) = u(0) exp(−ν (a² + b²) t) exactly (a = b = 1: Taylor–Green). */
typedef struct {
    int p, q;
    double a, b;
} cellular;

static void cellular_velocity(void *ctx, const double x[3], double u[3])
{
    const cellular *c = ctx;
    u[0] = u[1] = u[2] = 0.0;
    u[c->p] = c->b * sin(c->a * x[c->p]) * cos(c->b * x[c->q]);
    u[c->q] = -c->a * cos(c->a * x[c->p]) * sin(c->b * x[c->q]);
}

/* The integrating factor makes viscosity exact and the projection removes
 * the nonlinear term exactly (it is a gradient), so only round-off is
 * left: ~1e-16 per step over ~100 steps. Tolerance 1e-13 on the
 * energy ratio and on the pointwise velocity (relative to max |u|), with
 * the CFL-adaptive variable step and through non-cubic boxes and grids in
 * the (x, y) and (y, z) planes. */
static void test_taylor_green_2d_exact(void **state)
{
    (void)state;
    struct {
        cellular c;
        int n[3];
        double len[3];
    } cases[] = {
        {{0, 1, 1.0, 1.0}, {32, 32, 4}, {2 * M_PI, 2 * M_PI, 1.0}},  /* Taylor–Green */
        {{0, 1, 1.0, 2.0}, {32, 16, 4}, {2 * M_PI, M_PI, 2.0}},      /* a ≠ b, Ly = π */
        {{1, 2, 2.0, 1.0}, {4, 16, 24}, {3.0, M_PI, 2 * M_PI}},      /* (y, z) plane */
    };
    for (size_t ic = 0; ic < sizeof cases / sizeof *cases; ic++) {
        ft_ns_options o;
        ft_ns_options_default(&o);
        memcpy(o.n, cases[ic].n, sizeof o.n);
        memcpy(o.length, cases[ic].len, sizeof o.length);
        o.nu = 0.05;
        o.cfl = 0.5;
        o.dt_max = 0.05;
        ft_ns_solver *s = make_solver(&o);
        cellular *c = &cases[ic].c;
        set_velocity(s, cellular_velocity, c);
        double E0 = ft_ns_energy(s), T = 2.0;
        advance(s, T);
        double decay = exp(-o.nu * (c->a * c->a + c->b * c->b) * T);
        double e_energy = fabs(ft_ns_energy(s) / E0 / (decay * decay) - 1.0);
        /* pointwise */
        ft_ns_grid_info g;
        ft_ns_get_grid(s, &g);
        size_t np = (size_t)g.n[0] * g.n[1] * g.nz_local;
        double *u[3];
        for (int k = 0; k < 3; k++)
            u[k] = malloc(np * sizeof(double));
        ft_error err;
        assert_int_equal(ft_ns_get_velocity(s, u, NULL, &err), FT_OK);
        double e_point = 0.0, umax = 0.0;
        for (int k = 0; k < g.nz_local; k++)
            for (int j = 0; j < g.n[1]; j++)
                for (int i = 0; i < g.n[0]; i++) {
                    double x[3] = {i * g.dx[0], j * g.dx[1], (g.z0 + k) * g.dx[2]}, v[3];
                    cellular_velocity(c, x, v);
                    size_t m = ((size_t)k * g.n[1] + j) * g.n[0] + i;
                    for (int a = 0; a < 3; a++) {
                        e_point = fmax(e_point, fabs(u[a][m] - decay * v[a]));
                        umax = fmax(umax, fabs(v[a]));
                    }
                }
        for (int k = 0; k < 3; k++)
            free(u[k]);
        ft_ns_stats st;
        ft_ns_get_stats(s, &st);
        double div = max_divergence(s);
        print_message("cellular flow %zu (%dx%dx%d): %ld steps, energy error %.2e, "
                      "pointwise error %.2e, max|div u| %.2e\n",
                      ic, o.n[0], o.n[1], o.n[2], st.steps, e_energy, e_point / umax, div);
        assert_true(e_energy < 1e-13);
        assert_true(e_point < 1e-13 * umax);
        assert_true(div < 1e-13);
        assert_true(fabs(ft_ns_time(s) - T) < 1e-12);
        ft_ns_destroy(&s);
        assert_null(s);
    }
}

/* ------------------------------------------------------------------ */
/* 3-D Taylor–Green vortex                                              */
/* ------------------------------------------------------------------ */

static void taylor_green_3d(void *ctx, const double x[3], double u[3])
{
    (void)ctx;
    u[0] = sin(x[0]) * cos(x[1]) * cos(x[2]);
    u[1] = -cos(x[0]) * sin(x[1]) * cos(x[2]);
    u[2] = 0.0;
}

/* Analytic ∂u/∂t at t = 0 for ν = 0: −(u·∇)u = −¼(1 + cos 2z)(sin 2x, sin 2y, 0);
 * its projection (the (sin 2x, sin 2y) part is ∇ of −½(cos 2x + cos 2y)) is
 *   −⅛ (sin 2x cos 2z, sin 2y cos 2z, −(cos 2x + cos 2y) sin 2z). */
static void taylor_green_3d_rate(const double x[3], double r[3])
{
    r[0] = -0.125 * sin(2 * x[0]) * cos(2 * x[2]);
    r[1] = -0.125 * sin(2 * x[1]) * cos(2 * x[2]);
    r[2] = 0.125 * (cos(2 * x[0]) + cos(2 * x[1])) * sin(2 * x[2]);
}

static ft_ns_options tg3_options(int n, double nu)
{
    ft_ns_options o;
    ft_ns_options_default(&o);
    o.n[0] = o.n[1] = o.n[2] = n;
    o.nu = nu;
    o.dt_max = 1.0;
    o.cfl = 2.0;             /* the steps below are set by dt_cap */
    o.dt_growth_max = 10.0;
    return o;
}

/* One start (Heun) step of length h from the TG field with ν = 0:
 * (u(h) − u0)/h = ∂u/∂t(0) + (h/2) ∂²u/∂t²(0) + O(h²). With h = 1e-5 and
 * |∂²u/∂t²| ~ 0.25 the truncation is ~1.2e-6 (1.2e-5 measured at
 * h = 1e-4), round-off ε/h ~ 2e-11: tolerance 5e-6 against
 * max |∂u/∂t| = 0.25 — a wrong sign, factor or a missing projection or
 * dealiasing is O(0.1). Checks u × ω, the
 * projection and the 2/3 rule (16³ keeps |m| <= 5, so the k = 2 modes). */
static void test_nonlinear_term_analytic(void **state)
{
    (void)state;
    ft_ns_options o = tg3_options(16, 0.0);
    ft_ns_solver *s = make_solver(&o);
    set_velocity(s, taylor_green_3d, NULL);
    const double h = 1e-5;
    step(s, h);
    ft_ns_grid_info g;
    ft_ns_get_grid(s, &g);
    size_t np = (size_t)g.n[0] * g.n[1] * g.nz_local;
    double *u[3];
    for (int c = 0; c < 3; c++)
        u[c] = malloc(np * sizeof(double));
    ft_error err;
    assert_int_equal(ft_ns_get_velocity(s, u, NULL, &err), FT_OK);
    double e = 0.0;
    for (int k = 0; k < g.nz_local; k++)
        for (int j = 0; j < g.n[1]; j++)
            for (int i = 0; i < g.n[0]; i++) {
                double x[3] = {i * g.dx[0], j * g.dx[1], (g.z0 + k) * g.dx[2]}, u0[3], r[3];
                taylor_green_3d(NULL, x, u0);
                taylor_green_3d_rate(x, r);
                size_t m = ((size_t)k * g.n[1] + j) * g.n[0] + i;
                for (int c = 0; c < 3; c++)
                    e = fmax(e, fabs((u[c][m] - u0[c]) / h - r[c]));
            }
    for (int c = 0; c < 3; c++)
        free(u[c]);
    print_message("TG3D du/dt(0): max error %.2e (max |du/dt| = 0.25)\n", e);
    assert_true(e < 5e-6);
    ft_ns_destroy(&s);
}

/* Run the 3-D TG to T with steps from dt_cap: alternately h and h/2 when
 * `variable` (so the variable-step AB2 weights are exercised), h
 * otherwise. Returns E(T); *budget = (E0 − E(T) − ∫ ε dt)/E0 with the
 * trapezoidal rule on the steps. */
static double run_tg3(int n, double nu, double T, double h, int variable, double *budget,
                      double *div)
{
    ft_ns_options o = tg3_options(n, nu);
    ft_ns_solver *s = make_solver(&o);
    set_velocity(s, taylor_green_3d, NULL);
    double E0 = ft_ns_energy(s), eps_prev = ft_ns_dissipation(s), t_prev = 0.0, integral = 0.0;
    for (long i = 0; T - ft_ns_time(s) > 1e-12; i++) {
        double cap = (variable && (i % 2)) ? 0.5 * h : h;
        step(s, fmin(cap, T - ft_ns_time(s)));
        double eps = ft_ns_dissipation(s), t = ft_ns_time(s);
        integral += 0.5 * (eps + eps_prev) * (t - t_prev);
        eps_prev = eps;
        t_prev = t;
    }
    double E = ft_ns_energy(s);
    if (budget)
        *budget = (E0 - E - integral) / E0;
    if (div)
        *div = max_divergence(s);
    ft_ns_destroy(&s);
    return E;
}

/* Time order, variable steps: E(T = 1) at steps h, h/2, h/4 (h = 0.02,
 * each run alternating h and h/2) gives the observed order
 * p = log2 |E_h − E_{h/2}| / |E_{h/2} − E_{h/4}|, expected 2 (AB2 with a
 * second-order start); accept [1.8, 2.3] (measured ~1.95, approaching 2
 * from below as h falls). The Richardson value E_{h/4} + (E_{h/4} − E_{h/2})/3
 * is the time-converged reference, and E_{h/4} must be within 1e-7 of it.
 * 24³ against 32³ shows the grid is converged to < 5e-8 of E (measured
 * 8e-9: at t = 1, ν = 0.01 little energy has reached the 2/3 cut-off).
 * Energy budget E0 − E(T) = ∫ ε dt to O(h²): < 2e-7 at h = 0.005
 * (measured ~6e-8) and falling with h. max |∇·u| stays at round-off
 * (< 1e-13). */
static void test_taylor_green_3d_order_and_budget(void **state)
{
    (void)state;
    const double nu = 0.01, T = 1.0;
    double b[3], div;
    double E1 = run_tg3(24, nu, T, 0.02, 1, &b[0], NULL);
    double E2 = run_tg3(24, nu, T, 0.01, 1, &b[1], NULL);
    double E3 = run_tg3(24, nu, T, 0.005, 1, &b[2], &div);
    double p = log2(fabs(E1 - E2) / fabs(E2 - E3));
    double E_ref = E3 + (E3 - E2) / 3.0;
    double E_32 = run_tg3(32, nu, T, 0.005, 1, NULL, NULL);
    print_message("TG3D E(1): %.12f %.12f %.12f, order %.3f, Richardson %.12f, "
                  "32^3 - 24^3 = %.2e\n",
                  E1, E2, E3, p, E_ref, E_32 - E3);
    print_message("TG3D budget errors (h = 0.02, 0.01, 0.005): %.2e %.2e %.2e; max|div u| %.2e\n",
                  b[0], b[1], b[2], div);
    assert_true(p > 1.8 && p < 2.3);
    assert_true(fabs(E3 - E_ref) / E_ref < 1e-7);
    assert_true(fabs(E_32 - E3) < 5e-8 * E3);
    assert_true(fabs(b[2]) < 2e-7);
    assert_true(fabs(b[1]) > fabs(b[2]) && fabs(b[0]) > fabs(b[1]));
    assert_true(div < 1e-13);
}

/* ν = 0: the dealiased rotational form conserves energy exactly in space
 * (rhs.h), so E changes only through the time discretisation, O(h²):
 * |ΔE|/E0 < 2e-5 at h = 0.02 (measured ~9e-7) and at least 3x smaller at
 * h/2 (order >= 1.6). */
static void test_inviscid_energy_conservation(void **state)
{
    (void)state;
    double Ea = run_tg3(24, 0.0, 1.0, 0.02, 0, NULL, NULL);
    double Eb = run_tg3(24, 0.0, 1.0, 0.01, 0, NULL, NULL);
    double E0 = 0.125, da = fabs(Ea - E0) / E0, db = fabs(Eb - E0) / E0;
    print_message("inviscid TG3D |dE|/E0 at h = 0.02, 0.01: %.2e %.2e\n", da, db);
    assert_true(da < 2e-5);
    assert_true(db < da / 3.0);
}

/* ------------------------------------------------------------------ */
/* Galilean consistency                                                 */
/* ------------------------------------------------------------------ */

/* Sphere of diameter 1 in a periodic box of 4 (32³), Re = U D/ν = 40,
 * no sponge (a sponge fixed to the box would see the two cases
 * differently). A: fluid at rest (imposed mean 0), sphere moving at −U;
 * B: free stream +U, sphere fixed. u_A(x, t) = u_B(x + U t, t) − U solves
 * A exactly, so the forces are equal up to discretisation: the mask of A
 * slides across the grid, which modulates its sampled shape at the
 * cell-crossing frequency U/Δx (a "grid-locking" ripple, ~1 % at
 * D = 8 Δx, halving at 12 Δx). Hence: time-mean drag over t ∈ [0.5, 1.5]
 * (8 cell crossings) within 2e-3 (measured ~4e-4), every sample within
 * 3e-2 (measured ~1e-2), and the side forces zero by symmetry. */
typedef struct {
    int n;
    double t[4096], fx[4096], fyz;
} force_history;

static void run_sphere_galilean(int moving, force_history *h)
{
    ft_ns_options o;
    ft_ns_options_default(&o);
    o.n[0] = o.n[1] = o.n[2] = 32;
    for (int a = 0; a < 3; a++)
        o.length[a] = 4.0;
    o.nu = 1.0 / 40.0;
    o.c_eta = 5e-3;
    o.cfl = 0.2;
    o.dt_max = 0.05;
    o.impose_mean_flow = 1;
    o.mean_flow[0] = moving ? 0.0 : 1.0;
    ft_ns_solver *s = make_solver(&o);
    ft_ns_ellipsoid e;
    memset(&e, 0, sizeof e);
    e.center[0] = 2.75;
    e.center[1] = e.center[2] = 2.0;
    e.semi_axes[0] = e.semi_axes[1] = e.semi_axes[2] = 0.5;
    e.velocity[0] = moving ? -1.0 : 0.0;
    int id;
    ft_error err;
    assert_int_equal(ft_ns_add_ellipsoid(s, &e, &id, &err), FT_OK);
    h->n = 0;
    h->fyz = 0.0;
    while (1.5 - ft_ns_time(s) > 1e-12 && h->n < 4096) {
        step(s, 1.5 - ft_ns_time(s));
        ft_ns_loads l;
        assert_int_equal(ft_ns_part_loads(s, id, &l, &err), FT_OK);
        h->t[h->n] = l.t;
        h->fx[h->n] = l.force[0];
        h->fyz = fmax(h->fyz, fmax(fabs(l.force[1]), fabs(l.force[2])));
        h->n++;
    }
    ft_ns_destroy(&s);
}

static void test_galilean_sphere(void **state)
{
    (void)state;
    static force_history a, b;
    run_sphere_galilean(1, &a);
    run_sphere_galilean(0, &b);
    assert_int_equal(a.n, b.n); /* same Δt sequence: penalization-limited */
    double ma = 0.0, mb = 0.0, worst = 0.0;
    int count = 0;
    for (int i = 0; i < a.n; i++) {
        assert_true(fabs(a.t[i] - b.t[i]) < 1e-12);
        if (a.t[i] < 0.5)
            continue;
        ma += a.fx[i];
        mb += b.fx[i];
        worst = fmax(worst, fabs(a.fx[i] - b.fx[i]) / fabs(b.fx[i]));
        count++;
    }
    ma /= count;
    mb /= count;
    double rel = fabs(ma - mb) / fabs(mb);
    print_message("Galilean: mean Fx moving %.6f, fixed %.6f, rel. difference %.2e, worst "
                  "sample %.2e, max |Fy|,|Fz| %.2e %.2e\n",
                  ma, mb, rel, worst, a.fyz, b.fyz);
    assert_true(rel < 2e-3);
    assert_true(worst < 3e-2);
    assert_true(a.fyz < 1e-9 && b.fyz < 1e-9);
}

/* ------------------------------------------------------------------ */
/* Error paths                                                          */
/* ------------------------------------------------------------------ */

/* A fixed step far above the CFL limit: FT_EDIVERGE with a message, and
 * the state (time, energy) stays that before the step. */
static void test_divergence_reported(void **state)
{
    (void)state;
    ft_ns_options o = tg3_options(16, 0.0);
    o.dt_fixed = 2.0; /* CFL = 2 max|u| / Δx ~ 5 */
    ft_ns_solver *s = make_solver(&o);
    set_velocity(s, taylor_green_3d, NULL);
    double E0 = ft_ns_energy(s), t0 = ft_ns_time(s);
    ft_error err;
    ft_error_clear(&err);
    assert_int_equal(ft_ns_step(s, 0.0, &err), FT_EDIVERGE);
    assert_non_null(strstr(err.message, "CFL"));
    assert_true(ft_ns_energy(s) == E0 && ft_ns_time(s) == t0);
    ft_ns_destroy(&s);
    ft_ns_destroy(&s); /* NULL is fine */
}

/* 1e100 × TG: the nonlinear term overflows to Inf in the first step, and
 * the NaN/Inf check stops the run with the state before the step. */
static void huge_taylor_green(void *ctx, const double x[3], double u[3])
{
    taylor_green_3d(ctx, x, u);
    for (int c = 0; c < 3; c++)
        u[c] *= 1e100;
}

static void test_overflow_reported(void **state)
{
    (void)state;
    ft_ns_options o = tg3_options(16, 0.0);
    o.dt_fixed = 1e-3;
    o.cfl_diverge = 1e300; /* let the step run into the overflow */
    ft_ns_solver *s = make_solver(&o);
    set_velocity(s, huge_taylor_green, NULL);
    double E0 = ft_ns_energy(s);
    ft_error err;
    assert_int_equal(ft_ns_step(s, 0.0, &err), FT_EDIVERGE);
    assert_non_null(strstr(err.message, "not finite"));
    assert_true(ft_ns_energy(s) == E0 && ft_ns_time(s) == 0.0);
    ft_ns_destroy(&s);
}

static void nan_velocity(void *ctx, const double x[3], double u[3])
{
    (void)ctx;
    u[0] = x[0] > 3.0 ? NAN : 0.0;
    u[1] = u[2] = 0.0;
}

static void test_bad_input(void **state)
{
    (void)state;
    ft_ns_options o;
    ft_ns_options_default(&o);
    ft_ns_solver *s = NULL;
    ft_error err;
    o.nu = -1.0;
    assert_int_equal(ft_ns_create(&o, &s, &err), FT_ERANGE);
    assert_non_null(strstr(err.message, "nu"));
    assert_null(s);
    ft_ns_options_default(&o);
    o.c_eta = 0.0;
    assert_int_equal(ft_ns_create(&o, &s, &err), FT_ERANGE);
    ft_ns_options_default(&o);
    o.sponge_thickness[1] = 0.2;
    o.c_sponge = 0.0;
    assert_int_equal(ft_ns_options_check(&o, &err), FT_ERANGE);
    assert_non_null(strstr(err.message, "c_sponge"));
    /* Initial velocity with NaN: refused, the state is unchanged. */
    ft_ns_options_default(&o);
    o.n[0] = o.n[1] = o.n[2] = 8;
    s = make_solver(&o);
    assert_int_equal(ft_ns_set_velocity(s, nan_velocity, NULL, &err), FT_EINVAL);
    assert_true(ft_ns_energy(s) == 0.0);
    ft_ns_loads l;
    assert_int_equal(ft_ns_part_loads(s, 0, &l, &err), FT_EINVAL);
    double x0[3] = {0, 0, 0};
    assert_int_equal(ft_ns_set_moment_point(s, 3, x0, &err), FT_EINVAL);
    /* A part whose box outgrows its declared max_extent. */
    ft_ns_ellipsoid e;
    memset(&e, 0, sizeof e);
    e.semi_axes[0] = e.semi_axes[1] = e.semi_axes[2] = 0.0;
    assert_int_equal(ft_ns_add_ellipsoid(s, &e, NULL, &err), FT_EINVAL);
    assert_int_equal(ft_ns_part_count(s), 0);
    ft_ns_destroy(&s);
}

/* Memory: the estimate is 12 fields of 2 (nx/2 + 1) ny nz doubles, i.e.
 * 96 (1 + 2/nx) bytes per point plus small tables, and a limit below it
 * refuses the grid with FT_ENOMEM. */
/* A cap of a rounding error (t_event - t after a sum of steps) lands on
 * the event without a step; the run then goes on normally (it used to
 * take a 1e-13 step whose growth limit fell under dt_min: "diverged"). */
static void test_roundoff_cap_lands(void **state)
{
    (void)state;
    ft_ns_options o;
    ft_ns_options_default(&o);
    int n[3] = {16, 16, 16};
    memcpy(o.n, n, sizeof o.n);
    o.nu = 0.05;
    o.dt_max = 0.01;
    ft_ns_solver *s = make_solver(&o);
    cellular c = {0, 1, 1.0, 1.0};
    set_velocity(s, cellular_velocity, &c);
    ft_error err;
    assert_int_equal(ft_ns_step(s, 0.0, &err), FT_OK);
    ft_ns_stats st0, st1;
    ft_ns_get_stats(s, &st0);
    double t0 = ft_ns_time(s);
    assert_int_equal(ft_ns_step(s, 1e-14, &err), FT_OK);
    ft_ns_get_stats(s, &st1);
    assert_true(ft_ns_time(s) == t0 + 1e-14);
    assert_int_equal(st1.steps, st0.steps);
    for (int k = 0; k < 5; k++)
        if (ft_ns_step(s, 0.0, &err) != FT_OK)
            fail_msg("step %d after the round-off cap: %s", k, err.message);
    ft_ns_destroy(&s);
}

static void test_memory_limit(void **state)
{
    (void)state;
    ft_ns_options o;
    ft_ns_options_default(&o);
    o.n[0] = o.n[1] = o.n[2] = 256;
    size_t bytes;
    ft_error err;
    assert_int_equal(ft_ns_memory_estimate(&o, &bytes, &err), FT_OK);
    double per_point = (double)bytes / (256.0 * 256 * 256);
    print_message("memory estimate 256^3: %.1f MiB, %.2f bytes per point\n", bytes / 1048576.0,
                  per_point);
    assert_true(per_point > 96.0 * (1 + 2.0 / 256) && per_point < 96.0 * (1 + 2.0 / 256) + 0.01);
    o.memory_limit = bytes - 1;
    ft_ns_solver *s = NULL;
    assert_int_equal(ft_ns_create(&o, &s, &err), FT_ENOMEM);
    assert_null(s);
    assert_non_null(strstr(err.message, "MiB"));
    /* 8192^3 would need ~53 TB: refused by a 64 GiB limit without trying. */
    o.n[0] = o.n[1] = o.n[2] = 8192;
    o.memory_limit = (size_t)64 << 30;
    assert_int_equal(ft_ns_create(&o, &s, &err), FT_ENOMEM);
    /* A part over the limit is refused and its context released. */
    ft_ns_options_default(&o);
    o.n[0] = o.n[1] = o.n[2] = 16;
    assert_int_equal(ft_ns_memory_estimate(&o, &bytes, &err), FT_OK);
    o.memory_limit = bytes + 1000;
    s = make_solver(&o);
    ft_ns_ellipsoid e;
    memset(&e, 0, sizeof e);
    for (int a = 0; a < 3; a++) {
        e.center[a] = M_PI;
        e.semi_axes[a] = 2.0;
    }
    assert_int_equal(ft_ns_add_ellipsoid(s, &e, NULL, &err), FT_ENOMEM);
    ft_ns_destroy(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_taylor_green_2d_exact),
        cmocka_unit_test(test_nonlinear_term_analytic),
        cmocka_unit_test(test_taylor_green_3d_order_and_budget),
        cmocka_unit_test(test_inviscid_energy_conservation),
        cmocka_unit_test(test_galilean_sphere),
        cmocka_unit_test(test_divergence_reported),
        cmocka_unit_test(test_overflow_reported),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_roundoff_cap_lands),
        cmocka_unit_test(test_memory_limit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
