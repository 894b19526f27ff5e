/* Private units on purpose (io/h5fields.h); otherwise the public API.
 * Checkpoints and flow fields of the Navier–Stokes solver and the CFD
 * model (flaptrim/ns_io.h, flaptrim/cfd_model.h):
 *  - a run restored from a checkpoint and continued gives the
 *    uninterrupted run's loads and velocity bit for bit, and computing the
 *    fields in the middle of a run does not change it either;
 *  - checkpoints of another grid, viscosity, part set or case are refused,
 *    a truncated one too, and the CFD model falls back to PATH.prev;
 *  - the CFD model interrupted and resumed writes the same arrays and the
 *    same field files as the uninterrupted run;
 *  - pressure, Q and vorticity of Taylor–Green fields against their
 *    analytic values, at round-off; a field file of the insect holds
 *    finite data of the right shape and a divergence-free velocity.
 * Why bit for bit: the restored solver performs the same floating-point
 * operations in the same order as the one that wrote the checkpoint (same
 * thread count, deterministic FFTW_ESTIMATE plans, static OpenMP
 * schedules). The only values rebuilt rather than restored — the work
 * arrays — differ at most in the sign of some zeros, which compare equal
 * and cannot change a nonzero result, so the comparisons below are ==.
 * Scratch files live under FT_BINARY_DIR/test_cfd_restart_scratch. */
#define _POSIX_C_SOURCE 200809L

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <fftw3.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cfd_fixtures.h"
#include "flaptrim/ns_io.h"
#include "flaptrim/output.h"
#include "io/h5fields.h"

#ifndef FT_BINARY_DIR
#define FT_BINARY_DIR "."
#endif
#define SCRATCH FT_BINARY_DIR "/test_cfd_restart_scratch"

enum { NSTEPS = 24, NPARTS = 2 };

static void scratch(char *buf, size_t cap, const char *name)
{
    ft_error err;
    assert_int_equal(ft_mkdir_p(SCRATCH, &err), FT_OK);
    snprintf(buf, cap, "%s/%s", SCRATCH, name);
}

static void rm_rf(const char *path)
{
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", path);
    assert_int_equal(system(cmd), 0);
}

/* ---- the solver: straight against restored ------------------------------- */

/* 3-D Taylor–Green, amplitude a (ctx), plus a small shear so nothing is
 * symmetric. */
static void tg3(void *ctx, const double x[3], double u[3])
{
    double a = ctx ? *(const double *)ctx : 1.0;
    u[0] = a * sin(x[0]) * cos(x[1]) * cos(x[2]) + 0.05 * sin(x[2]);
    u[1] = -a * cos(x[0]) * sin(x[1]) * cos(x[2]);
    u[2] = 0.03 * cos(x[0]);
}

/* A box with a sponge, a free stream, a moving and turning ellipsoid and a
 * static sphere: every kind of state a step reads. */
static ft_ns_solver *insect_like_in(int n, double nu, int nparts, int threads,
                                    ft_ns_precision precision)
{
    ft_ns_options o;
    ft_ns_options_default(&o);
    o.precision = precision;
    for (int a = 0; a < 3; a++)
        o.n[a] = n;
    o.nu = nu;
    o.c_eta = 1e-2;
    o.cfl = 0.3;
    o.sponge_thickness[0] = 0.6;
    o.c_sponge = 0.1;
    o.impose_mean_flow = 1;
    o.mean_flow[0] = 0.3;
    o.threads = threads;
    ft_ns_solver *s = NULL;
    ft_error err;
    if (ft_ns_create(&o, &s, &err) != FT_OK)
        fail_msg("%s", err.message);
    ft_ns_ellipsoid e;
    memset(&e, 0, sizeof e);
    e.center[0] = 2.5, e.center[1] = 3.0, e.center[2] = 3.3;
    e.semi_axes[0] = 0.9, e.semi_axes[1] = 0.5, e.semi_axes[2] = 0.4;
    e.velocity[0] = 0.4, e.velocity[2] = -0.2;
    e.omega[1] = 1.5;
    if (ft_ns_add_ellipsoid(s, &e, NULL, &err) != FT_OK)
        fail_msg("%s", err.message);
    if (nparts > 1) {
        memset(&e, 0, sizeof e);
        e.center[0] = 4.5, e.center[1] = 3.0, e.center[2] = 2.8;
        e.semi_axes[0] = e.semi_axes[1] = e.semi_axes[2] = 0.6;
        if (ft_ns_add_ellipsoid(s, &e, NULL, &err) != FT_OK)
            fail_msg("%s", err.message);
    }
    double amp = 0.5;
    if (ft_ns_set_velocity(s, tg3, &amp, &err) != FT_OK)
        fail_msg("%s", err.message);
    return s;
}

