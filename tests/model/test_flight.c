/* Private units on purpose (core/linalg.h); otherwise the public API.
 * Steady flight conditions (flaptrim/flight.h, docs/theory.md §4): body
 * velocity, rates, gravity and acceleration for hover, level flight,
 * climb and turns, the 3-2-1 Euler matrix, and input validation.
 *
 * Tolerances: every quantity here is a product of at most three rotation
 * matrices and a vector, a handful of roundings per component, so the
 * errors are a few ulp of the largest magnitude involved; TOL_ULP = 16 ulp
 * of that scale leaves room without hiding a wrong term (wrong terms are of
 * order the scale itself). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <float.h>
#include <math.h>
#include <string.h>

#include "core/linalg.h"
#include "flaptrim/flight.h"

#define DEG (M_PI / 180.0)
#define TOL_ULP (16.0 * DBL_EPSILON)
#define G0 9.80665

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

static uint64_t lcg_state;
static double urand(void) /* Knuth MMIX LCG, 53-bit uniform in [0, 1) */
{
    lcg_state = lcg_state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(lcg_state >> 11) * 0x1.0p-53;
}
static double uniform(double a, double b) { return a + (b - a) * urand(); }

static ft_flight make_flight(double V, double gamma, double heading, double turn_rate,
                             double k, double pitch)
{
    ft_flight f;
    memset(&f, 0, sizeof f);
    f.speed = V;
    f.path_angle = gamma;
    f.heading = heading;
    f.turn_rate = turn_rate;
    f.roll_fraction = k;
    f.body_pitch = pitch;
    f.air.density = 1.225;
    f.air.kinematic_viscosity = 1.5e-5;
    f.air.sound_speed = 340.3;
    return f;
}

static ft_flight_state eval_ok(const ft_flight *f, double g)
{
    ft_flight_state s;
    ft_error err;
    memset(&s, 0, sizeof s);
    if (ft_flight_state_eval(f, g, &s, &err) != FT_OK)
        fail_msg("ft_flight_state_eval: %s", err.message);
    return s;
}

/* ------------------------------------------------------------------ hover */

static void test_hover(void **state)
{
    lcg_state = 101;
    for (int trial = 0; trial < 50; trial++) {
        double heading = uniform(-M_PI, M_PI);
        ft_flight f = make_flight(0.0, uniform(-1.0, 1.0), heading, 0.0, 1.0, 0.0);
        ft_flight_state s = eval_ok(&f, G0);
        const double zero[3] = {0, 0, 0}, down[3] = {0, 0, G0};
        assert_vec_close(s.velocity, zero, 0.0, "hover velocity");
        assert_vec_close(s.omega, zero, 0.0, "hover omega");
        assert_vec_close(s.accel, zero, 0.0, "hover accel");
        assert_vec_close(s.gravity, down, TOL_ULP * G0, "hover gravity");
        assert_close(s.roll, 0.0, 0.0, "hover roll");
        assert_close(s.pitch, 0.0, 0.0, "hover pitch");
        assert_close(s.heading, heading, 0.0, "heading kept");

        /* nose-up body pitch: gravity (-g sin theta, 0, g cos theta) */
        double th = uniform(-40.0, 40.0) * DEG;
        f.body_pitch = th;
        s = eval_ok(&f, G0);
        const double gb[3] = {-G0 * sin(th), 0.0, G0 * cos(th)};
        assert_vec_close(s.gravity, gb, TOL_ULP * G0, "pitched hover gravity");
        assert_close(s.pitch, th, 0.0, "pitch kept");
    }
}

/* ----------------------------------------------------------- level, climb */

