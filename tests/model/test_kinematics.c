/* Private units on purpose (core/linalg.h); otherwise the public API.
 * Wing kinematics (flaptrim/kinematics.h): motion laws, their analytic
 * rates against finite differences, the wing frames, angular velocity and
 * acceleration against finite differences of the rotation matrices, mirror
 * symmetry and the sign conventions of docs/theory.md §3.
 *
 * Finite-difference tolerances. All rates are checked with the fourth-order
 * central difference
 *   D f(t) = [8 (f(t+h) - f(t-h)) - (f(t+2h) - f(t-2h))] / (12 h)
 *   |D f - f'| <= h^4/30 max|f^(5)| + 1.5 e / h,
 * e being the error with which f itself is evaluated (the weights sum to
 * 18/12). In the phase tau = w t, w = 2 pi f, the step is delta = w h in
 * (1e-4, 2e-4] (h a power of two in t, and t a multiple of it, so the
 * abscissae are exact). max|f^(5)| is bounded per motion from its
 * parameters (motion_bounds(), rotation_bounds(), omega_deriv_bound()
 * below), e from the value of f and from the rounding of tau
 * (eps tau |f'|), and the tolerance is FD_SAFETY times the sum. Measured
 * errors are 1-3% of the tolerance, and a relative change of 1e-9 in one
 * analytic rate is detected. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <float.h>
#include <math.h>
#include <string.h>

#include "core/linalg.h"
#include "flaptrim/kinematics.h"

#define DEG (M_PI / 180.0)
#define EPS DBL_EPSILON
#define FD_DELTA 2e-4
#define FD_SAFETY 4.0
#define NB 8 /* derivative bounds kept: orders 0..7 */

static void assert_close_at(double got, double want, double tol, const char *what,
                            const char *file, int line)
{
    if (!(fabs(got - want) <= tol)) {
        print_error("%s: got %.17g, want %.17g, |diff| %.3e > tol %.3e\n", what, got, want,
                    fabs(got - want), tol);
        _fail(file, line);
    }
}
#define assert_close(got, want, tol, what) \
    assert_close_at(got, want, tol, what, __FILE__, __LINE__)

static void assert_vec_close_at(const double *got, const double *want, double tol,
                                const char *what, const char *file, int line)
{
    for (int i = 0; i < 3; i++)
        if (!(fabs(got[i] - want[i]) <= tol)) {
            print_error("%s[%d]: got (%.17g, %.17g, %.17g), want (%.17g, %.17g, %.17g), "
                        "|diff| %.3e > tol %.3e\n",
                        what, i, got[0], got[1], got[2], want[0], want[1], want[2],
                        fabs(got[i] - want[i]), tol);
            _fail(file, line);
        }
}
#define assert_vec_close(got, want, tol, what) \
    assert_vec_close_at(got, want, tol, what, __FILE__, __LINE__)

/* ------------------------------------------------------------- random motions */

static uint64_t lcg_state;
static double urand(void) /* Knuth MMIX LCG, 53-bit uniform in [0, 1) */
{
    lcg_state = lcg_state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(lcg_state >> 11) * 0x1.0p-53;
}
static double uniform(double a, double b) { return a + (b - a) * urand(); }

enum { PITCH_C_MAX = 4 }; /* the tanh bounds below hold for C <= 4 */

static ft_wing_motion random_motion(ft_law_kind law)
{
    ft_wing_motion m;
    memset(&m, 0, sizeof m);
    m.law = law;
    m.phi_max = uniform(20.0, 80.0) * DEG;
    m.phi_off = uniform(-10.0, 10.0) * DEG;
    m.beta = uniform(-30.0, 60.0) * DEG;
    m.alpha_mid = uniform(10.0, 80.0) * DEG;
    m.pitch_sharpness = uniform(0.5, PITCH_C_MAX);
    if (law == FT_LAW_FOURIER) {
        m.n_harmonics = 1 + (int)(4.0 * urand());
        m.pitch_mean = uniform(70.0, 110.0) * DEG;
        m.dev_mean = uniform(-10.0, 10.0) * DEG;
        for (int k = 0; k < m.n_harmonics; k++) {
            double s = 1.0 / (k + 1);
            m.flap_cos[k] = (k == 0 ? 1.0 : 0.0) + uniform(-0.15, 0.15) * s;
            m.flap_sin[k] = uniform(-0.15, 0.15) * s;
            m.pitch_cos[k] = uniform(-0.4, 0.4) * s;
            m.pitch_sin[k] = uniform(-0.8, 0.8) * s;
            m.dev_cos[k] = uniform(-0.15, 0.15) * s;
            m.dev_sin[k] = uniform(-0.15, 0.15) * s;
        }
    }
    return m;
}

/* --------------------------------------------------- derivative bounds */

/* max over tau of |d^m g / d tau^m|, g = tanh(C sin tau) / tanh C, at
 * C = 4 (evaluated symbolically on a 20000-point grid, rounded up; every
 * one of them grows monotonically with C, so they bound all C <= 4). */
static const double tanh_law_bound[NB] = {1.0, 4.01, 12.5, 135.0, 1.12e3, 1.8e4, 2.4e5, 5.1e6};

typedef struct {
    double phi[NB], theta[NB], psi[NB]; /* max |d^m angle / d tau^m| */
} angle_bounds;

/* x = mean + sum_k a_k cos k tau + b_k sin k tau:
 * |x^(m)| <= sum_k k^m (|a_k| + |b_k|)  (+ |mean| for m = 0). */
static void series_bounds(double mean, const double *a, const double *b, int n, double scale,
                          double offset, double out[NB])
{
    for (int m = 0; m < NB; m++) {
        double s = 0.0;
        for (int k = 1; k <= n; k++)
            s += pow(k, m) * (fabs(a[k - 1]) + fabs(b[k - 1]));
        out[m] = scale * s + (m == 0 ? fabs(mean) + fabs(offset) : 0.0);
    }
}

