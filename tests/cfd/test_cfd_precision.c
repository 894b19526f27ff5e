/* Single precision of the Navier–Stokes solver (ft_ns_options.precision,
 * [cfd] precision; docs/theory.md §10.11): exact decaying flows with
 * single-precision tolerances, the memory it saves, single against double
 * cycle-mean loads of the baseline hover through the CFD model (full box,
 * half box, both schemes, two threads), a single-precision resume bit for
 * bit, and the refusal of a resume in the other precision.
 *
 * Round-off model for the tolerances: a float holds ε = 2^-24 ≈ 6e-8
 * relative. A step stores every field as float several times (the state,
 * the carried right-hand side, the transforms' outputs, each an FFT of
 * depth log2 N ≈ 12-15 whose rms error is ~ε sqrt(log2 N) and worst
 * ~ε log2 N), so a step adds an error of order 10 ε ≈ 6e-7 relative to the
 * field's size; over n steps these add at worst linearly (n 10 ε) and
 * typically as a random walk (sqrt(n) 10 ε). The measured values are
 * printed (ctest -V shows them). */
#define _POSIX_C_SOURCE 200809L

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cfd_fixtures.h"
#include "flaptrim/ns_io.h"
#include "flaptrim/output.h"

#ifndef FT_BINARY_DIR
#define FT_BINARY_DIR "."
#endif
#define SCRATCH FT_BINARY_DIR "/test_cfd_precision_scratch"

static void scratch(char *buf, size_t cap, const char *name)
{
    ft_error err;
    assert_int_equal(ft_mkdir_p(SCRATCH, &err), FT_OK);
    snprintf(buf, cap, "%s/%s", SCRATCH, name);
}

/* ---- exact decaying flows ------------------------------------------------ */

/* 2-D Taylor–Green ψ = sin x sin y: u(t) = u(0) e^{−2νt} exactly (the
 * nonlinear term is a gradient), so what is left is round-off. */
static void taylor_green_2d(void *ctx, const double x[3], double u[3])
{
    (void)ctx;
    u[0] = sin(x[0]) * cos(x[1]);
    u[1] = -cos(x[0]) * sin(x[1]);
    u[2] = 0.0;
}

/* Taylor–Green to T = 2 on 32 x 32 x 4 in each precision: energy ratio
 * and pointwise error against the exact decay, max |∇·u|. Double must be
 * at round-off (1e-13, as test_cfd_ns). Single: 40 steps of ~10 ε each,
 * at worst linear, 40 x 10 x 6e-8 ≈ 2.4e-5 of max |u| pointwise and of
 * the energy ratio (quadratic, so twice the amplitude's relative error,
 * which the worst case already covers): bound 3e-5 on both (measured
 * 2.2e-7 and 3.9e-7: the errors do not add up linearly). The divergence
 * of a stored float field is the rounding of a projected one, at most
 * ε |k| |û| per mode: 6e-8 x 16 x 1, bound 1e-6 (measured 4e-15: the
 * Taylor–Green mode's components round alike). The single run must also
 * differ from the double one (> 1e-10): a solver that silently ran in
 * double would fail here. */
static void test_taylor_green_single(void **state)
{
    (void)state;
    double e_energy[2], e_point[2], div[2];
    long steps = 0;
    for (int single = 0; single < 2; single++) {
        ft_ns_options o;
        ft_ns_options_default(&o);
        o.n[0] = o.n[1] = 32;
        o.n[2] = 4;
        o.length[2] = 1.0;
        o.nu = 0.05;
        o.cfl = 0.5;
        o.dt_max = 0.05;
        o.precision = single ? FT_NS_PRECISION_SINGLE : FT_NS_PRECISION_DOUBLE;
        ft_ns_solver *s = NULL;
        ft_error err;
        if (ft_ns_create(&o, &s, &err) != FT_OK)
            fail_msg("%s", err.message);
        assert_int_equal(ft_ns_set_velocity(s, taylor_green_2d, NULL, &err), FT_OK);
        const double E0 = ft_ns_energy(s), T = 2.0;
        assert_int_equal(ft_ns_advance(s, T, 0, NULL, &err), FT_OK);
        const double decay = exp(-2.0 * o.nu * T);
        e_energy[single] = fabs(ft_ns_energy(s) / E0 / (decay * decay) - 1.0);
        ft_ns_grid_info g;
        ft_ns_get_grid(s, &g);
        size_t np = (size_t)g.n[0] * g.n[1] * g.nz_local;
        double *u[3];
        for (int c = 0; c < 3; c++)
            assert_non_null(u[c] = malloc(np * sizeof(double)));
        assert_int_equal(ft_ns_get_velocity(s, u, NULL, &err), FT_OK);
        e_point[single] = 0.0;
        for (int k = 0; k < g.nz_local; k++)
            for (int j = 0; j < g.n[1]; j++)
                for (int i = 0; i < g.n[0]; i++) {
                    double x[3] = {i * g.dx[0], j * g.dx[1], (g.z0 + k) * g.dx[2]}, v[3];
                    taylor_green_2d(NULL, x, v);
                    size_t m = ((size_t)k * g.n[1] + j) * g.n[0] + i;
                    for (int c = 0; c < 3; c++)
                        e_point[single] = fmax(e_point[single], fabs(u[c][m] - decay * v[c]));
                }
        for (int c = 0; c < 3; c++)
            free(u[c]);
        assert_int_equal(ft_ns_max_divergence(s, &div[single], &err), FT_OK);
        ft_ns_stats st;
        ft_ns_get_stats(s, &st);
        steps = st.steps;
        ft_ns_destroy(&s);
    }
    print_message("Taylor-Green, %ld steps: energy error %.2e (double %.2e), pointwise %.2e "
                  "(double %.2e), max|div u| %.2e (double %.2e)\n",
                  steps, e_energy[1], e_energy[0], e_point[1], e_point[0], div[1], div[0]);
    assert_true(e_energy[0] < 1e-13 && e_point[0] < 1e-13 && div[0] < 1e-13);
    assert_true(e_energy[1] < 3e-5 && e_point[1] < 3e-5 && div[1] < 1e-6);
    assert_true(e_point[1] > 1e-10); /* the single build really ran */
}

