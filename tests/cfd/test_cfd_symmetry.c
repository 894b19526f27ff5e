/* Mirror symmetry about the x–z plane (the half box): the parity
 * transforms of the FFT layer (src/cfd/fft.h, fft_mirror.c) against the
 * full-box FFT of the mirrored field, and the half-box solver against the
 * full box on a symmetric flow.
 *
 * Tolerances: transforms as test_cfd_fft.c (round-off of an O(1) field,
 * a few 1e-16 for N <= 32³; 1e-13 leaves a margin and fails on any wrong
 * sign, index or scale, all O(1)). Solver comparisons: stated per test. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cfd/fft.h"
#include "cfd/grid.h"
#include "cfd/symmetry.h"
#include "cfd_fixtures.h"
#include "flaptrim/cfd_domain.h"
#include "flaptrim/ns_io.h"

static const double TOL = 1e-13;

/* Deterministic uniform numbers in [-1, 1) (64-bit LCG, Knuth's MMIX). */
static double uniform(uint64_t *state)
{
    *state = *state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*state >> 11) / 4503599627370496.0 - 1.0;
}

static size_t phys(const ft_fft_layout *L, int i, int j, int k)
{
    return ((size_t)k * L->n[1] + j) * L->px + i;
}

/* A full and a half handle for the full-box grid n, and one field each. */
typedef struct {
    ft_fft *full, *half;
    const ft_fft_layout *F, *H;
    double *f, *h;
} pair;

static void pair_make(pair *p, const int n[3], int threads)
{
    ft_error err;
    memset(p, 0, sizeof *p);
    if (ft_fft_create(n, 1, FT_NS_FFT_ESTIMATE, NULL, &p->full, &err) != FT_OK ||
        ft_fft_create_mirror(n, threads, FT_NS_FFT_ESTIMATE, &p->half, &err) != FT_OK)
        fail_msg("create: %s", err.message);
    p->F = ft_fft_get_layout(p->full);
    p->H = ft_fft_get_layout(p->half);
    p->f = ft_fft_alloc_field(p->full);
    p->h = ft_fft_alloc_field(p->half);
    assert_non_null(p->f);
    assert_non_null(p->h);
}

static void pair_free(pair *p)
{
    ft_fft_free_field(p->f);
    ft_fft_free_field(p->h);
    ft_fft_destroy(&p->full);
    ft_fft_destroy(&p->half);
}

/* Random values on the half box's planes (zero on y = 0 and Ly/2 when
 * odd), and the mirrored field f(−y) = ±f(y) on the full box. */
static void fill_mirrored(pair *p, ft_fft_parity parity, uint64_t seed)
{
    const int nx = p->F->n[0], ny = p->F->n[1], nz = p->F->n[2], nyh = p->H->n[1];
    const double sign = parity == FT_FFT_ODD ? -1.0 : 1.0;
    for (int k = 0; k < nz; k++)
        for (int j = 0; j < nyh; j++)
            for (int i = 0; i < nx; i++) {
                double v = uniform(&seed);
                if (parity == FT_FFT_ODD && (j == 0 || j == nyh - 1))
                    v = 0.0;
                p->h[phys(p->H, i, j, k)] = v;
                p->f[phys(p->F, i, j, k)] = v;
                if (j > 0 && j < nyh - 1)
                    p->f[phys(p->F, i, ny - j, k)] = sign * v;
            }
}

/* Fourier element (i, j, k) of the serial layouts ([z][y][kx] complex). */
static size_t fourier(const ft_fft_layout *L, int i, int j, int k)
{
    return 2 * (((size_t)k * L->n_mid + j) * L->nkx + i);
}

/* max |half − full| over the stored wavenumbers, relative to max |full|;
 * also checks the full box's f̂(−k_y) = ±f̂(k_y). */
static double spectra_differ(const pair *p, ft_fft_parity parity)
{
    const int ny = p->F->n[1], nyh = p->H->n[1];
    const double sign = parity == FT_FFT_ODD ? -1.0 : 1.0;
    double d = 0.0, scale = 0.0;
    for (int k = 0; k < p->F->n[2]; k++)
        for (int j = 0; j < nyh; j++)
            for (int i = 0; i < p->F->nkx; i++)
                for (int c = 0; c < 2; c++) {
                    double full = p->f[fourier(p->F, i, j, k) + c];
                    double mirror = p->f[fourier(p->F, i, (ny - j) % ny, k) + c];
                    scale = fmax(scale, fabs(full));
                    d = fmax(d, fabs(full - sign * mirror));
                    if (parity == FT_FFT_EVEN || (j > 0 && j < nyh - 1))
                        d = fmax(d, fabs(p->h[fourier(p->H, i, j, k) + c] - full));
                }
    return d / scale;
}