static angle_bounds motion_bounds(const ft_wing_motion *m)
{
    angle_bounds B;
    memset(&B, 0, sizeof B);
    if (m->law == FT_LAW_STANDARD) {
        double A = 0.5 * M_PI - m->alpha_mid;
        for (int k = 0; k < NB; k++) {
            B.phi[k] = m->phi_max + (k == 0 ? fabs(m->phi_off) : 0.0);
            B.psi[k] = A * tanh_law_bound[k] + (k == 0 ? 0.5 * M_PI : 0.0);
            B.theta[k] = 0.0;
        }
    } else {
        series_bounds(0.0, m->flap_cos, m->flap_sin, m->n_harmonics, m->phi_max, m->phi_off,
                      B.phi);
        series_bounds(m->pitch_mean, m->pitch_cos, m->pitch_sin, m->n_harmonics, 1.0, 0.0,
                      B.psi);
        series_bounds(m->dev_mean, m->dev_cos, m->dev_sin, m->n_harmonics, 1.0, 0.0, B.theta);
    }
    return B;
}

/* Complete Bell polynomials Y_0..Y_{NB-1}(x_1, x_2, ...), x[j] = x_j.
 * For R(tau) = prod_i exp(q_i(tau) K_i) with unit-axis generators
 * (||K_i^j|| <= 1) the Faa di Bruno / Leibniz expansion gives
 *   ||d^m R / d tau^m||_2 <= Y_m(X_1, ..., X_m),  X_j = sum_i max|q_i^(j)|,
 * because Y_m is of binomial type, Y_m(x + y) = sum_k C(m,k) Y_k(x) Y_{m-k}(y). */
static void bell(const double x[NB], double Y[NB])
{
    Y[0] = 1.0;
    for (int n = 0; n + 1 < NB; n++) {
        double s = 0.0, c = 1.0; /* c = C(n, k) */
        for (int k = 0; k <= n; k++) {
            if (k + 1 < NB)
                s += c * Y[n - k] * x[k + 1];
            c = c * (n - k) / (k + 1);
        }
        Y[n + 1] = s;
    }
}

static void rotation_bounds(const angle_bounds *B, double X[NB], double Y[NB])
{
    for (int j = 0; j < NB; j++)
        X[j] = B->phi[j] + B->theta[j] + B->psi[j];
    bell(X, Y);
}

/* Bound on max |d^m/d tau^m of omega_tau|, omega_tau = sum_i q_i' u_i(tau),
 * u_i a unit vector rotated by the preceding factors:
 *   <= sum_j C(m,j) X_{j+1} Y_{m-j}(X). */
static double omega_deriv_bound(const double X[NB], const double Y[NB], int m)
{
    double s = 0.0, c = 1.0;
    for (int j = 0; j <= m; j++) {
        if (j + 1 < NB)
            s += c * X[j + 1] * Y[m - j];
        c = c * (m - j) / (j + 1);
    }
    return s;
}

/* Tolerance of the fourth-order difference of a function of tau with
 * |f^(5)| <= d5, |f| <= d0, |f'| <= d1, evaluated to `ulps` ulp of d0, over
 * tau <= tau_max with step delta; in units of d/d tau. */
static double fd_tol(double delta, double d5, double d0, double d1, double ulps, double tau_max)
{
    double trunc = pow(delta, 4) / 30.0 * d5;
    double round = 1.5 * (ulps * EPS * d0 + EPS * tau_max * d1) / delta;
    return FD_SAFETY * (trunc + round);
}

/* A step h = 2^-n with w h in (delta/2, delta], and a time t = j h in [0, T). */
static double fd_step(double w)
{
    return exp2(floor(log2(FD_DELTA / w)));
}
static double fd_time(double h, double T)
{
    return floor(urand() * T / h) * h;
}

/* ------------------------------------------------------------ matrix helpers */

static void state_at(const ft_wing_motion *m, double f, ft_wing_side side, const double hinge[3],
                     double t, ft_wing_state *st)
{
    ft_wing_angles a;
    ft_wing_angles_eval(m, f, t, &a);
    ft_wing_state_eval(side, hinge, &a, st);
}

static double det3(const double A[3][3])
{
    return A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
           A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
           A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
}

static void assert_rotation_at(const double R[3][3], double tol, const char *file, int line)
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double s = 0.0;
            for (int k = 0; k < 3; k++)
                s += R[i][k] * R[j][k];
            if (!(fabs(s - (i == j)) <= tol)) {
                print_error("R R^T [%d][%d] = %.17g\n", i, j, s);
                _fail(file, line);
            }
        }
    if (!(fabs(det3(R) - 1.0) <= tol)) {
        print_error("det R = %.17g\n", det3(R));
        _fail(file, line);
    }
}
#define assert_rotation(R, tol) assert_rotation_at(M3C(R), tol, __FILE__, __LINE__)

static void column_of(const double R[3][3], int j, double v[3])
{
    v3_set(v, R[0][j], R[1][j], R[2][j]);
}
#define column(R, j, v) column_of(M3C(R), j, v)

static const double hinge_right[3] = {1.2e-3, 0.8e-3, -0.4e-3};
static const double Mdiag[3] = {1.0, -1.0, 1.0};

/* ===================================================================== tests */

/* R_bw and R_bs are rotations. A product of four rotation matrices built
 * from sin/cos carries a few ulp per entry: 1e-14 (~45 eps). */
static void test_rotations_orthonormal(void **state)
{
    lcg_state = 1;
    for (int law = 0; law < FT_LAW_COUNT; law++)
        for (int trial = 0; trial < 200; trial++) {
            ft_wing_motion m = random_motion((ft_law_kind)law);
            double f = uniform(20.0, 250.0), t = urand() / f;
            for (int side = 0; side < FT_NWINGS; side++) {
                ft_wing_state st;
                state_at(&m, f, (ft_wing_side)side, hinge_right, t, &st);
                assert_rotation(st.R_bw, 1e-14);
                assert_rotation(st.R_bs, 1e-14);
            }
        }
}

/* Standard law at its key instants. Errors come from sin/cos of the
 * rounded phase (tau = pi/2 is not exact): a few ulp of pi, so 1e-14. */
