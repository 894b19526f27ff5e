/* Flow past a fixed sphere: the ellipsoid mask's geometry, and the steady
 * drag at Re = 40 against the standard drag curve of Clift, Grace & Weber
 * (1978), C_D = 24/Re (1 + 0.1935 Re^0.6305), valid 20 < Re <= 260,
 * with the error falling under grid refinement.
 *
 * Set-up (non-dimensional, D = U = 1, Re = 40, ν = 1/40): periodic box of
 * side L = 4 D (D = L/4, the CI-sized box), vorticity sponge 0.5 D thick
 * on every face (C_sp = 0.1), free stream imposed as the mean flow, the
 * sphere in the box centre with a mask edge of half-width h = Δx and
 * penalization constant C_η = (K Δx)²/ν, K = 0.2: the penalization layer
 * √(ν C_η) = K Δx is a fixed fraction of the cell, so both the mask
 * smoothing and the penalization error shrink with Δx (the volume-
 * penalization error is first order in the layer thickness, Angot et al.
 * 1999, Engels et al. 2016). Grids 32³, 48³, 64³: D = 8, 12, 16 Δx.
 *
 * What limits the agreement, measured (docs/performance.md, Navier–Stokes solver):
 *  - resolution: the smoothed, penalized body acts slightly larger than D
 *    (its edge is 2h wide and strongly penalized where χ > C_η U/Δx), so
 *    C_D is high by ~32 %, 24 %, 20 % on the three grids, falling like
 *    Δx^p, p ≈ 1.3;
 *  - blockage: the periodic images 4 D apart raise C_D by ~12 % over an
 *    unbounded flow (at D = 8 Δx: +12 % at L = 4 D, +3.3 % at 6 D,
 *    +0.6 % at 8 D, relative to 10 D). The test measures the factor
 *    β = C_D(L = 8D) / C_D(L = 4D) at D = 8 Δx and applies it to the
 *    grid-extrapolated value (the factor is taken as resolution-
 *    independent to leading order).
 * Tolerances: each run steady to 0.2 % over its last time unit; the error
 * against Clift decreases monotonically 32³ → 48³ → 64³; the observed
 * order in [0.5, 2.5]; the Richardson-extrapolated, blockage-corrected
 * C_D within 6 % of Clift (residual blockage at 8 D ~0.6 %, the spread
 * between extrapolating with the fitted p and with p = 1 ~3 %, and the
 * correlation's own scatter of a few %). The finest grid alone must be
 * within 25 %.
 *
 * Sanitizer and unoptimised (Debug) builds run 10x slower: there the test
 * runs the 32³ and 48³ grids only, for 4 time units, and checks
 * steadiness (0.5 %), the fall of the error and a 35 % bound. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cfd_fixtures.h"

#if defined(__SANITIZE_ADDRESS__) || !defined(__OPTIMIZE__)
#define SLOW_BUILD 1
#else
#define SLOW_BUILD 0
#endif

static const double RE = 40.0;

static double clift_cd(double re) { return 24.0 / re * (1.0 + 0.1935 * pow(re, 0.6305)); }

typedef struct {
    double cd;        /* at T                    */
    double cd_prev;   /* at T − 1                */
    double volume;    /* mask volume             */
    double side;      /* max |F_y|, |F_z| / F_x  */
    long steps;
    double seconds;
} drag_run;

/* Steady drag of the sphere on an n³ grid in a box of side len. */
static void run_drag(int n, double len, double T, drag_run *r)
{
    int id;
    ft_ns_solver *s = cfd_sphere_solver(n, len, RE, 0.2, 2, &id);
    ft_error err;
    const double q_area = 0.5 * M_PI / 4.0; /* ½ ρ U² π D²/4 */
    ft_ns_loads l;
    if (ft_ns_advance(s, T - 1.0, 0, NULL, &err) != FT_OK)
        fail_msg("advance: %s", err.message);
    assert_int_equal(ft_ns_part_loads(s, id, &l, &err), FT_OK);
    r->cd_prev = l.force[0] / q_area;
    if (ft_ns_advance(s, T, 0, NULL, &err) != FT_OK)
        fail_msg("advance: %s", err.message);
    assert_int_equal(ft_ns_part_loads(s, id, &l, &err), FT_OK);
    r->cd = l.force[0] / q_area;
    r->volume = l.volume;
    r->side = fmax(fabs(l.force[1]), fabs(l.force[2])) / fabs(l.force[0]);
    ft_ns_stats st;
    ft_ns_get_stats(s, &st);
    r->steps = st.steps;
    r->seconds = st.step_seconds;
    ft_ns_destroy(&s);
}

