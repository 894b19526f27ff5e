/* Wing planforms (moments of area, chord tables, validation) and the
 * vehicle's mass properties (flaptrim/vehicle.h).
 *
 * References used here, independent of src/model/planform.c:
 *  - closed forms for the rectangle, the triangle and the ellipse;
 *  - a composite Simpson rule on ft_planform_chord(), written below, with
 *    Richardson extrapolation for the square-root tips (see ref_moment()).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "flaptrim/vehicle.h"

/* Documented accuracy of ft_planform_init()/ft_planform_moment(): relative
 * ~1e-12 (flaptrim/vehicle.h). Tolerances against exact references use it;
 * closed forms themselves are evaluated to a few ulp. */
#define QUAD_REL 1e-12

static void assert_rel_at(double got, double want, double rel, const char *what,
                          const char *file, int line)
{
    double d = fabs(got - want), s = fmax(fabs(want), 1e-300);
    if (!(d <= rel * s)) {
        print_error("%s: got %.17g, want %.17g, rel diff %.3e > %.1e\n", what, got, want,
                    d / s, rel);
        _fail(file, line);
    }
}
#define assert_rel(got, want, rel, what) assert_rel_at(got, want, rel, what, __FILE__, __LINE__)

static ft_wing_spec make_spec(ft_planform_kind kind, double R, double r0, double AR)
{
    ft_wing_spec s;
    memset(&s, 0, sizeof s);
    s.kind = kind;
    s.length = R;
    s.root_offset = r0;
    s.aspect_ratio = AR;
    s.pitch_axis = 0.25;
    return s;
}

static ft_wing_spec make_table(double R, double r0, double AR, int n, const double *eta,
                               const double *chord)
{
    ft_wing_spec s = make_spec(FT_PLANFORM_TABLE, R, r0, AR);
    s.table_n = n;
    for (int i = 0; i < n; i++) {
        s.table_eta[i] = eta[i];
        s.table_chord[i] = chord[i];
    }
    return s;
}

static ft_planform init_ok(const ft_wing_spec *s)
{
    ft_planform pf;
    ft_error err;
    memset(&pf, 0, sizeof pf);
    ft_status st = ft_planform_init(s, &pf, &err);
    if (st != FT_OK)
        fail_msg("ft_planform_init failed: %s", err.message);
    return pf;
}

/* Neumaier-compensated composite Simpson rule for \int_{r0}^{R} c(r) r^k dr
 * on n (even) panels; the last node is exactly R so c(R) is sampled. The
 * compensated sum keeps the rounding error at a few ulp for 2^18 terms. */
static double simpson_moment(const ft_planform *pf, int k, long n)
{
    double r0 = pf->spec.root_offset, R = pf->spec.length, L = R - r0;
    double sum = 0.0, comp = 0.0;
    for (long i = 0; i <= n; i++) {
        double r = (i == n) ? R : r0 + (double)i * L / (double)n;
        double w = (i == 0 || i == n) ? 1.0 : ((i & 1) ? 4.0 : 2.0);
        double x = w * ft_planform_chord(pf, r) * pow(r, k);
        double t = sum + x;
        comp += (fabs(sum) >= fabs(x)) ? (sum - t) + x : (x - t) + sum;
        sum = t;
    }
    return (sum + comp) * (L / (double)n) / 3.0;
}

/* Reference moment. Simpson's rule is O(h^4) for smooth integrands, but
 * the built-in outlines close with c ~ sqrt(R - r) (the ellipse also opens
 * with sqrt(r - r0)); the end panels then give an error expansion
 *   E(h) = a h^{3/2} + b h^{5/2} + O(h^4)
 * (measured: the plain error falls by 2^{1.5} = 2.83 per halving of h,
 * about 4e-9 relative at 2^18 panels). Richardson extrapolation with
 * q = 2^{3/2} removes the h^{3/2} term; the h^{5/2} remainder at n = 2^18 is
 * ~1e-14 relative (it falls by 4^{2.5} = 32 per 4x in n: 8e-13 at 2^16,
 * 2.5e-14 at 2^18 measured for all built-in shapes). For polynomial chords
 * (rectangle, tables with kinks on even nodes) both rules are exact to
 * rounding and so is the extrapolation. */
enum { REF_PANELS = 1 << 18 };
static double ref_moment(const ft_planform *pf, int k)
{
    const double q = pow(2.0, 1.5);
    double coarse = simpson_moment(pf, k, REF_PANELS / 2);
    double fine = simpson_moment(pf, k, REF_PANELS);
    return (q * fine - coarse) / (q - 1.0);
}
/* Tolerance against ref_moment(): the library's 1e-12 plus the reference's
 * own ~1e-14 residual, doubled for margin. */
#define REF_REL 2e-12