static void test_standard_law_key_instants(void **state)
{
    lcg_state = 2;
    for (int trial = 0; trial < 100; trial++) {
        ft_wing_motion m = random_motion(FT_LAW_STANDARD);
        double f = uniform(20.0, 250.0), T = 1.0 / f, w = 2.0 * M_PI * f;
        ft_wing_angles a;
        ft_wing_angles_eval(&m, f, 0.0, &a);
        assert_close(a.phi, -m.phi_max - m.phi_off, 1e-14, "phi(0)");
        assert_close(a.phi_dot, 0.0, 1e-14 * w, "phi_dot(0): stroke reversal");
        assert_close(a.psi, 0.5 * M_PI, 1e-14, "psi(0) = 90 deg");
        assert_close(a.theta, 0.0, 0.0, "theta = 0");
        assert_close(a.beta, m.beta, 0.0, "beta");

        ft_wing_angles_eval(&m, f, 0.25 * T, &a);
        assert_close(a.psi, m.alpha_mid, 1e-14, "psi(T/4) = alpha_mid");
        assert_close(a.phi, -m.phi_off, 1e-14, "phi(T/4) = -phi_off");
        assert_close(a.phi_dot, m.phi_max * w, 1e-14 * w, "phi_dot(T/4): peak speed");
        assert_close(a.psi_dot, 0.0, 1e-13 * w, "psi_dot(T/4) = 0 (pitch held)");

        ft_wing_angles_eval(&m, f, 0.5 * T, &a);
        assert_close(a.phi, m.phi_max - m.phi_off, 1e-14, "phi(T/2)");
        assert_close(a.psi, 0.5 * M_PI, 1e-14, "psi(T/2) = 90 deg");

        ft_wing_angles_eval(&m, f, 0.75 * T, &a);
        assert_close(a.psi, M_PI - m.alpha_mid, 1e-14, "psi(3T/4) = 180 deg - alpha_mid");
        assert_close(a.phi_dot, -m.phi_max * w, 1e-14 * w, "phi_dot(3T/4)");

        /* periodic: the phase of t + T differs by 2 pi up to ~4 pi eps */
        double t = urand() * T;
        ft_wing_angles a1, a2;
        ft_wing_angles_eval(&m, f, t, &a1);
        ft_wing_angles_eval(&m, f, t + T, &a2);
        assert_close(a2.phi, a1.phi, 1e-13, "phi periodic");
        assert_close(a2.psi, a1.psi, 1e-13 * PITCH_C_MAX, "psi periodic");
        assert_close(a2.phi_dot, a1.phi_dot, 1e-13 * w, "phi_dot periodic");
    }
}

/* Rates against fourth-order central differences of the angles (first
 * derivatives) and of the analytic first derivatives (second derivatives),
 * with the tolerance of fd_tol() built from the motion's own bounds. */
static void check_rate(double fm2, double fm1, double fp1, double fp2, double h, double w,
                       double analytic, const double *B, int order, const char *what)
{
    /* B[] bounds the tau-derivatives of the differenced function, whose
     * values are given in units of w^(order-1) */
    double scale = pow(w, order - 1);
    double fd = (8.0 * (fp1 - fm1) - (fp2 - fm2)) / (12.0 * h);
    double tol = scale * w * fd_tol(w * h, B[order + 4], B[order - 1], B[order], 16.0,
                                    2.0 * M_PI + 4.0 * w * h);
    if (!(fabs(fd - analytic) <= tol))
        fail_msg("%s: analytic %.17g, finite difference %.17g, |diff| %.3e > tol %.3e", what,
                 analytic, fd, fabs(fd - analytic), tol);
}

static void test_angle_rates_vs_finite_differences(void **state)
{
    lcg_state = 3;
    /* the periodic laws (the sweep law's rates are checked exactly below) */
    for (int law = 0; law <= FT_LAW_FOURIER; law++)
        for (int trial = 0; trial < 300; trial++) {
            ft_wing_motion m = random_motion((ft_law_kind)law);
            double f = uniform(20.0, 250.0), w = 2.0 * M_PI * f, h = fd_step(w);
            double t = fd_time(h, 1.0 / f);
            angle_bounds B = motion_bounds(&m);
            ft_wing_angles a, s[4];
            ft_wing_angles_eval(&m, f, t, &a);
            const double off[4] = {-2.0, -1.0, 1.0, 2.0};
            for (int i = 0; i < 4; i++)
                ft_wing_angles_eval(&m, f, t + off[i] * h, &s[i]);
#define RATE(x, xd, Bx, order, what) \
    check_rate(s[0].x, s[1].x, s[2].x, s[3].x, h, w, a.xd, Bx, order, what)
            RATE(phi, phi_dot, B.phi, 1, "phi_dot");
            RATE(psi, psi_dot, B.psi, 1, "psi_dot");
            RATE(theta, theta_dot, B.theta, 1, "theta_dot");
            RATE(phi_dot, phi_ddot, B.phi, 2, "phi_ddot");
            RATE(psi_dot, psi_ddot, B.psi, 2, "psi_ddot");
            RATE(theta_dot, theta_ddot, B.theta, 2, "theta_ddot");
#undef RATE
            if (law == FT_LAW_FOURIER) /* deviation really moves */
                assert_true(B.theta[1] > 0.0);
        }
}

/* Sweep law: phi from -phi_off - phi_max at t = 0 to -phi_off at T/2 at
 * the constant rate 2 phi_max f, pitch and deviation held (rounding of
 * t f: 1e-14); the wing's angular velocity is then constant in the body
 * frame and its acceleration zero. */