static ft_ns_solver *insect_like(int n, double nu, int nparts, int threads)
{
    return insect_like_in(n, nu, nparts, threads, FT_NS_PRECISION_DOUBLE);
}

/* Steps [from, to), the loads of every part after each. */
static void run(ft_ns_solver *s, int from, int to, ft_ns_loads hist[][NPARTS])
{
    ft_error err;
    for (int i = from; i < to; i++) {
        if (ft_ns_step(s, 0.0, &err) != FT_OK)
            fail_msg("step %d: %s", i, err.message);
        for (int p = 0; p < ft_ns_part_count(s); p++)
            assert_int_equal(ft_ns_part_loads(s, p, &hist[i][p], &err), FT_OK);
    }
}

/* Number of doubles of the loads that differ (==) in steps [from, to). */
static long loads_differ(ft_ns_loads a[][NPARTS], ft_ns_loads b[][NPARTS], int from, int to,
                         int nparts, double *worst)
{
    long n = 0;
    *worst = 0.0;
    for (int i = from; i < to; i++)
        for (int p = 0; p < nparts; p++) {
            const double *x = (const double *)&a[i][p], *y = (const double *)&b[i][p];
            /* every member up to unsteady_order is a double */
            size_t nd = offsetof(ft_ns_loads, unsteady_order) / sizeof(double);
            for (size_t k = 0; k < nd; k++)
                if (x[k] != y[k]) {
                    n++;
                    *worst = fmax(*worst, fabs(x[k] - y[k]) / fmax(fabs(x[k]), 1e-300));
                }
            n += a[i][p].unsteady_order != b[i][p].unsteady_order;
        }
    return n;
}

/* Velocity of the current state, n^3 points per component. */
static double *velocity(ft_ns_solver *s, int n)
{
    size_t np = (size_t)n * n * n;
    double *u = malloc(3 * np * sizeof *u);
    assert_non_null(u);
    double *const c[3] = {u, u + np, u + 2 * np};
    ft_error err;
    assert_int_equal(ft_ns_get_velocity(s, c, NULL, &err), FT_OK);
    return u;
}

/* Straight run A; run B computes the fields at step NSTEPS/4 and writes a
 * checkpoint at NSTEPS/2; C is a fresh solver restored from it. A, B and C
 * must agree bit for bit at every step (1 and 2 threads; and in single
 * precision, where the step's own ω̂ must be the curl of the stored float
 * û, as a restored or re-evaluated state computes it). */
