/* Warm starts of the CFD model (flaptrim/cfd_model.h, warm_start;
 * docs/theory.md §9 "Warm starts"), on the baseline insect at 32³, 1
 * thread:
 *  - a run of slightly changed kinematics (φ_max + 2°) started from the
 *    periodic flow field of the baseline run needs fewer cycles to become
 *    periodic than the same run started from rest, and its periodic cycle
 *    means agree with the cold run's within 2 periodic_tol (justified at
 *    the comparison);
 *  - a warm-started run interrupted and evaluated again (no `resume`:
 *    warm start case a) resumes its own checkpoint and ends bit for bit
 *    as the uninterrupted warm run (same thread count, deterministic
 *    plans: test_cfd_restart.c says why == is the right comparison);
 *  - a checkpoint of another grid is not used: the run starts from rest
 *    and repeats a run without any checkpoint bit for bit;
 *  - FFTW_MEASURE plans (fft_effort) give the FFTW_ESTIMATE run to
 *    round-off.
 * Scratch files live under FT_BINARY_DIR/test_cfd_warm_scratch. */
#define _POSIX_C_SOURCE 200809L

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cfd_fixtures.h"

#ifndef FT_BINARY_DIR
#define FT_BINARY_DIR "."
#endif
#define SCRATCH FT_BINARY_DIR "/test_cfd_warm_scratch"

enum { N = 32 };
static const double TOL = 0.005; /* periodic_tol of these runs */

static void remove_ckpt(const char *path)
{
    char p[2 * FT_CFD_PATH_MAX];
    unlink(path);
    snprintf(p, sizeof p, "%s.prev", path);
    unlink(p);
}

static ft_cfd_options options(const char *name, int n, cfd_probe *pr)
{
    ft_cfd_options o = cfd_options(n, 2, 6);
    o.warm_min_cycles = 2;
    o.periodic_tol = TOL;
    o.case_hash = 4321;
    o.progress = cfd_progress_probe;
    o.progress_ctx = pr;
    if (name)
        snprintf(o.checkpoint_path, sizeof o.checkpoint_path, "%s/%s", SCRATCH, name);
    return o;
}

/* Evaluate a new model with options o on the baseline, φ_max + dphi. */
static ft_status run(const ft_cfd_options *o, double dphi_deg, cfd_model_run *mr, ft_error *err)
{
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    for (int w = 0; w < 2; w++)
        fx.c.kinematics.wing[w].phi_max += dphi_deg * DEG;
    return cfd_model_evaluate(o, &fx, 20, mr, err);
}

static void run_ok(const ft_cfd_options *o, double dphi_deg, cfd_model_run *mr)
{
    ft_error err;
    ft_error_clear(&err);
    if (run(o, dphi_deg, mr, &err) != FT_OK)
        fail_msg("%s", err.message);
    assert_non_null(mr->r);
}

static void copy_file(const char *from, const char *to)
{
    FILE *a = fopen(from, "rb"), *b = fopen(to, "wb");
    assert_non_null(a);
    assert_non_null(b);
    char buf[65536];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, a)) > 0)
        assert_int_equal(fwrite(buf, 1, n, b), n);
    fclose(a);
    assert_int_equal(fclose(b), 0);
}

/* The largest change of the cycle means between cycles c-1 and c, in
 * units of W (forces) and W R (moments), power left out (its own scale). */
static double change(const ft_cfd_run *r, int c, double W, double WR)
{
    double worst = 0.0;
    for (int k = 0; k < 6; k++)
        worst = fmax(worst, fabs(r->cycle_mean[7 * c + k] - r->cycle_mean[7 * (c - 1) + k]) /
                                (k < 3 ? W : WR));
    return worst;
}

static void print_cycles(const char *label, const ft_cfd_run *r, double W, double WR)
{
    for (int c = 0; c < r->cycles; c++)
        print_message("%s cycle %d: mean Fz/W = %+.5f Fx/W = %+.5f My/WR = %+.5f P = %.4e W"
                      "%s%.2e\n",
                      label, c + 1, r->cycle_mean[7 * c + 2] / W, r->cycle_mean[7 * c] / W,
                      r->cycle_mean[7 * c + 4] / WR, r->cycle_mean[7 * c + 6],
                      c ? ", change " : "", c ? change(r, c, W, WR) : 0.0);
}

