/* Private units on purpose (cfd/fft.h); otherwise the public API.
 * 1 rank against 2 ranks: the Navier–Stokes solver on FFTW-MPI's slab
 * decomposition reproduces the one-process solver to round-off.
 *
 * Run under `mpiexec -n 2` (CTest does; on one rank the 2-rank half is
 * skipped with a message). Each case solves one problem three times:
 *   serial  comm = NULL: the serial FFT backend, the very code a build
 *           without MPI runs (every rank runs it whole);
 *   self    comm = MPI_COMM_SELF: the MPI backend on one rank;
 *   world   comm = MPI_COMM_WORLD: the MPI backend over every rank.
 * Compared, step by step: every part's loads (force, moment and their
 * penalization and unsteady parts, volume, centroid, momentum), the
 * energy, the dissipation and Δt; at the end the velocity and vorticity on
 * each rank's z-planes against the same planes of the serial run.
 *
 * Tolerance: 1e-12 of each quantity's scale (its largest magnitude over the
 * run; compare() says which scale judges the parts of a load, the moments
 * and the momentum). Why: the three runs do the same arithmetic point by point and mode
 * by mode; they differ only in (a) the order of operations inside the
 * transforms (FFTW's serial 3-D plan against the MPI plan's local 2-D
 * transforms, all-to-all exchange and 1-D transforms along z), a
 * round-off of a few ε ≈ 1e-16 of the field's norm per transform, and
 * (b) the order of the global sums (each rank sums its own slab, then
 * MPI_Allreduce adds the ranks' sums). Over 20–30 steps of a laminar flow these grow
 * at most linearly, to ~1e-14; 1e-12 leaves a factor ~100 and is still
 * many orders below any discretisation error, while an error of the
 * decomposition (a plane or a mode in the wrong place, a missing
 * reduction) shows at O(1). The measured values are printed.
 *
 * Case A is the issue's: 32³, a moving sphere and a turning ellipsoid
 * straddling the plane where the two slabs meet. Case B breaks every
 * symmetry a mapping error could hide behind: 24 × 21 × 27 points in a
 * 3 × 2.5 × 3.5 box (uneven slabs, 14 + 13 z-planes and 11 + 10
 * ky-planes), sponge on all faces, a time-dependent imposed mean flow, a
 * static sphere on the slab boundary next to a moving, turning ellipsoid,
 * and two threads per rank in the 2-rank run. Also checked: the FFT
 * layer alone (a single mode lands where the transposed layout says, and
 * the round trip), that a mask provider failing on one rank's planes only
 * fails the step on every rank with that rank's message (no hang), and
 * that a decomposition leaving a rank without planes is refused on all.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mpi.h>

#include "cfd/fft.h"
#include "flaptrim/ns.h"
#include "flaptrim/cfd_mpi.h"

static const double TOL = 1e-12;
/* Single precision (ft_ns_options.precision): the same argument with the
 * float unit round-off 2^-24 for the double one 2^-53, so TOL 2^29. */
static const double TOL_SINGLE = 1e-12 * 536870912.0;

static int world_rank, world_size;

/* max over the ranks of MPI_COMM_WORLD (every assertion below is made on
 * values the ranks agree on, so that all ranks pass or fail together). */
static double world_max(double v)
{
    MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    return v;
}

/* ------------------------------------------------------------------ */
/* The FFT layer alone                                                 */
/* ------------------------------------------------------------------ */

/* cos(3ξx − 2ξy + ξz), ξ_a = 2π m_a/n_a: on the half spectrum, N/2 at
 * kx = 3, ky = −2 (index ny − 2), kz = 1, nothing else; the rank owning
 * ky-plane ny − 2 has it at outer index ny − 2 − slow0, middle index 1. */
