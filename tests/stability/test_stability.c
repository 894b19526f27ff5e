/* Flight stability: the linearisation, modes of systems with known
 * eigenvalues, Floquet against the matrix exponential, QS derivatives
 * against a closed form, the longitudinal-lateral symmetry zeros, and the
 * refusal of a model that takes no body motion. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_poly.h>

#include "fixtures.h"
#include "flaptrim/qs.h"
#include "flaptrim/stability.h"

static ft_stability_result res; /* large: keep it off the stack */

static const ft_rigid_body body = {1.0e-6, {2.0e-12, 4.0e-12, 3.5e-12}, 9.81};

/* A of ft_rigid_body_linearise against central differences of
 * ft_rigid_body_rhs with the loads F0 + D (x - x0), at a turning, climbing,
 * rolled state where every term of the Jacobian is non-zero. Step h = 1e-5
 * of each state's scale: truncation O(h^2) ~ 1e-10 and rounding
 * ~ 1e-16 / 1e-5 relative, so 1e-7 of the entry scale is a safe bound. */
static void test_linearisation_matches_differences(void **state)
{
    (void)state;
    const double x0[FT_SX_N] = {0.4, -0.05, 0.3, 0.2, 0.1, -0.2, 0.5, 0.3};
    const double scale[FT_SX_N] = {1, 1, 1, 1, 1, 1, 1, 1};
    double D[6][FT_SM_N], F0[6] = {1e-7, -2e-7, -9e-6, 1e-11, -2e-11, 3e-11};
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < FT_SM_N; j++)
            D[i][j] = (i < 3 ? 1e-5 : 1e-10) * sin(1.0 + i + 7.0 * j) * (j < 3 ? 1.0 : 1e-3);
    double A[FT_SX_N][FT_SX_N];
    ft_rigid_body_linearise(&body, x0, (const double(*)[FT_SM_N])D, A);
    const int motion[FT_SM_N] = {FT_SX_U, FT_SX_V, FT_SX_W, FT_SX_P, FT_SX_Q, FT_SX_R};
    for (int j = 0; j < FT_SX_N; j++) {
        double col[2][FT_SX_N], h = 1e-5 * scale[j];
        for (int s = 0; s < 2; s++) {
            double x[FT_SX_N], FM[6];
            memcpy(x, x0, sizeof x);
            x[j] += s ? h : -h;
            for (int i = 0; i < 6; i++) {
                FM[i] = F0[i];
                for (int k = 0; k < FT_SM_N; k++)
                    FM[i] += D[i][k] * (x[motion[k]] - x0[motion[k]]);
            }
            ft_rigid_body_rhs(&body, x, FM, col[s]);
        }
        for (int i = 0; i < FT_SX_N; i++) {
            double fd = (col[1][i] - col[0][i]) / (2.0 * h);
            assert_true(fabs(fd - A[i][j]) <= 1e-7 * fmax(1.0, fabs(A[i][j])));
        }
    }
}

static int has_eigenvalue(const double *re, const double *im, int n, double r, double i,
                          double tol)
{
    for (int k = 0; k < n; k++)
        if (hypot(re[k] - r, im[k] - i) <= tol)
            return 1;
    return 0;
}

/* Hover with pure damping derivatives: the longitudinal system is
 * triangular in (u, theta, q) plus w, so its eigenvalues are X_u/m,
 * Z_w/m, M_q/Iyy and 0 (lateral likewise Y_v/m, L_p/Ixx, N_r/Izz, 0).
 * Adding M_u couples u, q and theta into the hover cubic
 *   s^3 - (a + c) s^2 + a c s + g b = 0,  a = X_u/m, b = M_u/Iyy, c = M_q/Iyy,
 * solved independently by gsl_poly_complex_solve. Eigenvalues of a
 * well-conditioned 4 x 4: agreement 1e-9 of the largest. */