static void test_warm_start(void **state)
{
    (void)state;
    mkdir(SCRATCH, 0777);
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    const double W = fx.vehicle.weight, WR = W * fx.vehicle.wing.spec.length;
    cfd_probe p0 = {0}, pc = {0}, pw = {0}, pi = {0}, pa = {0};
    ft_cfd_options o0 = options("base.h5", N, &p0);
    remove_ckpt(o0.checkpoint_path);

    /* the baseline, from rest */
    cfd_model_run B;
    run_ok(&o0, 0.0, &B);
    print_cycles("baseline cold", B.r, W, WR);
    assert_int_equal(B.r->start, FT_CFD_START_COLD);
    assert_true(B.r->periodic);
    char keep[FT_CFD_PATH_MAX + 16];
    snprintf(keep, sizeof keep, "%s/keep.h5", SCRATCH);
    remove_ckpt(keep);
    copy_file(o0.checkpoint_path, keep); /* the baseline's periodic field */

    /* the changed kinematics from rest (no checkpoint to start from) */
    ft_cfd_options oc = options("cold.h5", N, &pc);
    remove_ckpt(oc.checkpoint_path);
    cfd_model_run C;
    run_ok(&oc, 2.0, &C);
    print_cycles("phi_max + 2 deg cold", C.r, W, WR);
    assert_int_equal(C.r->start, FT_CFD_START_COLD);
    assert_true(C.r->periodic);

    /* ... and from the baseline's field: the same checkpoint path */
    ft_cfd_options ow = options("base.h5", N, &pw);
    cfd_model_run Wm;
    run_ok(&ow, 2.0, &Wm);
    print_message("warm notice: %s\n", pw.notice);
    print_cycles("phi_max + 2 deg warm", Wm.r, W, WR);
    assert_int_equal(Wm.r->start, FT_CFD_START_WARM);
    assert_true(Wm.r->warm);
    assert_non_null(strstr(pw.notice, "warm start"));
    assert_true(Wm.r->periodic);
    assert_int_equal(Wm.r->cycles_run, Wm.r->cycles);
    print_message("cycles to periodic: cold %d, warm %d\n", C.r->cycles, Wm.r->cycles);
    assert_true(Wm.r->cycles < C.r->cycles);
    assert_true(Wm.r->t[0] < 0.01 / fx.c.kinematics.frequency); /* time reset to 0 */

    /* Periodic loads. Each run stopped when its last two cycle means were
     * within TOL (W, W R) of each other. Were the means approaching one
     * periodic state geometrically at a ratio rho <= 1/2 per cycle, the
     * last mean of each run would be within TOL rho / (1 - rho) <= TOL of
     * it, and the two runs within 2 TOL. The box flow has a slower mode
     * as well (the recirculating downwash of hover in a periodic box) that
     * a per-cycle criterion cannot see: continuing the cold baseline from
     * 5 to 9 cycles moves its mean Fx by 9e-3 W and Fz by 2e-3 W while
     * every per-cycle change stays under TOL, and the warm run has seen 4
     * more periods of it than the cold one (docs/performance.md, "Warm
     * starts"). Hence 2 TOL for Fz, My, P and 3 TOL for every component. */
    const ft_cfd_run *a = C.r, *b = Wm.r;
    const double *ma = &a->cycle_mean[7 * (a->cycles - 1)], *mb = &b->cycle_mean[7 * (b->cycles - 1)];
    double worst = 0.0, dfz = fabs(ma[2] - mb[2]) / W, dmy = fabs(ma[4] - mb[4]) / WR;
    for (int k = 0; k < 6; k++)
        worst = fmax(worst, fabs(ma[k] - mb[k]) / (k < 3 ? W : WR));
    double dp = fabs(ma[6] - mb[6]) / fabs(ma[6]);
    print_message("periodic cycle, warm vs cold: Fz %.2e W, My %.2e W R, P %.2e of P "
                  "(tolerance %.2e); largest component %.2e (tolerance %.2e)\n",
                  dfz, dmy, dp, 2 * TOL, worst, 3 * TOL);
    assert_true(dfz < 2 * TOL && dmy < 2 * TOL && dp < 2 * TOL);
    assert_true(worst < 3 * TOL);
    /* the contract's loads: the right wing's vertical force over the cycle */
    double lmax = 0.0, ldiff = 0.0;
    for (int i = 0; i < C.L->n; i++) {
        lmax = fmax(lmax, fabs(C.L->wing[0][i].F_w[2]));
        ldiff = fmax(ldiff, fabs(C.L->wing[0][i].F_w[2] - Wm.L->wing[0][i].F_w[2]));
    }
    print_message("right wing normal force over the cycle: max %.3e N, warm - cold %.3e N (%.2e W)\n",
                  lmax, ldiff, ldiff / W);

    /* case (a): a warm run stopped half-way through its second cycle and
     * evaluated again resumes its own checkpoint */
    ft_cfd_options oi = options("interrupted.h5", N, &pi);
    remove_ckpt(oi.checkpoint_path);
    copy_file(keep, oi.checkpoint_path);
    oi.stop_after_steps = (int)(Wm.r->steps * 3 / 4);
    cfd_model_run I;
    ft_error err;
    ft_error_clear(&err);
    assert_int_equal(run(&oi, 2.0, &I, &err), FT_EINTERRUPT);
    print_message("interrupted: %s\n", err.message);
    cfd_model_run_free(&I);
    ft_cfd_options oa = options("interrupted.h5", N, &pa);
    cfd_model_run A;
    run_ok(&oa, 2.0, &A);
    print_message("notice: %s\n", pa.notice);
    assert_int_equal(A.r->start, FT_CFD_START_RESUMED);
    assert_true(A.r->warm); /* warm_min_cycles kept through the resume */
    assert_true(A.r->cycles_run < A.r->cycles);
    long d = cfd_runs_differ(Wm.r, A.r);
    print_message("resumed warm run: %ld values differ from the uninterrupted warm run\n", d);
    assert_int_equal(d, 0);
    for (int i = 0; i < Wm.L->n; i++)
        for (int w = 0; w < 2; w++)
            for (int c = 0; c < 3; c++)
                assert_true(Wm.L->wing[w][i].F_w[c] == A.L->wing[w][i].F_w[c]);
    /* evaluated once more, the finished run is not run again */
    cfd_probe pf = {0};
    ft_cfd_options of = options("interrupted.h5", N, &pf);
    cfd_model_run F;
    run_ok(&of, 2.0, &F);
    assert_int_equal(F.r->start, FT_CFD_START_RESUMED);
    assert_int_equal(F.r->cycles_run, 0);
    assert_int_equal(cfd_runs_differ(Wm.r, F.r), 0);
    cfd_model_run_free(&F);
    cfd_model_run_free(&A);
    cfd_model_run_free(&B);
    cfd_model_run_free(&C);
    cfd_model_run_free(&Wm);
}