/* The half-box transform of an even (odd) field is the full-box FFT of its
 * mirrored field on the stored wavenumbers, and the round trip returns
 * N f; shapes with odd nx and with odd ny/2 (the recurrences end on
 * either parity), and 2 threads (the z-slabs shared). */
static void test_transforms_match_full_box(void **state)
{
    (void)state;
    const int shapes[][4] = {{8, 12, 6, 1}, {9, 16, 10, 1}, {6, 10, 4, 1}, {5, 6, 3, 1},
                             {16, 12, 10, 2}};
    for (size_t s = 0; s < sizeof shapes / sizeof *shapes; s++) {
        pair p;
        pair_make(&p, shapes[s], shapes[s][3]);
        assert_int_equal(p.H->n[1], shapes[s][1] / 2 + 1);
        assert_int_equal(p.H->mirror, 1);
        for (int par = 0; par < 2; par++) {
            ft_fft_parity parity = (ft_fft_parity)par;
            fill_mirrored(&p, parity, 77 + 10 * s + par);
            double *ref = malloc(p.H->field_doubles * sizeof *ref);
            assert_non_null(ref);
            memcpy(ref, p.h, p.H->field_doubles * sizeof *ref);
            ft_fft_forward(p.full, p.f);
            ft_fft_forward_parity(p.half, p.h, parity);
            double d = spectra_differ(&p, parity);
            print_message("%dx%dx%d %s: spectra differ by %.2e\n", shapes[s][0], shapes[s][1],
                          shapes[s][2], par ? "odd" : "even", d);
            assert_true(d < TOL);
            ft_fft_backward_parity(p.half, p.h, parity);
            double N = (double)shapes[s][0] * shapes[s][1] * shapes[s][2], e = 0.0;
            for (int k = 0; k < p.H->n[2]; k++)
                for (int j = 0; j < p.H->n[1]; j++)
                    for (int i = 0; i < p.H->n[0]; i++) {
                        size_t m = phys(p.H, i, j, k);
                        e = fmax(e, fabs(p.h[m] / N - ref[m]));
                    }
            print_message("  round trip: %.2e\n", e);
            assert_true(e < TOL);
            free(ref);
        }
        pair_free(&p);
    }
}

/* ∂f/∂y of an even field: i k_y f̂ on the half box (an odd field), back
 * with the odd transform, equals the full box's derivative of the
 * mirrored field on the planes y = 0 .. Ly/2 (the derivative wavenumbers
 * of grid.h: Nyquist zero). Also ∂²/∂y² (even back to even). */
static void test_derivative_matches_full_box(void **state)
{
    (void)state;
    const int n[3] = {8, 16, 6};
    const double len[3] = {1.0, 2.5, 1.5};
    pair p;
    pair_make(&p, n, 1);
    ft_ns_grid g;
    ft_error err;
    assert_int_equal(ft_ns_grid_init(&g, n, len, 0.0, &err), FT_OK);
    for (int order = 1; order <= 2; order++) {
        fill_mirrored(&p, FT_FFT_EVEN, 5 + order);
        ft_fft_forward(p.full, p.f);
        ft_fft_forward_parity(p.half, p.h, FT_FFT_EVEN);
        const ft_fft_layout *Ls[2] = {p.F, p.H};
        double *fs[2] = {p.f, p.h};
        for (int b = 0; b < 2; b++)
            for (int k = 0; k < n[2]; k++)
                for (int j = 0; j < Ls[b]->n_mid; j++)
                    for (int i = 0; i < Ls[b]->nkx; i++) {
                        size_t m = fourier(Ls[b], i, j, k);
                        double ky = g.kd[1][j], re = fs[b][m], im = fs[b][m + 1];
                        if (order == 1) { /* i ky (re + i im) */
                            fs[b][m] = -ky * im;
                            fs[b][m + 1] = ky * re;
                        } else {
                            fs[b][m] = -ky * ky * re;
                            fs[b][m + 1] = -ky * ky * im;
                        }
                    }
        ft_fft_backward(p.full, p.f);
        ft_fft_backward_parity(p.half, p.h, order == 1 ? FT_FFT_ODD : FT_FFT_EVEN);
        double d = 0.0, scale = 0.0;
        for (int k = 0; k < n[2]; k++)
            for (int j = 0; j < p.H->n[1]; j++)
                for (int i = 0; i < n[0]; i++) {
                    double full = p.f[phys(p.F, i, j, k)];
                    scale = fmax(scale, fabs(full));
                    d = fmax(d, fabs(p.h[phys(p.H, i, j, k)] - full));
                }
        print_message("d^%d/dy^%d: half and full differ by %.2e of %.2e\n", order, order, d,
                      scale);
        assert_true(d < TOL * scale);
    }
    ft_ns_grid_free(&g);
    pair_free(&p);
}

