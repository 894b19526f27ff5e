/* Numerical helpers of the validation cases (src/validate/numerics.c,
 * checks.c): analytic checks with tolerances stated per test. The cases
 * themselves run in tests/cli/validate_quick.sh. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "flaptrim/validate.h"

/* Clift's two branches at points computed by hand from the formulas
 * (Re 40: 24/40 (1 + 0.1935 · 40^0.6305) = 1.78830..., Re 10:
 * 2.4 (1 + 0.1315 · 10^0.77) = 4.25839...), the branches meeting at Re 20
 * to 2 % (the table's own discontinuity), NaN outside the range. */
static void test_clift(void **state)
{
    (void)state;
    double e40 = 24.0 / 40.0 * (1.0 + 0.1935 * pow(40.0, 0.6305));
    double e10 = 2.4 * (1.0 + 0.1315 * pow(10.0, 0.77));
    assert_true(fabs(ft_clift_sphere_cd(40.0) - e40) < 1e-14);
    assert_true(fabs(ft_clift_sphere_cd(10.0) - e10) < 1e-14);
    assert_true(fabs(ft_clift_sphere_cd(40.0) - 1.7883) < 1e-4);
    assert_true(fabs(ft_clift_sphere_cd(10.0) - 4.2584) < 1e-4);
    double lo = ft_clift_sphere_cd(20.0), hi = ft_clift_sphere_cd(20.0 + 1e-9);
    assert_true(fabs(hi / lo - 1.0) < 0.02);
    assert_true(isnan(ft_clift_sphere_cd(300.0)) && isnan(ft_clift_sphere_cd(0.0)));
    /* wake reference: 0 up to Re 20, 0.6 ln 5 at Re 100 */
    assert_true(ft_sphere_wake_length_ref(10.0) == 0.0);
    assert_true(fabs(ft_sphere_wake_length_ref(100.0) - 0.6 * log(5.0)) < 1e-15);
    assert_true(isnan(ft_sphere_wake_length_ref(200.0)));
}

/* f(h) = f_∞ + a h^p sampled exactly: the observed order and the limit
 * come back to round-off (1e-10), for a constant ratio (closed form), a
 * non-constant one (bisection) and both signs of a. */
static void test_richardson_exact(void **state)
{
    (void)state;
    const double ps[] = {0.7, 1.0, 1.38, 2.0, 3.5};
    const double hs[2][3] = {{0.1, 0.05, 0.025}, {0.125, 0.1, 0.08 * 0.97}};
    for (int k = 0; k < 2; k++)
        for (size_t i = 0; i < sizeof ps / sizeof *ps; i++)
            for (int sgn = -1; sgn <= 1; sgn += 2) {
                double f[3], p, finf;
                for (int g = 0; g < 3; g++)
                    f[g] = 2.5 + sgn * 0.8 * pow(hs[k][g], ps[i]);
                ft_error err;
                assert_int_equal(ft_richardson(hs[k], f, &p, &finf, &err), FT_OK);
                assert_true(fabs(p - ps[i]) < 1e-10);
                assert_true(fabs(finf - 2.5) < 1e-10);
            }
}

/* Non-monotone data, a zero difference or unordered h are refused with
 * NaN outputs. */
static void test_richardson_refuses(void **state)
{
    (void)state;
    const double h[3] = {0.1, 0.05, 0.025}, bad_h[3] = {0.05, 0.1, 0.025};
    const double osc[3] = {1.0, 1.1, 1.05}, flat[3] = {1.0, 1.0, 1.0}, ok[3] = {1.2, 1.1, 1.05};
    double p, f;
    ft_error err;
    assert_int_equal(ft_richardson(h, osc, &p, &f, &err), FT_ENOCONV);
    assert_true(isnan(p) && isnan(f));
    assert_int_equal(ft_richardson(h, flat, &p, &f, &err), FT_ENOCONV);
    assert_int_equal(ft_richardson(bad_h, ok, &p, &f, &err), FT_EINVAL);
    /* differences growing by 2^40 between the grids: order 40, out of range */
    const double wild[3] = {1.0 + 1e12, 1.0 + 1.0, 1.0};
    assert_int_equal(ft_richardson(h, wild, &p, &f, &err), FT_ENOCONV);
}

/* A synthetic wake profile u(x) = 1 − (1 + c) exp(−(x − x_r)/s) … with a
 * known zero: u = (x − x_r)(x − x_e) / w² on [x_r, x_e] (negative, a
 * parabola), then positive. Linear interpolation between samples of a
 * parabola errs by O(Δx²) at the crossing: with Δx = 0.01 and curvature
 * 2/w² the error is below Δx² (1e-4 for w = 1). Attached flow (u > 0
 * everywhere behind the body) gives 0; a bubble that reaches the end of
 * the line is refused. */
static void test_recirculation(void **state)
{
    (void)state;
    enum { N = 400 };
    double x[N], u[N];
    const double xr = 0.5, xe = 1.37;
    for (int i = 0; i < N; i++) {
        x[i] = -1.0 + 0.01 * i;
        /* inside the body (x < x_r) the penalized velocity is small and
         * of either sign: the search starts at x_r */
        u[i] = x[i] < xr ? -0.01 : (x[i] - xr) * (x[i] - xe) * (x[i] < xe ? 1.0 : 0.5);
    }
    double L;
    ft_error err;
    assert_int_equal(ft_recirculation_length(x, u, N, xr, &L, &err), FT_OK);
    assert_true(fabs(L - (xe - xr)) < 1e-4);
    for (int i = 0; i < N; i++)
        u[i] = x[i] < xr ? 0.0 : 1.0 - exp(-(x[i] - xr));
    assert_int_equal(ft_recirculation_length(x, u, N, xr, &L, &err), FT_OK);
    assert_true(L == 0.0);
    for (int i = 0; i < N; i++)
        u[i] = x[i] < xr ? 0.0 : -0.5;
    assert_int_equal(ft_recirculation_length(x, u, N, xr, &L, &err), FT_ENOCONV);
    assert_int_equal(ft_recirculation_length(x, u, 1, xr, &L, &err), FT_EINVAL);
}