/* r^_k from a moment: (M_k / (S R^k))^{1/k}. */
static double rhat(double Mk, double S, double R, int k)
{
    return pow(Mk / (S * pow(R, k)), 1.0 / k);
}

static void check_rhats(const ft_planform *pf, const double M[4], double rel)
{
    double S = pf->area, R = pf->spec.length;
    assert_rel(pf->r1_hat, rhat(M[1], S, R, 1), rel, "r1_hat");
    assert_rel(pf->r2_hat, rhat(M[2], S, R, 2), rel, "r2_hat");
    assert_rel(pf->r3_hat, rhat(M[3], S, R, 3), rel, "r3_hat");
}

/* ------------------------------------------------------------- rectangle */

/* c = S / (R - r0), \int c r^k dr = c (R^{k+1} - r0^{k+1}) / (k + 1). */
static void test_rectangle_closed_form(void **state)
{
    const double R0[] = {0.0, 0.002, 0.015, 0.04};
    for (size_t i = 0; i < sizeof R0 / sizeof *R0; i++) {
        double R = 0.05, r0 = R0[i], AR = 3.3;
        ft_wing_spec s = make_spec(FT_PLANFORM_RECTANGLE, R, r0, AR);
        ft_planform pf = init_ok(&s);
        double S = R * R / AR, c = S / (R - r0);
        assert_rel(pf.area, S, 4e-16, "area");
        assert_rel(pf.mean_chord, R / AR, 4e-16, "mean chord");
        assert_rel(pf.max_chord, c, 1e-14, "max chord");
        double M[4];
        for (int k = 0; k <= 3; k++) {
            M[k] = c * (pow(R, k + 1) - pow(r0, k + 1)) / (k + 1);
            assert_rel(ft_planform_moment(&pf, k), M[k], QUAD_REL, "rectangle moment");
        }
        check_rhats(&pf, M, QUAD_REL);
        /* constant chord on the closed interval [r0, R] */
        for (int j = 0; j <= 10; j++) {
            double r = (j == 10) ? R : r0 + j * (R - r0) / 10.0;
            assert_rel(ft_planform_chord(&pf, r), c, 1e-14, "rectangle chord");
        }
        if (r0 == 0.0) {
            /* r^_1 = 1/2, r^_2 = 1/sqrt(3), r^_3 = 4^{-1/3} */
            assert_rel(pf.r1_hat, 0.5, QUAD_REL, "r1");
            assert_rel(pf.r2_hat, sqrt(1.0 / 3.0), QUAD_REL, "r2");
            assert_rel(pf.r3_hat, cbrt(0.25), QUAD_REL, "r3");
        }
    }
}

/* --------------------------------------------------------------- ellipse */

/* Ellipse on [r0, R], L = R - r0: c ∝ sqrt(eta (1 - eta)). With the Beta
 * integrals \int_0^1 eta^j sqrt(eta(1-eta)) d eta = B(j + 3/2, 3/2):
 * pi/8, pi/16, 5 pi/128, 7 pi/256 for j = 0..3, the chord-weighted means
 * of r = r0 + eta L are
 *   E[r]   = r0 + L/2
 *   E[r^2] = r0^2 + r0 L + 5 L^2 / 16
 *   E[r^3] = r0^3 + 3/2 r0^2 L + 15/16 r0 L^2 + 7/32 L^3
 * and M_k = S E[r^k]. For r0 = 0: r^_1 = 1/2, r^_2 = sqrt(5/16),
 * r^_3 = (7/32)^{1/3}. The widest chord, at mid-span, is 4 S / (pi L). */