static void test_known_eigenvalues(void **state)
{
    (void)state;
    double D[6][FT_SM_N] = {{0}};
    const double x0[FT_SX_N] = {0};
    D[0][FT_SM_U] = -3e-6;
    D[1][FT_SM_V] = -4e-6;
    D[2][FT_SM_W] = -5e-6;
    D[3][FT_SM_P] = -6e-11;
    D[4][FT_SM_Q] = -7e-11;
    D[5][FT_SM_R] = -8e-11;
    double A[FT_SX_N][FT_SX_N], re[FT_SX_N], im[FT_SX_N];
    ft_error err;
    ft_rigid_body_linearise(&body, x0, (const double(*)[FT_SM_N])D, A);
    assert_int_equal(ft_eigenvalues(FT_SX_N, &A[0][0], re, im, &err), FT_OK);
    const double expect[] = {-3, -5, -7e-11 / 4e-12, 0, -4, -6e-11 / 2e-12, -8e-11 / 3.5e-12, 0};
    for (int k = 0; k < FT_SX_N; k++)
        assert_true(has_eigenvalue(re, im, FT_SX_N, expect[k], 0.0, 1e-9 * 30.0));

    /* the hover cubic, and its modes through ft_stability_modes */
    D[4][FT_SM_U] = 2e-9;
    ft_rigid_body_linearise(&body, x0, (const double(*)[FT_SM_N])D, A);
    double a = -3.0, b = 2e-9 / 4e-12, c = -7e-11 / 4e-12, g = body.gravity;
    double poly[4] = {g * b, a * c, -(a + c), 1.0}, z[6];
    gsl_poly_complex_workspace *w = gsl_poly_complex_workspace_alloc(4);
    assert_int_equal(gsl_poly_complex_solve(poly, 4, w, z), GSL_SUCCESS);
    gsl_poly_complex_workspace_free(w);
    double lon[16];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            lon[i * 4 + j] = A[i][j];
    const int kind[4] = {FT_STATE_VELOCITY, FT_STATE_VELOCITY, FT_STATE_RATE, FT_STATE_ANGLE};
    ft_mode modes[4];
    int nm = 0;
    assert_int_equal(ft_stability_modes(4, lon, kind, 1.0, 1e-3, modes, &nm, &err), FT_OK);
    double mre[8], mim[8];
    int k = 0;
    for (int i = 0; i < nm; i++) {
        mre[k] = modes[i].re;
        mim[k++] = modes[i].im;
        if (modes[i].oscillatory) {
            mre[k] = modes[i].re;
            mim[k++] = -modes[i].im;
        }
    }
    assert_int_equal(k, 4);
    assert_true(has_eigenvalue(mre, mim, k, -5.0, 0.0, 1e-9 * 30.0)); /* Z_w/m, decoupled */
    for (int r = 0; r < 3; r++)
        assert_true(has_eigenvalue(mre, mim, k, z[2 * r], z[2 * r + 1], 1e-9 * 30.0));
    /* M_u > 0 (nose up as the body moves forward) large enough that
     * g b > -(a + c) a c (Routh) makes the hover mode an unstable
     * oscillation: the pendulum-like mode of the literature */
    int unstable_osc = 0;
    for (int i = 0; i < nm; i++)
        if (modes[i].oscillatory && !modes[i].stable) {
            unstable_osc++;
            assert_true(fabs(modes[i].time_to_double - M_LN2 / modes[i].re) < 1e-12);
            assert_true(fabs(modes[i].period - 2.0 * M_PI / modes[i].im) < 1e-12);
            assert_true(modes[i].damping_ratio < 0.0);
        }
    assert_int_equal(unstable_osc, 1);
}

/* exp(A T) by scaling and squaring of the Taylor series (independent of
 * the RK4 under test): 2^-s A T with norm < 1/2, 30 terms. */
static void expm(int d, const double *A, double T, double *E)
{
    double norm = 0.0;
    for (int i = 0; i < d * d; i++)
        norm = fmax(norm, fabs(A[i]) * T * d);
    int s = 0;
    while (norm > 0.5) {
        norm *= 0.5;
        s++;
    }
    double h = T / ldexp(1.0, s), term[64], next[64], sum[64];
    for (int i = 0; i < d * d; i++)
        term[i] = sum[i] = (i / d == i % d);
    for (int k = 1; k <= 30; k++) {
        for (int i = 0; i < d; i++)
            for (int j = 0; j < d; j++) {
                double v = 0.0;
                for (int l = 0; l < d; l++)
                    v += term[i * d + l] * A[l * d + j] * h;
                next[i * d + j] = v / k;
            }
        for (int i = 0; i < d * d; i++) {
            term[i] = next[i];
            sum[i] += term[i];
        }
    }
    for (; s > 0; s--) {
        for (int i = 0; i < d; i++)
            for (int j = 0; j < d; j++) {
                double v = 0.0;
                for (int l = 0; l < d; l++)
                    v += sum[i * d + l] * sum[l * d + j];
                next[i * d + j] = v;
            }
        memcpy(sum, next, sizeof(double) * (size_t)(d * d));
    }
    memcpy(E, sum, sizeof(double) * (size_t)(d * d));
}