static void restart_bit_exact_in(int threads, ft_ns_precision precision)
{
    const int n = 32, half = NSTEPS / 2;
    static ft_ns_loads a[NSTEPS][NPARTS], b[NSTEPS][NPARTS], c[NSTEPS][NPARTS];
    char path[512];
    scratch(path, sizeof path,
            precision == FT_NS_PRECISION_SINGLE ? "restart_single.h5"
            : threads == 1                      ? "restart1.h5"
                                                : "restart2.h5");
    ft_error err;

    ft_ns_solver *sa = insect_like_in(n, 0.02, NPARTS, threads, precision);
    run(sa, 0, NSTEPS, a);

    ft_ns_solver *sb = insect_like_in(n, 0.02, NPARTS, threads, precision);
    run(sb, 0, NSTEPS / 4, b);
    size_t np = (size_t)n * n * n;
    double *f = malloc(9 * np * sizeof *f);
    assert_non_null(f);
    ft_ns_fields out = {{f, f + np, f + 2 * np}, {f + 3 * np, f + 4 * np, f + 5 * np},
                        f + 6 * np, f + 7 * np, f + 8 * np};
    if (ft_ns_compute_fields(sb, &out, &err) != FT_OK)
        fail_msg("%s", err.message);
    run(sb, NSTEPS / 4, half, b);
    if (ft_ns_save_state(sb, path, 42, &err) != FT_OK)
        fail_msg("%s", err.message);
    ft_ns_stats stb;
    ft_ns_get_stats(sb, &stb);
    ft_ns_destroy(&sb);

    ft_ns_solver *sc = insect_like_in(n, 0.02, NPARTS, threads, precision);
    if (ft_ns_load_state(sc, path, 42, &err) != FT_OK)
        fail_msg("%s", err.message);
    ft_ns_stats stc;
    ft_ns_get_stats(sc, &stc);
    assert_int_equal(stc.steps, stb.steps);
    assert_true(stc.t == stb.t && stc.dt == stb.dt);
    memcpy(c, b, sizeof(ft_ns_loads) * NPARTS * (size_t)half);
    run(sc, half, NSTEPS, c);

    double worst;
    long d_fields = loads_differ(a, b, 0, half, NPARTS, &worst);
    print_message("threads %d: loads after a field evaluation: %ld values differ\n", threads,
                  d_fields);
    assert_int_equal(d_fields, 0);
    long d_restart = loads_differ(a, c, half, NSTEPS, NPARTS, &worst);
    print_message("threads %d: loads of the restored run, steps %d-%d: %ld values differ "
                  "(worst %.2g)\n",
                  threads, half, NSTEPS, d_restart, worst);
    assert_int_equal(d_restart, 0);
    double *ua = velocity(sa, n), *uc = velocity(sc, n);
    long d_u = cfd_doubles_differ(ua, uc, 3 * np);
    print_message("threads %d: velocity after %d steps: %ld of %zu values differ\n", threads,
                  NSTEPS, d_u, 3 * np);
    assert_int_equal(d_u, 0);
    /* the unsteady term uses the restored history: order 2 throughout */
    assert_int_equal(c[half][0].unsteady_order, 2);
    free(ua);
    free(uc);
    free(f);
    ft_ns_destroy(&sa);
    ft_ns_destroy(&sc);
}

static void test_restart_bit_exact(void **state)
{
    (void)state;
    restart_bit_exact_in(1, FT_NS_PRECISION_DOUBLE);
    restart_bit_exact_in(2, FT_NS_PRECISION_DOUBLE);
    restart_bit_exact_in(1, FT_NS_PRECISION_SINGLE);
}

/* ---- refusals ------------------------------------------------------------ */

static void expect_refused(ft_ns_solver *s, const char *path, uint64_t hash, ft_status code,
                           const char *words)
{
    ft_error err;
    ft_error_clear(&err);
    ft_status st = ft_ns_load_state(s, path, hash, &err);
    print_message("refused (%s): %s\n", ft_status_name(st), err.message);
    assert_int_equal(st, code);
    if (!strstr(err.message, words))
        fail_msg("message lacks '%s': %s", words, err.message);
    assert_non_null(strstr(err.message, path)); /* names the file */
}

static void test_refusals(void **state)
{
    (void)state;
    char path[512];
    scratch(path, sizeof path, "refuse.h5");
    ft_error err;
    ft_ns_solver *s = insect_like(32, 0.02, NPARTS, 1);
    static ft_ns_loads h[NSTEPS][NPARTS];
    run(s, 0, 3, h);
    assert_int_equal(ft_ns_save_state(s, path, 7, &err), FT_OK);
    ft_ns_destroy(&s);

    s = insect_like(24, 0.02, NPARTS, 1);
    expect_refused(s, path, 7, FT_EINVAL, "grid");
    ft_ns_destroy(&s);
    s = insect_like(32, 0.03, NPARTS, 1);
    expect_refused(s, path, 7, FT_EINVAL, "viscosity");
    ft_ns_destroy(&s);
    s = insect_like(32, 0.02, 1, 1);
    expect_refused(s, path, 7, FT_EINVAL, "solid parts");
    ft_ns_destroy(&s);
    s = insect_like(32, 0.02, NPARTS, 1);
    expect_refused(s, path, 8, FT_EINVAL, "another case");
    /* a truncated file, with a good PATH.prev */
    run(s, 0, 3, h);
    assert_int_equal(ft_ns_save_state(s, path, 7, &err), FT_OK); /* refuse.h5.prev: the first */
    struct stat sb;
    assert_int_equal(stat(path, &sb), 0);
    assert_int_equal(truncate(path, sb.st_size / 2), 0);
    expect_refused(s, path, 7, FT_EPARSE, "truncated");
    char prev[600];
    snprintf(prev, sizeof prev, "%s.prev", path);
    assert_int_equal(ft_ns_load_state(s, prev, 7, &err), FT_OK);
    ft_ns_destroy(&s);
}