static void test_ellipse_closed_form(void **state)
{
    const double R0[] = {0.0, 0.004, 0.02};
    for (size_t i = 0; i < sizeof R0 / sizeof *R0; i++) {
        double R = 0.04, r0 = R0[i], AR = 4.1, L = R - r0;
        ft_wing_spec s = make_spec(FT_PLANFORM_ELLIPSE, R, r0, AR);
        ft_planform pf = init_ok(&s);
        double S = R * R / AR;
        double E[4] = {1.0, r0 + 0.5 * L, r0 * r0 + r0 * L + 5.0 / 16.0 * L * L,
                       r0 * r0 * r0 + 1.5 * r0 * r0 * L + 15.0 / 16.0 * r0 * L * L +
                           7.0 / 32.0 * L * L * L};
        double M[4];
        for (int k = 0; k <= 3; k++) {
            M[k] = S * E[k];
            assert_rel(ft_planform_moment(&pf, k), M[k], QUAD_REL, "ellipse moment (closed)");
            assert_rel(ft_planform_moment(&pf, k), ref_moment(&pf, k), REF_REL,
                       "ellipse moment (Simpson)");
        }
        check_rhats(&pf, M, QUAD_REL);
        if (r0 == 0.0) {
            assert_rel(pf.r1_hat, 0.5, QUAD_REL, "ellipse r1");
            assert_rel(pf.r2_hat, sqrt(5.0 / 16.0), QUAD_REL, "ellipse r2");
            assert_rel(pf.r3_hat, cbrt(7.0 / 32.0), QUAD_REL, "ellipse r3");
        }
        double cmax = 4.0 * S / (M_PI * L);
        assert_rel(ft_planform_chord(&pf, r0 + 0.5 * L), cmax, QUAD_REL, "ellipse mid chord");
        assert_rel(pf.max_chord, cmax, QUAD_REL, "ellipse max chord");
        /* elliptic shape: c(eta) / c_max = 2 sqrt(eta (1 - eta)) */
        for (int j = 1; j < 20; j++) {
            double eta = j / 20.0;
            assert_rel(ft_planform_chord(&pf, r0 + eta * L), cmax * 2.0 * sqrt(eta * (1.0 - eta)),
                       QUAD_REL, "ellipse chord");
        }
        /* closes at both ends */
        assert_true(ft_planform_chord(&pf, r0) <= 1e-12 * cmax);
        assert_true(ft_planform_chord(&pf, R) <= 1e-12 * cmax);
    }
}

/* ----------------------------------------------------- insect outlines */

/* Drosophila and blowfly outlines against the independent Simpson
 * reference (square-root tip handled by the extrapolation, REF_REL). */
static void test_insect_moments_vs_simpson(void **state)
{
    const ft_planform_kind kinds[] = {FT_PLANFORM_DROSOPHILA, FT_PLANFORM_BLOWFLY};
    const double R0[] = {0.0, 0.0007, 0.003};
    for (size_t a = 0; a < 2; a++)
        for (size_t b = 0; b < sizeof R0 / sizeof *R0; b++) {
            ft_wing_spec s = make_spec(kinds[a], 0.0125, R0[b], 3.0);
            ft_planform pf = init_ok(&s);
            double M[4];
            for (int k = 0; k <= 3; k++) {
                M[k] = ref_moment(&pf, k);
                assert_rel(ft_planform_moment(&pf, k), M[k], REF_REL, "insect moment");
            }
            /* zeroth moment is the area the aspect ratio fixes */
            assert_rel(M[0], pf.area, REF_REL, "insect area by Simpson");
            check_rhats(&pf, M, REF_REL);
            /* finite root chord, tip closes */
            assert_true(ft_planform_chord(&pf, s.root_offset) > 0.05 * pf.max_chord);
            assert_true(ft_planform_chord(&pf, s.length) <= 1e-12 * pf.max_chord);
        }
    /* the blowfly outline carries its chord further outboard */
    ft_wing_spec sd = make_spec(FT_PLANFORM_DROSOPHILA, 0.01, 0.0, 3.0);
    ft_wing_spec sb = make_spec(FT_PLANFORM_BLOWFLY, 0.01, 0.0, 3.0);
    ft_planform pd = init_ok(&sd), pb = init_ok(&sb);
    assert_true(pb.r1_hat > pd.r1_hat);
    assert_true(pb.r2_hat > pd.r2_hat);
}

/* ---------------------------------------------------------------- tables */

/* Constant table == rectangle (to the quadrature accuracy). */
static void test_constant_table_is_rectangle(void **state)
{
    const double eta[] = {0.0, 0.25, 0.3, 0.7, 1.0};
    const double chord[] = {0.37, 0.37, 0.37, 0.37, 0.37};
    const double R0[] = {0.0, 0.01};
    for (size_t i = 0; i < 2; i++) {
        ft_wing_spec st = make_table(0.05, R0[i], 2.7, 5, eta, chord);
        ft_wing_spec sr = make_spec(FT_PLANFORM_RECTANGLE, 0.05, R0[i], 2.7);
        ft_planform pt = init_ok(&st), pr = init_ok(&sr);
        assert_rel(pt.area, pr.area, 4e-16, "area");
        assert_rel(pt.mean_chord, pr.mean_chord, 4e-16, "mean chord");
        assert_rel(pt.max_chord, pr.max_chord, 1e-14, "max chord");
        assert_rel(pt.r1_hat, pr.r1_hat, QUAD_REL, "r1");
        assert_rel(pt.r2_hat, pr.r2_hat, QUAD_REL, "r2");
        assert_rel(pt.r3_hat, pr.r3_hat, QUAD_REL, "r3");
        for (int k = 0; k <= 3; k++)
            assert_rel(ft_planform_moment(&pt, k), ft_planform_moment(&pr, k), QUAD_REL, "moment");
        for (int j = 0; j <= 50; j++) {
            double r = R0[i] + j * (0.05 - R0[i]) / 50.0;
            assert_rel(ft_planform_chord(&pt, r), ft_planform_chord(&pr, r), 1e-14, "chord");
        }
    }
}

