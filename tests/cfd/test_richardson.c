/* Observed order, extrapolation and error bars (flaptrim/richardson.h) on
 * manufactured grid sequences whose exact limit and order are known. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>

#include "flaptrim/richardson.h"

/* phi(h) = phi0 + C h^p + D h^(p+1): sampled on h, 1.5 h, 2.25 h. */
static void sequence(double phi0, double C, double D, double p, const double h[3], double phi[3])
{
    for (int i = 0; i < 3; i++)
        phi[i] = phi0 + C * pow(h[i], p) + D * pow(h[i], p + 1.0);
}

/* A pure power law: the fixed point gives p and phi0 to round-off (the
 * iteration's own tolerance 1e-12 bounds p; phi0 then to ~1e-12 of C h^p). */
static void test_pure_power_law(void **state)
{
    (void)state;
    const double ps[] = {1.0, 1.37, 2.0};
    const double h[3] = {0.04, 0.06, 0.09};
    for (int i = 0; i < 3; i++) {
        double phi[3];
        sequence(0.5, 2.0, 0.0, ps[i], h, phi);
        ft_rich_result r;
        ft_error err;
        assert_int_equal(ft_gci(3, h, phi, NULL, &r, &err), FT_OK);
        assert_int_equal(r.status, FT_RICH_THREE_GRID);
        assert_true(fabs(r.order - ps[i]) < 1e-9);
        assert_true(fabs(r.extrapolated - 0.5) < 1e-10);
        /* the error bar covers the true error of the finest grid */
        assert_true(r.error_bar >= fabs(phi[0] - 0.5) * 1.25 * (1 - 1e-9));
    }
}

/* Non-constant ratios (grids 1.4 and 1.6 apart): the q(p) term of Celik's
 * iteration is what recovers p; without it the estimate is off by ~0.1. */
static void test_uneven_ratios(void **state)
{
    (void)state;
    const double h[3] = {0.05, 0.07, 0.112};
    double phi[3];
    sequence(-1.2, 3.0, 0.0, 1.0, h, phi);
    ft_rich_result r;
    ft_error err;
    assert_int_equal(ft_gci(3, h, phi, NULL, &r, &err), FT_OK);
    assert_true(fabs(r.order - 1.0) < 1e-9);
    assert_true(fabs(r.extrapolated + 1.2) < 1e-10);
}

/* A higher-order term: the observed order drifts from p by O(h D/C); the
 * extrapolated value's error is then second order, far below the finest
 * grid's, and within the GCI error bar. */
static void test_leading_order_with_correction(void **state)
{
    (void)state;
    const double h[3] = {0.02, 0.03, 0.045};
    double phi[3];
    sequence(1.0, 1.0, 2.0, 1.0, h, phi);
    ft_rich_result r;
    ft_error err;
    assert_int_equal(ft_gci(3, h, phi, NULL, &r, &err), FT_OK);
    assert_int_equal(r.status, FT_RICH_THREE_GRID);
    assert_true(fabs(r.order - 1.0) < 0.2);
    double err_fine = fabs(phi[0] - 1.0), err_ext = fabs(r.extrapolated - 1.0);
    assert_true(err_ext < 0.1 * err_fine);
    assert_true(err_ext <= r.error_bar);
}

/* Oscillatory and out-of-band sequences fall back to the finest value
 * with the coarse-to-fine difference as the error bar; never extrapolated. */