/* ---- fields against Taylor–Green ------------------------------------------ */

static void tg2(void *ctx, const double x[3], double u[3])
{
    (void)ctx;
    u[0] = sin(x[0]) * cos(x[1]);
    u[1] = -cos(x[0]) * sin(x[1]);
    u[2] = 0.0;
}

static void tg3_pure(void *ctx, const double x[3], double u[3])
{
    (void)ctx;
    u[0] = sin(x[0]) * cos(x[1]) * cos(x[2]);
    u[1] = -cos(x[0]) * sin(x[1]) * cos(x[2]);
    u[2] = 0.0;
}

/* Largest |computed − exact| of p, Q, ω over the grid. For the 2-D flow
 * u = sin x cos y, v = −cos x sin y: p = (cos 2x + cos 2y)/4,
 * Q = −(cos 2x + cos 2y)/2, ω = (0, 0, 2 sin x sin y). For the 3-D one
 * (× cos z, w = 0): p = (cos 2x + cos 2y)(cos 2z + 2)/16 and, from
 * ∇²p = 2Q, Q = −(cos 2x + cos 2y)(cos 2z + 1)/4. Every product is inside
 * the 2/3 rule at 32³, so only round-off is left. */
static void check_tg(int three_d)
{
    const int n = 32;
    ft_ns_options o;
    ft_ns_options_default(&o);
    for (int a = 0; a < 3; a++)
        o.n[a] = n;
    ft_ns_solver *s = NULL;
    ft_error err;
    assert_int_equal(ft_ns_create(&o, &s, &err), FT_OK);
    assert_int_equal(ft_ns_set_velocity(s, three_d ? tg3_pure : tg2, NULL, &err), FT_OK);
    size_t np = (size_t)n * n * n;
    double *f = malloc(9 * np * sizeof *f);
    assert_non_null(f);
    ft_ns_fields out = {{f, f + np, f + 2 * np}, {f + 3 * np, f + 4 * np, f + 5 * np},
                        f + 6 * np, f + 7 * np, f + 8 * np};
    assert_int_equal(ft_ns_compute_fields(s, &out, &err), FT_OK);
    double ep = 0, eq = 0, ew = 0, em = 0, pmean = 0;
    const double h = 2 * M_PI / n;
    for (int k = 0; k < n; k++)
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++) {
                size_t m = ((size_t)k * n + j) * n + i;
                double x = i * h, y = j * h, z = k * h, c2 = cos(2 * x) + cos(2 * y);
                double p = three_d ? c2 * (cos(2 * z) + 2) / 16 : c2 / 4;
                double q = three_d ? -c2 * (cos(2 * z) + 1) / 4 : -c2 / 2;
                double wz = three_d ? 2 * sin(x) * sin(y) * cos(z) : 2 * sin(x) * sin(y);
                ep = fmax(ep, fabs(out.pressure[m] - p));
                eq = fmax(eq, fabs(out.q[m] - q));
                ew = fmax(ew, fabs(out.vorticity[2][m] - wz));
                em = fmax(em, fabs(out.mask[m]));
                pmean += out.pressure[m] / (double)np;
            }
    print_message("%s Taylor-Green: |p - p_exact| %.2e, |Q - Q_exact| %.2e, |w_z - exact| %.2e, "
                  "mean p %.1e\n",
                  three_d ? "3-D" : "2-D", ep, eq, ew, pmean);
    /* round-off of O(N) FFT sums of O(1) values: 1e-13 is ~500 eps */
    assert_true(ep < 1e-13 && eq < 1e-13 && ew < 1e-13);
    assert_true(fabs(pmean) < 1e-15);
    assert_true(em == 0.0); /* no parts */
    free(f);
    ft_ns_destroy(&s);
}

static void test_fields_taylor_green(void **state)
{
    (void)state;
    check_tg(0);
    check_tg(1);
}

/* ---- the CFD model: interrupted, resumed, fields ----------------------- */