/* A half box needs an even ny >= 4. */
static void test_mirror_refuses_odd_ny(void **state)
{
    (void)state;
    ft_fft *f = NULL;
    ft_error err;
    const int bad[2][3] = {{8, 9, 8}, {8, 2, 8}};
    for (int b = 0; b < 2; b++) {
        assert_int_equal(ft_fft_create_mirror(bad[b], 1, FT_NS_FFT_ESTIMATE, &f, &err),
                         FT_EINVAL);
        assert_null(f);
        assert_non_null(strstr(err.message, "even ny"));
    }
}

/* ---- the half-box solver against the full box ------------------------ */

/* The symmetric forward flight of cfd_fixtures.h (cfd_symmetric_options):
 * full box with both wings, half box with the right wing only. */
enum { RIGHT = 0, LEFT = 1, BODY = 2 };
typedef struct {
    ft_ns_solver *s;
    int id[3]; /* part index; −1 not registered */
} sym_run;

static void sym_make(sym_run *r, const fixture *fx, int n, int half, ft_ns_scheme scheme)
{
    ft_ns_options o;
    cfd_symmetric_options(&o, n, half, scheme);
    ft_error err;
    if (ft_ns_create(&o, &r->s, &err) != FT_OK)
        fail_msg("create: %s", err.message);
    cfd_symmetric_parts(r->s, fx, n, half, r->id);
}

/* |a − b| over the six load components, and max(|a|) for the scale. */
static void loads_differ(const ft_ns_loads *a, const double bF[3], const double bM[3],
                         double *dF, double *dM, double *sF, double *sM)
{
    for (int c = 0; c < 3; c++) {
        *dF = fmax(*dF, fabs(a->force[c] - bF[c]));
        *dM = fmax(*dM, fabs(a->moment[c] - bM[c]));
        *sF = fmax(*sF, fabs(a->force[c]));
        *sM = fmax(*sM, fabs(a->moment[c]));
    }
}

/* max |a − b| / max |a| over the half box's planes of a field of the
 * ft_ns_get_velocity layout: full-box plane ny/2 + j is half-box plane j
 * (the full box's mirror plane is its centre). */
static double field_differ(const ft_ns_grid_info *gf, const ft_ns_grid_info *gh, const double *a,
                           const double *b)
{
    double d = 0.0, scale = 0.0;
    const int nx = gf->n[0], ny = gf->n[1];
    for (int k = 0; k < gf->nz_local; k++)
        for (int j = 0; j < gh->ny_stored; j++)
            for (int i = 0; i < nx; i++) {
                double va = a[((size_t)k * ny + (ny / 2 + j) % ny) * nx + i];
                double vb = b[((size_t)k * gh->ny_stored + j) * nx + i];
                scale = fmax(scale, fabs(va));
                d = fmax(d, fabs(va - vb));
            }
    return scale > 0.0 ? d / scale : d;
}

/* The physical fields the model reads on a half box (velocity, vorticity,
 * the pressure and viscous force densities of the span split) and the
 * divergence are the full box's on y = 0 .. Ly/2: every backward
 * transform's parity. Round-off (bound 1e-11, as the loads). */