/* Order p of C(h) = C_∞ + a h^p through three grids h1 > h2 > h3:
 * solve (C1 − C2)/(C2 − C3) = (h1^p − h2^p)/(h2^p − h3^p) by bisection. */
static double observed_order(const double h[3], const double c[3])
{
    double target = (c[0] - c[1]) / (c[1] - c[2]), lo = 0.05, hi = 8.0;
    for (int it = 0; it < 200; it++) {
        double p = 0.5 * (lo + hi);
        double r = (pow(h[0], p) - pow(h[1], p)) / (pow(h[1], p) - pow(h[2], p));
        /* r grows with p for h1 > h2 > h3 */
        if (r < target)
            lo = p;
        else
            hi = p;
    }
    return 0.5 * (lo + hi);
}

static void test_sphere_drag_re40(void **state)
{
    (void)state;
    const double cd_ref = clift_cd(RE);
    const int grids[3] = {32, 48, 64};
    const int ngrids = SLOW_BUILD ? 2 : 3;
    const double T = SLOW_BUILD ? 4.0 : 5.0, steady_tol = SLOW_BUILD ? 5e-3 : 2e-3;
    drag_run runs[3];
    double h[3], c[3], err_prev = INFINITY;
    for (int g = 0; g < ngrids; g++) {
        run_drag(grids[g], 4.0, T, &runs[g]);
        h[g] = 4.0 / grids[g];
        c[g] = runs[g].cd;
        double e = c[g] / cd_ref - 1.0, drift = fabs(runs[g].cd - runs[g].cd_prev) / runs[g].cd;
        print_message("sphere Re=40 %d^3 (D = %d dx): C_D = %.4f (Clift %.4f, error %+.1f %%), "
                      "change over the last time unit %.1e, side force %.1e, mask volume %.4f, "
                      "%ld steps, %.2f s\n",
                      grids[g], grids[g] / 4, c[g], cd_ref, 100 * e, drift, runs[g].side,
                      runs[g].volume, runs[g].steps, runs[g].seconds);
        assert_true(drift < steady_tol);
        assert_true(runs[g].side < 1e-10);
        assert_true(fabs(e) < fabs(err_prev)); /* the error falls under refinement */
        err_prev = e;
    }
    if (SLOW_BUILD) {
        assert_true(fabs(err_prev) < 0.35);
        return;
    }
    assert_true(fabs(err_prev) < 0.25);
    double p = observed_order(h, c);
    double c_inf = c[2] - (c[1] - c[2]) / (pow(h[1] / h[2], p) - 1.0);
    double c_inf1 = c[2] - (c[1] - c[2]) / (h[1] / h[2] - 1.0); /* p = 1 */
    /* Blockage factor at D = 8 dx: the same cell in a box twice as wide. */
    drag_run wide;
    run_drag(64, 8.0, T, &wide);
    double beta = wide.cd / runs[0].cd;
    double cd_corr = beta * c_inf, cd_corr1 = beta * c_inf1;
    print_message("observed order %.2f; extrapolated C_D %.4f (p = 1: %.4f); blockage factor "
                  "C_D(8D)/C_D(4D) = %.4f (%.2f s); corrected C_D %.4f (p = 1: %.4f), error "
                  "%+.1f %% (%+.1f %%)\n",
                  p, c_inf, c_inf1, beta, wide.seconds, cd_corr, cd_corr1,
                  100 * (cd_corr / cd_ref - 1), 100 * (cd_corr1 / cd_ref - 1));
    assert_true(p > 0.5 && p < 2.5);
    assert_true(fabs(cd_corr / cd_ref - 1.0) < 0.06);
    assert_true(fabs(cd_corr1 / cd_ref - 1.0) < 0.06);
}

