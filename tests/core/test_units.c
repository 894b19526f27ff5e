/* Private units on purpose (core/units.h); otherwise the public API.
 * Tests of core/units.h: every unit round-trips, known conversions,
 * scientific notation, lists, and every class of bad input says what was
 * expected and leaves the output alone. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/units.h"

#define DEG FT_UNITS_DEG

/* |a - b| <= k eps max(|a|, |b|) */
static int close_ulps(double a, double b, double k)
{
    return fabs(a - b) <= k * DBL_EPSILON * fmax(fabs(a), fabs(b));
}

static void check_value(const char *text, ft_dimension dim, double expected)
{
    double v = -12345.0;
    char why[256] = "";
    ft_status st = ft_unit_parse(text, dim, &v, why, sizeof why);
    if (st != FT_OK || !close_ulps(v, expected, 4.0))
        fail_msg("'%s': status %s, value %.17g, expected %.17g (%s)", text, ft_status_name(st),
                 v, expected, why);
}

/* Parse must fail with `code`, leave the value alone and explain itself. */
static void check_error(const char *text, ft_dimension dim, ft_status code, const char *needle)
{
    double v = -12345.0;
    char why[512] = "";
    ft_status st = ft_unit_parse(text, dim, &v, why, sizeof why);
    if (st != code)
        fail_msg("'%s': status %s, expected %s (%s)", text, ft_status_name(st),
                 ft_status_name(code), why);
    assert_true(v == -12345.0);
    if (!strstr(why, needle))
        fail_msg("'%s': message '%s' lacks '%s'", text, why, needle);
}

/* Every accepted spelling of every dimension, written as "%.17g unit" with
 * and without a space, reads back as number * scale exactly. */
static void test_round_trip_every_unit(void **state)
{
    (void)state;
    static const double numbers[] = {1.0, 3.25, -2.5e-3, 12345.678, 7e-9, 0.0};
    int n_units = 0;
    for (int d = 1; d < FT_DIM_COUNT; d++) {
        assert_true(ft_unit_count((ft_dimension)d) > 0);
        for (int i = 0; i < ft_unit_count((ft_dimension)d); i++) {
            const char *u = ft_unit_name((ft_dimension)d, i);
            double scale = 0.0;
            assert_non_null(u);
            assert_true(ft_unit_scale((ft_dimension)d, u, &scale));
            assert_true(scale > 0.0);
            for (size_t k = 0; k < sizeof numbers / sizeof *numbers; k++) {
                for (int space = 0; space < 2; space++) {
                    char text[128];
                    snprintf(text, sizeof text, "%.17g%s%s", numbers[k], space ? " " : "", u);
                    double v = NAN;
                    char why[256] = "";
                    ft_status st = ft_unit_parse(text, (ft_dimension)d, &v, why, sizeof why);
                    if (st != FT_OK || v != numbers[k] * scale)
                        fail_msg("'%s' (%s): %s %.17g (%s)", text,
                                 ft_dimension_name((ft_dimension)d), ft_status_name(st), v, why);
                }
            }
            n_units++;
        }
    }
    assert_true(n_units >= 30);
    assert_null(ft_unit_name(FT_DIM_LENGTH, 99));
    assert_int_equal(ft_unit_count(FT_DIM_NONE), 0);
}

/* Conversions checked against independently written SI values. */
static void test_known_conversions(void **state)
{
    (void)state;
    check_value("3 mm", FT_DIM_LENGTH, 3e-3);
    check_value("0.3 cm", FT_DIM_LENGTH, 3e-3);
    check_value("750 um", FT_DIM_LENGTH, 7.5e-4);
    check_value("750 \xC2\xB5m", FT_DIM_LENGTH, 7.5e-4);
    check_value("750 \xCE\xBCm", FT_DIM_LENGTH, 7.5e-4);
    check_value("1.11 mg", FT_DIM_MASS, 1.11e-6);
    check_value("1.2 g", FT_DIM_MASS, 1.2e-3);
    check_value("40 ug", FT_DIM_MASS, 4e-8);
    check_value("5 ms", FT_DIM_TIME, 5e-3);
    check_value("0.15 kHz", FT_DIM_FREQUENCY, 150.0);
    check_value("180 deg", FT_DIM_ANGLE, 3.14159265358979323846);
    check_value("1 rad", FT_DIM_ANGLE, 1.0);
    check_value("90\xC2\xB0", FT_DIM_ANGLE, 90 * DEG);
    check_value("360 deg/s", FT_DIM_ANGULAR_RATE, 2 * 3.14159265358979323846);
    check_value("3.6 km/h", FT_DIM_VELOCITY, 1.0);
    check_value("150 cm/s", FT_DIM_VELOCITY, 1.5);
    check_value("9.81 m/s2", FT_DIM_ACCELERATION, 9.81);
    check_value("1 g/cm^3", FT_DIM_DENSITY, 1000.0);
    check_value("14.6 mm^2/s", FT_DIM_KINEMATIC_VISCOSITY, 1.46e-5);
    check_value("1 cm^2/s", FT_DIM_KINEMATIC_VISCOSITY, 1e-4);
    check_value("2.5 g*mm^2", FT_DIM_INERTIA, 2.5e-9);
    check_value("2.5 mg*mm^2", FT_DIM_INERTIA, 2.5e-12);
    check_value("2.5e-12 kg m^2", FT_DIM_INERTIA, 2.5e-12);
    check_value("2.8", FT_DIM_NONE, 2.8);
}