static void test_sweep_law(void **state)
{
    (void)state;
    lcg_state = 9;
    for (int trial = 0; trial < 50; trial++) {
        ft_wing_motion m = random_motion(FT_LAW_SWEEP);
        m.pitch_mean = uniform(5.0, 85.0) * DEG;
        m.dev_mean = uniform(-5.0, 5.0) * DEG;
        double f = uniform(20.0, 250.0), T = 1.0 / f;
        ft_error err;
        assert_int_equal(ft_wing_motion_check(&m, &err), FT_OK);
        const double at[3] = {0.0, 0.5, 0.9};
        for (int i = 0; i < 3; i++) {
            ft_wing_angles a;
            ft_wing_angles_eval(&m, f, at[i] * T, &a);
            assert_close(a.phi, -m.phi_off - m.phi_max + 2.0 * m.phi_max * at[i], 1e-14, "phi");
            assert_close(a.phi_dot, 2.0 * m.phi_max * f, 1e-14 * f, "phi_dot");
            assert_close(a.phi_ddot, 0.0, 0.0, "phi_ddot");
            assert_close(a.psi, m.pitch_mean, 0.0, "psi");
            assert_close(a.theta, m.dev_mean, 0.0, "theta");
            assert_close(a.psi_dot + a.theta_dot + a.psi_ddot + a.theta_ddot, 0.0, 0.0, "rates");
            double hinge[3] = {0.3e-3, 1e-3, -0.4e-3};
            ft_wing_state st;
            ft_wing_state_eval(FT_WING_RIGHT, hinge, &a, &st);
            for (int k = 0; k < 3; k++)
                assert_close(st.omega_dot[k], 0.0, 1e-12 * f * f, "omega_dot");
        }
    }
    ft_wing_motion z = random_motion(FT_LAW_SWEEP);
    z.phi_max = 0.0;
    ft_error err;
    assert_int_equal(ft_wing_motion_check(&z, &err), FT_ERANGE);
}

/* Fourier law with flap_cos = {1}: the flap angle of the standard law, to
 * rounding (8 ulp of the amplitude: two or three roundings either way).
 * With pitch_mean = 90 deg and pitch_sin = {-(90 deg - alpha_mid)},
 * psi = 90 deg - A sin tau, the limit
 * C -> 0 of the tanh law: tanh(C s)/tanh(C) = s [1 + C^2 (1 - s^2)/3] + O(C^4),
 * so the difference is <= A C^2 (and its tau-derivatives <= 3 A C^2). At
 * C = 1e-6 that is 1e-12 A, above the rounding of either law (~16 ulp). */
static void test_fourier_reproduces_standard(void **state)
{
    lcg_state = 4;
    for (int trial = 0; trial < 100; trial++) {
        ft_wing_motion s = random_motion(FT_LAW_STANDARD);
        s.pitch_sharpness = 1e-6;
        double A = 0.5 * M_PI - s.alpha_mid, C = s.pitch_sharpness;
        ft_wing_motion fo = s;
        fo.law = FT_LAW_FOURIER;
        fo.n_harmonics = 1 + trial % FT_FOURIER_MAX; /* zero higher harmonics are inert */
        fo.flap_cos[0] = 1.0;
        fo.pitch_mean = 0.5 * M_PI;
        fo.pitch_sin[0] = -A;
        assert_int_equal(ft_wing_motion_check(&fo, NULL), FT_OK);
        double f = uniform(20.0, 250.0), w = 2.0 * M_PI * f, t = urand() / f;
        ft_wing_angles as, af;
        ft_wing_angles_eval(&s, f, t, &as);
        ft_wing_angles_eval(&fo, f, t, &af);
        double B0 = s.phi_max + fabs(s.phi_off);
        assert_close(af.phi, as.phi, 8 * EPS * B0, "fourier phi");
        assert_close(af.phi_dot, as.phi_dot, 8 * EPS * w * s.phi_max, "fourier phi_dot");
        assert_close(af.phi_ddot, as.phi_ddot, 8 * EPS * w * w * s.phi_max, "fourier phi_ddot");
        double tp = 3.0 * A * C * C + 16 * EPS * M_PI;
        assert_close(af.psi, as.psi, tp, "fourier psi");
        assert_close(af.psi_dot, as.psi_dot, w * tp, "fourier psi_dot");
        assert_close(af.psi_ddot, as.psi_ddot, w * w * tp, "fourier psi_ddot");
        assert_close(af.theta, 0.0, 0.0, "theta");
        /* the same motion gives the same frame and rates (they depend on the
         * angles through rotations with unit-norm derivatives) */
        ft_wing_state ss, sf;
        ft_wing_state_eval(FT_WING_RIGHT, hinge_right, &as, &ss);
        ft_wing_state_eval(FT_WING_RIGHT, hinge_right, &af, &sf);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                assert_close(sf.R_bw[i][j], ss.R_bw[i][j], 2.0 * tp + 1e-14, "R_bw");
        double wscale = w * (s.phi_max + A);
        assert_vec_close(sf.omega, ss.omega, 2.0 * wscale * tp + 1e-14 * wscale, "omega");
    }

    /* n_harmonics = 0: the wing rests at the offset and mean pitch */
    ft_wing_motion z;
    memset(&z, 0, sizeof z);
    z.law = FT_LAW_FOURIER;
    z.phi_max = 1.0;
    z.phi_off = 0.1;
    z.pitch_mean = 1.2;
    z.dev_mean = -0.05;
    z.flap_cos[0] = 1.0; /* ignored: no harmonics in use */
    assert_int_equal(ft_wing_motion_check(&z, NULL), FT_OK);
    ft_wing_angles a;
    ft_wing_angles_eval(&z, 100.0, 0.0013, &a);
    assert_close(a.phi, -0.1, 0.0, "phi rest");
    assert_close(a.psi, 1.2, 0.0, "psi rest");
    assert_close(a.theta, -0.05, 0.0, "theta rest");
    assert_close(a.phi_dot, 0.0, 0.0, "phi_dot rest");
}

/* omega from the rotation matrices alone: [omega]x = dR/dt R^T with dR/dt
 * by the fourth-order central difference of R_bw; omega = vee of its skew
 * part. ||d^5 R/d tau^5|| <= Y_5(X) (rotation_bounds()); the error of each
 * entry of R is ~8 ulp, and of the phase eps tau |dR/d tau| <= eps tau Y_1.
 * The symmetric part of dR/dt R^T must vanish to the same tolerance. */