/* Mask geometry. A sphere's smoothed mask has the volume
 *   V = (4π/3) R³ [1 + (3 − 24/π²)(h/R)²]
 * (integrating ½(1 − sin(π d/2h)) over the shell |r − R| < h), which the
 * grid sum reproduces to O(Δx²) of the C¹ profile: tolerance 0.3 %. Its
 * centroid is the centre (to 1e-3 Δx for a centre off the grid points).
 * A rotated ellipsoid: volume (4π/3) a b c to O((h/a_min)²) — with
 * h = 0.5 Δx = 0.042 and a_min = 0.3, within 2 % — and centroid at the
 * centre to 0.02 Δx (its edge is only Δx wide, so the grid samples it
 * more coarsely than the sphere's). A static part in fluid at rest feels
 * no force. */
static void test_ellipsoid_mask(void **state)
{
    (void)state;
    ft_ns_options o;
    ft_ns_options_default(&o);
    o.n[0] = o.n[1] = o.n[2] = 48;
    for (int a = 0; a < 3; a++)
        o.length[a] = 4.0;
    ft_ns_solver *s = NULL;
    ft_error err;
    assert_int_equal(ft_ns_create(&o, &s, &err), FT_OK);
    const double dx = 4.0 / 48;
    ft_ns_ellipsoid sph, ell;
    memset(&sph, 0, sizeof sph);
    memset(&ell, 0, sizeof ell);
    const double c0[3] = {1.23, 1.31, 1.17}, c1[3] = {2.71, 2.64, 2.58};
    for (int a = 0; a < 3; a++) {
        sph.center[a] = c0[a];
        sph.semi_axes[a] = 0.5;
        ell.center[a] = c1[a];
    }
    sph.smoothing = dx;
    ell.semi_axes[0] = 0.8;
    ell.semi_axes[1] = 0.4;
    ell.semi_axes[2] = 0.3;
    double ang = M_PI / 6; /* 30° about z, then the rows are the body axes */
    double axes[3][3] = {{cos(ang), sin(ang), 0}, {-sin(ang), cos(ang), 0}, {0, 0, 1}};
    memcpy(ell.axes, axes, sizeof axes);
    ell.smoothing = 0.5 * dx;
    int is, ie;
    assert_int_equal(ft_ns_add_ellipsoid(s, &sph, &is, &err), FT_OK);
    assert_int_equal(ft_ns_add_ellipsoid(s, &ell, &ie, &err), FT_OK);
    assert_int_equal(ft_ns_part_count(s), 2);
    assert_int_equal(ft_ns_step(s, 0.0, &err), FT_OK);
    ft_ns_loads ls, le;
    assert_int_equal(ft_ns_part_loads(s, is, &ls, &err), FT_OK);
    assert_int_equal(ft_ns_part_loads(s, ie, &le, &err), FT_OK);
    double hr = dx / 0.5;
    double v_sph = 4.0 * M_PI / 3.0 * 0.125 * (1.0 + (3.0 - 24.0 / (M_PI * M_PI)) * hr * hr);
    double v_ell = 4.0 * M_PI / 3.0 * 0.8 * 0.4 * 0.3;
    double dc_s = 0.0, dc_e = 0.0, f = 0.0;
    for (int a = 0; a < 3; a++) {
        dc_s = fmax(dc_s, fabs(ls.centroid[a] - c0[a]));
        dc_e = fmax(dc_e, fabs(le.centroid[a] - c1[a]));
        f = fmax(f, fmax(fabs(ls.force[a]), fabs(le.force[a])));
    }
    print_message("sphere mask: volume %.5f vs %.5f (%+.2e), centroid off by %.1e dx; ellipsoid: "
                  "volume %.5f vs %.5f (%+.2e), centroid off by %.1e dx; max |F| %.1e\n",
                  ls.volume, v_sph, ls.volume / v_sph - 1, dc_s / dx, le.volume, v_ell,
                  le.volume / v_ell - 1, dc_e / dx, f);
    assert_true(fabs(ls.volume / v_sph - 1.0) < 3e-3);
    assert_true(dc_s < 1e-3 * dx);
    assert_true(fabs(le.volume / v_ell - 1.0) < 2e-2);
    assert_true(dc_e < 2e-2 * dx);
    assert_true(f < 1e-12);
    ft_ns_destroy(&s);
}

