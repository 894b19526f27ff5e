/* The box from the geometry (flaptrim/cfd_domain.h): swept bounds against
 * their closed form, the box rule, the refusal of a sponge that reaches
 * the wings; the plate's leak estimate against its closed form. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "fixtures.h"
#include "flaptrim/cfd_domain.h"

/* The baseline with its stroke plane horizontal (beta = 0, both wings). */
static ft_kinematics flat_stroke(fixture *fx)
{
    assert_int_equal(fixture_baseline(fx), 0);
    ft_kinematics k = fx->c.kinematics;
    for (int w = 0; w < FT_NWINGS; w++)
        k.wing[w].beta = 0.0;
    return k;
}

/* Hover baseline with beta = 0, no stroke deviation: the stroke plane is
 * the body x-y plane, and at phi = 0 (passed twice a cycle, since
 * phi_max > |phi_off|) the span is along y, so the outermost point is the
 * padded tip: y_max = (hinge_y + R) / R + pad. With 256 phases the
 * sampled phi misses 0 by at most pi phi_max / 256 ~ 0.0063 rad, the
 * y of the tip by R (1 - cos) < 2e-5 R: tolerance 1e-4. The outermost x
 * is the tip at the extreme stroke angle, LE or TE included: bounded by
 * hinge_x + (R + pad) sin(phi_max + |phi_off|) + chord terms; checked as
 * an inclusion with the x of the tip alone as the lower bound. */
static void test_swept_bounds_closed_form(void **state)
{
    (void)state;
    fixture fx;
    ft_kinematics k = flat_stroke(&fx);
    double lo[3], hi[3], pad = 0.01, R = fx.vehicle.wing.spec.length;
    ft_error err;
    assert_int_equal(ft_cfd_swept_bounds(&fx.vehicle, &k, 0, pad, lo, hi, &err), FT_OK);
    double ymax = (fx.vehicle.hinge[0][1] + R) / R + pad;
    assert_true(fabs(hi[1] - ymax) < 1e-4);
    assert_true(fabs(lo[1] + ymax) < 1e-4); /* the left wing mirrors it */
    const ft_wing_motion *m = &k.wing[0];
    double forward = m->phi_max - m->phi_off; /* phi = -phi_max cos - phi_off */
    double tip_x = fx.vehicle.hinge[0][0] / R + sin(forward);
    assert_true(hi[0] >= tip_x - 1e-3);
    assert_true(hi[0] <= tip_x + fx.vehicle.wing.max_chord / R + 2 * pad);
    /* with the body, the bounds only grow, and hold its nose */
    double lob[3], hib[3];
    assert_int_equal(ft_cfd_swept_bounds(&fx.vehicle, &k, 1, pad, lob, hib, &err), FT_OK);
    const ft_body_spec *b = &fx.vehicle.spec.body;
    for (int a = 0; a < 3; a++) {
        assert_true(lob[a] <= lo[a] && hib[a] >= hi[a]);
    }
    assert_true(hib[0] >= (b->center[0] + 0.5 * b->length) / R + pad - 1e-12);
}

static void test_fft_size(void **state)
{
    (void)state;
    assert_int_equal(ft_cfd_fft_size(73, 1), 75);   /* 3 5^2 */
    assert_int_equal(ft_cfd_fft_size(97, 1), 98);   /* 2 7^2 */
    assert_int_equal(ft_cfd_fft_size(64, 1), 64);
    assert_int_equal(ft_cfd_fft_size(69, 4), 72);   /* 2^3 3^2 */
    assert_int_equal(ft_cfd_fft_size(101, 4), 108); /* 2^2 3^3 */
    assert_int_equal(ft_cfd_fft_size(5, 8), 8);
    for (int n = 8; n < 400; n++) {
        int m = ft_cfd_fft_size(n, 4);
        assert_true(m >= n && m % 4 == 0);
        /* the refined levels of ratio 1.5 are sizes too */
        assert_int_equal(ft_cfd_fft_size(m / 2 * 3, 1), m / 2 * 3);
        assert_int_equal(ft_cfd_fft_size(m / 4 * 9, 1), m / 4 * 9);
    }
}

/* L_k = n_k dx >= extent + 2 (sponge + clearance), dx the same on all
 * axes, the swept volume centred: both gaps equal, each >= clearance. */
static void test_plan_rule(void **state)
{
    (void)state;
    double lo[3] = {-1.2, -1.4, -0.5}, hi[3] = {0.9, 1.4, 0.3};
    int n[3] = {0, 0, 0};
    double box[3], origin[3];
    ft_error err;
    assert_int_equal(ft_cfd_domain_plan(lo, hi, 0.357, 6.5, 0.3, 1.0, 4, n, box, origin, &err),
                     FT_OK);
    double dx = 0.357 / 6.5;
    ft_cfd_clearance c;
    ft_cfd_clearance_of(lo, hi, box, origin, 0.3, &c);
    for (int a = 0; a < 3; a++) {
        assert_true(fabs(box[a] / n[a] - dx) < 1e-14);
        assert_int_equal(n[a] % 4, 0);
        assert_true(box[a] >= hi[a] - lo[a] + 2.6 - 1e-12);
        assert_true(box[a] < hi[a] - lo[a] + 2.6 + 0.35 * box[a]); /* next size, not far */
        assert_true(fabs(c.gap[a][0] - c.gap[a][1]) < 1e-12);
        assert_true(c.gap[a][0] >= 1.0 - 1e-12);
        assert_true(fabs(c.image[a] - (box[a] - (hi[a] - lo[a]))) < 1e-12);
    }
    /* a given grid: dx from the axis that needs the most */
    int g[3] = {32, 32, 32};
    assert_int_equal(ft_cfd_domain_plan(lo, hi, 0.357, 6.5, 0.3, 1.0, 1, g, box, origin, &err),
                     FT_OK);
    assert_int_equal(g[0], 32);
    /* dx from the axis that needs the most, raised to the next power of
     * 1.01: the same box for bounds a little apart */
    double need = (2.8 + 2.6) / 32, dxg = box[0] / 32;
    assert_true(dxg >= need && dxg < need * 1.01 + 1e-15);
    assert_true(fabs(log(dxg) / log(1.01) - round(log(dxg) / log(1.01))) < 1e-9);
    for (int a = 0; a < 3; a++)
        assert_true(fabs(box[a] - 32 * dxg) < 1e-12);
    double box2[3], origin2[3], hi2[3] = {0.9, 1.4 + 1e-5, 0.3};
    assert_int_equal(ft_cfd_domain_plan(lo, hi2, 0.357, 6.5, 0.3, 1.0, 1, g, box2, origin2, &err),
                     FT_OK);
    for (int a = 0; a < 3; a++)
        assert_true(box2[a] == box[a]);
}