static void test_omega_from_rotation_matrices(void **state)
{
    lcg_state = 5;
    for (int law = 0; law < FT_LAW_COUNT; law++)
        for (int trial = 0; trial < 200; trial++) {
            ft_wing_motion m = random_motion((ft_law_kind)law);
            double f = uniform(20.0, 250.0), w = 2.0 * M_PI * f, h = fd_step(w);
            double t = fd_time(h, 1.0 / f);
            angle_bounds B = motion_bounds(&m);
            double X[NB], Y[NB];
            rotation_bounds(&B, X, Y);
            double tol = w * fd_tol(w * h, Y[5], 1.0, Y[1], 8.0 * 3.0, 2.0 * M_PI + 4.0 * w * h);
            for (int side = 0; side < FT_NWINGS; side++) {
                ft_wing_state c, s[4];
                state_at(&m, f, (ft_wing_side)side, hinge_right, t, &c);
                const double off[4] = {-2.0, -1.0, 1.0, 2.0};
                for (int i = 0; i < 4; i++)
                    state_at(&m, f, (ft_wing_side)side, hinge_right, t + off[i] * h, &s[i]);
                double Rd[3][3], W[3][3], Rt[3][3];
                for (int i = 0; i < 3; i++)
                    for (int j = 0; j < 3; j++) {
                        Rd[i][j] = (8.0 * (s[2].R_bw[i][j] - s[1].R_bw[i][j]) -
                                    (s[3].R_bw[i][j] - s[0].R_bw[i][j])) /
                                   (12.0 * h);
                        Rt[i][j] = c.R_bw[j][i];
                    }
                m3_mul(M3C(Rd), M3C(Rt), W);
                double om[3] = {0.5 * (W[2][1] - W[1][2]), 0.5 * (W[0][2] - W[2][0]),
                                0.5 * (W[1][0] - W[0][1])};
                assert_vec_close(c.omega, om, tol, side ? "left omega" : "right omega");
                for (int i = 0; i < 3; i++)
                    for (int j = 0; j < 3; j++)
                        assert_close(W[i][j] + W[j][i], 0.0, 2.0 * tol, "dR/dt R^T skew");
            }
        }
}

/* omega_dot against the fourth-order difference of omega (seen in B).
 * |d^5 omega_tau / d tau^5| <= sum_j C(5,j) X_{j+1} Y_{5-j} (omega_deriv_bound). */
static void test_omega_dot_vs_finite_difference(void **state)
{
    lcg_state = 6;
    for (int law = 0; law < FT_LAW_COUNT; law++)
        for (int trial = 0; trial < 200; trial++) {
            ft_wing_motion m = random_motion((ft_law_kind)law);
            double f = uniform(20.0, 250.0), w = 2.0 * M_PI * f, h = fd_step(w);
            double t = fd_time(h, 1.0 / f);
            angle_bounds B = motion_bounds(&m);
            double X[NB], Y[NB];
            rotation_bounds(&B, X, Y);
            double tol = w * w *
                         fd_tol(w * h, omega_deriv_bound(X, Y, 5), omega_deriv_bound(X, Y, 0),
                                omega_deriv_bound(X, Y, 1), 16.0, 2.0 * M_PI + 4.0 * w * h);
            for (int side = 0; side < FT_NWINGS; side++) {
                ft_wing_state c, s[4];
                state_at(&m, f, (ft_wing_side)side, hinge_right, t, &c);
                const double off[4] = {-2.0, -1.0, 1.0, 2.0};
                for (int i = 0; i < 4; i++)
                    state_at(&m, f, (ft_wing_side)side, hinge_right, t + off[i] * h, &s[i]);
                double od[3];
                for (int i = 0; i < 3; i++)
                    od[i] = (8.0 * (s[2].omega[i] - s[1].omega[i]) -
                             (s[3].omega[i] - s[0].omega[i])) /
                            (12.0 * h);
                assert_vec_close(c.omega_dot, od, tol, side ? "left omega_dot" : "right omega_dot");
            }
        }
}

/* Left wing = mirror image of the right one in the body x-z plane:
 * R_left = M R_right M, polar vectors v -> M v, angular velocity and
 * acceleration (pseudo-vectors) w -> -M w. Exact sign flips: tolerance 0
 * would do; 1e-15 of each quantity's scale leaves room for a different but
 * equivalent evaluation order. */
static void test_mirror_symmetry(void **state)
{
    lcg_state = 7;
    for (int law = 0; law < FT_LAW_COUNT; law++)
        for (int trial = 0; trial < 200; trial++) {
            ft_wing_motion m = random_motion((ft_law_kind)law);
            ft_kinematics k;
            memset(&k, 0, sizeof k);
            k.frequency = uniform(20.0, 250.0);
            k.wing[0] = k.wing[1] = m;
            double t = urand() / k.frequency, w = 2.0 * M_PI * k.frequency;
            ft_wing_state r, l;
            ft_kinematics_state(&k, FT_WING_RIGHT, hinge_right, t, &r);
            ft_kinematics_state(&k, FT_WING_LEFT, hinge_right, t, &l);
            for (int i = 0; i < 3; i++) {
                for (int j = 0; j < 3; j++) {
                    assert_close(l.R_bw[i][j], Mdiag[i] * r.R_bw[i][j] * Mdiag[j], 1e-15, "R_bw");
                    assert_close(l.R_bs[i][j], Mdiag[i] * r.R_bs[i][j] * Mdiag[j], 1e-15, "R_bs");
                }
                assert_close(l.omega[i], -Mdiag[i] * r.omega[i], 1e-15 * 10 * w, "omega");
                assert_close(l.omega_dot[i], -Mdiag[i] * r.omega_dot[i], 1e-15 * 1e3 * w * w,
                             "omega_dot");
                assert_close(l.hinge[i], Mdiag[i] * r.hinge[i], 0.0, "hinge");
                assert_close(r.hinge[i], hinge_right[i], 0.0, "right hinge");
                assert_close(l.span[i], Mdiag[i] * r.span[i], 1e-15, "span");
                assert_close(l.tangent[i], Mdiag[i] * r.tangent[i], 1e-15, "tangent");
            }
            assert_close(l.angles.phi, r.angles.phi, 0.0, "same angles");
            assert_close(l.angles.psi, r.angles.psi, 0.0, "same angles");
        }
}