static void fields_agree(ft_ns_solver *full, ft_ns_solver *half)
{
    ft_ns_grid_info gf, gh;
    ft_ns_get_grid(full, &gf);
    ft_ns_get_grid(half, &gh);
    assert_int_equal(gh.mirror_y, 1);
    assert_int_equal(gh.ny_stored, gh.n[1] / 2 + 1);
    const size_t nf = (size_t)gf.n[0] * gf.n[1] * gf.nz_local;
    double *a[12], *b[12];
    for (int c = 0; c < 12; c++) {
        a[c] = calloc(nf, sizeof(double));
        b[c] = calloc(nf, sizeof(double));
        assert_true(a[c] && b[c]);
    }
    ft_error err;
    assert_int_equal(ft_ns_get_velocity(full, a, a + 3, &err), FT_OK);
    assert_int_equal(ft_ns_get_velocity(half, b, b + 3, &err), FT_OK);
    assert_int_equal(ft_ns_split_density(full, a + 6, a + 9, &err), FT_OK);
    assert_int_equal(ft_ns_split_density(half, b + 6, b + 9, &err), FT_OK);
    static const char *name[4] = {"u", "omega", "f_p", "f_v"};
    for (int c = 0; c < 12; c++) {
        double d = field_differ(&gf, &gh, a[c], b[c]);
        print_message("  %s_%c differs by %.2e\n", name[c / 3], "xyz"[c % 3], d);
        assert_true(d < 1e-11);
    }
    double div_f, div_h;
    assert_int_equal(ft_ns_max_divergence(full, &div_f, &err), FT_OK);
    assert_int_equal(ft_ns_max_divergence(half, &div_h, &err), FT_OK);
    print_message("  max |div u| full %.2e, half %.2e\n", div_f, div_h);
    assert_true(div_h < 1e-10);
    for (int c = 0; c < 12; c++) {
        free(a[c]);
        free(b[c]);
    }
}

/* 40 steps on 24³ of each scheme: every step's loads of the right wing
 * and the body agree with the full box's, the left wing's full-box loads
 * are the mirror image of the half box's right wing (F_y, M_x, M_z
 * reversed), and so do the energy and the time step. The two solve the
 * same discrete equations on the symmetric fields, so they differ by
 * round-off only, grown through 40 nonlinear steps: measured <= 6e-15 of
 * the peak load (all schemes); bound 1e-11, which any wrong weight,
 * parity or sign (>= 1e-4 here) fails. */
static void test_half_box_matches_full_box(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    for (int sc = 0; sc < FT_NS_SCHEME_COUNT; sc++) {
        ft_ns_scheme scheme = (ft_ns_scheme)sc;
        sym_run full, half;
        sym_make(&full, &fx, 24, 0, scheme);
        sym_make(&half, &fx, 24, 1, scheme);
        double d[3][2] = {{0}}, sc_[3][2] = {{0}}, de = 0.0, ddt = 0.0;
        ft_error err;
        for (int step = 0; step < 40; step++) {
            if (ft_ns_step(full.s, 0.0, &err) != FT_OK || ft_ns_step(half.s, 0.0, &err) != FT_OK)
                fail_msg("step %d: %s", step, err.message);
            ft_ns_loads lf[3], lh[2];
            for (int p = 0; p < 3; p++)
                assert_int_equal(ft_ns_part_loads(full.s, full.id[p], &lf[p], &err), FT_OK);
            assert_int_equal(ft_ns_part_loads(half.s, half.id[RIGHT], &lh[0], &err), FT_OK);
            assert_int_equal(ft_ns_part_loads(half.s, half.id[BODY], &lh[1], &err), FT_OK);
            const ft_ns_loads *h[3] = {&lh[0], &lh[0], &lh[1]};
            for (int p = 0; p < 3; p++) {
                double F[3], M[3];
                for (int c = 0; c < 3; c++) {
                    /* the left wing: the right one's mirror image */
                    double sf = (p == LEFT && c == 1) ? -1.0 : 1.0, sm = (p == LEFT) ? -sf : 1.0;
                    F[c] = sf * h[p]->force[c];
                    M[c] = sm * h[p]->moment[c];
                }
                loads_differ(&lf[p], F, M, &d[p][0], &d[p][1], &sc_[p][0], &sc_[p][1]);
            }
            de = fmax(de, fabs(ft_ns_energy(full.s) - ft_ns_energy(half.s)) / ft_ns_energy(full.s));
            ft_ns_stats a, b;
            ft_ns_get_stats(full.s, &a);
            ft_ns_get_stats(half.s, &b);
            ddt = fmax(ddt, fabs(a.dt - b.dt) / a.dt);
        }
        static const char *name[3] = {"right wing", "left wing", "body"};
        for (int p = 0; p < 3; p++) {
            print_message("%s %s: F differs by %.2e of %.3g, M by %.2e of %.3g\n",
                          ft_ns_scheme_name(scheme), name[p], d[p][0], sc_[p][0], d[p][1],
                          sc_[p][1]);
            assert_true(sc_[p][0] > 0.0 && sc_[p][1] > 0.0);
            assert_true(d[p][0] < 1e-11 * sc_[p][0]);
            assert_true(d[p][1] < 1e-11 * sc_[p][1]);
        }
        print_message("  energy differs by %.2e, dt by %.2e (relative)\n", de, ddt);
        assert_true(de < 1e-11);
        assert_true(ddt < 1e-11);
        fields_agree(full.s, half.s);
        ft_ns_destroy(&full.s);
        ft_ns_destroy(&half.s);
    }
}