static void test_fft_mode_placement(void **state)
{
    (void)state;
    const int n[3] = {12, 10, 14};
    ft_ns_comm world = ft_ns_comm_of(MPI_COMM_WORLD);
    ft_fft *f = NULL;
    ft_error err;
    if (ft_fft_create(n, 1, FT_NS_FFT_ESTIMATE, &world, &f, &err) != FT_OK)
        fail_msg("ft_fft_create: %s", err.message);
    const ft_fft_layout *L = ft_fft_get_layout(f);
    assert_int_equal(L->ranks, world_size);
    assert_int_equal(L->slow_axis, 1);
    assert_int_equal(L->mid_axis, 2);
    assert_int_equal(L->n_mid, n[2]);
    double *u = ft_fft_alloc_field(f), *orig = ft_fft_alloc_field(f);
    assert_non_null(u);
    assert_non_null(orig);
    for (int k = 0; k < L->nz_local; k++)
        for (int j = 0; j < n[1]; j++)
            for (int i = 0; i < n[0]; i++) {
                double a =
                    2.0 * M_PI * (3.0 * i / n[0] - 2.0 * j / n[1] + (double)(L->z0 + k) / n[2]);
                u[((size_t)k * n[1] + j) * L->px + i] = cos(a);
            }
    memcpy(orig, u, L->field_doubles * sizeof *u);
    ft_fft_forward(f, u);
    const double N = (double)n[0] * n[1] * n[2];
    double off = 0.0, peak = 0.0;
    for (int p = 0; p < L->n_slow_local; p++)
        for (int q = 0; q < L->n_mid; q++)
            for (int i = 0; i < L->nkx; i++) {
                size_t m = 2 * (((size_t)p * L->n_mid + q) * L->nkx + i);
                int jy = L->slow0 + p, kz = q; /* slow axis y, middle z */
                if (i == 3 && jy == n[1] - 2 && kz == 1) {
                    peak = fmax(peak, fabs(u[m] - 0.5 * N) + fabs(u[m + 1]));
                } else {
                    off = fmax(off, fabs(u[m]) + fabs(u[m + 1]));
                }
            }
    /* every rank: is the mode on some rank? */
    int here = (n[1] - 2 >= L->slow0 && n[1] - 2 < L->slow0 + L->n_slow_local), owners = here;
    MPI_Allreduce(MPI_IN_PLACE, &owners, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
    ft_fft_backward(f, u);
    double trip = 0.0;
    for (int k = 0; k < L->nz_local; k++)
        for (int j = 0; j < n[1]; j++)
            for (int i = 0; i < n[0]; i++) {
                size_t m = ((size_t)k * n[1] + j) * L->px + i;
                trip = fmax(trip, fabs(u[m] / N - orig[m]));
            }
    peak = world_max(peak) / N;
    off = world_max(off) / N;
    trip = world_max(trip);
    if (world_rank == 0)
        print_message("FFT-MPI %dx%dx%d over %d ranks: mode error %.1e, elsewhere %.1e, round "
                      "trip %.1e\n",
                      n[0], n[1], n[2], world_size, peak, off, trip);
    assert_int_equal(owners, 1);
    assert_true(peak < 1e-14);
    assert_true(off < 1e-14);
    assert_true(trip < 1e-14);
    ft_fft_free_field(u);
    ft_fft_free_field(orig);
    ft_fft_destroy(&f);
    assert_null(f);
}

/* ------------------------------------------------------------------ */
/* Solver runs                                                         */
/* ------------------------------------------------------------------ */

enum { MAX_PARTS = 2, MAX_STEPS = 40 };

/* Per-step quantities compared, each with its own scale. */
enum {
    Q_F, Q_FPEN, Q_FUNST, Q_M, Q_MPEN, Q_MUNST, Q_VOL, Q_CENTROID, Q_MOMENTUM, Q_LOADS,
};
static const char *const q_names[Q_LOADS] = {"force", "force_penal", "force_unsteady",
                                             "moment", "moment_penal", "moment_unsteady",
                                             "volume", "centroid", "momentum"};

typedef struct {
    int nparts, steps;
    double loads[MAX_STEPS][MAX_PARTS][Q_LOADS][3];
    double energy[MAX_STEPS], dissipation[MAX_STEPS], dt[MAX_STEPS];
    double div_max;
    ft_ns_grid_info grid;
    double *u[3], *w[3]; /* this rank's planes at the end */
} run_record;

typedef struct {
    const char *name;
    int n[3];
    double length[3];
    double nu, c_eta;
    double sponge[3];
    int mean_flow; /* impose u_∞(t) = (0.3 + 0.5 t, 0.05, −0.1 t) */
    int steps;
    int world_threads;
    int nparts;
    ft_ns_ellipsoid parts[MAX_PARTS];
    ft_ns_precision precision;
} test_case;

/* A smooth field with modes along every axis and no symmetry, in the
 * normalised coordinates ξ_a = 2π x_a/L_a (the solver projects it). */
static void initial_velocity(void *ctx, const double x[3], double u[3])
{
    const double *L = ctx;
    double a = 2.0 * M_PI * x[0] / L[0], b = 2.0 * M_PI * x[1] / L[1], c = 2.0 * M_PI * x[2] / L[2];
    u[0] = 0.6 * sin(b + 0.3) * cos(2.0 * c) + 0.2 * cos(a - c + 1.0);
    u[1] = 0.5 * cos(a + 0.7) * sin(c) + 0.25 * sin(2.0 * a + b);
    u[2] = 0.4 * sin(a) * cos(b - 0.2) + 0.2 * cos(b + 2.0 * c);
}

static void mean_flow(void *ctx, double t, double u[3])
{
    (void)ctx;
    u[0] = 0.3 + 0.5 * t;
    u[1] = 0.05;
    u[2] = -0.1 * t;
}

static void record_free(run_record *r)
{
    for (int c = 0; c < 3; c++) {
        free(r->u[c]);
        free(r->w[c]);
        r->u[c] = r->w[c] = NULL;
    }
}

static void copy3(double dst[3], const double src[3]) { memcpy(dst, src, 3 * sizeof *dst); }

/* Run case tc over comm (NULL: serial) with `threads` threads. */
static void run_case(const test_case *tc, const ft_ns_comm *comm, int threads, run_record *r)
{
    memset(r, 0, sizeof *r);
    ft_ns_options o;
    ft_ns_options_default(&o);
    for (int a = 0; a < 3; a++) {
        o.n[a] = tc->n[a];
        o.length[a] = tc->length[a];
        o.sponge_thickness[a] = tc->sponge[a];
    }
    o.nu = tc->nu;
    o.c_eta = tc->c_eta;
    o.c_sponge = 0.05;
    o.impose_mean_flow = tc->mean_flow;
    o.mean_flow_fn = tc->mean_flow ? mean_flow : NULL;
    o.threads = threads;
    o.comm = comm;
    o.precision = tc->precision;
    ft_error err;
    ft_ns_solver *s = NULL;
    if (ft_ns_create(&o, &s, &err) != FT_OK)
        fail_msg("ft_ns_create: %s", err.message);
    for (int p = 0; p < tc->nparts; p++)
        if (ft_ns_add_ellipsoid(s, &tc->parts[p], NULL, &err) != FT_OK)
            fail_msg("ft_ns_add_ellipsoid: %s", err.message);
    double L[3] = {tc->length[0], tc->length[1], tc->length[2]};
    if (ft_ns_set_velocity(s, initial_velocity, L, &err) != FT_OK)
        fail_msg("ft_ns_set_velocity: %s", err.message);
    r->nparts = tc->nparts;
    r->steps = tc->steps;
    for (int n = 0; n < tc->steps; n++) {
        if (ft_ns_step(s, 0.0, &err) != FT_OK)
            fail_msg("ft_ns_step %d: %s", n, err.message);
        for (int p = 0; p < tc->nparts; p++) {
            ft_ns_loads l;
            assert_int_equal(ft_ns_part_loads(s, p, &l, &err), FT_OK);
            double(*q)[3] = r->loads[n][p];
            copy3(q[Q_F], l.force);
            copy3(q[Q_FPEN], l.force_penal);
            copy3(q[Q_FUNST], l.force_unsteady);
            copy3(q[Q_M], l.moment);
            copy3(q[Q_MPEN], l.moment_penal);
            copy3(q[Q_MUNST], l.moment_unsteady);
            q[Q_VOL][0] = l.volume;
            copy3(q[Q_CENTROID], l.centroid);
            copy3(q[Q_MOMENTUM], l.momentum);
        }
        ft_ns_stats st;
        ft_ns_get_stats(s, &st);
        r->dt[n] = st.dt;
        r->energy[n] = ft_ns_energy(s);
        r->dissipation[n] = ft_ns_dissipation(s);
    }
    assert_int_equal(ft_ns_max_divergence(s, &r->div_max, &err), FT_OK);
    ft_ns_get_grid(s, &r->grid);
    size_t np = (size_t)r->grid.n[0] * r->grid.n[1] * r->grid.nz_local;
    for (int c = 0; c < 3; c++) {
        r->u[c] = malloc((np ? np : 1) * sizeof(double));
        r->w[c] = malloc((np ? np : 1) * sizeof(double));
        assert_non_null(r->u[c]);
        assert_non_null(r->w[c]);
    }
    if (ft_ns_get_velocity(s, r->u, r->w, &err) != FT_OK)
        fail_msg("ft_ns_get_velocity: %s", err.message);
    ft_ns_destroy(&s);
    assert_null(s);
}

/* Largest |a − b| over a series against the largest |ref| (its scale). */
typedef struct {
    double diff, scale;
} deviation;

static void deviate(deviation *d, double a, double ref)
{
    d->diff = fmax(d->diff, fabs(a - ref));
    d->scale = fmax(d->scale, fabs(ref));
}

static double relative(const deviation *d) { return d->scale > 0.0 ? d->diff / d->scale : d->diff; }

/* Compare run a (any decomposition) with the serial reference ref; print
 * and return the worst relative deviation, agreed over the ranks. */
static double compare(const char *what, const test_case *tc, const run_record *a,
                      const run_record *ref)
{
    assert_int_equal(a->steps, ref->steps);
    double worst = 0.0;
    char line[1024];
    int len = snprintf(line, sizeof line, "%s:", what);
    /* Per part, each load on the scale it is judged by: the penalization
     * and unsteady parts of a force on the force's scale F (the unsteady
     * part is a backward difference of the momentum over Δt, which
     * multiplies the momentum's round-off by ~3/Δt while being itself near
     * zero for a part moving steadily), moments on max(M, a F) with a the
     * part's largest semi-axis, the momentum on its volume times the
     * part's largest surface speed (a rotating body has almost none). */
    deviation d[Q_LOADS][MAX_PARTS];
    memset(d, 0, sizeof d);
    for (int n = 0; n < a->steps; n++)
        for (int p = 0; p < a->nparts; p++)
            for (int q = 0; q < Q_LOADS; q++)
                for (int c = 0; c < 3; c++)
                    deviate(&d[q][p], a->loads[n][p][q][c], ref->loads[n][p][q][c]);
    for (int q = 0; q < Q_LOADS; q++) {
        double e = 0.0;
        for (int p = 0; p < a->nparts; p++) {
            const ft_ns_ellipsoid *el = &tc->parts[p];
            const double *v = el->velocity, *w = el->omega, *ax = el->semi_axes;
            double amax = fmax(ax[0], fmax(ax[1], ax[2]));
            double speed = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) +
                           amax * sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
            deviation dq = d[q][p];
            if (q == Q_FPEN || q == Q_FUNST)
                dq.scale = fmax(dq.scale, d[Q_F][p].scale);
            if (q == Q_M || q == Q_MPEN || q == Q_MUNST)
                dq.scale = fmax(dq.scale, fmax(d[Q_M][p].scale, amax * d[Q_F][p].scale));
            if (q == Q_MOMENTUM)
                dq.scale = fmax(dq.scale, d[Q_VOL][p].scale * speed);
            e = fmax(e, relative(&dq));
        }
        e = world_max(e);
        worst = fmax(worst, e);
        len += snprintf(line + len, sizeof line - (size_t)len, " %s %.1e", q_names[q], e);
    }
    deviation de = {0.0, 0.0}, dd = {0.0, 0.0}, dt = {0.0, 0.0};
    for (int n = 0; n < a->steps; n++) {
        deviate(&de, a->energy[n], ref->energy[n]);
        deviate(&dd, a->dissipation[n], ref->dissipation[n]);
        deviate(&dt, a->dt[n], ref->dt[n]);
    }
    double ee = world_max(relative(&de)), ed = world_max(relative(&dd)),
           et = world_max(relative(&dt));
    worst = fmax(worst, fmax(ee, fmax(ed, et)));
    /* fields: this rank's planes against the same planes of the serial run */
    const ft_ns_grid_info *g = &a->grid;
    deviation du = {0.0, 0.0}, dw = {0.0, 0.0};
    size_t plane = (size_t)g->n[0] * g->n[1];
    for (int c = 0; c < 3; c++)
        for (size_t m = 0; m < plane * (size_t)g->nz_local; m++) {
            size_t mr = m + plane * (size_t)g->z0;
            deviate(&du, a->u[c][m], ref->u[c][mr]);
            deviate(&dw, a->w[c][m], ref->w[c][mr]);
        }
    du.diff = world_max(du.diff);
    du.scale = world_max(du.scale);
    dw.diff = world_max(dw.diff);
    dw.scale = world_max(dw.scale);
    double eu = relative(&du), ew = relative(&dw);
    worst = fmax(worst, fmax(eu, ew));
    double div = world_max(a->div_max);
    if (world_rank == 0)
        print_message("%s energy %.1e dissipation %.1e dt %.1e velocity %.1e vorticity %.1e "
                      "(max |div u| %.1e) -> worst %.1e\n",
                      line, ee, ed, et, eu, ew, div, worst);
    return worst;
}

