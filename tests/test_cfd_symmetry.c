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

static void pair_make(pair *p, const int n[3])
{
    ft_error err;
    memset(p, 0, sizeof *p);
    if (ft_fft_create(n, 1, FT_NS_FFT_ESTIMATE, NULL, &p->full, &err) != FT_OK ||
        ft_fft_create_mirror(n, 1, FT_NS_FFT_ESTIMATE, &p->half, &err) != FT_OK)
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
 * N f; two shapes, one with odd nx. */
static void test_transforms_match_full_box(void **state)
{
    (void)state;
    const int shapes[][3] = {{8, 12, 6}, {9, 16, 10}};
    for (size_t s = 0; s < 2; s++) {
        pair p;
        pair_make(&p, shapes[s]);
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
    pair_make(&p, n);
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_transforms_match_full_box),
        cmocka_unit_test(test_derivative_matches_full_box),
        cmocka_unit_test(test_mirror_refuses_odd_ny),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