/* A checkpoint records the symmetry: a half-box state resumes on a half
 * box (the next step's loads then equal those of the run that went on
 * without stopping, bit for bit) and is refused on the full box, and a
 * full-box state on the half box, with a message naming both. */
static void test_checkpoint_records_symmetry(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    char path_half[512], path_full[512];
    snprintf(path_half, sizeof path_half, "%s/sym_half.ckpt", FT_BINARY_DIR);
    snprintf(path_full, sizeof path_full, "%s/sym_full.ckpt", FT_BINARY_DIR);
    sym_run full, half, again;
    sym_make(&full, &fx, 16, 0, FT_NS_SCHEME_AB2);
    sym_make(&half, &fx, 16, 1, FT_NS_SCHEME_AB2);
    ft_error err;
    for (int step = 0; step < 3; step++)
        if (ft_ns_step(full.s, 0.0, &err) != FT_OK || ft_ns_step(half.s, 0.0, &err) != FT_OK)
            fail_msg("step: %s", err.message);
    assert_int_equal(ft_ns_save_state(half.s, path_half, 7, &err), FT_OK);
    assert_int_equal(ft_ns_save_state(full.s, path_full, 7, &err), FT_OK);
    /* the half state on a half box: the run goes on as if never stopped */
    sym_make(&again, &fx, 16, 1, FT_NS_SCHEME_AB2);
    if (ft_ns_load_state(again.s, path_half, 7, &err) != FT_OK)
        fail_msg("load: %s", err.message);
    assert_int_equal(ft_ns_step(half.s, 0.0, &err), FT_OK);
    assert_int_equal(ft_ns_step(again.s, 0.0, &err), FT_OK);
    ft_ns_loads a, b;
    assert_int_equal(ft_ns_part_loads(half.s, half.id[RIGHT], &a, &err), FT_OK);
    assert_int_equal(ft_ns_part_loads(again.s, again.id[RIGHT], &b, &err), FT_OK);
    assert_memory_equal(a.force, b.force, sizeof a.force);
    ft_ns_destroy(&again.s);
    /* across: refused, naming the box kinds */
    const char *paths[2] = {path_half, path_full};
    for (int k = 0; k < 2; k++) {
        sym_make(&again, &fx, 16, k, FT_NS_SCHEME_AB2); /* the other kind */
        assert_int_equal(ft_ns_load_state(again.s, paths[k], 7, &err), FT_EINVAL);
        print_message("refused: %s\n", err.message);
        assert_non_null(strstr(err.message, "half box"));
        assert_non_null(strstr(err.message, "full box"));
        ft_ns_destroy(&again.s);
    }
    ft_ns_destroy(&full.s);
    ft_ns_destroy(&half.s);
    remove(path_half);
    remove(path_full);
}

/* A part that reaches the mirror plane during a run changes what its loads
 * mean (its own, or it and its image): the step that finds it there fails
 * (FT_ERANGE) naming the part, and a body on the plane from the start is
 * fine. An ellipsoid of radius 0.2 at y = 0.5 moving at −2 toward the
 * plane reaches it (with its edge h) after ~0.1. */