/* The z-planes of the ranks tile [0, nz) in rank order. */
static void check_tiling(const run_record *r)
{
    int mine[2] = {r->grid.z0, r->grid.nz_local};
    int *all = malloc(2 * (size_t)world_size * sizeof *all);
    assert_non_null(all);
    MPI_Allgather(mine, 2, MPI_INT, all, 2, MPI_INT, MPI_COMM_WORLD);
    int next = 0;
    for (int q = 0; q < world_size; q++) {
        assert_int_equal(all[2 * q], next);
        assert_true(all[2 * q + 1] > 0);
        next += all[2 * q + 1];
    }
    assert_int_equal(next, r->grid.n[2]);
    assert_int_equal(r->grid.ranks, world_size);
    assert_int_equal(r->grid.rank, world_rank);
    free(all);
}

static void run_and_compare(const test_case *tc)
{
    static run_record serial, self, world;
    ft_ns_comm c_self = ft_ns_comm_of(MPI_COMM_SELF), c_world = ft_ns_comm_of(MPI_COMM_WORLD);
    run_case(tc, NULL, 1, &serial);
    assert_int_equal(serial.grid.nz_local, tc->n[2]);
    run_case(tc, &c_self, 1, &self);
    char what[128];
    snprintf(what, sizeof what, "%s, 1 MPI rank vs serial", tc->name);
    const double tol = tc->precision == FT_NS_PRECISION_SINGLE ? TOL_SINGLE : TOL;
    double e_self = compare(what, tc, &self, &serial);
    assert_true(e_self < tol);
    if (world_size > 1) {
        double t0 = MPI_Wtime();
        run_case(tc, &c_world, tc->world_threads, &world);
        double seconds = world_max(MPI_Wtime() - t0);
        check_tiling(&world);
        snprintf(what, sizeof what, "%s, %d ranks x %d threads vs serial", tc->name, world_size,
                 tc->world_threads);
        double e_world = compare(what, tc, &world, &serial);
        if (world_rank == 0)
            print_message("%s: %d steps on %d ranks in %.2f s; rank 0 owns z-planes %d..%d\n",
                          tc->name, tc->steps, world_size, seconds, world.grid.z0,
                          world.grid.z0 + world.grid.nz_local - 1);
        assert_true(e_world < tol);
        record_free(&world);
    } else if (world_rank == 0) {
        print_message("%s: one rank only (run under mpiexec -n 2): the 2-rank comparison is "
                      "skipped\n",
                      tc->name);
    }
    record_free(&serial);
    record_free(&self);
}