/* Torque on a sphere spinning at Ω about z in fluid at rest, Stokes
 * regime (Re_Ω = Ω R²/ν = 0.25): M = −8π ν R³ Ω (Lamb), ρ = 1. Checks the
 * moment's sign and arm (u_s = Ω × (x − c), M about the centre), the
 * symmetry (no force, no M_x, M_y) and the power P = −M·Ω > 0 the sphere
 * spends on the fluid. The magnitude carries the same first-order
 * resolution error as the drag (the smoothed, penalized body acts ~0.3 Δx
 * larger, and M ∝ R³): measured +35 % (24³, D = 6 Δx) and +25 % (32³),
 * falling with Δx; the periodic images of a rotlet change M by
 * O((R/L)³) ~ 0.2 %. Tolerance: within 40 % at 32³ and falling. */
static double spinning_torque(int n, double *side, double *power)
{
    ft_ns_options o;
    ft_ns_options_default(&o);
    o.n[0] = o.n[1] = o.n[2] = n;
    for (int a = 0; a < 3; a++)
        o.length[a] = 4.0;
    const double dx = 4.0 / n;
    o.nu = 1.0;
    o.c_eta = 0.04 * dx * dx / o.nu; /* K = 0.2 as for the drag */
    o.threads = 2;
    ft_ns_solver *s = NULL;
    ft_error err;
    assert_int_equal(ft_ns_create(&o, &s, &err), FT_OK);
    ft_ns_ellipsoid e;
    memset(&e, 0, sizeof e);
    for (int a = 0; a < 3; a++) {
        e.center[a] = 2.0;
        e.semi_axes[a] = 0.5;
    }
    e.smoothing = dx;
    e.omega[2] = 1.0;
    int id;
    assert_int_equal(ft_ns_add_ellipsoid(s, &e, &id, &err), FT_OK);
    if (ft_ns_advance(s, 0.5, 0, NULL, &err) != FT_OK)
        fail_msg("advance: %s", err.message);
    ft_ns_loads l;
    assert_int_equal(ft_ns_part_loads(s, id, &l, &err), FT_OK);
    *side = fmax(fmax(fabs(l.moment[0]), fabs(l.moment[1])),
                 fmax(fabs(l.force[0]), fmax(fabs(l.force[1]), fabs(l.force[2]))));
    *power = -l.moment[2] * e.omega[2];
    ft_ns_destroy(&s);
    return l.moment[2];
}

static void test_spinning_sphere_torque(void **state)
{
    (void)state;
    const double stokes = -8.0 * M_PI * 1.0 * 0.125 * 1.0;
    double side24, side32, p24, p32;
    double m24 = spinning_torque(24, &side24, &p24), m32 = spinning_torque(32, &side32, &p32);
    print_message("spinning sphere: M_z / (-8 pi nu R^3 Omega) = %.4f (24^3), %.4f (32^3); "
                  "other components %.1e %.1e; power %.3f %.3f\n",
                  m24 / stokes, m32 / stokes, side24, side32, p24, p32);
    assert_true(m24 < 0.0 && m32 < 0.0 && p24 > 0.0 && p32 > 0.0);
    assert_true(fabs(m32 / stokes - 1.0) < fabs(m24 / stokes - 1.0));
    assert_true(fabs(m32 / stokes - 1.0) < 0.4);
    assert_true(side24 < 1e-10 && side32 < 1e-10);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ellipsoid_mask),
        cmocka_unit_test(test_spinning_sphere_torque),
        cmocka_unit_test(test_sphere_drag_re40),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