/* Span: unit vector from the hinge toward the tip, the pitch axis
 * (independent of psi), perpendicular to the chord (wing x axis), and, from
 * the composition R_y(-beta) R_z(-phi) R_x(-theta) of the header,
 *   span_right = (cb sp ct + sb st, cp ct, sb sp ct - cb st).
 * The wing y axis is the span for the right wing; for the left wing it is
 * the mirror image pointing toward the vehicle's right, i.e. -span.
 * A few ulp per component: 1e-14. */
static void test_span_vector(void **state)
{
    lcg_state = 8;
    for (int trial = 0; trial < 500; trial++) {
        ft_wing_angles a;
        memset(&a, 0, sizeof a);
        a.beta = uniform(-60.0, 60.0) * DEG;
        a.phi = uniform(-100.0, 100.0) * DEG;
        a.theta = uniform(-30.0, 30.0) * DEG;
        a.psi = uniform(-180.0, 180.0) * DEG;
        a.phi_dot = uniform(-1e3, 1e3);
        a.psi_dot = uniform(-1e3, 1e3);
        a.theta_dot = uniform(-1e2, 1e2);
        double cb = cos(a.beta), sb = sin(a.beta), cp = cos(a.phi), sp = sin(a.phi);
        double ct = cos(a.theta), st = sin(a.theta);
        double want[3] = {cb * sp * ct + sb * st, cp * ct, sb * sp * ct - cb * st};
        ft_wing_state r, l, r2;
        ft_wing_state_eval(FT_WING_RIGHT, hinge_right, &a, &r);
        ft_wing_state_eval(FT_WING_LEFT, hinge_right, &a, &l);
        assert_vec_close(r.span, want, 1e-14, "right span closed form");
        double wl[3] = {want[0], -want[1], want[2]};
        assert_vec_close(l.span, wl, 1e-14, "left span closed form");
        for (int s = 0; s < 2; s++) {
            const ft_wing_state *st_ = s ? &l : &r;
            double x[3], y[3];
            column(st_->R_bw, 0, x);
            column(st_->R_bw, 1, y);
            assert_close(v3_norm(st_->span), 1.0, 1e-14, "|span| = 1");
            assert_close(v3_dot(st_->span, x), 0.0, 1e-14, "span perpendicular to chord");
            if (s)
                v3_scale(-1.0, y);
            assert_vec_close(st_->span, y, 1e-14, "span = +-wing y axis");
        }
        /* the span is the pitch axis: changing psi leaves it alone */
        ft_wing_angles b = a;
        b.psi += 1.234;
        ft_wing_state_eval(FT_WING_RIGHT, hinge_right, &b, &r2);
        assert_vec_close(r2.span, r.span, 1e-14, "span independent of psi");
        /* the right span points to the right at phi = theta = 0 and the left to the left */
        if (fabs(a.phi) < 80.0 * DEG && fabs(a.theta) < 10.0 * DEG) {
            assert_true(r.span[1] > 0.0);
            assert_true(l.span[1] < 0.0);
        }
    }
}

/* Stroke tangent = d(span)/d(phi), normalised, by the fourth-order central
 * difference in phi with h = 2^-10: |d^5 span/d phi^5| <= 1 so the
 * truncation is h^4/30 ~ 3e-14, rounding 1.5 * 4 eps / h ~ 1.4e-12; the
 * normalisation (|d span/d phi| = cos theta >= cos 30 deg) at most doubles
 * it: tolerance 1e-11. Also unit length and perpendicular to the span. */
static void test_stroke_tangent(void **state)
{
    lcg_state = 9;
    const double h = 0x1.0p-10;
    for (int trial = 0; trial < 500; trial++) {
        ft_wing_angles a;
        memset(&a, 0, sizeof a);
        a.beta = uniform(-60.0, 60.0) * DEG;
        a.phi = uniform(-100.0, 100.0) * DEG;
        a.theta = uniform(-30.0, 30.0) * DEG;
        a.psi = uniform(-180.0, 180.0) * DEG;
        for (int side = 0; side < FT_NWINGS; side++) {
            ft_wing_state c, s[4];
            ft_wing_state_eval((ft_wing_side)side, hinge_right, &a, &c);
            const double off[4] = {-2.0, -1.0, 1.0, 2.0};
            for (int i = 0; i < 4; i++) {
                ft_wing_angles b = a;
                b.phi = a.phi + off[i] * h;
                ft_wing_state_eval((ft_wing_side)side, hinge_right, &b, &s[i]);
            }
            double d[3];
            for (int i = 0; i < 3; i++)
                d[i] = (8.0 * (s[2].span[i] - s[1].span[i]) - (s[3].span[i] - s[0].span[i])) /
                       (12.0 * h);
            assert_close(v3_norm(d), cos(a.theta), 1e-11, "|d span / d phi| = cos theta");
            v3_scale(1.0 / v3_norm(d), d);
            assert_vec_close(c.tangent, d, 1e-11, "tangent");
            assert_close(v3_norm(c.tangent), 1.0, 1e-14, "|tangent| = 1");
            assert_close(v3_dot(c.tangent, c.span), 0.0, 1e-14, "tangent perpendicular to span");
        }
    }
}

/* For the standard law (theta = 0) the span moves only by flapping:
 * d(span)/dt = omega x span = phi_dot * tangent, both wings. Checks the
 * angular velocity and the tangent together, including the pseudo-vector
 * sign of the left wing. Scale |phi_dot| <= w phi_max; 1e-14 relative. */
static void test_span_velocity_is_flapping(void **state)
{
    lcg_state = 10;
    for (int trial = 0; trial < 300; trial++) {
        ft_wing_motion m = random_motion(FT_LAW_STANDARD);
        double f = uniform(20.0, 250.0), w = 2.0 * M_PI * f, t = urand() / f;
        for (int side = 0; side < FT_NWINGS; side++) {
            ft_wing_state st;
            state_at(&m, f, (ft_wing_side)side, hinge_right, t, &st);
            double v[3], want[3];
            v3_cross(st.omega, st.span, v);
            v3_set(want, 0, 0, 0);
            v3_axpy(st.angles.phi_dot, st.tangent, want);
            double scale = w * (m.phi_max + 0.5 * M_PI * m.pitch_sharpness / tanh(m.pitch_sharpness));
            assert_vec_close(v, want, 1e-14 * scale, "omega x span = phi_dot tangent");
        }
    }
}