static void test_number_syntax(void **state)
{
    (void)state;
    check_value("1.46e-5 m^2/s", FT_DIM_KINEMATIC_VISCOSITY, 1.46e-5);
    check_value("2E3 Hz", FT_DIM_FREQUENCY, 2000.0);
    check_value("1e+2 mm", FT_DIM_LENGTH, 0.1);
    check_value("1.5e-3m", FT_DIM_LENGTH, 1.5e-3);
    check_value(".5 mm", FT_DIM_LENGTH, 5e-4);
    check_value("5. mm", FT_DIM_LENGTH, 5e-3);
    check_value("-0.4 mm", FT_DIM_LENGTH, -4e-4);
    check_value("+3 mm", FT_DIM_LENGTH, 3e-3);
    check_value("  3 mm  ", FT_DIM_LENGTH, 3e-3);
    check_value("3\tmm", FT_DIM_LENGTH, 3e-3);
    check_value("1e-10", FT_DIM_NONE, 1e-10);
    /* "3em": the 'e' without digits is not an exponent, so "em" is the unit */
    check_error("3em", FT_DIM_LENGTH, FT_EUNIT, "unknown unit 'em'");

    double v = 0.0;
    const char *end = NULL;
    assert_int_equal(ft_number_scan("2.5e3xyz", &v, &end, NULL, 0), FT_OK);
    assert_true(v == 2500.0);
    assert_string_equal(end, "xyz");
}

static void test_bad_values(void **state)
{
    (void)state;
    check_error("", FT_DIM_LENGTH, FT_EPARSE, "empty value: expected a length such as '3 mm'");
    check_error("   ", FT_DIM_NONE, FT_EPARSE, "empty value");
    check_error("mm", FT_DIM_LENGTH, FT_EPARSE, "expected a number");
    check_error("nan", FT_DIM_NONE, FT_EPARSE, "not a finite number");
    check_error("NaN deg", FT_DIM_ANGLE, FT_EPARSE, "not a finite number");
    check_error("inf m", FT_DIM_LENGTH, FT_EPARSE, "not a finite number");
    check_error("-infinity m", FT_DIM_LENGTH, FT_EPARSE, "not a finite number");
    check_error("1e400 m", FT_DIM_LENGTH, FT_EPARSE, "not a finite number");
    check_error("3", FT_DIM_LENGTH, FT_EUNIT,
                 "missing unit: expected a length such as '3 mm' (accepted: m, cm, mm, um)");
    check_error("40", FT_DIM_ANGLE, FT_EUNIT, "expected an angle such as '40 deg'");
    check_error("3 Hz", FT_DIM_LENGTH, FT_EUNIT, "'Hz' is a unit of frequency");
    check_error("3 MM", FT_DIM_LENGTH, FT_EUNIT, "did you mean 'mm'?");
    check_error("3 furlongs", FT_DIM_LENGTH, FT_EUNIT, "unknown unit 'furlongs'");
    check_error("2.8 mm", FT_DIM_NONE, FT_EUNIT, "dimensionless");
    check_error("3 mm extra", FT_DIM_LENGTH, FT_EPARSE, "unexpected text 'extra'");
    check_error("2.8, 3", FT_DIM_NONE, FT_EPARSE, "unexpected text ', 3'");
    check_error("3 4 mm", FT_DIM_LENGTH, FT_EPARSE, "unexpected text '4 mm'");
    check_error("0x10 m", FT_DIM_LENGTH, FT_EUNIT, "unknown unit");
    /* representable: a denormal, an underflow to 0 and values whose square
     * leaves the doubles are refused here, at their key, not in the model */
    check_error("1e-320 mm", FT_DIM_LENGTH, FT_EPARSE, "too small to represent");
    check_error("1e-400 mm", FT_DIM_LENGTH, FT_EPARSE, "too small to represent");
    check_error("1e-200 mm", FT_DIM_LENGTH, FT_ERANGE, "outside the range flaptrim computes with");
    check_error("1e200 m", FT_DIM_LENGTH, FT_ERANGE, "outside the range flaptrim computes with");
    check_error("1e-151", FT_DIM_NONE, FT_ERANGE, "1e-150");
    check_value("1e-149", FT_DIM_NONE, 1e-149);
    check_value("1e-140 mm", FT_DIM_LENGTH, 1e-143);
    check_value("0 mm", FT_DIM_LENGTH, 0.0);
    /* NULL message buffer is allowed */
    double v = 1.0;
    assert_int_equal(ft_unit_parse("3", FT_DIM_LENGTH, &v, NULL, 0), FT_EUNIT);
    assert_true(v == 1.0);
}

