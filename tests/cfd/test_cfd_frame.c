/* The solver in a rotating frame (turns): the Coriolis term done as
 * u x (omega + 2 Omega). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdlib.h>

#include "flaptrim/ns.h"

static void uniform_x(void *ctx, const double x[3], double u[3])
{
    (void)ctx;
    (void)x;
    u[0] = 1.0;
    u[1] = u[2] = 0.0;
}

static void taylor_green(void *ctx, const double x[3], double u[3])
{
    (void)ctx;
    u[0] = sin(x[0]) * cos(x[1]);
    u[1] = -cos(x[0]) * sin(x[1]);
    u[2] = 0.0;
}

static ft_ns_solver *make(double omega_z, double dt, int n)
{
    ft_ns_options o;
    ft_ns_options_default(&o);
    for (int a = 0; a < 3; a++)
        o.n[a] = n;
    o.nu = 0.05;
    o.dt_fixed = dt;
    o.frame_rotation[2] = omega_z;
    ft_ns_solver *s = NULL;
    ft_error err;
    if (ft_ns_create(&o, &s, &err) != FT_OK)
        fail_msg("%s", err.message);
    return s;
}

/* A uniform stream in a frame rotating at Omega about z turns at 2 Omega
 * (inertial oscillation): du/dt = -2 Omega x u, u = (cos 2wt, -sin 2wt, 0).
 * IF-AB2 is second order: error <= C (2 w dt)^2 (2 w t); with w = 1,
 * dt = 1e-3, t = 1 the bound is 2e-5 (measured below it), and halving dt
 * must cut the error by at least 3.5. */
static void test_inertial_oscillation(void **state)
{
    (void)state;
    double errs[2];
    for (int r = 0; r < 2; r++) {
        double dt = r ? 5e-4 : 1e-3;
        ft_ns_solver *s = make(1.0, dt, 8);
        ft_error err;
        assert_int_equal(ft_ns_set_velocity(s, uniform_x, NULL, &err), FT_OK);
        assert_int_equal(ft_ns_advance(s, 1.0, 0, NULL, &err), FT_OK);
        ft_ns_grid_info g;
        ft_ns_get_grid(s, &g);
        size_t np = (size_t)g.n[0] * g.n[1] * g.nz_local;
        double *u[3];
        for (int c = 0; c < 3; c++)
            u[c] = malloc(np * sizeof *u[c]);
        assert_int_equal(ft_ns_get_velocity(s, u, NULL, &err), FT_OK);
        double t = ft_ns_time(s), e = 0.0;
        for (size_t i = 0; i < np; i++)
            e = fmax(e, fmax(fabs(u[0][i] - cos(2 * t)), fabs(u[1][i] + sin(2 * t))));
        errs[r] = e;
        for (int c = 0; c < 3; c++)
            free(u[c]);
        ft_ns_destroy(&s);
    }
    assert_true(errs[0] < 2e-5);
    assert_true(errs[0] > 3.5 * errs[1]);
}

/* For a flow in the plane normal to Omega the Coriolis force is a
 * gradient (2 Omega z x u = 2 Omega grad psi) and only changes the
 * pressure: the 2-D Taylor-Green vortex decays exactly as without
 * rotation, E(t) = E0 exp(-4 nu t). Tolerance 1e-12 (round-off: the
 * integrating factor makes the decay exact in time). */
static void test_coriolis_is_a_pressure_for_planar_flow(void **state)
{
    (void)state;
    ft_ns_solver *s = make(3.0, 2e-3, 16);
    ft_error err;
    assert_int_equal(ft_ns_set_velocity(s, taylor_green, NULL, &err), FT_OK);
    double e0 = ft_ns_energy(s);
    assert_int_equal(ft_ns_advance(s, 0.5, 0, NULL, &err), FT_OK);
    double e = ft_ns_energy(s), t = ft_ns_time(s);
    assert_true(fabs(e / e0 - exp(-4.0 * 0.05 * t)) < 1e-12);
    double div;
    assert_int_equal(ft_ns_max_divergence(s, &div, &err), FT_OK);
    assert_true(div < 1e-12);
    ft_ns_destroy(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_inertial_oscillation),
        cmocka_unit_test(test_coriolis_is_a_pressure_for_planar_flow),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