static void test_part_reaching_the_plane_is_refused(void **state)
{
    (void)state;
    ft_ns_options o;
    ft_ns_options_default(&o);
    for (int k = 0; k < 3; k++) {
        o.n[k] = 16;
        o.length[k] = 2.0;
    }
    o.mirror_y = 1;
    o.dt_fixed = 5e-3;
    o.c_eta = 1e-2;
    ft_ns_solver *s = NULL;
    ft_error err;
    assert_int_equal(ft_ns_create(&o, &s, &err), FT_OK);
    ft_ns_ellipsoid e;
    memset(&e, 0, sizeof e);
    e.center[0] = e.center[2] = 1.0;
    e.center[1] = 0.5;
    e.semi_axes[0] = e.semi_axes[1] = e.semi_axes[2] = 0.2;
    e.velocity[1] = -2.0;
    e.smoothing = 0.125;
    assert_int_equal(ft_ns_add_ellipsoid(s, &e, NULL, &err), FT_OK);
    ft_status st = FT_OK;
    int steps = 0;
    while (st == FT_OK && steps < 100) {
        st = ft_ns_step(s, 0.0, &err);
        steps++;
    }
    print_message("after %d steps: %s\n", steps, err.message);
    assert_int_equal(st, FT_ERANGE);
    assert_non_null(strstr(err.message, "mirror plane"));
    assert_true(steps > 5 && steps < 40); /* 0.5 − 0.2 − h = 0.175 at speed 2: t ≈ 0.09 */
    ft_ns_destroy(&s);
}

/* The half box's option checks: odd ny, a turn (Ω_z), a side stream. */
static void test_half_box_refuses_asymmetric_options(void **state)
{
    (void)state;
    ft_ns_options o;
    ft_error err;
    for (int c = 0; c < 4; c++) {
        ft_ns_options_default(&o);
        o.mirror_y = 1;
        o.impose_mean_flow = 1;
        if (c == 0)
            o.n[1] = 30;
        assert_int_equal(ft_ns_options_check(&o, &err), FT_OK);
        if (c == 1)
            o.n[1] = 31;
        if (c == 2)
            o.frame_rotation[2] = 0.1;
        if (c == 3)
            o.mean_flow[1] = 0.1;
        if (c > 0) {
            assert_int_equal(ft_ns_options_check(&o, &err), FT_EINVAL);
            print_message("refused: %s\n", err.message);
        }
    }
}

/* ---- the CFD model ----------------------------------------------------- */

/* The model's choice (cfd/symmetry.h) on the baseline hover and on what
 * breaks the symmetry, each alone. */
static void test_auto_falls_back_when_asymmetric(void **state)
{
    (void)state;
    enum { HOVER, NONE, TURN, SIDESLIP, KINEMATICS, BODY_OFF, FIELDS, NEAR_PLANE, CASES };
    static const char *const expect[CASES] = {"half box", "symmetry = none", "a turn",
                                              "sideslip", "kinematics differ", "body is off",
                                              "field output", "within a tenth"};
    for (int c = 0; c < CASES; c++) {
        fixture fx;
        assert_int_equal(fixture_baseline(&fx), 0);
        ft_cfd_options o = cfd_options(16, 1, 1), res;
        ft_cfd_clearance cl;
        ft_error err;
        ft_flight_state fs;
        if (c == TURN)
            fx.c.flight.turn_rate = 0.5;
        if (c == SIDESLIP)
            fx.c.flight.speed = 1.0; /* forward flight, then the air from the side */
        if (c == KINEMATICS)
            fx.c.kinematics.wing[FT_WING_LEFT].phi_max *= 0.9;
        if (c == BODY_OFF)
            fx.vehicle.spec.body.center[1] = 1e-4;
        if (c == NONE)
            o.symmetry = FT_CFD_SYMMETRY_NONE;
        if (c == FIELDS) {
            o.n_field_phases = 1;
            snprintf(o.fields_dir, sizeof o.fields_dir, "fields");
        }
        if (c == NEAR_PLANE) /* the hinge on the plane: the root's edge crosses it */
            fx.vehicle.hinge[0][1] = fx.vehicle.hinge[1][1] = 0.0;
        assert_int_equal(ft_flight_state_eval(&fx.c.flight, 9.81, &fs, &err), FT_OK);
        if (c == SIDESLIP) { /* a heading off the path: the air from the side */
            fs.velocity[1] = 0.1;
        }
        assert_int_equal(ft_cfd_domain_resolve(&o, &fx.vehicle, &fx.c.kinematics, 1, &res, &cl,
                                               &err),
                         FT_OK);
        ft_cfd_wing w;
        memset(&w, 0, sizeof w);
        w.planform = fx.vehicle.wing;
        w.motion = fx.c.kinematics.wing[FT_WING_RIGHT];
        w.frequency = fx.c.kinematics.frequency;
        memcpy(w.hinge_right, fx.vehicle.hinge[0], sizeof w.hinge_right);
        ft_cfd_wing_default_mask(res.box[0] / res.n[0], &w.thickness, &w.smoothing);
        ft_aero_input in = {&fx.vehicle, &fx.c.flight, &fs, &fx.c.kinematics};
        char why[384];
        int half = ft_cfd_symmetry_half_box(&res, &in, &w, why, sizeof why);
        print_message("case %d: %s\n", c, why);
        assert_int_equal(half, c == HOVER);
        assert_non_null(strstr(why, expect[c]));
    }
}