/* Case A: 32³, a sphere moving through the fluid and a turning ellipsoid,
 * both across the plane z = π where the two slabs meet; in double and in
 * single precision (FFTW's float library, fftwf_mpi on the ranks). */
static void sphere_32(ft_ns_precision precision)
{
    test_case tc;
    memset(&tc, 0, sizeof tc);
    tc.name = precision == FT_NS_PRECISION_SINGLE ? "sphere 32^3 (single)" : "sphere 32^3";
    tc.precision = precision;
    for (int a = 0; a < 3; a++) {
        tc.n[a] = 32;
        tc.length[a] = 2.0 * M_PI;
    }
    tc.nu = 0.02;
    tc.c_eta = 2e-3;
    tc.steps = 30;
    tc.world_threads = 1;
    tc.nparts = 2;
    ft_ns_ellipsoid *e = &tc.parts[0];
    e->center[0] = 3.0;
    e->center[1] = 3.3;
    e->center[2] = M_PI - 0.1;
    e->semi_axes[0] = e->semi_axes[1] = e->semi_axes[2] = 0.8;
    e->velocity[0] = 0.8;
    e->velocity[1] = -0.3;
    e->velocity[2] = 0.5;
    e = &tc.parts[1];
    e->center[0] = 4.6;
    e->center[1] = 1.4;
    e->center[2] = M_PI + 0.2;
    e->semi_axes[0] = 0.9;
    e->semi_axes[1] = 0.35;
    e->semi_axes[2] = 0.25;
    e->omega[1] = 4.0;
    e->omega[2] = 6.0;
    run_and_compare(&tc);
}