static ft_cfd_options model_options(const char *tag, cfd_probe *pr)
{
    ft_cfd_options o = cfd_options(16, 1, 2);
    o.periodic_tol = 1e-9; /* never periodic: both cycles run */
    o.case_hash = 1234;
    snprintf(o.checkpoint_path, sizeof o.checkpoint_path, "%s/%s.h5", SCRATCH, tag);
    snprintf(o.fields_dir, sizeof o.fields_dir, "%s/%s_fields", SCRATCH, tag);
    o.n_field_phases = 2;
    o.field_phases[0] = 0.5; /* sorted by the model */
    o.field_phases[1] = 0.0;
    cfd_probe_attach(&o, pr);
    return o;
}

static ft_status run_model(const ft_cfd_options *o, cfd_model_run *mr, ft_error *err)
{
    return cfd_model_evaluate_baseline(o, 20, mr, err);
}

/* Values of field `name` (vector if comps == 3) of file path, n per comp. */
static double *read_field(const char *path, const char *name, int comps, size_t n, size_t nslow)
{
    double *v = malloc((size_t)comps * n * sizeof *v);
    assert_non_null(v);
    ft_error err;
    ft_status st;
    if (comps == 3) {
        double *const c[3] = {v, v + n, v + 2 * n};
        st = ft_fields_read_vector(path, name, 0, nslow, c, &err);
    } else {
        st = ft_fields_read_scalar(path, name, 0, nslow, v, &err);
    }
    if (st != FT_OK)
        fail_msg("%s: %s", path, err.message);
    return v;
}

/* Remove the checkpoints and field directories of the runs tagged a, b. */
static void clear_model_files(const char *a, const char *b)
{
    const char *const tags[2] = {a, b};
    for (int t = 0; t < 2; t++) {
        char p[700];
        snprintf(p, sizeof p, "%s/%s_fields", SCRATCH, tags[t]);
        rm_rf(p);
        snprintf(p, sizeof p, "%s/%s_fields.partial", SCRATCH, tags[t]);
        rm_rf(p);
        snprintf(p, sizeof p, "%s/%s.h5", SCRATCH, tags[t]);
        unlink(p);
        snprintf(p, sizeof p, "%s/%s.h5.prev", SCRATCH, tags[t]);
        unlink(p);
    }
}

/* The uninterrupted run U; run I stopped by its stop callback in the second
 * cycle, its checkpoint then truncated; run R resumed from I's PATH.prev
 * (the end of the first cycle). R's arrays, loads and field files equal U's. */
static void test_model_resume(void **state)
{
    (void)state;
    char dir[512];
    scratch(dir, sizeof dir, "");
    clear_model_files("u", "i");
    ft_error err;
    cfd_probe pu = {0, 0, ""}, pi = {0, 0, ""}, pr = {0, 0, ""};
    ft_cfd_options ou = model_options("u", &pu);
    cfd_model_run U, I, R;
    if (run_model(&ou, &U, &err) != FT_OK)
        fail_msg("%s", err.message);
    const ft_cfd_run *ru = ft_cfd_last_run(U.m);
    assert_int_equal(ru->cycles, 2);
    assert_int_equal(ru->field_frames, 2);

    /* stop three quarters through: the stop callback is polled once a step */
    ft_cfd_options oi = model_options("i", &pi);
    pi.stop_at = (int)(ru->steps * 3 / 4);
    ft_status st = run_model(&oi, &I, &err);
    print_message("interrupted: %s\n", err.message);
    assert_int_equal(st, FT_EINTERRUPT);
    assert_non_null(strstr(err.message, oi.checkpoint_path));
    struct stat sb;
    assert_int_not_equal(stat(oi.fields_dir, &sb), 0); /* nothing published */
    cfd_model_run_free(&I);

    /* damage the newest checkpoint: the model falls back to PATH.prev */
    assert_int_equal(stat(oi.checkpoint_path, &sb), 0);
    assert_int_equal(truncate(oi.checkpoint_path, sb.st_size - 100), 0);
    ft_cfd_options orr = model_options("i", &pr);
    orr.resume = 1;
    if (run_model(&orr, &R, &err) != FT_OK)
        fail_msg("%s", err.message);
    print_message("notice: %s\n", pr.notice);
    assert_non_null(strstr(pr.notice, ".prev"));
    assert_non_null(strstr(pr.notice, "truncated"));
    const ft_cfd_run *rr = ft_cfd_last_run(R.m);
    assert_true(rr->resumed);
    assert_true(rr->resumed_t == 1.0); /* the end of the first cycle */
    long d = cfd_runs_differ(ru, rr);
    print_message("resumed run: %ld steps, %ld values differ from the uninterrupted run\n",
                  rr->steps, d);
    assert_int_equal(d, 0);
    /* the contract's loads */
    for (int i = 0; i < U.L->n; i++)
        for (int w = 0; w < 2; w++)
            for (int c = 0; c < 3; c++) {
                assert_true(U.L->wing[w][i].F_w[c] == R.L->wing[w][i].F_w[c]);
                assert_true(U.L->wing[w][i].M_w[c] == R.L->wing[w][i].M_w[c]);
            }
    /* the field files of the last cycle, frame by frame */
    static const char *const fields[] = {"u", "vorticity", "p", "Q", "mask"};
    for (int frame = 0; frame < 2; frame++) {
        char fa[FT_CFD_PATH_MAX + 32], fb[FT_CFD_PATH_MAX + 32];
        snprintf(fa, sizeof fa, "%s/fields_%04d.h5", ou.fields_dir, frame);
        snprintf(fb, sizeof fb, "%s/fields_%04d.h5", oi.fields_dir, frame);
        ft_fields_info ia, ib;
        assert_int_equal(ft_fields_read_info(fa, &ia, &err), FT_OK);
        assert_int_equal(ft_fields_read_info(fb, &ib, &err), FT_OK);
        assert_true(ia.time == ib.time);
        size_t n = 16 * 16 * 16;
        for (size_t k = 0; k < sizeof fields / sizeof *fields; k++) {
            int comps = k < 2 ? 3 : 1;
            double *va = read_field(fa, fields[k], comps, n, 16);
            double *vb = read_field(fb, fields[k], comps, n, 16);
            assert_int_equal(cfd_doubles_differ(va, vb, (size_t)comps * n), 0);
            free(va);
            free(vb);
        }
    }
    cfd_model_run_free(&U);
    cfd_model_run_free(&R);
}

