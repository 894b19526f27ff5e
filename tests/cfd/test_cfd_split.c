/* Pressure/viscous split of the loads (flaptrim/ns_io.h, src/cfd/surface_split.c,
 * docs/theory.md §9 "Pressure and viscous loads") on a fixed sphere in a
 * uniform stream, the set-up of tests/cfd/test_cfd_sphere.c (D = U = 1, box
 * 4 D, sponge 0.5 D, mask edge h = Δx, C_η = (K Δx)²/ν), 1 thread:
 *
 *  - the sum F_p + F_v of the surface integrals (taken on the outer level
 *    surface of the mask, surface_split.c) agrees with the solver's own
 *    (penalization) drag up to the momentum of the fluid that crosses the
 *    smoothed surface, which shrinks with the layer width: the difference
 *    must fall from 32³ to 48³ and stay under the bounds measured below;
 *  - the split itself against the sphere's known one. In Stokes flow
 *    (Re → 0) the pressure drag is exactly 1/3 of the total (Stokes 1851;
 *    Batchelor 1967 §4.9: 2πμUa of 6πμUa). With inertia the pressure
 *    share grows; at Re = 40 the computed steady axisymmetric flows of
 *    Le Clair, Hamielec & Pruppacher (1970, J. Atmos. Sci. 27, 308) as
 *    summarised by Clift, Grace & Weber (1978, ch. 5) put it near
 *    0.45–0.5 of the total. Here a Re = 0.5 run gives the low-Re end and
 *    a Re = 40 run the other; the smoothed, penalized sphere acts larger
 *    than D (test_cfd_sphere.c: C_D high by 32 % at D = 8 Δx) and the
 *    periodic images 4 D apart block the flow, which both shift the
 *    split, so the tolerances below are the measured spread, stated
 *    where they are checked;
 *  - the densities themselves: f_p and f_v of a Taylor–Green vortex
 *    against their analytic values (spectral: round-off), which checks
 *    the pressure gradient and the Laplacian independently of any mask.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cfd_fixtures.h"
#include "flaptrim/ns_io.h"

/* Tolerances from the runs below (measured, 1 thread, this build):
 *  - F_p + F_v against the penalization drag: Re = 40 −12.0 % at 32³,
 *    −10.0 % at 48³; Re = 0.5 −4.2 % at 32³. The remainder is the
 *    momentum of the fluid crossing the mask's support, ∫ (u·∇)u dV over
 *    it (the smoothed, penalized surface is not impermeable; the identity
 *    in surface_split.c), hence larger with inertia and falling with Δx:
 *    bounds 12 % at 48³ (Re = 40) and 6 % (Re = 0.5), and the fall.
 *  - the pressure share F_p / (F_p + F_v): Re = 0.5 0.344 against Stokes'
 *    1/3 (+3 %: the O(Re) inertia and the periodic images), window
 *    [0.30, 0.37]; Re = 40 0.571 at 32³ and 0.515 at 48³, falling toward
 *    the published 0.45–0.5 as the smoothed sphere's effective diameter
 *    approaches D: window [0.45, 0.56] at 48³ and the fall. */
#define SUM_TOL_48 0.12
#define SUM_TOL_LOW 0.06
#define SHARE40_LO 0.45
#define SHARE40_HI 0.56
#define SHARE0_LO 0.30
#define SHARE0_HI 0.37

typedef struct {
    double f_penal, f_p, f_v; /* drag components (x) */
    double side;              /* max |F_y|, |F_z| of p + v over F_x */
    double drift;             /* relative change of the drag over the last time unit */
    double p_power;           /* |P_p| + |P_v| (a fixed body spends none) */
} split_run;