/* Two-point table {1 -> 0}: a triangle with its apex at the tip.
 * c(r) = c0 (R - r) / L, c0 = 2 S / L, and
 *   M_k = (c0 / L) [R (R^{k+1} - r0^{k+1})/(k+1) - (R^{k+2} - r0^{k+2})/(k+2)];
 * for r0 = 0, r^_k^k = 2 / ((k+1)(k+2)): r^_1 = 1/3, r^_2 = 1/sqrt(6),
 * r^_3 = 10^{-1/3}. */
static void test_triangle_table(void **state)
{
    const double eta[] = {0.0, 1.0}, chord[] = {1.0, 0.0};
    const double R0[] = {0.0, 0.005, 0.02};
    for (size_t i = 0; i < sizeof R0 / sizeof *R0; i++) {
        double R = 0.05, r0 = R0[i], AR = 5.0, L = R - r0, S = R * R / AR, c0 = 2.0 * S / L;
        ft_wing_spec s = make_table(R, r0, AR, 2, eta, chord);
        ft_planform pf = init_ok(&s);
        double M[4];
        for (int k = 0; k <= 3; k++) {
            M[k] = c0 / L *
                   (R * (pow(R, k + 1) - pow(r0, k + 1)) / (k + 1) -
                    (pow(R, k + 2) - pow(r0, k + 2)) / (k + 2));
            assert_rel(ft_planform_moment(&pf, k), M[k], QUAD_REL, "triangle moment");
            assert_rel(ft_planform_moment(&pf, k), ref_moment(&pf, k), REF_REL,
                       "triangle moment (Simpson)");
        }
        check_rhats(&pf, M, QUAD_REL);
        assert_rel(pf.max_chord, c0, 1e-14, "triangle root chord");
        for (int j = 0; j <= 20; j++) {
            double r = (j == 20) ? R : r0 + j * L / 20.0;
            double want = c0 * (R - r) / L;
            assert_true(fabs(ft_planform_chord(&pf, r) - want) <= 1e-14 * c0);
        }
        if (r0 == 0.0) {
            assert_rel(pf.r1_hat, 1.0 / 3.0, QUAD_REL, "r1");
            assert_rel(pf.r2_hat, sqrt(1.0 / 6.0), QUAD_REL, "r2");
            assert_rel(pf.r3_hat, cbrt(0.1), QUAD_REL, "r3");
        }
    }
}

/* Scaling the table's chord values does not change the planform: the
 * chord is rescaled to meet the aspect ratio. */
static void test_table_scale_invariance(void **state)
{
    const double eta[] = {0.0, 0.2, 0.55, 0.9, 1.0};
    const double c1[] = {0.3, 0.8, 1.0, 0.6, 0.1};
    double c2[5];
    for (int i = 0; i < 5; i++)
        c2[i] = 17.5 * c1[i];
    ft_wing_spec s1 = make_table(0.03, 0.002, 3.4, 5, eta, c1);
    ft_wing_spec s2 = make_table(0.03, 0.002, 3.4, 5, eta, c2);
    ft_planform p1 = init_ok(&s1), p2 = init_ok(&s2);
    assert_rel(p2.r1_hat, p1.r1_hat, QUAD_REL, "r1");
    assert_rel(p2.r2_hat, p1.r2_hat, QUAD_REL, "r2");
    assert_rel(p2.r3_hat, p1.r3_hat, QUAD_REL, "r3");
    for (int j = 0; j <= 40; j++) {
        double r = 0.002 + j * 0.028 / 40.0;
        assert_true(fabs(ft_planform_chord(&p2, r) - ft_planform_chord(&p1, r)) <=
                    QUAD_REL * p1.max_chord);
    }
}

/* Simple LCG (Knuth MMIX constants), 53-bit uniform in [0, 1). */
static uint64_t lcg_state;
static double urand(void)
{
    lcg_state = lcg_state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(lcg_state >> 11) * 0x1.0p-53;
}

/* Random tables (break points on the grid j/64, so every kink lies on an
 * even Simpson node and the reference is exact to rounding): area, chord
 * normalisation, moments against Simpson, and the power-mean ordering
 * r0/R < r^_1 < r^_2 < r^_3 < 1 (Jensen's inequality for the chord-weighted
 * distribution of r, strict because it is not a point mass). */