/* Sign conventions of docs/theory.md §3 (strict inequalities, no tolerance). */
static void test_orientation_signs(void **state)
{
    lcg_state = 11;
    for (int trial = 0; trial < 300; trial++) {
        ft_wing_angles a;
        memset(&a, 0, sizeof a);
        ft_wing_state r, l;

        /* beta > 0 tilts the stroke plane forward: its upward normal
         * -R_bs e_z leans toward the head (x > 0) and points up (z < 0) */
        a.beta = uniform(1.0, 80.0) * DEG;
        a.phi = uniform(-80.0, 80.0) * DEG;
        a.psi = uniform(0.0, 180.0) * DEG;
        ft_wing_state_eval(FT_WING_RIGHT, hinge_right, &a, &r);
        ft_wing_state_eval(FT_WING_LEFT, hinge_right, &a, &l);
        assert_true(-r.R_bs[0][2] > 0.0);
        assert_true(-r.R_bs[2][2] < 0.0);
        assert_true(-l.R_bs[0][2] > 0.0);
        assert_close(-r.R_bs[0][2], sin(a.beta), 1e-15, "normal x = sin beta");
        a.beta = -a.beta;
        ft_wing_state_eval(FT_WING_RIGHT, hinge_right, &a, &r);
        assert_true(-r.R_bs[0][2] < 0.0);

        /* phi > 0 swings the wing toward the head, either wing */
        a.beta = uniform(-45.0, 45.0) * DEG;
        a.phi = uniform(1.0, 80.0) * DEG;
        ft_wing_state_eval(FT_WING_RIGHT, hinge_right, &a, &r);
        ft_wing_state_eval(FT_WING_LEFT, hinge_right, &a, &l);
        assert_true(r.span[0] > 0.0);
        assert_true(l.span[0] > 0.0);
        a.phi = -a.phi;
        ft_wing_state_eval(FT_WING_RIGHT, hinge_right, &a, &r);
        assert_true(r.span[0] < 0.0);

        /* theta > 0 lifts the wing above the (horizontal) stroke plane: z < 0 */
        a.beta = 0.0;
        a.phi = uniform(-80.0, 80.0) * DEG;
        a.theta = uniform(1.0, 30.0) * DEG;
        ft_wing_state_eval(FT_WING_RIGHT, hinge_right, &a, &r);
        ft_wing_state_eval(FT_WING_LEFT, hinge_right, &a, &l);
        assert_true(r.span[2] < 0.0);
        assert_true(l.span[2] < 0.0);
    }

    /* Standard law, beta = 0: on the downstroke (0 < t/T < 1/2) the wing
     * moves toward the head (phi_dot > 0) leading edge first (wing x axis
     * has body x > 0); on the upstroke both reverse. */
    for (int trial = 0; trial < 300; trial++) {
        ft_wing_motion m = random_motion(FT_LAW_STANDARD);
        m.beta = 0.0;
        double f = uniform(20.0, 250.0), T = 1.0 / f;
        double u = uniform(0.01, 0.49);
        for (int side = 0; side < FT_NWINGS; side++) {
            ft_wing_state d, up;
            state_at(&m, f, (ft_wing_side)side, hinge_right, u * T, &d);
            state_at(&m, f, (ft_wing_side)side, hinge_right, (u + 0.5) * T, &up);
            assert_true(d.angles.phi_dot > 0.0);
            assert_true(d.R_bw[0][0] > 0.0);
            assert_true(up.angles.phi_dot < 0.0);
            assert_true(up.R_bw[0][0] < 0.0);
        }
    }
}

/* Geometric angle of attack: at mid-downstroke the chord makes alpha_mid
 * with the direction of motion (+tangent), at mid-upstroke with -tangent,
 * and in both the leading edge is tilted up, out of the stroke plane, on
 * the side of its upward normal -R_bs e_z. acos at 10..80 deg amplifies
 * ulp errors by 1/sin(alpha) < 6: 1e-13. */
static void test_geometric_angle_of_attack(void **state)
{
    lcg_state = 12;
    for (int trial = 0; trial < 200; trial++) {
        ft_wing_motion m = random_motion(FT_LAW_STANDARD);
        double f = uniform(20.0, 250.0), T = 1.0 / f;
        for (int side = 0; side < FT_NWINGS; side++) {
            ft_wing_state d, up;
            state_at(&m, f, (ft_wing_side)side, hinge_right, 0.25 * T, &d);
            state_at(&m, f, (ft_wing_side)side, hinge_right, 0.75 * T, &up);
            double le[3], n[3];
            column(d.R_bw, 0, le);
            column(d.R_bs, 2, n);
            v3_scale(-1.0, n);
            assert_close(acos(v3_dot(le, d.tangent)), m.alpha_mid, 1e-13, "alpha downstroke");
            assert_true(v3_dot(le, n) > 0.0);
            column(up.R_bw, 0, le);
            assert_close(acos(-v3_dot(le, up.tangent)), m.alpha_mid, 1e-13, "alpha upstroke");
            assert_true(v3_dot(le, n) > 0.0);

            /* at any instant (theta = 0): LE = cos psi t - sin psi n_down,
             * n_down = R_bs e_z (docs/theory.md §3); a few ulp: 1e-14 */
            ft_wing_state any;
            state_at(&m, f, (ft_wing_side)side, hinge_right, urand() * T, &any);
            double nd[3], want[3] = {0, 0, 0};
            column(any.R_bw, 0, le);
            column(any.R_bs, 2, nd);
            v3_axpy(cos(any.angles.psi), any.tangent, want);
            v3_axpy(-sin(any.angles.psi), nd, want);
            assert_vec_close(le, want, 1e-14, "LE = cos psi t - sin psi n");
        }
    }
}