static void density(ft_ns_solver *s, int np, double *buf, split_run *r, int id, int last)
{
    double *fp[3] = {buf, buf + np, buf + 2 * (size_t)np};
    double *fv[3] = {buf + 3 * (size_t)np, buf + 4 * (size_t)np, buf + 5 * (size_t)np};
    ft_error err;
    if (ft_ns_split_density(s, fp, fv, &err) != FT_OK)
        fail_msg("split_density: %s", err.message);
    ft_ns_split_loads sl;
    assert_int_equal(ft_ns_part_split(s, id, (const double *const *)fp,
                                      (const double *const *)fv, &sl, &err),
                     FT_OK);
    ft_ns_loads l;
    assert_int_equal(ft_ns_part_loads(s, id, &l, &err), FT_OK);
    if (!last) {
        r->drift = l.force_penal[0];
        return;
    }
    r->drift = fabs(l.force_penal[0] - r->drift) / fabs(l.force_penal[0]);
    r->f_penal = l.force_penal[0];
    r->f_p = sl.force_pressure[0];
    r->f_v = sl.force_viscous[0];
    r->side = fmax(fabs(sl.force_pressure[1] + sl.force_viscous[1]),
                   fabs(sl.force_pressure[2] + sl.force_viscous[2])) /
              fabs(r->f_p + r->f_v);
    r->p_power = fabs(sl.power_pressure) + fabs(sl.power_viscous);
}

/* Steady flow past the sphere on an n³ grid at Reynolds number re. */
static void run_split(int n, double re, double K, double T, split_run *r)
{
    int id;
    ft_ns_solver *s = cfd_sphere_solver(n, 4.0, re, K, 1, &id);
    ft_error err;
    int np = n * n * n;
    double *buf = malloc(6 * (size_t)np * sizeof *buf);
    assert_non_null(buf);
    if (ft_ns_advance(s, T - 1.0, 0, NULL, &err) != FT_OK)
        fail_msg("advance: %s", err.message);
    density(s, np, buf, r, id, 0);
    if (ft_ns_advance(s, T, 0, NULL, &err) != FT_OK)
        fail_msg("advance: %s", err.message);
    density(s, np, buf, r, id, 1);
    free(buf);
    ft_ns_destroy(&s);
}

static void report(const char *what, int n, double re, const split_run *r)
{
    double sum = r->f_p + r->f_v;
    print_message("%s Re = %g, %d^3: penalization drag %.5f, pressure %.5f + viscous %.5f = "
                  "%.5f (%+.2f %% of the penalization drag); pressure share %.3f; steady to "
                  "%.1e; side %.1e; power %.1e\n",
                  what, re, n, r->f_penal, r->f_p, r->f_v, sum,
                  100.0 * (sum / r->f_penal - 1.0), r->f_p / sum, r->drift, r->side, r->p_power);
}

static void test_sphere_re40(void **state)
{
    (void)state;
    split_run a, b;
    run_split(32, 40.0, 0.2, 4.0, &a);
    report("sphere", 32, 40.0, &a);
    run_split(48, 40.0, 0.2, 4.0, &b);
    report("sphere", 48, 40.0, &b);
    for (int g = 0; g < 2; g++) {
        const split_run *r = g ? &b : &a;
        assert_true(r->drift < 5e-3);
        assert_true(r->side < 1e-8);
        assert_true(r->p_power < 1e-12); /* a fixed body does no work */
    }
    double da = fabs((a.f_p + a.f_v) / a.f_penal - 1.0);
    double db = fabs((b.f_p + b.f_v) / b.f_penal - 1.0);
    /* measured: see docs/theory.md §9 */
    assert_true(db < da);
    assert_true(db < SUM_TOL_48);
    double share = b.f_p / (b.f_p + b.f_v), share32 = a.f_p / (a.f_p + a.f_v);
    assert_true(share > SHARE40_LO && share < SHARE40_HI);
    assert_true(share < share32);
}

static void test_sphere_low_re(void **state)
{
    (void)state;
    split_run r;
    run_split(32, 0.5, 0.5, 3.0, &r);
    report("sphere", 32, 0.5, &r);
    assert_true(r.drift < 5e-3);
    assert_true(fabs((r.f_p + r.f_v) / r.f_penal - 1.0) < SUM_TOL_LOW);
    double share = r.f_p / (r.f_p + r.f_v);
    assert_true(share > SHARE0_LO && share < SHARE0_HI);
}