/* A constant-coefficient system: the monodromy equals exp(A T) and the
 * Floquet exponents equal the eigenvalues of A. RK4 with 64 steps of
 * h |A| <= 0.1: local error (h|A|)^5 / 120 ~ 1e-7 per step, global
 * ~ 64 x 1e-7 / 5 of the entries in the worst case; tolerance 1e-6. */
static void test_floquet_constant_system(void **state)
{
    (void)state;
    const int d = 4, n = 128;
    const double A[16] = {-3, 0, 0, -9.81, 0, -5, 0, 0, 50, 0, -17.5, 0, 0, 0, 1, 0};
    double T = 0.02, *Ap = malloc(sizeof(double) * 16 * n), Phi[16], E[16];
    assert_non_null(Ap);
    for (int i = 0; i < n; i++)
        memcpy(Ap + 16 * i, A, sizeof A);
    ft_error err;
    assert_int_equal(ft_floquet_monodromy(d, n, Ap, T, Phi, &err), FT_OK);
    expm(d, A, T, E);
    for (int i = 0; i < 16; i++)
        assert_true(fabs(Phi[i] - E[i]) < 1e-6);
    double rr[4], ri[4], mr[4], mi[4], er[4], ei[4];
    assert_int_equal(ft_floquet_exponents(d, Phi, T, rr, ri, mr, mi, &err), FT_OK);
    assert_int_equal(ft_eigenvalues(d, A, er, ei, &err), FT_OK);
    for (int k = 0; k < d; k++)
        assert_true(has_eigenvalue(er, ei, d, mr[k], mi[k], 1e-6 / T));
    /* odd sample counts cannot place the RK4 mid-steps on samples */
    assert_int_equal(ft_floquet_monodromy(d, 7, Ap, T, Phi, &err), FT_ERANGE);
    free(Ap);
}

/* A time-periodic diagonal system x_k' = (a_k + b_k cos(2 pi t / T)) x_k
 * has the multipliers exp(a_k T) exactly (the cosine integrates to zero);
 * RK4 with 64 steps: relative error below 1e-8 for |b| T = 2. */
static void test_floquet_periodic_diagonal(void **state)
{
    (void)state;
    const int d = 2, n = 128;
    const double T = 0.01, a[2] = {-40.0, 25.0}, b[2] = {200.0, -150.0};
    double *Ap = calloc((size_t)(4 * n), sizeof *Ap), Phi[4];
    assert_non_null(Ap);
    for (int i = 0; i < n; i++)
        for (int k = 0; k < d; k++)
            Ap[4 * i + 3 * k] = a[k] + b[k] * cos(2.0 * M_PI * i / n);
    ft_error err;
    assert_int_equal(ft_floquet_monodromy(d, n, Ap, T, Phi, &err), FT_OK);
    for (int k = 0; k < d; k++)
        assert_true(fabs(Phi[3 * k] / exp(a[k] * T) - 1.0) < 1e-8);
    assert_true(fabs(Phi[1]) == 0.0 && fabs(Phi[2]) == 0.0);
    free(Ap);
}

/* A non-commuting periodic system: A(t) = R(t) A0 R(t)^T with R(t) the
 * rotation by omega t, omega = 2 pi / T. With x = R y, y' = (A0 - W) y
 * (W the generator of R), and R(T) = I, so the monodromy is exactly
 * exp((A0 - W) T). RK4 with 64 steps of h omega ~ 0.1: error ~ 64 (0.1)^5
 * / 120 ~ 5e-7 of the entries' scale; tolerance 1e-5. */
static void test_floquet_rotating_frame(void **state)
{
    (void)state;
    const int n = 128;
    const double T = 0.01, w = 2.0 * M_PI / T, A0[4] = {-80.0, 150.0, -30.0, 40.0};
    double *Ap = malloc(sizeof(double) * 4 * n), Phi[4], E[4];
    assert_non_null(Ap);
    for (int i = 0; i < n; i++) {
        double c = cos(w * T * i / n), s = sin(w * T * i / n);
        double R[4] = {c, -s, s, c}, RA[4];
        for (int a = 0; a < 2; a++)
            for (int b = 0; b < 2; b++)
                RA[2 * a + b] = R[2 * a] * A0[b] + R[2 * a + 1] * A0[2 + b];
        for (int a = 0; a < 2; a++)
            for (int b = 0; b < 2; b++) /* (R A0) R^T */
                Ap[4 * i + 2 * a + b] = RA[2 * a] * R[2 * b] + RA[2 * a + 1] * R[2 * b + 1];
    }
    ft_error err;
    assert_int_equal(ft_floquet_monodromy(2, n, Ap, T, Phi, &err), FT_OK);
    const double AW[4] = {A0[0], A0[1] + w, A0[2] - w, A0[3]};
    expm(2, AW, T, E);
    for (int i = 0; i < 4; i++)
        assert_true(fabs(Phi[i] - E[i]) < 1e-5 * fmax(1.0, fabs(E[i])));
    free(Ap);
}