static void test_fallbacks(void **state)
{
    (void)state;
    const double h[3] = {0.04, 0.06, 0.09};
    ft_rich_result r;
    ft_error err;
    double osc[3] = {1.0, 1.1, 0.95};
    assert_int_equal(ft_gci(3, h, osc, NULL, &r, &err), FT_OK);
    assert_int_equal(r.status, FT_RICH_OSCILLATORY);
    assert_true(r.value == 1.0 && fabs(r.error_bar - 0.1) < 1e-15 && isnan(r.extrapolated));
    double steep[3];
    sequence(0.0, 1.0, 0.0, 5.0, h, steep); /* p = 5 > p_hi = 3 */
    assert_int_equal(ft_gci(3, h, steep, NULL, &r, &err), FT_OK);
    assert_int_equal(r.status, FT_RICH_ORDER_OUT);
    assert_true(r.value == steep[0] && isnan(r.extrapolated));
    /* differences that grow under refinement (0.1 then 0.2 toward the
     * finest): not converging, whatever |.| Celik's formula takes */
    double grow[3] = {0.55, 0.35, 0.25};
    assert_int_equal(ft_gci(3, h, grow, NULL, &r, &err), FT_OK);
    assert_int_equal(r.status, FT_RICH_ORDER_OUT);
    assert_true(r.order < 0.0 && r.value == 0.55 && fabs(r.error_bar - 0.2) < 1e-15);
    double flat[3] = {0.3, 0.3, 0.3};
    assert_int_equal(ft_gci(3, h, flat, NULL, &r, &err), FT_OK);
    assert_int_equal(r.status, FT_RICH_CONVERGED);
    assert_true(r.error_bar == 0.0 && r.value == 0.3);
    /* a sequence the three-grid path would extrapolate, marked unsettled
     * by the caller: the finest value, never extrapolated; values that
     * agree to round-off (a symmetric zero) stay converged */
    ft_rich_options o;
    ft_rich_options_default(&o);
    o.unsettled = 1;
    double first[3];
    sequence(1.0, 1.0, 0.0, 1.0, h, first);
    assert_int_equal(ft_gci(3, h, first, &o, &r, &err), FT_OK);
    assert_int_equal(r.status, FT_RICH_UNSETTLED);
    assert_true(r.value == first[0] && isnan(r.extrapolated) && r.safety == 0.0);
    assert_true(fabs(r.error_bar - fabs(first[0] - first[1])) < 1e-15);
    assert_int_equal(ft_gci(2, h, first, &o, &r, &err), FT_OK);
    assert_int_equal(r.status, FT_RICH_UNSETTLED);
    assert_int_equal(ft_gci(3, h, flat, &o, &r, &err), FT_OK);
    assert_int_equal(r.status, FT_RICH_CONVERGED);
    assert_string_equal(ft_rich_status_name(FT_RICH_UNSETTLED), "unsettled");
}

/* Two grids: the formal order and Roache's safety factor 3; exact for a
 * first-order sequence. One grid: no error bar. Bad spacings refused. */
static void test_two_and_one_grid(void **state)
{
    (void)state;
    const double h[2] = {0.04, 0.08};
    double phi[2] = {1.0 + 0.04, 1.0 + 0.08}; /* 1 + h */
    ft_rich_result r;
    ft_error err;
    assert_int_equal(ft_gci(2, h, phi, NULL, &r, &err), FT_OK);
    assert_int_equal(r.status, FT_RICH_TWO_GRID);
    assert_true(fabs(r.extrapolated - 1.0) < 1e-14);
    assert_true(fabs(r.error_bar - 3.0 * 0.04) < 1e-14);
    assert_int_equal(ft_gci(1, h, phi, NULL, &r, &err), FT_OK);
    assert_int_equal(r.status, FT_RICH_SINGLE);
    assert_true(isnan(r.error_bar) && r.value == phi[0]);
    const double bad[2] = {0.08, 0.04};
    assert_int_equal(ft_gci(2, bad, phi, NULL, &r, &err), FT_EINVAL);
    assert_true(fabs(ft_gci_apply(0.04, 0.08, phi[0], phi[1], 1.0) - 1.0) < 1e-14);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pure_power_law),
        cmocka_unit_test(test_uneven_ratios),
        cmocka_unit_test(test_leading_order_with_correction),
        cmocka_unit_test(test_fallbacks),
        cmocka_unit_test(test_two_and_one_grid),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