/* Taylor–Green: u = sin x cos y cos z, v = −cos x sin y cos z, w = 0 with
 * p = (cos 2x + cos 2y)(cos 2z + 2)/16 (docs/theory.md §9): f_p = −∇p,
 * f_v = ν∇²u = −3ν u, no parts. */
static void tg(void *ctx, const double x[3], double u[3])
{
    (void)ctx;
    u[0] = sin(x[0]) * cos(x[1]) * cos(x[2]);
    u[1] = -cos(x[0]) * sin(x[1]) * cos(x[2]);
    u[2] = 0.0;
}

static void test_taylor_green_densities(void **state)
{
    (void)state;
    ft_ns_options o;
    ft_ns_options_default(&o);
    const int n = 32;
    o.n[0] = o.n[1] = o.n[2] = n;
    o.nu = 0.05;
    ft_ns_solver *s = NULL;
    ft_error err;
    assert_int_equal(ft_ns_create(&o, &s, &err), FT_OK);
    assert_int_equal(ft_ns_set_velocity(s, tg, NULL, &err), FT_OK);
    size_t np = (size_t)n * n * n;
    double *buf = malloc(6 * np * sizeof *buf);
    assert_non_null(buf);
    double *fp[3] = {buf, buf + np, buf + 2 * np}, *fv[3] = {buf + 3 * np, buf + 4 * np, buf + 5 * np};
    assert_int_equal(ft_ns_split_density(s, fp, fv, &err), FT_OK);
    const double h = 2.0 * M_PI / n;
    double ep = 0.0, ev = 0.0;
    for (int k = 0; k < n; k++)
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++) {
                double x[3] = {i * h, j * h, k * h}, u[3];
                size_t g = ((size_t)k * n + j) * n + i;
                /* −∇p */
                double c2z = cos(2 * x[2]) + 2.0, s2 = cos(2 * x[0]) + cos(2 * x[1]);
                double gp[3] = {2 * sin(2 * x[0]) * c2z / 16, 2 * sin(2 * x[1]) * c2z / 16,
                                2 * sin(2 * x[2]) * s2 / 16};
                tg(NULL, x, u);
                for (int c = 0; c < 3; c++) {
                    ep = fmax(ep, fabs(fp[c][g] - gp[c]));
                    ev = fmax(ev, fabs(fv[c][g] + 3.0 * o.nu * u[c]));
                }
            }
    print_message("Taylor-Green 32^3: max |f_p - (-grad p)| = %.1e, max |f_v - nu lap u| = %.1e\n",
                  ep, ev);
    assert_true(ep < 1e-13);
    assert_true(ev < 1e-14);
    free(buf);
    ft_ns_destroy(&s);
}

/* A flapping wing: the strips of ft_cfd_wing_span_split add up to the
 * part's ft_ns_part_split (the same points, summed in another order:
 * round-off), and a non-wing part is refused. */