static void test_random_tables(void **state)
{
    lcg_state = 20240611u;
    for (int trial = 0; trial < 25; trial++) {
        double eta[FT_CHORD_TABLE_MAX], chord[FT_CHORD_TABLE_MAX];
        int n = 0;
        eta[n] = 0.0;
        chord[n++] = urand();
        for (int j = 1; j < 64; j++)
            if (urand() < 0.2) {
                eta[n] = j / 64.0;
                chord[n++] = urand() < 0.1 ? 0.0 : urand();
            }
        eta[n] = 1.0;
        chord[n++] = urand() < 0.3 ? 0.0 : urand();
        double R = 0.005 + 0.1 * urand(), r0 = urand() < 0.5 ? 0.0 : 0.3 * R * urand();
        double AR = 1.5 + 8.0 * urand();
        ft_wing_spec s = make_table(R, r0, AR, n, eta, chord);
        ft_planform pf = init_ok(&s);
        double S = R * R / AR;
        assert_rel(pf.area, S, 4e-16, "table area");
        assert_rel(pf.mean_chord, R / AR, 4e-16, "table mean chord");
        double M[4];
        for (int k = 0; k <= 3; k++) {
            M[k] = ref_moment(&pf, k);
            assert_rel(ft_planform_moment(&pf, k), M[k], REF_REL, "table moment");
        }
        assert_rel(M[0], S, REF_REL, "table area by Simpson");
        check_rhats(&pf, M, REF_REL);
        assert_true(r0 / R < pf.r1_hat);
        assert_true(pf.r1_hat < pf.r2_hat);
        assert_true(pf.r2_hat < pf.r3_hat);
        assert_true(pf.r3_hat < 1.0);
        /* c(r0 + eta_i L) = chord_scale * chord_i, linear in between, and
         * chord_scale = S / (L \int s d eta) with the trapezoid sum, exact
         * for a piecewise-linear s (a few roundings per term: 1e-13). */
        double L = R - r0, integral = 0.0;
        for (int i = 0; i + 1 < n; i++)
            integral += 0.5 * (chord[i] + chord[i + 1]) * (eta[i + 1] - eta[i]);
        assert_rel(pf.chord_scale, S / (L * integral), 1e-13, "table chord scale");
        for (int i = 0; i < n; i++) {
            assert_true(fabs(ft_planform_chord(&pf, r0 + eta[i] * L) - pf.chord_scale * chord[i]) <=
                        1e-13 * pf.max_chord);
            if (i + 1 < n) {
                double em = 0.5 * (eta[i] + eta[i + 1]);
                assert_true(fabs(ft_planform_chord(&pf, r0 + em * L) -
                                 pf.chord_scale * 0.5 * (chord[i] + chord[i + 1])) <=
                            1e-13 * pf.max_chord);
            }
        }
    }
}

/* ---------------------------------------------- every shape: S, cbar, c */

static void test_area_and_mean_chord_all_shapes(void **state)
{
    const double eta[] = {0.0, 0.5, 1.0}, chord[] = {0.5, 1.0, 0.25};
    for (int kind = 0; kind < FT_PLANFORM_COUNT; kind++) {
        assert_non_null(ft_planform_name((ft_planform_kind)kind));
        const double R0[] = {0.0, 0.006};
        for (int i = 0; i < 2; i++) {
            double R = 0.03, r0 = R0[i], AR = 3.7;
            ft_wing_spec s = make_table(R, r0, AR, 3, eta, chord);
            s.kind = (ft_planform_kind)kind;
            ft_planform pf = init_ok(&s);
            /* S = R^2 / AR, cbar = S / R = R / AR (one or two roundings) */
            assert_rel(pf.area, R * R / AR, 4e-16, "S = R^2/AR");
            assert_rel(pf.mean_chord, R / AR, 4e-16, "cbar = R/AR");
            assert_rel(ft_planform_moment(&pf, 0), pf.area, QUAD_REL, "moment 0 = S");
            /* the chord the library reports integrates to S */
            assert_rel(ref_moment(&pf, 0), pf.area, REF_REL, "integral of chord = S");
            /* the spec is kept */
            assert_int_equal(pf.spec.kind, kind);
            assert_true(pf.spec.length == R && pf.spec.root_offset == r0);
            /* chord >= 0 inside; 0 outside [r0, R] (exactly: no wing there) */
            for (int j = 0; j <= 200; j++) {
                double r = r0 + j * (R - r0) / 200.0;
                assert_true(ft_planform_chord(&pf, r) >= 0.0);
            }
            /* well outside (1e-9 R, far beyond rounding in eta) */
            const double outside[] = {-R, -1e-9 * R, r0 - 1e-9 * R, R + 1e-9 * R, 1.5 * R,
                                      10.0 * R};
            for (size_t j = 0; j < sizeof outside / sizeof *outside; j++)
                if (ft_planform_chord(&pf, outside[j]) != 0.0)
                    fail_msg("%s: chord(%.17g) = %g outside [%g, %g]",
                             ft_planform_name((ft_planform_kind)kind), outside[j],
                             ft_planform_chord(&pf, outside[j]), r0, R);
        }
    }
    assert_null(ft_planform_name(FT_PLANFORM_COUNT));
}