/* A given box whose sponge reaches the swept wings is refused, naming the
 * keys; the same box with a thin sponge passes; half-automatic boxes are
 * refused. */
static void test_resolve_refuses(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    ft_cfd_options o = fx.c.cfd, r;
    ft_cfd_clearance c;
    ft_error err;
    /* the defaults: automatic, with the clearance asked for */
    assert_int_equal(ft_cfd_domain_resolve(&o, &fx.vehicle, &fx.c.kinematics, 1, &r, &c, &err),
                     FT_OK);
    assert_true(c.min_gap >= o.clearance - 1e-12);
    for (int a = 0; a < 3; a++)
        assert_true(r.n[a] >= 8 && r.box[a] > 0.0);
    o.box[0] = o.box[1] = o.box[2] = 3.5;
    o.n[0] = o.n[1] = o.n[2] = 64;
    o.sponge = 0.6;
    assert_int_equal(ft_cfd_domain_resolve(&o, &fx.vehicle, &fx.c.kinematics, 1, &r, &c, &err),
                     FT_ERANGE);
    assert_non_null(strstr(err.message, "cfd.sponge"));
    assert_non_null(strstr(err.message, "cfd.box_y"));
    o.sponge = 0.1;
    assert_int_equal(ft_cfd_domain_resolve(&o, &fx.vehicle, &fx.c.kinematics, 1, &r, &c, &err),
                     FT_OK);
    assert_true(c.min_gap > 0.0 && c.min_gap < 1.0);
    for (int a = 0; a < 3; a++)
        assert_true(fabs(r.origin[a] - 1.75) < 1e-15); /* a given box: CG at its centre */
    o.box[2] = 0.0;
    assert_int_equal(ft_cfd_domain_resolve(&o, &fx.vehicle, &fx.c.kinematics, 1, &r, &c, &err),
                     FT_ERANGE);
    assert_non_null(strstr(err.message, "cfd.box_x"));
}

/* With β = 0 and no deviation the span turns only about the stroke-plane
 * normal (the pitch rate is along the span), so |ω × ê| = |φ̇|, whose
 * largest value under the standard law is 2π f φ_max at phase 1/4, one of
 * the 256 samples: the closed form w/U = C_η U/t with
 * U = 2π φ_max r̂₂ + V/(R f) [R f], t = mask_thickness Δx, to round-off
 * (1e-12). */
static void test_leak_closed_form(void **state)
{
    (void)state;
    fixture fx;
    ft_kinematics k = flat_stroke(&fx);
    ft_cfd_options o = fx.c.cfd;
    for (int a = 0; a < 3; a++) {
        o.box[a] = 4.0;
        o.n[a] = 80;
    }
    o.c_eta = 0.002;
    o.thickness = 0.0;
    o.mask_thickness = 1.0;
    const double R = fx.vehicle.wing.spec.length, f = k.frequency, dx = 4.0 / 80;
    const double u0 = 2.0 * M_PI * k.wing[0].phi_max * fx.vehicle.wing.r2_hat;
    double ce1 = 0.0, w = ft_cfd_leak_estimate(&o, &fx.vehicle, &k, 0.0, &ce1);
    assert_true(fabs(w / (0.002 * u0 / dx) - 1.0) < 1e-12);
    assert_true(fabs(ce1 / (0.01 * dx / u0) - 1.0) < 1e-12);
    /* the flight speed adds; a given thickness replaces the grid's */
    const double u1 = u0 + 1.0 / (R * f);
    o.thickness = 0.03;
    w = ft_cfd_leak_estimate(&o, &fx.vehicle, &k, 1.0, NULL);
    assert_true(fabs(w / (0.002 * u1 / 0.03) - 1.0) < 1e-12);
}

/* The placement warning's threshold: flagged below c̄/Δx 6.5, not at the
 * grid the default points_per_chord gives (Δx = c̄/6.5 to round-off). */
static void test_placement_threshold(void **state)
{
    (void)state;
    const double c = 0.357;
    assert_false(ft_cfd_placement_sensitive(c, c / 6.5));
    assert_false(ft_cfd_placement_sensitive(c, c / 6.5 * (1.0 + 1e-12)));
    assert_false(ft_cfd_placement_sensitive(c, c / 13.0));
    assert_true(ft_cfd_placement_sensitive(c, c / 6.49));
    assert_true(ft_cfd_placement_sensitive(c, c / 3.5));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_swept_bounds_closed_form),
        cmocka_unit_test(test_fft_size),
        cmocka_unit_test(test_plan_rule),
        cmocka_unit_test(test_resolve_refuses),
        cmocka_unit_test(test_leak_closed_form),
        cmocka_unit_test(test_placement_threshold),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