static void test_level_and_climbing_flight(void **state)
{
    lcg_state = 102;
    for (int trial = 0; trial < 100; trial++) {
        double V = uniform(0.1, 20.0), heading = uniform(-M_PI, M_PI), tol = TOL_ULP * V;

        /* level, body pitch 0: the air comes straight at the nose */
        ft_flight f = make_flight(V, 0.0, heading, 0.0, 1.0, 0.0);
        ft_flight_state s = eval_ok(&f, G0);
        const double v0[3] = {V, 0.0, 0.0};
        assert_vec_close(s.velocity, v0, tol, "level velocity");
        const double zero[3] = {0, 0, 0};
        assert_vec_close(s.omega, zero, 0.0, "level omega");
        assert_vec_close(s.accel, zero, 0.0, "level accel");

        /* nose up by theta: velocity (V cos theta, 0, V sin theta), i.e. a
         * positive angle of attack atan(w/u) = theta */
        double th = uniform(1.0, 60.0) * DEG;
        f.body_pitch = th;
        s = eval_ok(&f, G0);
        const double vt[3] = {V * cos(th), 0.0, V * sin(th)};
        assert_vec_close(s.velocity, vt, tol, "pitched velocity");
        assert_true(s.velocity[2] > 0.0);

        /* climbing at gamma with the body level: body z component -V sin gamma */
        double gam = uniform(-60.0, 60.0) * DEG;
        f = make_flight(V, gam, heading, 0.0, 1.0, 0.0);
        s = eval_ok(&f, G0);
        const double vc[3] = {V * cos(gam), 0.0, -V * sin(gam)};
        assert_vec_close(s.velocity, vc, tol, "climb velocity");
        if (gam > 0.0)
            assert_true(s.velocity[2] < 0.0);
        const double down[3] = {0, 0, G0};
        assert_vec_close(s.gravity, down, TOL_ULP * G0, "climb gravity");

        /* body pitched up by the path angle: flying along its own x axis */
        f.body_pitch = gam;
        s = eval_ok(&f, G0);
        assert_vec_close(s.velocity, v0, tol, "body along the path");
    }
}

/* ------------------------------------------------------------------ turns */

/* Coordinated turn (theta_B = 0, level): roll phi = atan(V psi_dot / g),
 * body rates (0, psi_dot sin phi, psi_dot cos phi) (eqs. 6.12-6.13), and
 * the aerodynamic force the trim needs, F = m (a_B - g_B), is
 * F_y = m V psi_dot cos phi - m g sin phi = 0,  F_z = -m g sec phi
 * (eqs. 6.15-6.16): the lift tilts with the wings and carries the load
 * factor sec phi. Scale of the components: g sec phi (<= 1.5 g here). */
static void test_coordinated_turn(void **state)
{
    lcg_state = 103;
    for (int trial = 0; trial < 200; trial++) {
        double V = uniform(0.2, 8.0), r = uniform(-4.0, 4.0), heading = uniform(-M_PI, M_PI);
        double g = uniform(9.7, 9.9);
        ft_flight f = make_flight(V, 0.0, heading, r, 1.0, 0.0);
        ft_flight_state s = eval_ok(&f, g);
        double phi = atan(V * r / g);
        assert_close(s.roll, phi, 4 * DBL_EPSILON, "coordinated roll");
        assert_true((r > 0.0) == (s.roll > 0.0)); /* right turn: right wing down */
        assert_close(s.turn_rate, r, 0.0, "turn rate kept");
        double wscale = fabs(r);
        const double om[3] = {0.0, r * sin(phi), r * cos(phi)};
        assert_vec_close(s.omega, om, TOL_ULP * wscale, "turn omega (6.12-6.13)");
        const double vb[3] = {V, 0.0, 0.0};
        assert_vec_close(s.velocity, vb, TOL_ULP * V, "turn velocity");

        double F[3];
        v3_sub(s.accel, s.gravity, F); /* per unit mass */
        double scale = g / cos(phi) + fabs(V * r);
        const double want[3] = {0.0, 0.0, -g / cos(phi)};
        assert_vec_close(F, want, TOL_ULP * scale, "aero force per mass (6.15-6.16)");
        /* the same through the published expression for F_y */
        assert_close(V * r * cos(s.roll) - g * sin(s.roll), 0.0, TOL_ULP * scale, "F_y = 0");

        /* R_ib is the 3-2-1 matrix of (heading, 0, roll) */
        double R[3][3];
        ft_euler321_matrix(heading, 0.0, phi, R);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                assert_close(s.R_ib[i][j], R[i][j], TOL_ULP, "R_ib");
    }
}

/* Roll fraction k scales the roll, phi = k atan(V psi_dot / g); the body
 * acceleration stays omega x V = (0, V r cos phi, -V r sin phi) and F_y is
 * no longer zero but m (V r cos phi - g sin phi). */