/* max_chord is the largest chord of the planform. For a piecewise-linear
 * table the maximum sits on a table point, so it is known exactly; a fine
 * scan of c(r) must never exceed it. */
static void test_max_chord(void **state)
{
    for (int kind = 0; kind < FT_PLANFORM_TABLE; kind++) {
        ft_wing_spec s = make_spec((ft_planform_kind)kind, 0.02, 0.001, 3.0);
        ft_planform pf = init_ok(&s);
        double scan = 0.0;
        for (int j = 0; j <= 100000; j++)
            scan = fmax(scan, ft_planform_chord(&pf, 0.001 + j * 0.019 / 100000.0));
        /* the scan can only fall short of the true maximum, by O(dr^2) at a
         * smooth crest: (1e-5)^2 relative at most here */
        assert_true(scan <= pf.max_chord * (1.0 + 1e-14));
        assert_true(scan >= pf.max_chord * (1.0 - 1e-9));
    }
    /* peak of a table at eta = 1/3, between any decimal sampling grid */
    const double eta[] = {0.0, 1.0 / 3.0, 1.0}, chord[] = {0.2, 1.0, 0.2};
    ft_wing_spec s = make_table(0.02, 0.0, 3.0, 3, eta, chord);
    ft_planform pf = init_ok(&s);
    double peak = ft_planform_chord(&pf, 0.02 / 3.0);
    assert_rel(pf.max_chord, peak, 1e-14, "max_chord of a table peaking at eta = 1/3");
}

/* ------------------------------------------------------------ validation */

static void expect_reject(const ft_wing_spec *s, ft_status want, const char *what)
{
    ft_planform pf;
    ft_error err;
    memset(&err, 0, sizeof err);
    ft_status st = ft_planform_init(s, &pf, &err);
    if (st != want)
        fail_msg("%s: status %s, want %s", what, ft_status_name(st), ft_status_name(want));
    assert_int_equal(err.code, want);
    assert_true(err.message[0] != '\0');
    /* a NULL error object is accepted too */
    assert_int_equal(ft_planform_init(s, &pf, NULL), want);
}

