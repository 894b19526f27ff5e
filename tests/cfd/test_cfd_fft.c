/* Private units on purpose (cfd/fft.h, cfd/grid.h); otherwise the public API.
 * FFT layer of the Navier–Stokes solver (src/cfd/fft.h) and the wavenumber
 * tables (src/cfd/grid.h): round trip, where each mode lands in the
 * Fourier layout, spectral derivatives, Parseval, threads.
 *
 * Tolerances: FFTW's round-off grows like ε √(log N) per transform
 * (ε = 2.2e-16); for the grids here (N <= 32³) a round trip or an exact
 * derivative of an O(1) field is good to a few 1e-16, so 1e-14 leaves a
 * margin of ~20 and still fails on any real error (a wrong sign, index or
 * normalisation is O(1)). */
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

/* Deterministic uniform numbers in [-1, 1) (64-bit LCG, Knuth's MMIX). */
static double uniform(uint64_t *state)
{
    *state = *state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*state >> 11) / 4503599627370496.0 - 1.0;
}

static ft_fft *make_fft(int nx, int ny, int nz, int threads)
{
    int n[3] = {nx, ny, nz};
    ft_fft *f = NULL;
    ft_error err;
    ft_status st = ft_fft_create(n, threads, FT_NS_FFT_ESTIMATE, NULL, &f, &err);
    if (st != FT_OK)
        fail_msg("ft_fft_create: %s", err.message);
    return f;
}

/* Index of physical point (i, j, k_local) in a field. */
static size_t phys(const ft_fft_layout *L, int i, int j, int k)
{
    return ((size_t)k * L->n[1] + j) * L->px + i;
}

static void fill_random(const ft_fft_layout *L, double *u, uint64_t seed)
{
    for (int k = 0; k < L->nz_local; k++)
        for (int j = 0; j < L->n[1]; j++)
            for (int i = 0; i < L->n[0]; i++)
                u[phys(L, i, j, k)] = uniform(&seed);
}

/* backward(forward(u)) / N == u, for several shapes (odd, even, flat) and
 * thread counts. */
static void test_round_trip(void **state)
{
    (void)state;
    const int shapes[][4] = {{32, 32, 32, 1}, {16, 12, 10, 1}, {9, 8, 6, 1},
                             {24, 16, 1, 1},  {32, 32, 32, 2}, {20, 18, 14, 2}};
    for (size_t s = 0; s < sizeof shapes / sizeof *shapes; s++) {
        ft_fft *f = make_fft(shapes[s][0], shapes[s][1], shapes[s][2], shapes[s][3]);
        const ft_fft_layout *L = ft_fft_get_layout(f);
        double *u = ft_fft_alloc_field(f), *ref = ft_fft_alloc_field(f);
        assert_non_null(u);
        assert_non_null(ref);
        fill_random(L, u, 12345 + s);
        memcpy(ref, u, L->field_doubles * sizeof(double));
        ft_fft_forward(f, u);
        ft_fft_backward(f, u);
        double N = (double)L->n[0] * L->n[1] * L->n[2], err = 0.0;
        for (int k = 0; k < L->nz_local; k++)
            for (int j = 0; j < L->n[1]; j++)
                for (int i = 0; i < L->n[0]; i++) {
                    size_t m = phys(L, i, j, k);
                    err = fmax(err, fabs(u[m] / N - ref[m]));
                }
        print_message("round trip %dx%dx%d, %d thread(s): max error %.2e\n", L->n[0], L->n[1],
                      L->n[2], shapes[s][3], err);
        if (err > 1e-14)
            fail_msg("round trip %dx%dx%d (%d threads): max error %.3e", L->n[0], L->n[1], L->n[2],
                     shapes[s][3], err);
        long count;
        double seconds;
        ft_fft_counters(f, &count, &seconds);
        assert_int_equal(count, 2);
        assert_true(seconds >= 0.0);
        ft_fft_free_field(u);
        ft_fft_free_field(ref);
        ft_fft_destroy(&f);
        assert_null(f);
    }
}

/* cos(a x + b y + c z) on a 2π box has the two coefficients N/2 at
 * (a, b, c) and (−a, −b, −c); only the first is in the kx >= 0 half
 * (for a > 0). Checks that the layout's axis mapping puts it where the
 * solver's loops will look, and that nothing else is non-zero. */