/* Half the field bytes: 48 (1 + 2/nx) bytes per point instead of 96
 * (12 fields of floats; the tables and the handle are the same). */
static void test_memory_single(void **state)
{
    (void)state;
    ft_ns_options o;
    ft_ns_options_default(&o);
    o.n[0] = o.n[1] = o.n[2] = 256;
    size_t bd, bs;
    ft_error err;
    assert_int_equal(ft_ns_memory_estimate(&o, &bd, &err), FT_OK);
    o.precision = FT_NS_PRECISION_SINGLE;
    assert_int_equal(ft_ns_memory_estimate(&o, &bs, &err), FT_OK);
    double pd = bd / (256.0 * 256 * 256), ps = bs / (256.0 * 256 * 256);
    print_message("256^3: %.2f bytes per point (double), %.2f (single)\n", pd, ps);
    assert_true(ps > 48.0 * (1 + 2.0 / 256) && ps < 48.0 * (1 + 2.0 / 256) + 0.01);
    o.precision = (ft_ns_precision)7;
    assert_int_equal(ft_ns_memory_estimate(&o, &bs, &err), FT_EINVAL);
    print_message("bad precision: %s\n", err.message);
    assert_non_null(strstr(err.message, "precision"));
}

/* ---- single against double through the CFD model -------------------------- */

/* The baseline hover at 16³ (ab2: one cycle, 560 steps; ab2_split and
 * rk3_split: two cycles, 220 and fewer steps), in double and in single, on the given box and
 * scheme; the last cycle's mean lift −Fz, drag Fx (in W) and power.
 * Bound, from the round-off model of the header: a step's loads are sums
 * over the wings' boxes, in double, of (χ/C_η)(u − u_s) with u read from
 * float fields, so each step's force carries the velocity's relative
 * error, which grows over n steps to at worst n 10 ε ≈ 560 x 6e-7 ≈
 * 3e-4 of the force's scale (~1 W at the stroke's peak) and as a random
 * walk to sqrt(n) 10 ε ≈ 1.4e-5; the cycle mean averages the steps'
 * errors, which are correlated (the flow carries them), so it keeps about
 * their size. Bound 2e-5 of W on lift and drag and 2e-5 relative on
 * power, the random-walk estimate rounded up (measured 1e-8 to 9e-8 with
 * two ab2 cycles: the viscous, penalized flow damps the round-off instead
 * of accumulating it, so the bound has a margin of ~200; the linear worst
 * case would be the "a few 1e-4 of W"). It must be above 1e-12
 * of W (the run really was single).
 * The CFD-fidelity error at 16³ is far larger (tens of %): single adds
 * nothing beyond round-off. */
typedef struct {
    double lift, drag, power; /* last cycle, SI */
    double weight;
} hover_means;