/* The same through the model with [cfd] scheme = rk3_split: a run stopped
 * three quarters through (the stop writes a checkpoint mid-cycle) and
 * resumed equals the uninterrupted one bit for bit. */
static void test_model_resume_rk3_split(void **state)
{
    (void)state;
    char dir[512];
    scratch(dir, sizeof dir, "");
    clear_model_files("ru", "ri");
    ft_error err;
    cfd_probe pu = {0, 0, ""}, pi = {0, 0, ""}, pr = {0, 0, ""};
    ft_cfd_options ou = model_options("ru", &pu);
    ou.scheme = FT_NS_SCHEME_RK3_SPLIT;
    ou.n_field_phases = 0;
    cfd_model_run U, I, R;
    if (run_model(&ou, &U, &err) != FT_OK)
        fail_msg("%s", err.message);
    const ft_cfd_run *ru = ft_cfd_last_run(U.m);
    ft_cfd_options oi = model_options("ri", &pi);
    oi.scheme = FT_NS_SCHEME_RK3_SPLIT;
    oi.n_field_phases = 0;
    pi.stop_at = (int)(ru->steps * 3 / 4);
    assert_int_equal(run_model(&oi, &I, &err), FT_EINTERRUPT);
    cfd_model_run_free(&I);
    ft_cfd_options orr = oi;
    orr.progress_ctx = &pr;
    orr.stop_ctx = &pr;
    orr.resume = 1;
    if (run_model(&orr, &R, &err) != FT_OK)
        fail_msg("%s", err.message);
    const ft_cfd_run *rr = ft_cfd_last_run(R.m);
    assert_true(rr->resumed);
    long d = cfd_runs_differ(ru, rr);
    print_message("rk3_split: resumed at t = %g: %ld steps, %ld values differ from the "
                  "uninterrupted run\n",
                  rr->resumed_t, rr->steps, d);
    assert_true(rr->resumed_t > 1.0); /* mid-cycle, from the stop's checkpoint */
    assert_int_equal(d, 0);
    cfd_model_run_free(&U);
    cfd_model_run_free(&R);
}