/* A 16³ run next to a 32³ checkpoint starts from rest, bit for bit as a
 * run without any checkpoint; warm_start = 0 ignores even a fitting one. */
static void test_other_grid(void **state)
{
    (void)state;
    mkdir(SCRATCH, 0777);
    char keep[FT_CFD_PATH_MAX + 16];
    snprintf(keep, sizeof keep, "%s/keep.h5", SCRATCH);
    struct stat sb;
    if (stat(keep, &sb) != 0) { /* test_warm_start did not run: make one */
        cfd_probe p = {0};
        ft_cfd_options o = options("keep.h5", N, &p);
        o.min_cycles = o.max_cycles = o.warm_min_cycles = 1;
        cfd_model_run K;
        run_ok(&o, 0.0, &K);
        cfd_model_run_free(&K);
    }
    cfd_probe pg = {0}, pn = {0};
    ft_cfd_options og = options("grid.h5", 16, &pg);
    og.min_cycles = og.max_cycles = og.warm_min_cycles = 1;
    remove_ckpt(og.checkpoint_path);
    copy_file(keep, og.checkpoint_path);
    cfd_model_run G, R;
    run_ok(&og, 2.0, &G);
    print_message("notice: %s\n", pg.notice);
    assert_int_equal(G.r->start, FT_CFD_START_COLD);
    assert_false(G.r->warm);
    assert_non_null(strstr(pg.notice, "grid"));
    ft_cfd_options on = options(NULL, 16, &pn); /* no checkpoints at all */
    on.min_cycles = on.max_cycles = on.warm_min_cycles = 1;
    run_ok(&on, 2.0, &R);
    assert_int_equal(cfd_runs_differ(G.r, R.r), 0);
    cfd_model_run_free(&G);

    /* warm_start = 0: a fitting checkpoint (the 16^3 run's own, just
     * written, of other kinematics) is left alone */
    cfd_probe po = {0};
    ft_cfd_options oo = options("grid.h5", 16, &po);
    oo.min_cycles = oo.max_cycles = oo.warm_min_cycles = 1;
    oo.warm_start = 0;
    cfd_model_run O;
    run_ok(&oo, 0.0, &O);
    assert_int_equal(O.r->start, FT_CFD_START_COLD);
    assert_int_equal(po.notice[0], '\0');
    cfd_probe pp = {0};
    ft_cfd_options op = options("grid.h5", 16, &pp); /* warm_start = 1: the same */
    op.min_cycles = op.max_cycles = op.warm_min_cycles = 1;
    cfd_model_run P;
    run_ok(&op, -2.0, &P);
    assert_int_equal(P.r->start, FT_CFD_START_WARM);
    cfd_model_run_free(&O);
    cfd_model_run_free(&P);
    cfd_model_run_free(&R);
}