static hover_means hover(ft_ns_precision precision, ft_cfd_symmetry symmetry,
                         ft_ns_scheme scheme, int threads, long *steps)
{
    fixture fx;
    cfd_model_run mr;
    const int cycles = scheme == FT_NS_SCHEME_AB2 ? 1 : 2;
    ft_cfd_options o = cfd_options(16, cycles, cycles);
    o.periodic_tol = 1e-9; /* never periodic: both cycles run */
    o.precision = precision;
    o.symmetry = symmetry;
    o.scheme = scheme;
    o.threads = threads;
    cfd_model_run_baseline(&o, 16, &fx, &mr);
    const ft_cfd_run *r = mr.r;
    assert_int_equal(r->cycles, cycles);
    assert_int_equal(r->half_box, symmetry == FT_CFD_SYMMETRY_AUTO);
    const double *m = r->cycle_mean + 7 * (r->cycles - 1);
    hover_means h = {-m[2], m[0], m[6], fx.vehicle.weight};
    *steps = r->steps;
    cfd_model_run_free(&mr);
    return h;
}

static void compare_hover(ft_cfd_symmetry symmetry, ft_ns_scheme scheme, int threads)
{
    long nd = 0, ns = 0;
    hover_means d = hover(FT_NS_PRECISION_DOUBLE, symmetry, scheme, threads, &nd);
    hover_means s = hover(FT_NS_PRECISION_SINGLE, symmetry, scheme, threads, &ns);
    const double W = d.weight;
    const double dl = fabs(s.lift - d.lift) / W, dd = fabs(s.drag - d.drag) / W;
    const double dp = fabs(s.power - d.power) / fabs(d.power);
    print_message("%s box, %s, %d thread(s), %ld/%ld steps: lift %.6f W (single %+.2e W), "
                  "drag %+.6f W (%+.2e W), power %.6g W (%+.2e relative)\n",
                  symmetry == FT_CFD_SYMMETRY_AUTO ? "half" : "full", ft_ns_scheme_name(scheme),
                  threads, nd, ns, d.lift / W, (s.lift - d.lift) / W, d.drag / W,
                  (s.drag - d.drag) / W, d.power, (s.power - d.power) / d.power);
    assert_true(dl < 2e-5 && dd < 2e-5 && dp < 2e-5);
    assert_true(dl + dd > 1e-12); /* single really ran */
}

static void test_hover_half_box(void **state)
{
    (void)state;
    compare_hover(FT_CFD_SYMMETRY_AUTO, FT_NS_SCHEME_AB2, 1);
    compare_hover(FT_CFD_SYMMETRY_AUTO, FT_NS_SCHEME_AB2_SPLIT, 2);
    compare_hover(FT_CFD_SYMMETRY_AUTO, FT_NS_SCHEME_RK3_SPLIT, 1);
}

static void test_hover_full_box(void **state)
{
    (void)state;
    compare_hover(FT_CFD_SYMMETRY_NONE, FT_NS_SCHEME_AB2_SPLIT, 1);
}

/* ---- checkpoints ---------------------------------------------------------- */

/* The model in single: the uninterrupted run U, run I stopped in the
 * second cycle, run R resumed from I's checkpoint: R's arrays equal U's
 * bit for bit (the float state goes through the checkpoint as doubles,
 * which convert back exactly). Then a resume of I's checkpoint in double
 * is refused, naming the precision. */
static ft_cfd_options model_options(const char *tag, cfd_probe *pr, ft_ns_precision precision)
{
    ft_cfd_options o = cfd_options(16, 1, 2);
    o.periodic_tol = 1e-9;
    o.case_hash = 4321;
    o.precision = precision;
    o.scheme = FT_NS_SCHEME_AB2_SPLIT; /* 220 steps for the two cycles (ab2: 1120) */
    snprintf(o.checkpoint_path, sizeof o.checkpoint_path, "%s/%s.h5", SCRATCH, tag);
    cfd_probe_attach(&o, pr);
    return o;
}

static ft_status run_model(const ft_cfd_options *o, cfd_model_run *mr, ft_error *err)
{
    return cfd_model_evaluate_baseline(o, 16, mr, err);
}

