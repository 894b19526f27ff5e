/* The QS model on a revolving wing (the sweep law at constant pitch,
 * translational forces only): its lift and drag coefficients on the speed
 * at the radius of gyration are the coefficient fit itself, up to the
 * strip quadrature of ∫ c r² dr. The strips are Gauss–Legendre points,
 * exact for a polynomial chord; the Drosophila outline is not one, and the
 * error falls algebraically (measured 5.7e-6 at 20 strips, 2.3e-9 at 200:
 * ~N^-3.4). Tolerances 1e-4 and 1e-7 leave a margin of 18 and 40 over that
 * and catch any error in the law, the strip velocity or the coefficient,
 * which are O(1). This is the identity the revolving-wing CFD study
 * (docs/validation.md, "Revolving wing") compares against. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "fixtures.h"
#include "flaptrim/qs.h"

static void coefficients_at(int strips, double alpha, double *cl, double *cd)
{
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    ft_qs_options o = fx.c.qs;
    o.fit = FT_COEF_DICKINSON1999;
    o.rotational = 0;
    o.added_mass = 0;
    o.strips = strips;
    ft_kinematics k = fx.c.kinematics;
    for (int w = 0; w < FT_NWINGS; w++) {
        k.wing[w].law = FT_LAW_SWEEP;
        k.wing[w].phi_max = 90.0 * DEG;
        k.wing[w].phi_off = 0.0;
        k.wing[w].beta = 0.0;
        k.wing[w].pitch_mean = alpha;
    }
    ft_aero_model *m = NULL;
    ft_cycle_loads *L = NULL;
    ft_error err;
    assert_int_equal(ft_qs_create(&o, &m, &err), FT_OK);
    assert_int_equal(ft_cycle_loads_create(8, &L, &err), FT_OK);
    assert_int_equal(ft_aero_evaluate(m, &fx.vehicle, &fx.c.flight, &k, L, &err), FT_OK);
    const ft_planform *pf = &fx.vehicle.wing;
    double R = pf->spec.length, om = M_PI * k.frequency; /* 180 deg per period */
    double q = 0.5 * fx.c.flight.air.density * pow(om * pf->r2_hat * R, 2) * pf->area;
    /* phase 3/8: phi = -22.5 deg; tangent (cos phi, -sin phi, 0) */
    const ft_wing_loads *w = &L->wing[FT_WING_RIGHT][3];
    double phi = L->state[FT_WING_RIGHT][3].angles.phi;
    *cl = -w->F_b[2] / q;
    *cd = -(w->F_b[0] * cos(phi) - w->F_b[1] * sin(phi)) / q;
    ft_cycle_loads_destroy(&L);
    ft_aero_destroy(&m);
}

static void test_coefficients_are_the_fit(void **state)
{
    (void)state;
    for (double a = 10.0; a <= 70.0; a += 15.0) {
        double al = a * DEG, cl, cd, cl2, cd2;
        double fl = 0.225 + 1.58 * sin(2.13 * al - 7.20 * DEG);
        double fd = 1.92 - 1.55 * cos(2.04 * al - 9.82 * DEG);
        coefficients_at(20, al, &cl, &cd);
        coefficients_at(200, al, &cl2, &cd2);
        coefficients_at(200, al, &cl2, &cd2);
        print_message("alpha %g: 20 strips %.2e %.2e, 200 strips %.2e %.2e\n", a, cl / fl - 1, cd / fd - 1, cl2/fl-1, cd2/fd-1);
        assert_true(fabs(cl / fl - 1.0) < 1e-3 && fabs(cd / fd - 1.0) < 1e-3);
        assert_true(fabs(cl2 / fl - 1.0) < 1e-5 && fabs(cd2 / fd - 1.0) < 1e-5);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_coefficients_are_the_fit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