static void test_lists(void **state)
{
    (void)state;
    double v[8] = {0};
    int n = 0;
    char why[256] = "";
    assert_int_equal(ft_unit_parse_list("0, 10, 0 deg", FT_DIM_ANGLE, v, 8, &n, why, sizeof why),
                     FT_OK);
    assert_int_equal(n, 3);
    assert_true(v[0] == 0.0 && v[1] == 10 * DEG && v[2] == 0.0);

    assert_int_equal(ft_unit_parse_list("1 mm, 2 cm,3", FT_DIM_LENGTH, v, 8, &n, why, sizeof why),
                     FT_EUNIT);
    assert_int_equal(ft_unit_parse_list("1 mm, 2, 3 cm", FT_DIM_LENGTH, v, 8, &n, why, sizeof why),
                     FT_OK);
    assert_int_equal(n, 3);
    assert_true(close_ulps(v[0], 1e-3, 2) && close_ulps(v[1], 2e-2, 2) && close_ulps(v[2], 3e-2, 2));

    assert_int_equal(ft_unit_parse_list("1, 0, -0.05", FT_DIM_NONE, v, 8, &n, why, sizeof why),
                     FT_OK);
    assert_int_equal(n, 3);
    assert_true(v[2] == -0.05);
    assert_int_equal(ft_unit_parse_list("2.5e-1", FT_DIM_NONE, v, 8, &n, why, sizeof why), FT_OK);
    assert_int_equal(n, 1);
    assert_true(v[0] == 0.25);

    /* failures leave values and count alone */
    double keep[3] = {7, 8, 9};
    int kn = 42;
    assert_int_equal(ft_unit_parse_list("1, 2", FT_DIM_ANGLE, keep, 3, &kn, why, sizeof why),
                     FT_EUNIT);
    assert_non_null(strstr(why, "element 2: missing unit"));
    assert_int_equal(ft_unit_parse_list("1,,2 deg", FT_DIM_ANGLE, keep, 3, &kn, why, sizeof why),
                     FT_EPARSE);
    assert_non_null(strstr(why, "element 2: empty value"));
    assert_int_equal(ft_unit_parse_list("1, 2, 3, 4", FT_DIM_NONE, keep, 3, &kn, why, sizeof why),
                     FT_ERANGE);
    assert_non_null(strstr(why, "at most 3"));
    assert_int_equal(ft_unit_parse_list("1, nan, 2", FT_DIM_NONE, keep, 3, &kn, why, sizeof why),
                     FT_EPARSE);
    assert_non_null(strstr(why, "element 2"));
    assert_int_equal(ft_unit_parse_list("1, 2,", FT_DIM_NONE, keep, 3, &kn, why, sizeof why),
                     FT_EPARSE);
    assert_int_equal(ft_unit_parse_list("1 Hz, 2 deg", FT_DIM_ANGLE, keep, 3, &kn, why, sizeof why),
                     FT_EUNIT);
    assert_non_null(strstr(why, "element 1"));
    assert_true(keep[0] == 7 && keep[1] == 8 && keep[2] == 9 && kn == 42);
}

static void test_dimension_info(void **state)
{
    (void)state;
    char buf[128];
    assert_string_equal(ft_unit_list_text(FT_DIM_LENGTH, buf, sizeof buf), "m, cm, mm, um");
    assert_string_equal(ft_unit_list_text(FT_DIM_ACCELERATION, buf, sizeof buf), "m/s^2");
    assert_string_equal(ft_dimension_si_unit(FT_DIM_ANGLE), "rad");
    assert_string_equal(ft_dimension_si_unit(FT_DIM_NONE), "-");
    assert_string_equal(ft_dimension_name(FT_DIM_INERTIA), "moment of inertia");
    assert_null(ft_dimension_name(FT_DIM_COUNT));
    /* every example is itself a valid value of its dimension */
    for (int d = 0; d < FT_DIM_COUNT; d++) {
        double v;
        assert_int_equal(ft_unit_parse(ft_dimension_example((ft_dimension)d), (ft_dimension)d,
                                       &v, NULL, 0),
                         FT_OK);
    }
    double s = 0.0;
    assert_false(ft_unit_scale(FT_DIM_LENGTH, "Hz", &s));
    assert_false(ft_unit_scale(FT_DIM_COUNT, "m", &s));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip_every_unit),
        cmocka_unit_test(test_known_conversions),
        cmocka_unit_test(test_number_syntax),
        cmocka_unit_test(test_bad_values),
        cmocka_unit_test(test_lists),
        cmocka_unit_test(test_dimension_info),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