static void test_bad_specs_rejected(void **state)
{
    const ft_wing_spec good = make_spec(FT_PLANFORM_DROSOPHILA, 0.01, 0.001, 3.0);
    ft_planform pf;
    assert_int_equal(ft_planform_init(&good, &pf, NULL), FT_OK);
    ft_wing_spec s;

    const double bad_len[] = {0.0, -0.01, NAN, INFINITY};
    for (size_t i = 0; i < 4; i++) {
        s = good;
        s.length = bad_len[i];
        s.root_offset = 0.0;
        expect_reject(&s, FT_ERANGE, "length <= 0 / non-finite");
    }
    const double bad_r0[] = {0.01, 0.02, -1e-6, NAN};
    for (size_t i = 0; i < 4; i++) {
        s = good;
        s.root_offset = bad_r0[i];
        expect_reject(&s, FT_ERANGE, "root_offset >= length / < 0");
    }
    const double bad_ar[] = {0.0, -3.0, NAN, INFINITY};
    for (size_t i = 0; i < 4; i++) {
        s = good;
        s.aspect_ratio = bad_ar[i];
        expect_reject(&s, FT_ERANGE, "aspect ratio <= 0");
    }
    const double bad_x0[] = {-1e-9, 1.0 + 1e-9, -0.5, 2.0, NAN};
    for (size_t i = 0; i < 5; i++) {
        s = good;
        s.pitch_axis = bad_x0[i];
        expect_reject(&s, FT_ERANGE, "pitch axis outside [0, 1]");
    }
    /* the ends of the pitch-axis interval are allowed */
    s = good;
    s.pitch_axis = 0.0;
    assert_int_equal(ft_planform_init(&s, &pf, NULL), FT_OK);
    s.pitch_axis = 1.0;
    assert_int_equal(ft_planform_init(&s, &pf, NULL), FT_OK);

    s = good;
    s.kind = FT_PLANFORM_COUNT;
    expect_reject(&s, FT_EINVAL, "unknown kind");
    s.kind = (ft_planform_kind)-1;
    expect_reject(&s, FT_EINVAL, "negative kind");
    assert_int_equal(ft_planform_init(NULL, &pf, NULL), FT_EINVAL);
    assert_int_equal(ft_planform_init(&good, NULL, NULL), FT_EINVAL);

    /* tables */
    const double e3[] = {0.0, 0.5, 1.0}, c3[] = {1.0, 1.0, 0.5};
    ft_wing_spec t = make_table(0.01, 0.0, 3.0, 3, e3, c3);
    assert_int_equal(ft_planform_init(&t, &pf, NULL), FT_OK);

    s = t;
    s.table_eta[0] = 0.1;
    expect_reject(&s, FT_ERANGE, "table not starting at 0");
    s = t;
    s.table_eta[2] = 0.9;
    expect_reject(&s, FT_ERANGE, "table not ending at 1");
    s = t;
    s.table_eta[1] = 0.0;
    expect_reject(&s, FT_ERANGE, "repeated eta");
    s = t;
    s.table_eta[1] = 1.0;
    expect_reject(&s, FT_ERANGE, "repeated eta at the end");
    const double e4[] = {0.0, 0.6, 0.4, 1.0}, c4[] = {1, 1, 1, 1};
    s = make_table(0.01, 0.0, 3.0, 4, e4, c4);
    expect_reject(&s, FT_ERANGE, "decreasing eta");
    s = t;
    s.table_eta[1] = NAN;
    expect_reject(&s, FT_ERANGE, "NaN eta");
    s = t;
    s.table_chord[1] = -0.1;
    expect_reject(&s, FT_ERANGE, "negative chord");
    s = t;
    s.table_chord[2] = -1e-12;
    expect_reject(&s, FT_ERANGE, "negative tip chord");
    s = t;
    s.table_chord[0] = NAN;
    expect_reject(&s, FT_ERANGE, "NaN chord");
    s = t;
    s.table_chord[1] = INFINITY;
    expect_reject(&s, FT_ERANGE, "infinite chord");
    s = t;
    s.table_chord[0] = s.table_chord[1] = s.table_chord[2] = 0.0;
    expect_reject(&s, FT_ERANGE, "all-zero table");
    s = t;
    s.table_n = 1;
    expect_reject(&s, FT_ERANGE, "one-point table");
    s.table_n = 0;
    expect_reject(&s, FT_ERANGE, "empty table");
    s.table_n = FT_CHORD_TABLE_MAX + 1;
    expect_reject(&s, FT_ERANGE, "table too long");

    /* a full-length table is accepted */
    double emax[FT_CHORD_TABLE_MAX], cmax[FT_CHORD_TABLE_MAX];
    for (int i = 0; i < FT_CHORD_TABLE_MAX; i++) {
        emax[i] = i / (double)(FT_CHORD_TABLE_MAX - 1);
        cmax[i] = 1.0 + 0.5 * sin(i);
    }
    s = make_table(0.01, 0.0, 3.0, FT_CHORD_TABLE_MAX, emax, cmax);
    assert_int_equal(ft_planform_init(&s, &pf, NULL), FT_OK);
}

/* --------------------------------------------------------------- vehicle */

static ft_vehicle_spec make_vehicle(void)
{
    ft_vehicle_spec v;
    memset(&v, 0, sizeof v);
    v.mass = 2.5e-4;
    v.gravity = 9.80665;
    v.wing = make_spec(FT_PLANFORM_DROSOPHILA, 0.012, 0.0005, 3.2);
    v.hinge[0] = 1.1e-3;
    v.hinge[1] = 0.9e-3;
    v.hinge[2] = -0.6e-3;
    v.body.length = 0.011;
    v.body.diameter = 0.0032;
    v.body.center[0] = -0.5e-3;
    return v;
}