/* ft_kinematics_state evaluates wing[side] at t; the two wings may differ. */
static void test_kinematics_state_per_side(void **state)
{
    lcg_state = 13;
    ft_kinematics k;
    memset(&k, 0, sizeof k);
    k.frequency = 120.0;
    k.wing[FT_WING_RIGHT] = random_motion(FT_LAW_STANDARD);
    k.wing[FT_WING_LEFT] = random_motion(FT_LAW_FOURIER);
    for (int trial = 0; trial < 20; trial++) {
        double t = urand() / k.frequency;
        for (int side = 0; side < FT_NWINGS; side++) {
            ft_wing_state got, want;
            ft_kinematics_state(&k, (ft_wing_side)side, hinge_right, t, &got);
            state_at(&k.wing[side], k.frequency, (ft_wing_side)side, hinge_right, t, &want);
            assert_memory_equal(got.R_bw, want.R_bw, sizeof got.R_bw);
            assert_memory_equal(got.omega, want.omega, sizeof got.omega);
            assert_memory_equal(got.omega_dot, want.omega_dot, sizeof got.omega_dot);
            assert_memory_equal(got.span, want.span, sizeof got.span);
            assert_true(got.angles.phi == want.angles.phi && got.angles.psi == want.angles.psi);
        }
    }
}

/* ------------------------------------------------------- ft_wing_motion_check */

static void expect_status(const ft_wing_motion *m, ft_status want, const char *what)
{
    ft_error err;
    memset(&err, 0, sizeof err);
    ft_status st = ft_wing_motion_check(m, &err);
    if (st != want)
        fail_msg("%s: status %s, want %s", what, ft_status_name(st), ft_status_name(want));
    if (want != FT_OK) {
        assert_int_equal(err.code, want);
        assert_true(err.message[0] != '\0');
    }
    assert_int_equal(ft_wing_motion_check(m, NULL), want);
}

static void test_motion_check(void **state)
{
    lcg_state = 14;
    ft_wing_motion s = random_motion(FT_LAW_STANDARD), f = random_motion(FT_LAW_FOURIER), m;
    expect_status(&s, FT_OK, "valid standard");
    expect_status(&f, FT_OK, "valid fourier");

    const double bad_phi[] = {NAN, INFINITY, -INFINITY, -1e-9, -0.5};
    for (int law = 0; law < 2; law++)
        for (size_t i = 0; i < 5; i++) {
            m = law ? f : s;
            m.phi_max = bad_phi[i];
            expect_status(&m, FT_ERANGE, "bad phi_max");
        }
    m = s;
    m.phi_max = 0.0;
    expect_status(&m, FT_OK, "phi_max = 0 (wing at rest)");
    m = s;
    m.phi_off = NAN;
    expect_status(&m, FT_ERANGE, "NaN phi_off");
    m = f;
    m.beta = INFINITY;
    expect_status(&m, FT_ERANGE, "infinite beta");

    const double bad_alpha[] = {-1e-9, -10.0 * DEG, 90.0 * DEG + 1e-9, 120.0 * DEG, NAN};
    for (size_t i = 0; i < 5; i++) {
        m = s;
        m.alpha_mid = bad_alpha[i];
        expect_status(&m, FT_ERANGE, "alpha_mid outside [0, 90 deg]");
    }
    m = s;
    m.alpha_mid = 0.0;
    expect_status(&m, FT_OK, "alpha_mid = 0");
    m.alpha_mid = 0.5 * M_PI;
    expect_status(&m, FT_OK, "alpha_mid = 90 deg");

    const double bad_c[] = {0.0, -1.0, NAN, INFINITY};
    for (size_t i = 0; i < 4; i++) {
        m = s;
        m.pitch_sharpness = bad_c[i];
        expect_status(&m, FT_ERANGE, "pitch_sharpness <= 0 / non-finite");
    }

    const int bad_n[] = {-1, FT_FOURIER_MAX + 1, 1000};
    for (size_t i = 0; i < 3; i++) {
        m = f;
        m.n_harmonics = bad_n[i];
        expect_status(&m, FT_ERANGE, "bad harmonics count");
    }
    m = f;
    m.n_harmonics = 0;
    expect_status(&m, FT_OK, "0 harmonics");
    m.n_harmonics = FT_FOURIER_MAX;
    expect_status(&m, FT_OK, "FT_FOURIER_MAX harmonics");

    m = f;
    m.n_harmonics = 3;
    m.pitch_sin[2] = NAN;
    expect_status(&m, FT_ERANGE, "NaN Fourier coefficient");
    m = f;
    m.n_harmonics = 3;
    m.dev_cos[0] = INFINITY;
    expect_status(&m, FT_ERANGE, "infinite Fourier coefficient");
    m = f;
    m.pitch_mean = NAN;
    expect_status(&m, FT_ERANGE, "NaN pitch_mean");

    m = s;
    m.law = FT_LAW_COUNT;
    expect_status(&m, FT_EINVAL, "unknown law");
    assert_int_equal(ft_wing_motion_check(NULL, NULL), FT_EINVAL);

    assert_string_equal(ft_law_name(FT_LAW_STANDARD), "standard");
    assert_string_equal(ft_law_name(FT_LAW_FOURIER), "fourier");
    assert_null(ft_law_name(FT_LAW_COUNT));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rotations_orthonormal),
        cmocka_unit_test(test_standard_law_key_instants),
        cmocka_unit_test(test_angle_rates_vs_finite_differences),
        cmocka_unit_test(test_sweep_law),
        cmocka_unit_test(test_fourier_reproduces_standard),
        cmocka_unit_test(test_omega_from_rotation_matrices),
        cmocka_unit_test(test_omega_dot_vs_finite_difference),
        cmocka_unit_test(test_mirror_symmetry),
        cmocka_unit_test(test_span_vector),
        cmocka_unit_test(test_stroke_tangent),
        cmocka_unit_test(test_span_velocity_is_flapping),
        cmocka_unit_test(test_orientation_signs),
        cmocka_unit_test(test_geometric_angle_of_attack),
        cmocka_unit_test(test_kinematics_state_per_side),
        cmocka_unit_test(test_motion_check),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