/* warm_min_cycles >= 1 is checked (only when warm starts are on). */
static void test_options(void **state)
{
    (void)state;
    ft_cfd_options o;
    ft_cfd_options_default(&o);
    assert_int_equal(o.warm_start, 1);
    assert_int_equal(o.warm_min_cycles, 2);
    o.warm_min_cycles = o.max_cycles + 1; /* fine: max_cycles still rules */
    ft_aero_model *m = NULL;
    ft_error err;
    assert_int_equal(ft_cfd_create(&o, &m, &err), FT_OK);
    ft_aero_destroy(&m);
    o.warm_min_cycles = 0;
    assert_int_equal(ft_cfd_create(&o, &m, &err), FT_ERANGE);
    assert_non_null(strstr(err.message, "warm_min_cycles"));
    o.warm_start = 0; /* not used, not checked */
    assert_int_equal(ft_cfd_create(&o, &m, &err), FT_OK);
    ft_aero_destroy(&m);
    assert_string_equal(ft_cfd_start_name(FT_CFD_START_WARM), "warm");
    assert_string_equal(ft_cfd_start_name(FT_CFD_START_RESUMED), "resumed");
    assert_string_equal(ft_cfd_start_name(FT_CFD_START_COLD), "cold");
}

/* fft_effort: FFTW_MEASURE plans give the FFTW_ESTIMATE run to round-off
 * (16³, one cycle: the plans differ, the arithmetic is the same transform),
 * and an unknown effort is refused by the solver. */
static void test_fft_plan(void **state)
{
    (void)state;
    cfd_probe pe = {0}, pm = {0};
    ft_cfd_options oe = options(NULL, 16, &pe), om = options(NULL, 16, &pm);
    oe.min_cycles = oe.max_cycles = om.min_cycles = om.max_cycles = 1;
    om.fft_effort = FT_NS_FFT_MEASURE;
    cfd_model_run E, M;
    run_ok(&oe, 0.0, &E);
    run_ok(&om, 0.0, &M);
    assert_int_equal(E.r->steps, M.r->steps);
    double worst = 0.0, scale = 0.0;
    for (int k = 0; k < 7; k++) {
        worst = fmax(worst, fabs(E.r->cycle_mean[k] - M.r->cycle_mean[k]));
        scale = fmax(scale, fabs(E.r->cycle_mean[k]));
    }
    print_message("measure vs estimate plans: cycle means differ by %.1e of %.1e\n", worst, scale);
    assert_true(worst <= 1e-10 * scale);
    cfd_model_run_free(&E);
    cfd_model_run_free(&M);
    ft_cfd_options ob = options(NULL, 16, &pe);
    ob.fft_effort = FT_NS_FFT_EFFORT_COUNT;
    cfd_model_run B;
    ft_error err;
    assert_int_equal(run(&ob, 0.0, &B, &err), FT_EINVAL);
    cfd_model_run_free(&B);
    assert_string_equal(ft_ns_fft_effort_name(FT_NS_FFT_MEASURE), "measure");
    assert_null(ft_ns_fft_effort_name(FT_NS_FFT_EFFORT_COUNT));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_options),
        cmocka_unit_test(test_warm_start),
        cmocka_unit_test(test_other_grid),
        cmocka_unit_test(test_fft_plan),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
