/* The umbrella header (include/flaptrim.h) compiles on its own, with no
 * private include path, and declares what a library user starts from. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <string.h>

#include <flaptrim.h>

static void test_umbrella(void **state)
{
    (void)state;
    ft_case c;
    ft_case_default(&c);
    ft_vehicle v;
    ft_error err;
    assert_int_equal(ft_vehicle_init(&c.vehicle, &v, &err), FT_OK);
    assert_true(v.weight > 0.0);
    assert_non_null(ft_status_name(FT_ERANGE));
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_umbrella)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