/* Resuming the wrong thing is refused clearly; so is resuming nothing. */
static void test_model_refusals(void **state)
{
    (void)state;
    ft_error err;
    cfd_probe p = {0, 0, ""};
    cfd_model_run M;
    /* the checkpoint of test_model_resume's run U (or make one) */
    ft_cfd_options o = model_options("u", &p);
    struct stat sb;
    if (stat(o.checkpoint_path, &sb) != 0) {
        assert_int_equal(run_model(&o, &M, &err), FT_OK);
        cfd_model_run_free(&M);
    }
    o.resume = 1;
    o.case_hash = 99; /* another case */
    assert_int_equal(run_model(&o, &M, &err), FT_EINVAL);
    print_message("another case: %s\n", err.message);
    assert_non_null(strstr(err.message, "another case"));
    cfd_model_run_free(&M);
    o = model_options("u", &p);
    o.resume = 1;
    o.n[0] = 20; /* another grid: part of the model's identity */
    assert_int_equal(run_model(&o, &M, &err), FT_EINVAL);
    cfd_model_run_free(&M);
    o = model_options("nothing", &p);
    o.resume = 1;
    assert_int_equal(run_model(&o, &M, &err), FT_EIO);
    print_message("nothing to resume: %s\n", err.message);
    assert_non_null(strstr(err.message, "no checkpoint to resume from"));
    cfd_model_run_free(&M);
}

/* Spectral max |∇·u| of a periodic field on an n³ grid of spacing h, and
 * max |u| / h for scale. */
static double spectral_divergence(const double *const u[3], int n, const double h[3],
                                  double *scale)
{
    size_t np = (size_t)n * n * n, nc = (size_t)n * n * (n / 2 + 1);
    double *in = fftw_malloc(np * sizeof *in);
    fftw_complex *hat = fftw_malloc(nc * sizeof *hat), *div = fftw_malloc(nc * sizeof *div);
    fftw_plan fw = fftw_plan_dft_r2c_3d(n, n, n, in, hat, FFTW_ESTIMATE);
    fftw_plan bw = fftw_plan_dft_c2r_3d(n, n, n, div, in, FFTW_ESTIMATE);
    memset(div, 0, nc * sizeof *div);
    *scale = 0.0;
    for (int c = 0; c < 3; c++) {
        for (size_t i = 0; i < np; i++) {
            in[i] = u[c][i];
            *scale = fmax(*scale, fabs(u[c][i]) / h[c]);
        }
        fftw_execute(fw);
        for (int k = 0; k < n; k++)
            for (int j = 0; j < n; j++)
                for (int i = 0; i <= n / 2; i++) {
                    int m[3] = {i, j, k};
                    int mm = m[c] <= n / 2 ? m[c] : m[c] - n;
                    double kk = (2 * mm == n) ? 0.0 : 2 * M_PI * mm / (n * h[c]);
                    size_t q = ((size_t)k * n + j) * (n / 2 + 1) + i;
                    div[q][0] -= kk * hat[q][1] / (double)np;
                    div[q][1] += kk * hat[q][0] / (double)np;
                }
    }
    fftw_execute(bw);
    double dmax = 0.0;
    for (size_t i = 0; i < np; i++)
        dmax = fmax(dmax, fabs(in[i]));
    fftw_destroy_plan(fw);
    fftw_destroy_plan(bw);
    fftw_free(in);
    fftw_free(hat);
    fftw_free(div);
    return dmax;
}

/* The files test_model_resume's run U published: shape, finite values,
 * a divergence-free velocity, the gauge of p, the mask, the inflow plane. */