static void test_roll_fraction(void **state)
{
    lcg_state = 104;
    const double ks[] = {0.0, 0.25, 0.5, 1.0, 1.5};
    for (int trial = 0; trial < 50; trial++)
        for (size_t i = 0; i < sizeof ks / sizeof *ks; i++) {
            double V = uniform(0.5, 6.0), r = uniform(-3.0, 3.0), k = ks[i];
            ft_flight f = make_flight(V, 0.0, uniform(-3.0, 3.0), r, k, 0.0);
            ft_flight_state s = eval_ok(&f, G0);
            double phi1 = atan(V * r / G0);
            assert_close(s.roll, k * phi1, 4 * DBL_EPSILON, "roll = k atan(V r / g)");
            double phi = s.roll, scale = G0 + fabs(V * r);
            const double acc[3] = {0.0, V * r * cos(phi), -V * r * sin(phi)};
            assert_vec_close(s.accel, acc, TOL_ULP * scale, "accel");
            double F[3];
            v3_sub(s.accel, s.gravity, F);
            const double want[3] = {0.0, V * r * cos(phi) - G0 * sin(phi),
                                    -V * r * sin(phi) - G0 * cos(phi)};
            assert_vec_close(F, want, TOL_ULP * scale, "aero force per mass");
            if (k != 1.0 && fabs(r) > 0.1)
                assert_true(fabs(F[1]) > 1e-6); /* uncoordinated: side force */
        }
}

/* Any steady condition: the body-frame vectors are the inertial ones
 * rotated by R_IB^T, the acceleration is omega x V (in the inertial frame
 * the centripetal psi_dot e_z x V_I), and the body rates follow the 3-2-1
 * Euler kinematics with only psi changing:
 *   p = -psi_dot sin theta, q = psi_dot sin phi cos theta, r = psi_dot cos phi cos theta. */
static void test_general_steady_flight(void **state)
{
    lcg_state = 105;
    for (int trial = 0; trial < 500; trial++) {
        double V = uniform(0.0, 15.0), gam = uniform(-80.0, 80.0) * DEG;
        double psi = uniform(-M_PI, M_PI), r = uniform(-5.0, 5.0);
        double k = uniform(0.0, 1.5), th = uniform(-60.0, 60.0) * DEG, g = uniform(1.0, 25.0);
        ft_flight f = make_flight(V, gam, psi, r, k, th);
        ft_flight_state s = eval_ok(&f, g);
        double VI[3] = {V * cos(gam) * cos(psi), V * cos(gam) * sin(psi), -V * sin(gam)};
        double wI[3] = {0.0, 0.0, r}, gI[3] = {0.0, 0.0, g};
        double x[3];
        m3_mul_v(M3C(s.R_ib), s.velocity, x);
        assert_vec_close(x, VI, TOL_ULP * (V + 1e-300), "R_ib v_B = V_I");
        assert_close(v3_norm(s.velocity), V, TOL_ULP * V, "|v| = V");
        m3_mul_v(M3C(s.R_ib), s.gravity, x);
        assert_vec_close(x, gI, TOL_ULP * g, "R_ib g_B = (0, 0, g)");
        m3_mul_v(M3C(s.R_ib), s.omega, x);
        assert_vec_close(x, wI, TOL_ULP * fabs(r), "R_ib omega_B = (0, 0, r)");
        double aI[3], aw[3];
        v3_cross(wI, VI, aI);
        m3_mul_v(M3C(s.R_ib), s.accel, aw);
        assert_vec_close(aw, aI, TOL_ULP * fabs(r) * V, "a_I = r e_z x V_I");
        double ob[3];
        v3_cross(s.omega, s.velocity, ob);
        assert_vec_close(s.accel, ob, TOL_ULP * fabs(r) * V, "a_B = omega x v");
        double phi = s.roll;
        assert_close(phi, k * atan(V * r / g), 4 * DBL_EPSILON, "roll");
        const double pqr[3] = {-r * sin(th), r * sin(phi) * cos(th), r * cos(phi) * cos(th)};
        assert_vec_close(s.omega, pqr, TOL_ULP * fabs(r), "Euler-rate kinematics");
        const double gb[3] = {-g * sin(th), g * sin(phi) * cos(th), g * cos(phi) * cos(th)};
        assert_vec_close(s.gravity, gb, TOL_ULP * g, "gravity in body axes");
    }
}

/* ------------------------------------------------------------- 3-2-1 matrix */

/* Orthonormal, det +1, equal to R_z(psi) R_y(theta) R_x(phi) written out
 * here from the right-handed elementary rotations, and to the textbook
 * direction-cosine matrix. A few roundings per entry: 16 ulp. */