/* A translational-only QS vehicle: rectangular wing from the hinge, no
 * rotational, added-mass, inflow or body loads; stroke plane horizontal
 * (beta = 0) in hover. docs/theory.md §13.4: a strip of speed U = r|phi'|
 * descending at w sees its angle of attack grow by w/U, so
 *   Z_w = -1/2 rho <|phi'| (C_L'(alpha) + C_D(alpha))> \int c r dr  per wing,
 * alpha the law's geometric angle at each phase. */
static void translational_vehicle(fixture *fx, ft_qs_options *qo, ft_aero_model **m)
{
    assert_int_equal(fixture_baseline(fx), 0);
    fx->c.vehicle.wing.kind = FT_PLANFORM_RECTANGLE;
    fx->c.vehicle.wing.root_offset = 0.0;
    fx->c.vehicle.body.aerodynamics = 0;
    ft_error err;
    assert_int_equal(ft_vehicle_init(&fx->c.vehicle, &fx->vehicle, &err), FT_OK);
    for (int s = 0; s < FT_NWINGS; s++) {
        fx->c.kinematics.wing[s].law = FT_LAW_STANDARD;
        fx->c.kinematics.wing[s].beta = 0.0;
        fx->c.kinematics.wing[s].phi_off = 0.0;
    }
    fx->c.flight.speed = 0.0;
    fx->c.flight.turn_rate = 0.0;
    fx->c.flight.body_pitch = 0.0;
    *qo = fx->c.qs;
    qo->variant = FT_QS_BLADE_ELEMENT;
    qo->fit = FT_COEF_DEFAULT;
    qo->translational = 1;
    qo->rotational = 0;
    qo->added_mass = 0;
    qo->inflow = FT_INFLOW_NONE;
    assert_int_equal(ft_qs_create(qo, m, &err), FT_OK);
}

/* default fit: C_L = 1.58 sin(2.13 a), C_D = 1.92 - 1.55 cos(2.04 a) */
static double closed_form_Zw(const fixture *fx, int n)
{
    const ft_wing_motion *wm = &fx->c.kinematics.wing[0];
    double f = fx->c.kinematics.frequency, mean = 0.0;
    for (int i = 0; i < n; i++) {
        ft_wing_angles an;
        ft_wing_angles_eval(wm, f, (double)i / n / f, &an);
        double alpha = an.psi <= M_PI / 2 ? an.psi : M_PI - an.psi;
        double dcl = 1.58 * 2.13 * cos(2.13 * alpha), cd = 1.92 - 1.55 * cos(2.04 * alpha);
        mean += fabs(an.phi_dot) * (dcl + cd) / n;
    }
    const ft_planform *pf = &fx->vehicle.wing;
    double first_moment = pf->area * pf->spec.length * pf->r1_hat;
    return -2.0 * 0.5 * fx->c.flight.air.density * mean * first_moment;
}

/* Z_w of the model against the closed form. The difference quotient is
 * exact to O((dw/U)^2) where the strip speed U >> dw, and errs only at the
 * inner strips near stroke reversal, where U < dw and the load is O(dw^2):
 * a relative error of order step, so step 1e-5 gives agreement within 1e-4,
 * and halving the step changes Z_w by less than that (checked). */
static void test_heave_damping_closed_form(void **state)
{
    (void)state;
    fixture fx;
    ft_qs_options qo;
    ft_aero_model *m = NULL;
    translational_vehicle(&fx, &qo, &m);
    ft_stability_options opt;
    ft_stability_options_default(&opt);
    opt.step = 1e-5;
    opt.floquet = 0;
    ft_error err;
    assert_int_equal(ft_stability_analyse(m, &fx.vehicle, &fx.c.flight, &fx.c.kinematics, &opt,
                                          &res, &err),
                     FT_OK);
    double Zw = res.D[2][FT_SM_W], ref = closed_form_Zw(&fx, opt.samples);
    assert_true(ref < 0.0);
    print_message("Z_w model %.10g closed form %.10g\n", Zw, ref);
    assert_true(fabs(Zw / ref - 1.0) < 1e-4);
    opt.step = 0.5e-5;
    assert_int_equal(ft_stability_analyse(m, &fx.vehicle, &fx.c.flight, &fx.c.kinematics, &opt,
                                          &res, &err),
                     FT_OK);
    assert_true(fabs(res.D[2][FT_SM_W] / Zw - 1.0) < 1e-4);
    ft_aero_destroy(&m);
}