/* Peak of y = 3 − 2 (t − 1.234)² + small cubic on a non-uniform grid:
 * the parabola through the three samples around the maximum is exact for
 * a parabola (1e-12) and O(Δt³)-close with the cubic; a window that
 * excludes the true peak returns its edge sample. */
static void test_peak(void **state)
{
    (void)state;
    enum { N = 50 };
    double t[N], y[N];
    for (int i = 0; i < N; i++) {
        t[i] = 0.1 * i + 0.013 * sin(1.7 * i);
        y[i] = 3.0 - 2.0 * (t[i] - 1.234) * (t[i] - 1.234);
    }
    double tp, yp;
    ft_error err;
    assert_int_equal(ft_find_peak(t, y, N, 0.0, 10.0, &tp, &yp, &err), FT_OK);
    assert_true(fabs(tp - 1.234) < 1e-12 && fabs(yp - 3.0) < 1e-12);
    for (int i = 0; i < N; i++)
        y[i] += 0.05 * pow(t[i] - 1.234, 3);
    assert_int_equal(ft_find_peak(t, y, N, 0.0, 10.0, &tp, &yp, &err), FT_OK);
    assert_true(fabs(tp - 1.234) < 2e-3 && fabs(yp - 3.0) < 1e-4);
    assert_int_equal(ft_find_peak(t, y, N, 2.0, 3.0, &tp, &yp, &err), FT_OK);
    assert_true(tp >= 2.0 && tp <= 2.1);
    assert_int_equal(ft_find_peak(t, y, N, 20.0, 30.0, &tp, &yp, &err), FT_EINVAL);
}

/* Periodic trapezoid mean and interpolation: the mean of a + b sin(2πt/T)
 * + c cos(4πt/T) on random non-uniform samples converges to a at second
 * order (checked < 2e-3 with 200 samples; exactly a for a linear
 * function of the wrapped segments); interpolation reproduces the samples
 * and wraps across the period. */
static void test_periodic(void **state)
{
    (void)state;
    enum { N = 200 };
    double t[N], y[N];
    const double T = 2.0;
    for (int i = 0; i < N; i++) {
        t[i] = 5.0 + T * (i + 0.3 * sin(3.1 * i)) / N;
        y[i] = 1.5 + 0.7 * sin(2 * M_PI * t[i] / T) + 0.2 * cos(4 * M_PI * t[i] / T);
    }
    assert_true(fabs(ft_periodic_mean(t, y, N, T) - 1.5) < 2e-3);
    for (int i = 0; i < N; i += 17)
        assert_true(fabs(ft_periodic_interp(t, y, N, T, t[i]) - y[i]) < 1e-14);
    /* one period later: the same values */
    assert_true(fabs(ft_periodic_interp(t, y, N, T, t[7] + T) - y[7]) < 1e-12);
    /* in the wrap segment: between the last sample and the first + T */
    double tq = 0.5 * (t[N - 1] + t[0] + T), w = (tq - t[N - 1]) / (t[0] + T - t[N - 1]);
    assert_true(fabs(ft_periodic_interp(t, y, N, T, tq) - ((1 - w) * y[N - 1] + w * y[0])) < 1e-14);
}

/* Check records: each kind's pass rule, NaN never passes. */
static void test_checks(void **state)
{
    (void)state;
    ft_validate_checks c;
    memset(&c, 0, sizeof c);
    ft_validate_add_check(&c, FT_CHECK_RELATIVE, "a", "s", 2.0, 2.1, 0.06);
    ft_validate_add_check(&c, FT_CHECK_RELATIVE, "b", "s", 2.0, 2.2, 0.06);
    ft_validate_add_check(&c, FT_CHECK_ABSOLUTE, "c", "s", 0.5, 0.6, 0.15);
    ft_validate_add_check(&c, FT_CHECK_BELOW, "d", "s", 1.0, 0.99, 0.0);
    ft_validate_add_check(&c, FT_CHECK_ABOVE, "e", "s", 1.0, 0.99, 0.0);
    ft_validate_add_check(&c, FT_CHECK_ABSOLUTE, "f", "s", 0.5, NAN, 1e9);
    assert_int_equal(c.n, 6);
    assert_true(c.c[0].pass && !c.c[1].pass && c.c[2].pass && c.c[3].pass);
    assert_true(!c.c[4].pass && !c.c[5].pass);
    assert_true(fabs(c.c[0].error - 0.05) < 1e-14);
    assert_false(ft_validate_all_pass(&c));
    c.n = 4;
    c.c[1].pass = 1;
    assert_true(ft_validate_all_pass(&c));
    c.n = 0;
    assert_false(ft_validate_all_pass(&c));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_clift),
        cmocka_unit_test(test_richardson_exact),
        cmocka_unit_test(test_richardson_refuses),
        cmocka_unit_test(test_recirculation),
        cmocka_unit_test(test_peak),
        cmocka_unit_test(test_periodic),
        cmocka_unit_test(test_checks),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