static void test_sphere_32(void **state)
{
    (void)state;
    sphere_32(FT_NS_PRECISION_DOUBLE);
}

static void test_sphere_32_single(void **state)
{
    (void)state;
    sphere_32(FT_NS_PRECISION_SINGLE);
}

/* Case B: anisotropic grid and box, uneven slabs, sponge, imposed mean
 * flow, a static and a moving part, two threads per rank. */
static void test_anisotropic(void **state)
{
    (void)state;
    test_case tc;
    memset(&tc, 0, sizeof tc);
    tc.name = "24x21x27 box";
    const int n[3] = {24, 21, 27};
    const double L[3] = {3.0, 2.5, 3.5}, sp[3] = {0.3, 0.3, 0.4};
    for (int a = 0; a < 3; a++) {
        tc.n[a] = n[a];
        tc.length[a] = L[a];
        tc.sponge[a] = sp[a];
    }
    tc.nu = 0.01;
    tc.c_eta = 5e-3;
    tc.mean_flow = 1;
    tc.steps = 20;
    tc.world_threads = 2;
    tc.nparts = 2;
    ft_ns_ellipsoid *e = &tc.parts[0]; /* static: filled once */
    e->center[0] = 2.0;
    e->center[1] = 1.2;
    e->center[2] = 1.75; /* the slabs meet at z = 14 dz = 1.815 */
    e->semi_axes[0] = e->semi_axes[1] = e->semi_axes[2] = 0.45;
    e = &tc.parts[1];
    e->center[0] = 1.0;
    e->center[1] = 1.3;
    e->center[2] = 1.9;
    e->semi_axes[0] = 0.5;
    e->semi_axes[1] = 0.2;
    e->semi_axes[2] = 0.3;
    e->velocity[0] = 0.5;
    e->velocity[2] = -0.4;
    e->omega[0] = 3.0;
    e->omega[1] = -2.0;
    run_and_compare(&tc);
}