static void test_vehicle_init(void **state)
{
    ft_vehicle_spec spec = make_vehicle();
    ft_vehicle veh;
    ft_error err;
    if (ft_vehicle_init(&spec, &veh, &err) != FT_OK)
        fail_msg("ft_vehicle_init: %s", err.message);
    /* W = m g: one multiplication */
    assert_rel(veh.weight, spec.mass * spec.gravity, 2.3e-16, "weight");
    /* right hinge as given, left mirrored in the x-z plane */
    for (int i = 0; i < 3; i++) {
        assert_true(veh.hinge[0][i] == spec.hinge[i]);
        assert_true(veh.hinge[1][i] == (i == 1 ? -spec.hinge[i] : spec.hinge[i]));
    }
    /* the wing planform is the one ft_planform_init builds */
    ft_planform pf = init_ok(&spec.wing);
    assert_rel(veh.wing.area, pf.area, 0.0, "wing area");
    assert_rel(veh.wing.r2_hat, pf.r2_hat, 0.0, "wing r2");
    assert_rel(veh.wing.chord_scale, pf.chord_scale, 0.0, "chord scale");

    /* inertia <= 0: uniform prolate ellipsoid, semi-axes a = length/2 (x),
     * b = diameter/2 (y, z): Ixx = 2 m b^2 / 5, Iyy = Izz = m (a^2 + b^2) / 5.
     * A few roundings: 1e-15 relative. */
    double m = spec.mass, a = 0.5 * spec.body.length, b = 0.5 * spec.body.diameter;
    double Ixx = 2.0 * m * b * b / 5.0, Iyy = m * (a * a + b * b) / 5.0;
    assert_rel(veh.inertia[0], Ixx, 1e-15, "ellipsoid Ixx");
    assert_rel(veh.inertia[1], Iyy, 1e-15, "ellipsoid Iyy");
    assert_rel(veh.inertia[2], Iyy, 1e-15, "ellipsoid Izz");

    /* user inertia kept; negative and zero entries replaced individually */
    spec.inertia[0] = 3.0e-10;
    spec.inertia[1] = -1.0;
    spec.inertia[2] = 7.5e-10;
    assert_int_equal(ft_vehicle_init(&spec, &veh, &err), FT_OK);
    assert_true(veh.inertia[0] == 3.0e-10);
    assert_rel(veh.inertia[1], Iyy, 1e-15, "replaced Iyy");
    assert_true(veh.inertia[2] == 7.5e-10);
    spec.inertia[0] = 0.0;
    spec.inertia[1] = 1.0e-9;
    spec.inertia[2] = 0.0;
    assert_int_equal(ft_vehicle_init(&spec, &veh, &err), FT_OK);
    assert_rel(veh.inertia[0], Ixx, 1e-15, "replaced Ixx");
    assert_true(veh.inertia[1] == 1.0e-9);
    assert_rel(veh.inertia[2], Iyy, 1e-15, "replaced Izz");

    /* a sphere (diameter == length) is allowed and isotropic: 2 m b^2 / 5 */
    spec = make_vehicle();
    spec.body.diameter = spec.body.length;
    assert_int_equal(ft_vehicle_init(&spec, &veh, &err), FT_OK);
    double Is = 0.4 * m * pow(0.5 * spec.body.length, 2);
    for (int i = 0; i < 3; i++)
        assert_rel(veh.inertia[i], Is, 1e-15, "sphere inertia");
}

static void test_vehicle_rejects(void **state)
{
    ft_vehicle veh;
    ft_error err;
    ft_vehicle_spec s;

    s = make_vehicle();
    s.body.diameter = 1.0001 * s.body.length;
    assert_int_equal(ft_vehicle_init(&s, &veh, &err), FT_ERANGE);
    assert_int_equal(err.code, FT_ERANGE);

    s = make_vehicle();
    s.mass = 0.0;
    assert_int_equal(ft_vehicle_init(&s, &veh, &err), FT_ERANGE);
    s.mass = NAN;
    assert_int_equal(ft_vehicle_init(&s, &veh, &err), FT_ERANGE);
    s = make_vehicle();
    s.gravity = -9.81;
    assert_int_equal(ft_vehicle_init(&s, &veh, &err), FT_ERANGE);
    s = make_vehicle();
    s.body.length = 0.0;
    assert_int_equal(ft_vehicle_init(&s, &veh, &err), FT_ERANGE);
    s = make_vehicle();
    s.body.diameter = NAN;
    assert_int_equal(ft_vehicle_init(&s, &veh, &err), FT_ERANGE);
    s = make_vehicle();
    s.hinge[2] = INFINITY;
    assert_int_equal(ft_vehicle_init(&s, &veh, &err), FT_ERANGE);
    s = make_vehicle();
    s.inertia[1] = NAN;
    assert_int_equal(ft_vehicle_init(&s, &veh, &err), FT_ERANGE);
    /* the right hinge must be on the right */
    s = make_vehicle();
    s.hinge[1] = -1e-4;
    assert_int_equal(ft_vehicle_init(&s, &veh, &err), FT_ERANGE);
    /* an invalid wing propagates its status */
    s = make_vehicle();
    s.wing.aspect_ratio = 0.0;
    assert_int_equal(ft_vehicle_init(&s, &veh, &err), FT_ERANGE);
    assert_int_equal(err.code, FT_ERANGE);
    s = make_vehicle();
    assert_int_equal(ft_vehicle_init(NULL, &veh, &err), FT_EINVAL);
    assert_int_equal(ft_vehicle_init(&s, NULL, &err), FT_EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rectangle_closed_form),
        cmocka_unit_test(test_ellipse_closed_form),
        cmocka_unit_test(test_insect_moments_vs_simpson),
        cmocka_unit_test(test_constant_table_is_rectangle),
        cmocka_unit_test(test_triangle_table),
        cmocka_unit_test(test_table_scale_invariance),
        cmocka_unit_test(test_random_tables),
        cmocka_unit_test(test_area_and_mean_chord_all_shapes),
        cmocka_unit_test(test_max_chord),
        cmocka_unit_test(test_bad_specs_rejected),
        cmocka_unit_test(test_vehicle_init),
        cmocka_unit_test(test_vehicle_rejects),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