static void test_field_files(void **state)
{
    (void)state;
    ft_error err;
    cfd_probe p = {0, 0, ""};
    ft_cfd_options o = model_options("u", &p);
    char path[FT_CFD_PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/fields_0001.h5", o.fields_dir);
    struct stat sb;
    if (stat(path, &sb) != 0) {
        cfd_model_run M;
        assert_int_equal(run_model(&o, &M, &err), FT_OK);
        cfd_model_run_free(&M);
    }
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    const double R = fx.vehicle.wing.spec.length, f = fx.c.kinematics.frequency;
    ft_fields_info info;
    assert_int_equal(ft_fields_read_info(path, &info, &err), FT_OK);
    assert_int_equal(info.kind, FT_FIELDS_VOLUME);
    for (int a = 0; a < 3; a++) {
        assert_int_equal(info.grid.n[a], 16);
        assert_true(fabs(info.grid.spacing[a] - 3.5 * R / 16) < 1e-15);
        assert_true(fabs(info.grid.origin[a] + 1.75 * R) < 1e-15); /* CG at the centre */
    }
    /* frame 1 is phase 0.5 of the last cycle (cycle 2: t f = 1.5) */
    print_message("frame 1 at t = %.9g s, t f = %.12g\n", info.time, info.time * f);
    assert_true(fabs(info.time * f - 1.5) < 1e-12);
    assert_int_equal(info.nfields, 5);
    const size_t n = 16 * 16 * 16;
    double *u = read_field(path, "u", 3, n, 16);
    double *pr = read_field(path, "p", 1, n, 16), *q = read_field(path, "Q", 1, n, 16);
    double *mask = read_field(path, "mask", 1, n, 16);
    double mean_p = 0, pmax = 0, mmax = 0, mmin = 1;
    int finite = 1;
    for (size_t i = 0; i < n; i++) {
        finite &= isfinite(u[i]) && isfinite(u[n + i]) && isfinite(u[2 * n + i]) &&
                  isfinite(pr[i]) && isfinite(q[i]) && isfinite(mask[i]);
        mean_p += pr[i] / (double)n;
        pmax = fmax(pmax, fabs(pr[i]));
        mmax = fmax(mmax, mask[i]);
        mmin = fmin(mmin, mask[i]);
    }
    assert_true(finite);
    const double *const uc[3] = {u, u + n, u + 2 * n};
    double scale, div = spectral_divergence(uc, 16, info.grid.spacing, &scale);
    print_message("field file: max|div u| = %.2e (max|u|/dx = %.2e), mean p = %.1e Pa of "
                  "max|p| %.2e, mask in [%g, %g]\n",
                  div, scale, mean_p, pmax, mmin, mmax);
    assert_true(div < 1e-12 * scale);           /* round-off of the projection */
    assert_true(fabs(mean_p) < 1e-13 * pmax);  /* zero-mean gauge */
    assert_true(mmin >= 0.0 && mmax > 0.99 && mmax <= 3.0);
    free(u);
    free(pr);
    free(q);
    free(mask);

    /* the inflow plane 0.5 R below the hinges */
    snprintf(path, sizeof path, "%s/inflow_0.5R_0001.h5", o.fields_dir);
    assert_int_equal(ft_fields_read_info(path, &info, &err), FT_OK);
    assert_int_equal(info.kind, FT_FIELDS_PLANE);
    size_t nu = info.plane.n[0], nv = info.plane.n[1], npl = nu * nv;
    assert_true(nu > 4 && nv > 4);
    double *lam = malloc(npl * sizeof *lam), *ind = malloc(npl * sizeof *ind);
    double *up = malloc(3 * npl * sizeof *up);
    double *const upc[3] = {up, up + npl, up + 2 * npl};
    assert_int_equal(ft_fields_read_scalar(path, "inflow_ratio", 0, nv, lam, &err), FT_OK);
    assert_int_equal(ft_fields_read_scalar(path, "induced_inflow_ratio", 0, nv, ind, &err), FT_OK);
    assert_int_equal(ft_fields_read_vector(path, "u", 0, nv, upc, &err), FT_OK);
    /* hover, horizontal stroke plane (beta = 0): n = +z, U_ref = 2 Phi f R */
    const double uref = ft_reference_velocity(&fx.vehicle, &fx.c.kinematics);
    double worst = 0, lmax = 0;
    for (size_t i = 0; i < npl; i++) {
        worst = fmax(worst, fabs(lam[i] - up[2 * npl + i] / uref));
        worst = fmax(worst, fabs(ind[i] - lam[i]));
        lmax = fmax(lmax, fabs(lam[i]));
    }
    print_message("inflow plane %zu x %zu: max|lambda| = %.3g, consistency %.1e\n", nu, nv, lmax,
                  worst);
    assert_true(worst < 1e-14 && isfinite(lmax) && lmax > 0.0);
    /* the plane is 0.5 R below the hinges' midpoint, parallel to body x-y */
    double zc = 0.5 * (fx.vehicle.hinge[0][2] + fx.vehicle.hinge[1][2]) + 0.5 * R;
    assert_true(fabs(info.plane.origin[2] - zc) < 1e-15);
    free(lam);
    free(ind);
    free(up);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_restart_bit_exact),
        cmocka_unit_test(test_refusals),
        cmocka_unit_test(test_fields_taylor_green),
        cmocka_unit_test(test_model_resume),
        cmocka_unit_test(test_model_resume_rk3_split),
        cmocka_unit_test(test_model_refusals),
        cmocka_unit_test(test_field_files),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