/* ------------------------------------------------------------------ */
/* Failures agreed over the ranks                                       */
/* ------------------------------------------------------------------ */

/* A provider that fails on the planes z >= nz/2 (rank 1's with 2 ranks). */
static ft_status half_bounds(void *ctx, double t, double lo[3], double hi[3], ft_error *err)
{
    (void)ctx, (void)t, (void)err;
    for (int a = 0; a < 3; a++) {
        lo[a] = 0.25;
        hi[a] = 0.75;
    }
    return FT_OK;
}

static ft_status half_fill(void *ctx, double t, const ft_ns_box *box, double *chi,
                           double *const us[3], ft_error *err)
{
    const int *nz = ctx;
    if (box->lo[2] >= *nz / 2)
        return ft_error_set(err, FT_EMODEL, "half provider: refusing plane %d", box->lo[2]);
    size_t m = (size_t)box->count[0] * box->count[1] * box->count[2];
    for (size_t i = 0; i < m; i++) {
        chi[i] = 1.0;
        us[0][i] = us[1][i] = us[2][i] = 0.0;
    }
    (void)t;
    return FT_OK;
}

static const ft_ns_part_type half_type = {"half", 0, half_bounds, half_fill, NULL};

static void test_failure_on_one_rank(void **state)
{
    (void)state;
    if (world_size < 2) {
        if (world_rank == 0)
            print_message("one rank only: the one-rank failure test is skipped\n");
        return;
    }
    static int nz = 16;
    ft_ns_comm world = ft_ns_comm_of(MPI_COMM_WORLD);
    ft_ns_options o;
    ft_ns_options_default(&o);
    o.n[0] = o.n[1] = o.n[2] = nz;
    o.length[0] = o.length[1] = o.length[2] = 1.0;
    o.comm = &world;
    ft_error err;
    ft_ns_solver *s = NULL;
    if (ft_ns_create(&o, &s, &err) != FT_OK)
        fail_msg("ft_ns_create: %s", err.message);
    const double extent[3] = {0.6, 0.6, 0.6};
    if (ft_ns_add_part(s, &half_type, &nz, extent, NULL, &err) != FT_OK)
        fail_msg("ft_ns_add_part: %s", err.message);
    ft_error_clear(&err);
    ft_status st = ft_ns_step(s, 0.0, &err);
    /* the ranks owning planes z >= nz/2 failed in the provider; the others
     * (rank 0 among them) report the lowest of those, its message prefixed */
    int ok = st == FT_EMODEL && strstr(err.message, "half provider") != NULL &&
             (world_rank != 0 || strncmp(err.message, "rank ", 5) == 0) && ft_ns_time(s) == 0.0;
    if (!ok || world_rank == 0)
        print_message("rank %d: status %s, \"%s\"\n", world_rank, ft_status_name(st),
                      err.message);
    MPI_Allreduce(MPI_IN_PLACE, &ok, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    ft_ns_destroy(&s);
    assert_true(ok);
}

static void test_rank_without_planes(void **state)
{
    (void)state;
    ft_ns_comm world = ft_ns_comm_of(MPI_COMM_WORLD);
    ft_ns_options o;
    ft_ns_options_default(&o);
    o.n[0] = o.n[1] = 8;
    o.n[2] = 1; /* one z-plane cannot be split */
    o.comm = &world;
    ft_error err;
    ft_ns_solver *s = NULL;
    ft_status st = ft_ns_create(&o, &s, &err);
    if (world_size < 2) {
        assert_int_equal(st, FT_OK);
        ft_ns_destroy(&s);
        return;
    }
    int ok = st == FT_EINVAL && s == NULL && strstr(err.message, "leaves a rank with none");
    if (world_rank == 0)
        print_message("8x8x1 over %d ranks: %s\n", world_size, err.message);
    MPI_Allreduce(MPI_IN_PLACE, &ok, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    assert_true(ok);
    /* and a memory limit that the largest rank exceeds is refused on all */
    o.n[2] = 8;
    o.memory_limit = 1024;
    st = ft_ns_create(&o, &s, &err);
    ok = st == FT_ENOMEM && s == NULL && strstr(err.message, "largest rank");
    MPI_Allreduce(MPI_IN_PLACE, &ok, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    assert_true(ok);
}

int main(int argc, char **argv)
{
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &world_rank);
    MPI_Comm_size(MPI_COMM_WORLD, &world_size);
    int failed = 0;
    if (provided < MPI_THREAD_FUNNELED || !ft_ns_mpi_available()) {
        fprintf(stderr, "test_cfd_mpi: needs MPI_THREAD_FUNNELED (got %d) and an MPI build\n",
                provided);
        failed = 1;
    } else {
        const struct CMUnitTest tests[] = {
            cmocka_unit_test(test_fft_mode_placement),
            cmocka_unit_test(test_sphere_32),
            cmocka_unit_test(test_sphere_32_single),
            cmocka_unit_test(test_anisotropic),
            cmocka_unit_test(test_failure_on_one_rank),
            cmocka_unit_test(test_rank_without_planes),
        };
        failed = cmocka_run_group_tests(tests, NULL, NULL);
    }
    MPI_Allreduce(MPI_IN_PLACE, &failed, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    MPI_Finalize();
    return failed;
}