static void test_mode_placement(void **state)
{
    (void)state;
    ft_fft *f = make_fft(12, 10, 8, 1);
    const ft_fft_layout *L = ft_fft_get_layout(f);
    const int want[3] = {3, -2, 1};
    double *u = ft_fft_alloc_field(f);
    for (int k = 0; k < L->nz_local; k++)
        for (int j = 0; j < L->n[1]; j++)
            for (int i = 0; i < L->n[0]; i++) {
                double x = 2 * M_PI * i / L->n[0], y = 2 * M_PI * j / L->n[1],
                       z = 2 * M_PI * (L->z0 + k) / L->n[2];
                u[phys(L, i, j, k)] = cos(want[0] * x + want[1] * y + want[2] * z);
            }
    ft_fft_forward(f, u);
    double N = (double)L->n[0] * L->n[1] * L->n[2];
    int found = 0;
    for (int p = 0; p < L->n_slow_local; p++)
        for (int q = 0; q < L->n_mid; q++) {
            int jy, kz;
            ft_ns_fourier_row(L, p, q, &jy, &kz);
            int my = jy <= L->n[1] / 2 ? jy : jy - L->n[1];
            int mz = kz <= L->n[2] / 2 ? kz : kz - L->n[2];
            for (int i = 0; i < L->nkx; i++) {
                size_t m = 2 * (((size_t)p * L->n_mid + q) * L->nkx + i);
                int here = i == want[0] && my == want[1] && mz == want[2];
                double expect_re = here ? N / 2 : 0.0;
                if (fabs(u[m] - expect_re) > 1e-12 * N || fabs(u[m + 1]) > 1e-12 * N)
                    fail_msg("mode (%d,%d,%d) = %g%+gi, expected %g", i, my, mz, u[m], u[m + 1],
                             expect_re);
                found += here;
            }
        }
    assert_int_equal(found, 1);
    ft_fft_free_field(u);
    ft_fft_destroy(&f);
}

/* A trigonometric polynomial below the Nyquist index:
 *   f = sin(x + 2y − 3z) + cos(2x) sin(4 z) + 0.5 cos(5 y),  on a box
 * (Lx, Ly, Lz) = (2π, π, 4π) after scaling (x → 2πx/Lx etc.).
 * The derivatives i k_a f̂ (grid.h kd tables) transformed back must equal
 * the analytic ones to round-off along every axis. */
static double field(const double x[3], const double L[3], double grad[3])
{
    double s[3] = {2 * M_PI / L[0], 2 * M_PI / L[1], 2 * M_PI / L[2]};
    double X = s[0] * x[0], Y = s[1] * x[1], Z = s[2] * x[2];
    double a = X + 2 * Y - 3 * Z;
    grad[0] = s[0] * (cos(a) - 2 * sin(2 * X) * sin(4 * Z));
    grad[1] = s[1] * (2 * cos(a) - 2.5 * sin(5 * Y));
    grad[2] = s[2] * (-3 * cos(a) + 4 * cos(2 * X) * cos(4 * Z));
    return sin(a) + cos(2 * X) * sin(4 * Z) + 0.5 * cos(5 * Y);
}

static void test_spectral_derivative(void **state)
{
    (void)state;
    const int n[3] = {16, 12, 10};
    const double len[3] = {2 * M_PI, M_PI, 4 * M_PI};
    ft_fft *f = make_fft(n[0], n[1], n[2], 1);
    const ft_fft_layout *L = ft_fft_get_layout(f);
    ft_ns_grid g;
    ft_error err;
    assert_int_equal(ft_ns_grid_init(&g, n, len, 0.0, &err), FT_OK);
    double *u = ft_fft_alloc_field(f), *d = ft_fft_alloc_field(f);
    for (int k = 0; k < L->nz_local; k++)
        for (int j = 0; j < n[1]; j++)
            for (int i = 0; i < n[0]; i++) {
                double x[3] = {i * g.dx[0], j * g.dx[1], (L->z0 + k) * g.dx[2]}, gr[3];
                u[phys(L, i, j, k)] = field(x, len, gr);
            }
    ft_fft_forward(f, u);
    double N = (double)n[0] * n[1] * n[2];
    for (int a = 0; a < 3; a++) {
        for (int p = 0; p < L->n_slow_local; p++)
            for (int q = 0; q < L->n_mid; q++) {
                int jy, kz;
                ft_ns_fourier_row(L, p, q, &jy, &kz);
                for (int i = 0; i < L->nkx; i++) {
                    size_t m = 2 * (((size_t)p * L->n_mid + q) * L->nkx + i);
                    int idx[3] = {i, jy, kz};
                    double k = g.kd[a][idx[a]] / N;
                    d[m] = -k * u[m + 1]; /* i k (re + i im) */
                    d[m + 1] = k * u[m];
                }
            }
        ft_fft_backward(f, d);
        double e = 0.0, scale = 0.0;
        for (int k = 0; k < L->nz_local; k++)
            for (int j = 0; j < n[1]; j++)
                for (int i = 0; i < n[0]; i++) {
                    double x[3] = {i * g.dx[0], j * g.dx[1], (L->z0 + k) * g.dx[2]}, gr[3];
                    field(x, len, gr);
                    e = fmax(e, fabs(d[phys(L, i, j, k)] - gr[a]));
                    scale = fmax(scale, fabs(gr[a]));
                }
        print_message("d/dx_%d: max error %.2e (max |df| = %.2f)\n", a, e, scale);
        if (e > 1e-14 * scale)
            fail_msg("d/dx_%d: max error %.3e (max |df| = %.3f)", a, e, scale);
    }
    /* Nyquist indices have no derivative; dealiasing keeps |m| < n/3. */
    assert_true(g.kd[0][8] == 0.0 && g.k[0][8] != 0.0);
    assert_true(g.kd[1][6] == 0.0 && g.kd[2][5] == 0.0);
    assert_true(g.keep[0][5] == 1.0 && g.keep[0][6] == 0.0);  /* 3*5 < 16 <= 3*6 */
    assert_true(g.keep[1][3] == 1.0 && g.keep[1][4] == 0.0);  /* 3*3 < 12 */
    assert_true(g.keep[1][9] == 1.0 && g.keep[1][8] == 0.0);  /* m' = −3, −4 */
    ft_ns_grid_free(&g);
    ft_fft_free_field(u);
    ft_fft_free_field(d);
    ft_fft_destroy(&f);
}