/* Symmetric flight of a mirror-symmetric vehicle (baseline, all QS terms,
 * hover and 0.5 m/s forward): every lateral derivative of a longitudinal
 * load and vice versa vanishes, so A is block-diagonal. The left wing is
 * the exact mirror of the right, so the zeros hold to rounding: the loads
 * (~W) differenced over dv ~ 1e-3 U_ref leave ~1e-13 of the derivative
 * scale; 1e-9 is the bound. */
static void test_symmetry_zeros(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    ft_aero_model *m = NULL;
    ft_error err;
    assert_int_equal(ft_qs_create(&fx.c.qs, &m, &err), FT_OK);
    ft_stability_options opt;
    ft_stability_options_default(&opt);
    opt.samples = 64;
    const double speeds[] = {0.0, 0.5};
    for (int k = 0; k < 2; k++) {
        fx.c.flight.speed = speeds[k];
        fx.c.flight.body_pitch = k ? 10.0 * DEG : 0.0;
        assert_int_equal(ft_stability_analyse(m, &fx.vehicle, &fx.c.flight, &fx.c.kinematics,
                                              &opt, &res, &err),
                         FT_OK);
        assert_true(res.evaluations == 13);
        /* longitudinal loads X, Z, M (rows 0, 2, 4) in v, p, r; lateral
         * Y, L, N (rows 1, 3, 5) in u, w, q */
        double scale = 0.0, worst = 0.0;
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < FT_SM_N; j++) {
                double nd = fabs(res.D_nd[i][j]);
                int lon_row = (i % 2 == 0), lon_col = (j == FT_SM_U || j == FT_SM_W || j == FT_SM_Q);
                if (lon_row != lon_col)
                    worst = fmax(worst, nd);
                else
                    scale = fmax(scale, nd);
            }
        assert_true(scale > 0.1);
        assert_true(worst < 1e-9 * scale);
        assert_true(res.coupling < 1e-9);
    }
    ft_aero_destroy(&m);
}

/* A model that takes only steady flight conditions is refused, by name. */
static ft_status steady_only_evaluate(void *s, const ft_aero_input *in, ft_cycle_loads *L,
                                      ft_error *err)
{
    (void)s;
    (void)in;
    (void)L;
    (void)err;
    return FT_OK;
}
static const ft_aero_model_type steady_only = {"steady-only", steady_only_evaluate, NULL, 0};

static void test_refuses_model_without_body_motion(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    ft_aero_model *m = NULL;
    ft_error err;
    assert_int_equal(ft_aero_create(&steady_only, NULL, &m, &err), FT_OK);
    ft_stability_options opt;
    ft_stability_options_default(&opt);
    assert_int_equal(ft_stability_analyse(m, &fx.vehicle, &fx.c.flight, &fx.c.kinematics, &opt,
                                          &res, &err),
                     FT_EINVAL);
    assert_non_null(strstr(err.message, "steady-only"));
    assert_non_null(strstr(err.message, "steady flight"));
    double dv[3] = {0}, dw[3] = {0};
    ft_cycle_loads *L = NULL;
    assert_int_equal(ft_cycle_loads_create(8, &L, &err), FT_OK);
    assert_int_equal(ft_aero_evaluate_motion(m, &fx.vehicle, &fx.c.flight, dv, dw,
                                             &fx.c.kinematics, L, &err),
                     FT_EINVAL);
    ft_cycle_loads_destroy(&L);
    opt.samples = 9;
    assert_int_equal(ft_stability_analyse(m, &fx.vehicle, &fx.c.flight, &fx.c.kinematics, &opt,
                                          &res, &err),
                     FT_ERANGE);
    ft_aero_destroy(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_linearisation_matches_differences),
        cmocka_unit_test(test_known_eigenvalues),
        cmocka_unit_test(test_floquet_constant_system),
        cmocka_unit_test(test_floquet_periodic_diagonal),
        cmocka_unit_test(test_floquet_rotating_frame),
        cmocka_unit_test(test_heave_damping_closed_form),
        cmocka_unit_test(test_symmetry_zeros),
        cmocka_unit_test(test_refuses_model_without_body_motion),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