static void test_model_resume_single(void **state)
{
    (void)state;
    char dir[512];
    scratch(dir, sizeof dir, "");
    static const char *const tags[] = {"u", "i"};
    for (int t = 0; t < 2; t++) {
        char p[700];
        snprintf(p, sizeof p, "%s/%s.h5", SCRATCH, tags[t]);
        unlink(p);
        snprintf(p, sizeof p, "%s/%s.h5.prev", SCRATCH, tags[t]);
        unlink(p);
    }
    ft_error err;
    cfd_probe pu = {0, 0, ""}, pi = {0, 0, ""}, pr = {0, 0, ""}, pd = {0, 0, ""};
    ft_cfd_options ou = model_options("u", &pu, FT_NS_PRECISION_SINGLE);
    cfd_model_run U, I, R, D;
    if (run_model(&ou, &U, &err) != FT_OK)
        fail_msg("%s", err.message);
    const ft_cfd_run *ru = ft_cfd_last_run(U.m);
    assert_int_equal(ru->cycles, 2);

    ft_cfd_options oi = model_options("i", &pi, FT_NS_PRECISION_SINGLE);
    pi.stop_at = (int)(ru->steps * 3 / 4); /* in the second cycle */
    assert_int_equal(run_model(&oi, &I, &err), FT_EINTERRUPT);
    cfd_model_run_free(&I);

    /* a double run may not continue the single one */
    ft_cfd_options od = model_options("i", &pd, FT_NS_PRECISION_DOUBLE);
    od.resume = 1;
    assert_int_equal(run_model(&od, &D, &err), FT_EINVAL);
    print_message("resume in double: %s\n", err.message);
    assert_non_null(strstr(err.message, "single precision"));
    assert_non_null(strstr(err.message, "[cfd] precision"));
    cfd_model_run_free(&D);

    /* but a double run with warm starts takes the single run's flow field
     * (another run: the precision is part of the model's identity) */
    cfd_probe pw = {0, 0, ""};
    ft_cfd_options ow = model_options("i", &pw, FT_NS_PRECISION_DOUBLE);
    ow.warm_start = 1;
    ow.max_cycles = 1;
    snprintf(ow.checkpoint_path, sizeof ow.checkpoint_path, "%s/u.h5", SCRATCH);
    if (run_model(&ow, &D, &err) != FT_OK)
        fail_msg("%s", err.message);
    print_message("warm start in double: %s\n", pw.notice);
    assert_int_equal(ft_cfd_last_run(D.m)->start, FT_CFD_START_WARM);
    cfd_model_run_free(&D);

    ft_cfd_options orr = model_options("i", &pr, FT_NS_PRECISION_SINGLE);
    orr.resume = 1;
    if (run_model(&orr, &R, &err) != FT_OK)
        fail_msg("%s", err.message);
    const ft_cfd_run *rr = ft_cfd_last_run(R.m);
    assert_true(rr->resumed);
    long d = cfd_runs_differ(ru, rr);
    print_message("single-precision resume: %ld steps, %ld values differ from the "
                  "uninterrupted run\n",
                  rr->steps, d);
    assert_int_equal(d, 0);
    cfd_model_run_free(&U);
    cfd_model_run_free(&R);
}

/* The solver alone: a state saved in one precision is refused by a solver
 * of the other, with a message naming both precisions and the key; a warm
 * start (velocity only) takes either. */
static ft_ns_solver *small_solver(ft_ns_precision precision)
{
    ft_ns_options o;
    ft_ns_options_default(&o);
    o.n[0] = o.n[1] = o.n[2] = 16;
    o.precision = precision;
    ft_ns_solver *s = NULL;
    ft_error err;
    if (ft_ns_create(&o, &s, &err) != FT_OK)
        fail_msg("%s", err.message);
    assert_int_equal(ft_ns_set_velocity(s, taylor_green_2d, NULL, &err), FT_OK);
    for (int i = 0; i < 3; i++)
        assert_int_equal(ft_ns_step(s, 0.0, &err), FT_OK);
    return s;
}

static void test_state_precision_refused(void **state)
{
    (void)state;
    for (int single = 0; single < 2; single++) {
        char path[512];
        scratch(path, sizeof path, single ? "state_single.h5" : "state_double.h5");
        ft_ns_precision mine = single ? FT_NS_PRECISION_SINGLE : FT_NS_PRECISION_DOUBLE;
        ft_ns_precision other = single ? FT_NS_PRECISION_DOUBLE : FT_NS_PRECISION_SINGLE;
        ft_error err;
        ft_ns_solver *a = small_solver(mine);
        assert_int_equal(ft_ns_save_state(a, path, 5, &err), FT_OK);
        ft_ns_solver *b = small_solver(other);
        assert_int_equal(ft_ns_load_state(b, path, 5, &err), FT_EINVAL);
        print_message("%s state into a %s solver: %s\n", ft_ns_precision_name(mine),
                      ft_ns_precision_name(other), err.message);
        char words[64];
        snprintf(words, sizeof words, "written in %s precision", ft_ns_precision_name(mine));
        assert_non_null(strstr(err.message, words));
        assert_non_null(strstr(err.message, "[cfd] precision"));
        /* the same precision restores, and the energy is the saved one exactly */
        ft_ns_solver *c = small_solver(mine);
        assert_int_equal(ft_ns_load_state(c, path, 5, &err), FT_OK);
        assert_true(ft_ns_energy(c) == ft_ns_energy(a));
        ft_ns_destroy(&a);
        ft_ns_destroy(&b);
        ft_ns_destroy(&c);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_taylor_green_single),
        cmocka_unit_test(test_memory_single),
        cmocka_unit_test(test_state_precision_refused),
        cmocka_unit_test(test_hover_half_box),
        cmocka_unit_test(test_hover_full_box),
        cmocka_unit_test(test_model_resume_single),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