static void test_wing_strips_add_up(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    const int n = 32;
    ft_ns_solver *s = cfd_wing_box(n, 3.0);
    ft_error err;
    ft_cfd_wing w = cfd_wing_desc(&fx, FT_WING_RIGHT, 3.0 / n); /* mid-stroke */
    int id;
    assert_int_equal(ft_cfd_add_wing(s, &w, &id, &err), FT_OK);
    ft_ns_ellipsoid e;
    memset(&e, 0, sizeof e);
    for (int a = 0; a < 3; a++) {
        e.center[a] = 1.5;
        e.semi_axes[a] = 0.15;
    }
    int body;
    assert_int_equal(ft_ns_add_ellipsoid(s, &e, &body, &err), FT_OK);
    for (int step = 0; step < 20; step++)
        assert_int_equal(ft_ns_step(s, 0.0, &err), FT_OK);
    size_t np = (size_t)n * n * n;
    double *buf = malloc(6 * np * sizeof *buf);
    assert_non_null(buf);
    double *fp[3] = {buf, buf + np, buf + 2 * np}, *fv[3] = {buf + 3 * np, buf + 4 * np, buf + 5 * np};
    assert_int_equal(ft_ns_split_density(s, fp, fv, &err), FT_OK);
    enum { NB = 12 };
    ft_ns_split_loads strips[NB], whole;
    const double *const *cp = (const double *const *)fp, *const *cv = (const double *const *)fv;
    assert_int_equal(ft_cfd_wing_span_split(s, id, cp, cv, NB, strips, &err), FT_OK);
    assert_int_equal(ft_ns_part_split(s, id, cp, cv, &whole, &err), FT_OK);
    const double *wv = (const double *)&whole;
    double sum[8] = {0}, scale = 0.0;
    for (int j = 0; j < NB; j++)
        for (int v = 0; v < 8; v++)
            sum[v] += ((const double *)&strips[j])[v];
    for (int v = 0; v < 8; v++)
        scale = fmax(scale, fabs(wv[v]));
    print_message("wing at mid-stroke: F_p = (%.3e, %.3e, %.3e), F_v = (%.3e, %.3e, %.3e), "
                  "P_p = %.3e, P_v = %.3e\n",
                  wv[0], wv[1], wv[2], wv[3], wv[4], wv[5], wv[6], wv[7]);
    assert_true(scale > 0.0 && isfinite(scale));
    for (int v = 0; v < 8; v++)
        if (fabs(sum[v] - wv[v]) > 1e-12 * scale)
            fail_msg("value %d: strips %.17g, part %.17g", v, sum[v], wv[v]);
    assert_int_equal(ft_cfd_wing_span_split(s, body, cp, cv, NB, strips, &err), FT_EINVAL);
    free(buf);
    ft_ns_destroy(&s);
}

/* The CFD model's split at the span phases (32³, one cycle of the
 * baseline hover): finite, the strips' pressure force dominating the
 * vertical force at mid-stroke (a plate at 40° incidence: lift from the
 * pressure difference, friction along the plate), and the wings spending
 * power on the fluid through both parts over the cycle. */
static void test_model_split(void **state)
{
    (void)state;
    fixture fx;
    ft_cfd_options o = cfd_options(32, 1, 1);
    cfd_model_run mr;
    cfd_model_run_baseline(&o, 20, &fx, &mr);
    const ft_cfd_run *r = mr.r;
    assert_non_null(r);
    assert_non_null(r->split_F);
    const int nb = r->span_bins;
    double pp = 0.0, pv = 0.0;
    for (int k = 0; k < r->span_phases; k++) {
        double fz[2] = {0, 0}; /* right wing, pressure and viscous */
        for (int j = 0; j < nb; j++) {
            const double *F = &r->split_F[((size_t)(k * 2) * nb + j) * 6];
            const double *P = &r->split_P[((size_t)(k * 2) * nb + j) * 2];
            for (int c = 0; c < 6; c++)
                assert_true(isfinite(F[c]));
            fz[0] += F[2];
            fz[1] += F[5];
            pp += P[0];
            pv += P[1];
        }
        print_message("phase %d/8: right wing -Fz pressure %.3e, viscous %.3e (N/m summed)\n", k,
                      -fz[0], -fz[1]);
        if (k == 2 || k == 6)
            assert_true(fabs(fz[0]) > 3.0 * fabs(fz[1]));
    }
    print_message("cycle sums of the power per span: pressure %.3e, viscous %.3e\n", pp, pv);
    assert_true(pp > 0.0 && pv > 0.0);
    cfd_model_run_free(&mr);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_taylor_green_densities),
        cmocka_unit_test(test_wing_strips_add_up),
        cmocka_unit_test(test_model_split),
        cmocka_unit_test(test_sphere_low_re),
        cmocka_unit_test(test_sphere_re40),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