/* Σ_x |u|² = (1/N) Σ_k |û|² over the full spectrum, the half spectrum
 * weighted by the Hermitian weight (2 for 0 < kx < nx/2). */
static void test_parseval(void **state)
{
    (void)state;
    const int shapes[][3] = {{16, 12, 10}, {15, 8, 6}};
    for (size_t s = 0; s < 2; s++) {
        ft_fft *f = make_fft(shapes[s][0], shapes[s][1], shapes[s][2], 1);
        const ft_fft_layout *L = ft_fft_get_layout(f);
        double *u = ft_fft_alloc_field(f);
        fill_random(L, u, 99 + s);
        double phys_sum = 0.0;
        for (int k = 0; k < L->nz_local; k++)
            for (int j = 0; j < L->n[1]; j++)
                for (int i = 0; i < L->n[0]; i++)
                    phys_sum += u[phys(L, i, j, k)] * u[phys(L, i, j, k)];
        ft_fft_forward(f, u);
        double spec_sum = 0.0;
        for (size_t r = 0; r < (size_t)L->n_slow_local * L->n_mid; r++)
            for (int i = 0; i < L->nkx; i++) {
                size_t m = 2 * (r * L->nkx + i);
                spec_sum +=
                    ft_ns_hermitian_weight(i, L->n[0]) * (u[m] * u[m] + u[m + 1] * u[m + 1]);
            }
        spec_sum /= (double)L->n[0] * L->n[1] * L->n[2];
        double rel = fabs(spec_sum - phys_sum) / phys_sum;
        print_message("Parseval %dx%dx%d: relative error %.2e\n", L->n[0], L->n[1], L->n[2], rel);
        if (rel > 1e-14)
            fail_msg("Parseval %dx%dx%d: relative error %.3e", L->n[0], L->n[1], L->n[2], rel);
        ft_fft_free_field(u);
        ft_fft_destroy(&f);
    }
}

static void test_bad_sizes(void **state)
{
    (void)state;
    ft_fft *f = NULL;
    ft_error err;
    int bad[3] = {16, 0, 16};
    assert_int_equal(ft_fft_create(bad, 1, FT_NS_FFT_ESTIMATE, NULL, &f, &err), FT_EINVAL);
    assert_null(f);
    int good[3] = {8, 8, 8};
    assert_int_equal(ft_fft_create(good, 0, FT_NS_FFT_ESTIMATE, NULL, &f, &err), FT_EINVAL);
    assert_non_null(strstr(err.message, "threads"));
    ft_fft_destroy(&f); /* NULL is fine */
    ft_fft_destroy(NULL);
    assert_int_equal(ft_fft_field_doubles(good, NULL), 2u * 5 * 8 * 8);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip),       cmocka_unit_test(test_mode_placement),
        cmocka_unit_test(test_spectral_derivative), cmocka_unit_test(test_parseval),
        cmocka_unit_test(test_bad_sizes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