static void test_euler321_matrix(void **state)
{
    lcg_state = 106;
    for (int trial = 0; trial < 500; trial++) {
        double psi = uniform(-M_PI, M_PI), th = uniform(-0.5 * M_PI, 0.5 * M_PI);
        double ph = uniform(-M_PI, M_PI);
        double R[3][3];
        ft_euler321_matrix(psi, th, ph, R);
        double cs = cos(psi), ss = sin(psi), ct = cos(th), st = sin(th), cp = cos(ph), sp = sin(ph);
        const double Rz[3][3] = {{cs, -ss, 0}, {ss, cs, 0}, {0, 0, 1}};
        const double Ry[3][3] = {{ct, 0, st}, {0, 1, 0}, {-st, 0, ct}};
        const double Rx[3][3] = {{1, 0, 0}, {0, cp, -sp}, {0, sp, cp}};
        double P[3][3] = {{0}}, Q[3][3] = {{0}};
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                for (int l = 0; l < 3; l++)
                    P[i][j] += Rz[i][l] * Ry[l][j];
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                for (int l = 0; l < 3; l++)
                    Q[i][j] += P[i][l] * Rx[l][j];
        const double D[3][3] = {
            {ct * cs, sp * st * cs - cp * ss, cp * st * cs + sp * ss},
            {ct * ss, sp * st * ss + cp * cs, cp * st * ss - sp * cs},
            {-st, sp * ct, cp * ct}};
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                assert_close(R[i][j], Q[i][j], TOL_ULP, "R_z R_y R_x");
                assert_close(R[i][j], D[i][j], TOL_ULP, "direction cosines");
                double o = 0.0;
                for (int l = 0; l < 3; l++)
                    o += R[i][l] * R[j][l];
                assert_close(o, i == j ? 1.0 : 0.0, TOL_ULP, "R R^T = I");
            }
        double det = R[0][0] * (R[1][1] * R[2][2] - R[1][2] * R[2][1]) -
                     R[0][1] * (R[1][0] * R[2][2] - R[1][2] * R[2][0]) +
                     R[0][2] * (R[1][0] * R[2][1] - R[1][1] * R[2][0]);
        assert_close(det, 1.0, TOL_ULP, "det R");
    }

    /* physical meaning of each angle (inertial x north, y east, z down) */
    double R[3][3];
    ft_euler321_matrix(0.5 * M_PI, 0.0, 0.0, R); /* heading east: nose -> east */
    assert_close(R[0][0], 0.0, 1e-16, "east x");
    assert_close(R[1][0], 1.0, 1e-16, "east y");
    ft_euler321_matrix(0.0, 30.0 * DEG, 0.0, R); /* nose up: nose has z < 0 */
    assert_close(R[2][0], -0.5, 1e-16, "nose up");
    ft_euler321_matrix(0.0, 0.0, 30.0 * DEG, R); /* right wing down: body y has z > 0 */
    assert_close(R[2][1], 0.5, 1e-16, "right wing down");
}

/* --------------------------------------------------------------- rejects */

static void test_rejects_bad_input(void **state)
{
    const double bad[] = {NAN, INFINITY, -INFINITY};
    ft_flight_state s;
    ft_error err;
    for (int field = 0; field < 7; field++)
        for (size_t b = 0; b < 3; b++) {
            ft_flight f = make_flight(2.0, 0.1, 0.2, 0.5, 1.0, 0.05);
            double g = G0;
            double *p[7] = {&f.speed, &f.path_angle, &f.heading, &f.turn_rate,
                            &f.roll_fraction, &f.body_pitch, &g};
            *p[field] = bad[b];
            memset(&err, 0, sizeof err);
            ft_status st = ft_flight_state_eval(&f, g, &s, &err);
            if (st != FT_ERANGE)
                fail_msg("field %d = %g: status %s, want FT_ERANGE", field, bad[b],
                         ft_status_name(st));
            assert_int_equal(err.code, FT_ERANGE);
            assert_true(err.message[0] != '\0');
            assert_int_equal(ft_flight_state_eval(&f, g, &s, NULL), FT_ERANGE);
        }
    ft_flight f = make_flight(-0.1, 0.0, 0.0, 0.0, 1.0, 0.0);
    assert_int_equal(ft_flight_state_eval(&f, G0, &s, &err), FT_ERANGE);
    f.speed = 1.0;
    assert_int_equal(ft_flight_state_eval(&f, 0.0, &s, &err), FT_ERANGE);
    assert_int_equal(ft_flight_state_eval(&f, -G0, &s, &err), FT_ERANGE);
    assert_int_equal(ft_flight_state_eval(NULL, G0, &s, &err), FT_EINVAL);
    assert_int_equal(ft_flight_state_eval(&f, G0, NULL, &err), FT_EINVAL);
    assert_int_equal(ft_flight_state_eval(&f, G0, &s, NULL), FT_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hover),
        cmocka_unit_test(test_level_and_climbing_flight),
        cmocka_unit_test(test_coordinated_turn),
        cmocka_unit_test(test_roll_fraction),
        cmocka_unit_test(test_general_steady_flight),
        cmocka_unit_test(test_euler321_matrix),
        cmocka_unit_test(test_rejects_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