/* max |a − b| / max |a| over n values. */
static double series_differ(const double *a, const double *b, size_t n)
{
    double d = 0.0, scale = 0.0;
    for (size_t i = 0; i < n; i++) {
        scale = fmax(scale, fabs(a[i]));
        d = fmax(d, fabs(a[i] - b[i]));
    }
    return scale > 0.0 ? d / scale : d;
}

/* One cycle of the baseline hover through the model at 16³, auto (the
 * half box) against none: every step's loads of all three parts, the
 * powers, the cycle means, the span loads and their pressure/viscous split
 * agree to round-off (bound 1e-10 of each series' peak: ~560 steps of the
 * same discrete equations, measured ~1e-13). */
static void test_model_half_box_matches_full_box(void **state)
{
    (void)state;
    fixture fx;
    cfd_model_run half, full;
    ft_cfd_options o = cfd_options(16, 1, 1);
    cfd_model_run_baseline(&o, 16, &fx, &half);
    o.symmetry = FT_CFD_SYMMETRY_NONE;
    cfd_model_run_baseline(&o, 16, &fx, &full);
    const ft_cfd_run *a = full.r, *b = half.r;
    assert_int_equal(a->half_box, 0);
    assert_int_equal(b->half_box, 1);
    assert_int_equal(a->steps, b->steps);
    const size_t ns = (size_t)a->steps, nsp = (size_t)a->span_phases * 2 * (size_t)a->span_bins;
    double d = series_differ(a->t, b->t, ns);
    for (int p = 0; p < 3; p++) {
        d = fmax(d, series_differ(a->F[p], b->F[p], 3 * ns));
        d = fmax(d, series_differ(a->M[p], b->M[p], 3 * ns));
    }
    for (int w = 0; w < 2; w++)
        d = fmax(d, series_differ(a->P[w], b->P[w], ns));
    print_message("per-step loads and powers differ by %.2e\n", d);
    assert_true(d < 1e-10);
    double dm = 0.0;
    for (int k = 0; k < 7; k++) /* component by component: Fy, Mx, Mz are ~0 */
        if (k != 1 && k != 3 && k != 5)
            dm = fmax(dm, fabs(a->cycle_mean[k] - b->cycle_mean[k]) / fabs(a->cycle_mean[k]));
    double ds = fmax(series_differ(a->span_F, b->span_F, 3 * nsp),
                     series_differ(a->span_P, b->span_P, nsp));
    double dx = fmax(series_differ(a->split_F, b->split_F, 6 * nsp),
                     series_differ(a->split_P, b->split_P, 2 * nsp));
    print_message("cycle means differ by %.2e, span loads by %.2e, their split by %.2e\n", dm,
                  ds, dx);
    assert_true(dm < 1e-10 && ds < 1e-10 && dx < 1e-10);
    cfd_model_run_free(&half);
    cfd_model_run_free(&full);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_transforms_match_full_box),
        cmocka_unit_test(test_derivative_matches_full_box),
        cmocka_unit_test(test_mirror_refuses_odd_ny),
        cmocka_unit_test(test_half_box_matches_full_box),
        cmocka_unit_test(test_half_box_refuses_asymmetric_options),
        cmocka_unit_test(test_checkpoint_records_symmetry),
        cmocka_unit_test(test_part_reaching_the_plane_is_refused),
        cmocka_unit_test(test_auto_falls_back_when_asymmetric),
        cmocka_unit_test(test_model_half_box_matches_full_box),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
