/* Private units on purpose (qs/coefficients.h); otherwise the public API.
 * Quasi-steady airloads: coefficient fits, symmetry, scaling laws and the
 * cycle averages theory predicts for each term. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "fixtures.h"
#include "flaptrim/qs.h"
#include "qs/coefficients.h"

static double v3n(const double v[3]) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

typedef struct {
    fixture fx;
    ft_qs_options opt;
    ft_cycle_loads *loads;
    ft_mean_loads mean;
} qs_run;

/* Evaluate one cycle for the fixture with the given options. */
static void run_qs(qs_run *r, int samples)
{
    ft_error err;
    ft_aero_model *m = NULL;
    assert_int_equal(ft_qs_create(&r->opt, &m, &err), FT_OK);
    ft_cycle_loads_destroy(&r->loads);
    assert_int_equal(ft_cycle_loads_create(samples, &r->loads, &err), FT_OK);
    ft_status st = ft_aero_evaluate(m, &r->fx.vehicle, &r->fx.c.flight, &r->fx.c.kinematics,
                                    r->loads, &err);
    if (st != FT_OK)
        fail_msg("evaluate failed: %s", err.message);
    ft_cycle_loads_mean(r->loads, &r->mean);
    ft_aero_destroy(&m);
}

static void setup_run(qs_run *r)
{
    memset(r, 0, sizeof *r);
    assert_int_equal(fixture_baseline(&r->fx), 0);
    ft_qs_options_default(&r->opt);
}

static void set_both(ft_kinematics *k, double phi_max, double phi_off, double beta)
{
    for (int s = 0; s < FT_NWINGS; s++) {
        k->wing[s].phi_max = phi_max;
        k->wing[s].phi_off = phi_off;
        k->wing[s].beta = beta;
    }
}

/* Fits against values computed here in degrees from the published forms.
 * Tolerance 1e-14: same formula, only the degree/radian conversion differs. */
static void test_coefficient_fits(void **state)
{
    (void)state;
    const double angles[] = {0.0, 10.0, 30.0, 45.0, 60.0, 90.0};
    for (size_t i = 0; i < sizeof angles / sizeof *angles; i++) {
        double a = angles[i], cl, cd;
        ft_coef_eval(FT_COEF_DEFAULT, a * DEG, &cl, &cd);
        assert_true(fabs(cl - 1.58 * sin(2.13 * a * DEG)) < 1e-14);
        assert_true(fabs(cd - (1.92 - 1.55 * cos(2.04 * a * DEG))) < 1e-14);
        ft_coef_eval(FT_COEF_DICKINSON1999, a * DEG, &cl, &cd);
        assert_true(fabs(cl - (0.225 + 1.58 * sin((2.13 * a - 7.20) * DEG))) < 1e-14);
        assert_true(fabs(cd - (1.92 - 1.55 * cos((2.04 * a - 9.82) * DEG))) < 1e-14);
    }
    /* Tabulated points: Wang 2004 and Whitney & Wood 2010 at 0, 45, 90 deg. */
    double cl, cd;
    ft_coef_eval(FT_COEF_WANG2004, 45.0 * DEG, &cl, &cd);
    assert_true(fabs(cl - 1.2) < 1e-14 && fabs(cd - 1.4) < 1e-14);
    ft_coef_eval(FT_COEF_WANG2004, 90.0 * DEG, &cl, &cd);
    assert_true(fabs(cl) < 1e-14 && fabs(cd - 2.4) < 1e-14);
    ft_coef_eval(FT_COEF_WHITNEY2010, 0.0, &cl, &cd);
    assert_true(fabs(cl) < 1e-14 && fabs(cd - 0.4) < 1e-14);
    ft_coef_eval(FT_COEF_WHITNEY2010, 45.0 * DEG, &cl, &cd);
    assert_true(fabs(cl - 1.8) < 1e-14 && fabs(cd - 1.9) < 1e-14);
    /* Default fit: lift peaks near 42 deg (2.13 a = 90 deg), C_D(0) = 0.37. */
    ft_coef_eval(FT_COEF_DEFAULT, 90.0 / 2.13 * DEG, &cl, &cd);
    assert_true(fabs(cl - 1.58) < 1e-14);
    ft_coef_eval(FT_COEF_DEFAULT, 0.0, &cl, &cd);
    assert_true(fabs(cd - 0.37) < 1e-14);
    for (int f = 0; f < FT_COEF_COUNT; f++)
        assert_non_null(ft_coef_fit_name((ft_coef_fit)f));
    assert_null(ft_coef_fit_name(FT_COEF_COUNT));
}

/* The strip loop's trig-free fit equals the direct one: for every fit the
 * correction angle d = (k - 2) a - p stays within |d| <= 0.25 on [0, 90 deg]
 * (where the Taylor series is exact to rounding), and the coefficients
 * agree to 4e-15 (a few ulps of the O(1) values). */
static void test_fast_coefficients(void **state)
{
    (void)state;
    for (int f = 0; f < FT_COEF_COUNT; f++) {
        const ft_coef_fit_data *d = &ft_coef_fits[f];
        for (int i = 0; i <= 900; i++) {
            double a = i * 0.1 * DEG, cl, cd, cl2, cd2;
            assert_true(fabs((d->lk - 2.0) * a - d->lphase) <= 0.25);
            assert_true(fabs((d->dk - 2.0) * a - d->dphase) <= 0.25);
            ft_coef_eval((ft_coef_fit)f, a, &cl, &cd);
            ft_coef_eval_fast(d, a, sin(2 * a), cos(2 * a), &cl2, &cd2);
            if (fabs(cl - cl2) > 4e-15 || fabs(cd - cd2) > 4e-15)
                fail_msg("fit %d at %g deg: CL %.17g vs %.17g, CD %.17g vs %.17g", f, a / DEG, cl,
                         cl2, cd, cd2);
        }
    }
}

/* A symmetric motion gives mirrored loads at every instant: equal Fx, Fz,
 * My and power, opposite Fy, Mx, Mz. Checked in forward, climbing flight
 * with a tilted, offset stroke and all terms on. Tolerance 1e-12 of the
 * largest load: the two wings follow identical arithmetic up to signs. */
static void test_mirror_symmetry(void **state)
{
    (void)state;
    qs_run r;
    setup_run(&r);
    set_both(&r.fx.c.kinematics, 50 * DEG, 10 * DEG, 20 * DEG);
    r.fx.c.flight.speed = 0.7;
    r.fx.c.flight.path_angle = 8 * DEG;
    r.fx.c.flight.body_pitch = 5 * DEG;
    run_qs(&r, 64);
    double scaleF = r.fx.vehicle.weight, scaleM = scaleF * r.fx.vehicle.wing.spec.length;
    for (int i = 0; i < r.loads->n; i++) {
        const ft_wing_loads *R = &r.loads->wing[FT_WING_RIGHT][i], *L = &r.loads->wing[FT_WING_LEFT][i];
        assert_true(fabs(R->F_b[0] - L->F_b[0]) < 1e-12 * scaleF);
        assert_true(fabs(R->F_b[1] + L->F_b[1]) < 1e-12 * scaleF);
        assert_true(fabs(R->F_b[2] - L->F_b[2]) < 1e-12 * scaleF);
        assert_true(fabs(R->M_cg[0] + L->M_cg[0]) < 1e-12 * scaleM);
        assert_true(fabs(R->M_cg[1] - L->M_cg[1]) < 1e-12 * scaleM);
        assert_true(fabs(R->M_cg[2] + L->M_cg[2]) < 1e-12 * scaleM);
        assert_true(fabs(R->power - L->power) < 1e-12 * fabs(R->power) + 1e-20);
        /* wing frames are mirror images too: same pattern in W */
        assert_true(fabs(R->F_w[0] - L->F_w[0]) < 1e-12 * scaleF);
        assert_true(fabs(R->F_w[2] - L->F_w[2]) < 1e-12 * scaleF);
    }
    /* so the totals have no side force, roll or yaw */
    assert_true(fabs(r.mean.F[1]) < 1e-12 * scaleF);
    assert_true(fabs(r.mean.M[0]) < 1e-12 * scaleM);
    assert_true(fabs(r.mean.M[2]) < 1e-12 * scaleM);
    ft_cycle_loads_destroy(&r.loads);
}

/* Hover, translational terms only, fixed pitch law: the air speed of every
 * strip is r phi_dot and its angle of attack psi, so forces scale as
 * phi_max^2 and, for the dissertation model (force on the pitch axis),
 * power as phi_max^3. Tolerance 1e-12: the scaling is exact in the model. */
static void test_amplitude_scaling(void **state)
{
    (void)state;
    for (int variant = 0; variant < FT_QS_VARIANT_COUNT; variant++) {
        qs_run a, b;
        setup_run(&a);
        setup_run(&b);
        a.opt.variant = b.opt.variant = (ft_qs_variant)variant;
        a.opt.rotational = b.opt.rotational = 0;
        a.opt.added_mass = b.opt.added_mass = 0;
        set_both(&a.fx.c.kinematics, 30 * DEG, 0, 0);
        set_both(&b.fx.c.kinematics, 60 * DEG, 0, 0);
        run_qs(&a, 100);
        run_qs(&b, 100);
        assert_true(a.mean.F[2] < 0.0);
        assert_true(rel_diff(b.mean.F[2], 4.0 * a.mean.F[2], 0) < 1e-12);
        if (variant == FT_QS_DISSERTATION)
            assert_true(rel_diff(b.mean.power, 8.0 * a.mean.power, 0) < 1e-12);
        else /* the pitching part of the power (centre-of-pressure offset from
              * the pitch axis times pitch rate) grows only as phi_max^2 but is
              * small: within 1 % of the cubic law */
            assert_true(rel_diff(b.mean.power, 8.0 * a.mean.power, 0) < 1e-2);
        ft_cycle_loads_destroy(&a.loads);
        ft_cycle_loads_destroy(&b.loads);
    }
}

/* Every term is linear in density; in hover velocities scale with f and
 * accelerations with f^2, so all forces scale as f^2 and power as f^3.
 * Tolerance 1e-12 (exact in exact arithmetic). */
static void test_density_and_frequency_scaling(void **state)
{
    (void)state;
    qs_run a, b, c;
    setup_run(&a);
    setup_run(&b);
    setup_run(&c);
    b.fx.c.flight.air.density *= 3.0;
    c.fx.c.kinematics.frequency *= 2.0;
    run_qs(&a, 80);
    run_qs(&b, 80);
    run_qs(&c, 80);
    for (int k = 0; k < 3; k++) {
        assert_true(fabs(b.mean.F[k] - 3.0 * a.mean.F[k]) < 1e-12 * fabs(a.mean.F[2]));
        assert_true(fabs(c.mean.F[k] - 4.0 * a.mean.F[k]) < 1e-12 * fabs(a.mean.F[2]));
    }
    assert_true(rel_diff(b.mean.power, 3.0 * a.mean.power, 0) < 1e-12);
    assert_true(rel_diff(c.mean.power, 8.0 * a.mean.power, 0) < 1e-12);
    for (int i = 0; i < a.loads->n; i++)
        assert_true(fabs(c.loads->wing[0][i].F_w[2] - 4.0 * a.loads->wing[0][i].F_w[2]) <
                    1e-12 * fabs(a.mean.F[2]));
    ft_cycle_loads_destroy(&a.loads);
    ft_cycle_loads_destroy(&b.loads);
    ft_cycle_loads_destroy(&c.loads);
}

/* Added mass alone: the wing-frame normal force is -m' d(v_n)/dt, a time
 * derivative of a periodic function, so its cycle mean vanishes for any
 * periodic motion (here tilted and offset, in forward flight). Tolerance
 * 1e-10 of the peak: the sample mean of a smooth periodic function is
 * exponentially accurate in the number of samples (200). */
static void test_added_mass_normal_force_averages_to_zero(void **state)
{
    (void)state;
    qs_run r;
    setup_run(&r);
    r.opt.translational = 0;
    r.opt.rotational = 0;
    set_both(&r.fx.c.kinematics, 55 * DEG, 12 * DEG, 25 * DEG);
    r.fx.c.flight.speed = 0.5;
    run_qs(&r, 200);
    double peak = 0.0, mean_n = 0.0;
    for (int i = 0; i < r.loads->n; i++) {
        double fz = r.loads->wing[0][i].F_w[2];
        peak = fmax(peak, fabs(fz));
        mean_n += fz / r.loads->n;
    }
    assert_true(peak > 1e-3 * r.fx.vehicle.weight);
    assert_true(fabs(mean_n) < 1e-10 * peak);
    ft_cycle_loads_destroy(&r.loads);
}

/* Added mass in the impulse form is minus the rate of change of a periodic
 * fluid impulse, so over a cycle of any periodic motion in non-turning flight
 * its mean force vanishes, and so does its mean power (the fluid's kinetic
 * energy is periodic; mean P = V . mean F = 0); in hover the mean moment
 * about the CG vanishes too. Tolerance 1e-10 of the peak (spectrally
 * accurate sample means over 256 phases). */
static void test_added_mass_impulse_averages_to_zero(void **state)
{
    (void)state;
    for (int flight = 0; flight < 2; flight++) {
        qs_run r;
        setup_run(&r);
        r.opt.translational = 0;
        r.opt.rotational = 0;
        set_both(&r.fx.c.kinematics, 52 * DEG, 9 * DEG, flight ? 30 * DEG : 0.0);
        r.fx.c.kinematics.wing[1].phi_max = 47 * DEG; /* asymmetric on purpose */
        r.fx.c.flight.speed = flight ? 0.8 : 0.0;
        r.fx.c.flight.path_angle = flight ? 10 * DEG : 0.0;
        run_qs(&r, 256);
        double pkF = 0.0, pkM = 0.0, pkP = 0.0;
        for (int i = 0; i < r.loads->n; i++)
            for (int s = 0; s < FT_NWINGS; s++) {
                const ft_wing_loads *w = &r.loads->wing[s][i];
                pkF = fmax(pkF, v3n(w->F_b));
                pkM = fmax(pkM, v3n(w->M_cg));
                pkP = fmax(pkP, fabs(w->power));
            }
        assert_true(pkF > 1e-2 * r.fx.vehicle.weight && pkP > 0.0);
        for (int k = 0; k < 3; k++) {
            if (fabs(r.mean.F[k]) > 1e-10 * pkF)
                fail_msg("flight %d: mean F[%d] = %g (peak %g)", flight, k, r.mean.F[k], pkF);
            if (!flight && fabs(r.mean.M[k]) > 1e-10 * pkM)
                fail_msg("hover: mean M[%d] = %g (peak %g)", k, r.mean.M[k], pkM);
        }
        if (fabs(r.mean.power) > 1e-10 * pkP)
            fail_msg("flight %d: mean power %g (peak %g)", flight, r.mean.power, pkP);
        ft_cycle_loads_destroy(&r.loads);
    }
}

/* Symmetric hover. Rotational circulation alone: zero mean vertical and
 * horizontal force, since |U| omega_y cos(psi) is odd about mid-stroke.
 * Added mass alone, normal part only (Sane & Dickinson): per strip F_z = -m' cos(psi) d/dt(r phi_dot sin psi -
 * e c psi_dot), m' = rho pi c^2 / 4, e c the mid-chord offset ahead of the
 * pitch axis; the first part is odd about mid-stroke and the second
 * integrates by parts to the closed form
 *   mean F_z = 2 rho (pi/4) e <psi_dot^2 sin psi> \int c^3 dr   (two wings),
 * zero when the pitch axis is at mid-chord. <.> is computed here from the
 * angles, \int c^3 dr by Simpson on 4000 panels. Tolerance 1e-6: 400
 * strips integrate c^3 of the rounded planform to ~1e-7. */
static void test_unsteady_terms_hover_means(void **state)
{
    (void)state;
    for (int term = 0; term < 2; term++)
        for (int mid = 0; mid < 2; mid++) {
            qs_run h;
            setup_run(&h);
            h.opt.translational = 0;
            h.opt.rotational = term == 0;
            h.opt.added_mass = term == 1;
            h.opt.added_mass_form = FT_ADDED_MASS_NORMAL;
            h.opt.strips = 400;
            if (mid) {
                h.fx.c.vehicle.wing.pitch_axis = 0.5;
                ft_error err;
                assert_int_equal(ft_vehicle_init(&h.fx.c.vehicle, &h.fx.vehicle, &err), FT_OK);
            }
            const int n = 200;
            run_qs(&h, n);
            double pk = 0.0;
            for (int i = 0; i < h.loads->n; i++)
                pk = fmax(pk, fabs(h.loads->wing[0][i].F_b[2]));
            assert_true(pk > 1e-3 * h.fx.vehicle.weight);
            assert_true(fabs(h.mean.F[0]) < 1e-10 * pk);
            double expect = 0.0;
            if (term == 1) {
                const ft_planform *pf = &h.fx.vehicle.wing;
                double r0 = pf->spec.root_offset, R = pf->spec.length, c3 = 0.0;
                const int panels = 4000;
                for (int j = 0; j <= panels; j++) {
                    double c = ft_planform_chord(pf, r0 + (R - r0) * j / panels);
                    double wgt = (j == 0 || j == panels) ? 1.0 : (j % 2 ? 4.0 : 2.0);
                    c3 += wgt * c * c * c;
                }
                c3 *= (R - r0) / (3.0 * panels);
                double avg = 0.0;
                for (int i = 0; i < n; i++) {
                    ft_wing_angles a;
                    ft_wing_angles_eval(&h.fx.c.kinematics.wing[0], h.fx.c.kinematics.frequency,
                                        h.loads->time[i], &a);
                    avg += a.psi_dot * a.psi_dot * sin(a.psi) / n;
                }
                double e = -(0.5 - pf->spec.pitch_axis);
                expect = 2.0 * h.fx.c.flight.air.density * 0.25 * M_PI * e * avg * c3;
                if (!mid)
                    assert_true(fabs(expect) > 0.05 * h.fx.vehicle.weight);
            }
            if (fabs(h.mean.F[2] - expect) > 1e-6 * pk)
                fail_msg("term %d mid %d: mean Fz %g, theory %g", term, mid, h.mean.F[2], expect);
            ft_cycle_loads_destroy(&h.loads);
        }
}

/* In hover the dissertation's whole-wing model equals the blade-element
 * translational model: both integrate q c over the span with the same
 * angle of attack (psi) everywhere, 1/2 rho phi_dot^2 \int c r^2 dr =
 * 1/2 rho V_tip^2 S r2^2. With 400 strips the quadrature error is < 1e-9. */
static void test_dissertation_model_matches_strips_in_hover(void **state)
{
    (void)state;
    qs_run a, b;
    setup_run(&a);
    setup_run(&b);
    a.opt.rotational = b.opt.rotational = 0;
    a.opt.added_mass = b.opt.added_mass = 0;
    a.opt.strips = 400;
    b.opt.variant = FT_QS_DISSERTATION;
    run_qs(&a, 50);
    run_qs(&b, 50);
    for (int i = 0; i < a.loads->n; i++)
        for (int k = 0; k < 3; k++)
            assert_true(fabs(a.loads->wing[0][i].F_w[k] - b.loads->wing[0][i].F_w[k]) <
                        1e-9 * a.fx.vehicle.weight);
    ft_cycle_loads_destroy(&a.loads);
    ft_cycle_loads_destroy(&b.loads);
}

/* Spanwise quadrature converges: 20 strips (default) within 2e-4 of 400. */
static void test_strip_convergence(void **state)
{
    (void)state;
    qs_run a, b;
    setup_run(&a);
    setup_run(&b);
    b.opt.strips = 400;
    run_qs(&a, 100);
    run_qs(&b, 100);
    assert_true(rel_diff(a.mean.F[2], b.mean.F[2], 0) < 2e-4);
    assert_true(rel_diff(a.mean.power, b.mean.power, 0) < 2e-4);
    ft_cycle_loads_destroy(&a.loads);
    ft_cycle_loads_destroy(&b.loads);
}

/* Derived loads are consistent: M_cg = M_hinge + h x F_B, F_B = R_BW F_W,
 * P = -M_hinge . omega. Tolerance 1e-13 relative (a few operations). */
static void test_completion_identities(void **state)
{
    (void)state;
    qs_run r;
    setup_run(&r);
    set_both(&r.fx.c.kinematics, 40 * DEG, -5 * DEG, 10 * DEG);
    r.fx.c.flight.speed = 0.3;
    run_qs(&r, 40);
    double W = r.fx.vehicle.weight, WR = W * r.fx.vehicle.wing.spec.length;
    for (int i = 0; i < r.loads->n; i++)
        for (int s = 0; s < FT_NWINGS; s++) {
            const ft_wing_state *st = &r.loads->state[s][i];
            const ft_wing_loads *w = &r.loads->wing[s][i];
            const double *h = st->hinge, *F = w->F_b;
            double hxF[3] = {h[1] * F[2] - h[2] * F[1], h[2] * F[0] - h[0] * F[2],
                             h[0] * F[1] - h[1] * F[0]};
            double P = 0.0;
            for (int k = 0; k < 3; k++) {
                double Fb = 0.0;
                for (int j = 0; j < 3; j++)
                    Fb += st->R_bw[k][j] * w->F_w[j];
                assert_true(fabs(Fb - F[k]) < 1e-13 * W);
                assert_true(fabs(w->M_cg[k] - (w->M_hinge[k] + hxF[k])) < 1e-13 * WR);
                P -= w->M_hinge[k] * st->omega[k];
            }
            assert_true(fabs(P - w->power) <= 1e-13 * fabs(P) + 1e-22);
        }
    ft_cycle_loads_destroy(&r.loads);
}

/* Momentum inflow: the converged induced velocity satisfies hover momentum
 * theory w = sqrt(T / (2 rho A)), A = 2 phi_max R^2, for the thrust the
 * model then produces, and it lowers the lift at the same kinematics.
 * Tolerance 1e-9: the fixed point is iterated to 1e-13 of U_ref. */
static void test_momentum_inflow_hover(void **state)
{
    (void)state;
    qs_run a, b;
    setup_run(&a);
    setup_run(&b);
    b.opt.inflow = FT_INFLOW_MOMENTUM;
    ft_error err;
    ft_aero_model *m = NULL;
    assert_int_equal(ft_qs_create(&b.opt, &m, &err), FT_OK);
    assert_int_equal(ft_cycle_loads_create(100, &b.loads, &err), FT_OK);
    assert_int_equal(ft_aero_evaluate(m, &b.fx.vehicle, &b.fx.c.flight, &b.fx.c.kinematics,
                                      b.loads, &err),
                     FT_OK);
    ft_cycle_loads_mean(b.loads, &b.mean);
    double w = ft_qs_last_inflow(m);
    ft_aero_destroy(&m);
    run_qs(&a, 100);
    double T = -b.mean.F[2], R = b.fx.vehicle.wing.spec.length;
    double A = 2.0 * b.fx.c.kinematics.wing[0].phi_max * R * R;
    double w_mt = sqrt(T / (2.0 * b.fx.c.flight.air.density * A));
    assert_true(w > 0.0);
    assert_true(rel_diff(w, w_mt, 0) < 1e-9);
    assert_true(-b.mean.F[2] < -a.mean.F[2]);
    ft_cycle_loads_destroy(&a.loads);
    ft_cycle_loads_destroy(&b.loads);
}

/* Symmetric hover, full model: rotational and (impulse) added-mass terms
 * add no mean vertical force, and the translational lift is vertical with
 * alpha = min(psi, pi - psi) and |U| = r |phi_dot| on every strip, so
 *   mean F_z = -2 (rho/2) \int c r^2 dr <phi_dot^2 C_L(alpha)>,
 * \int c r^2 dr = S R^2 r2^2. <.> from the angles over the same 200 phases;
 * tolerance 1e-6 (400 strips integrate c r^2 to ~1e-8). Also the signs:
 * lift up, power positive, nose-up pitching moment from hinges ahead of
 * the CG. */
static void test_hover_lift_closed_form(void **state)
{
    (void)state;
    qs_run r;
    setup_run(&r);
    r.opt.strips = 400;
    set_both(&r.fx.c.kinematics, 45.3 * DEG, 0, 0);
    const int n = 200;
    run_qs(&r, n);
    double avg = 0.0;
    for (int i = 0; i < n; i++) {
        ft_wing_angles a;
        ft_wing_angles_eval(&r.fx.c.kinematics.wing[0], r.fx.c.kinematics.frequency,
                            r.loads->time[i], &a);
        double alpha = fmin(a.psi, M_PI - a.psi), cl, cd;
        ft_coef_eval(FT_COEF_DEFAULT, alpha, &cl, &cd);
        avg += a.phi_dot * a.phi_dot * cl / n;
    }
    const ft_planform *pf = &r.fx.vehicle.wing;
    double R = pf->spec.length;
    double expect = -r.fx.c.flight.air.density * pf->area * R * R * pf->r2_hat * pf->r2_hat * avg;
    if (rel_diff(r.mean.F[2], expect, 0) > 1e-6)
        fail_msg("mean Fz %g, closed form %g", r.mean.F[2], expect);
    assert_true(r.mean.lift > 0.0 && r.mean.power > 0.0);
    assert_true(r.mean.lift_to_power > 0.0 && r.mean.lift_to_drag > 0.0);
    assert_true(r.mean.M[1] > 0.0);
    ft_cycle_loads_destroy(&r.loads);
}

/* Body crossflow model: nothing in hover; at zero incidence a pure axial
 * drag 1/2 rho V^2 (pi d^2/4) C_D(Re_d) opposing the flight; nose up, the
 * crossflow adds an upward force. Tolerance 1e-12 (same formula). */
static void test_body_aerodynamics(void **state)
{
    (void)state;
    qs_run r;
    setup_run(&r);
    r.fx.c.vehicle.body.aerodynamics = 1;
    ft_error err;
    assert_int_equal(ft_vehicle_init(&r.fx.c.vehicle, &r.fx.vehicle, &err), FT_OK);
    run_qs(&r, 20);
    for (int k = 0; k < 3; k++)
        assert_true(r.mean.body_F[k] == 0.0);
    double V = 0.5, d = r.fx.c.vehicle.body.diameter, nu = r.fx.c.flight.air.kinematic_viscosity;
    r.fx.c.flight.speed = V;
    run_qs(&r, 20);
    double Re = V * d / nu, cd = 24.0 / Re * (1.0 + 0.15 * pow(Re, 0.687));
    double D = 0.5 * r.fx.c.flight.air.density * V * V * 0.25 * M_PI * d * d * cd;
    assert_true(rel_diff(r.mean.body_F[0], -D, 0) < 1e-12);
    assert_true(fabs(r.mean.body_F[2]) < 1e-15 * D);
    assert_true(D > 0.01 * r.fx.vehicle.weight && D < 0.1 * r.fx.vehicle.weight);
    r.fx.c.flight.body_pitch = 20 * DEG;
    run_qs(&r, 20);
    assert_true(r.mean.body_F[2] < 0.0);
    assert_true(r.mean.body_F[0] < 0.0);
    ft_cycle_loads_destroy(&r.loads);
}

static void test_bad_options(void **state)
{
    (void)state;
    ft_qs_options o;
    ft_qs_options_default(&o);
    ft_error err;
    ft_aero_model *m = NULL;
    o.strips = 0;
    assert_int_equal(ft_qs_create(&o, &m, &err), FT_ERANGE);
    assert_null(m);
    ft_qs_options_default(&o);
    o.induced_factor = NAN;
    assert_int_equal(ft_qs_create(&o, &m, &err), FT_ERANGE);
    ft_qs_options_default(&o);
    o.fit = FT_COEF_COUNT;
    assert_int_equal(ft_qs_create(&o, &m, &err), FT_EINVAL);
    ft_aero_destroy(&m); /* NULL is accepted */
    assert_true(isnan(ft_qs_last_inflow(NULL)));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_coefficient_fits),
        cmocka_unit_test(test_fast_coefficients),
        cmocka_unit_test(test_mirror_symmetry),
        cmocka_unit_test(test_amplitude_scaling),
        cmocka_unit_test(test_density_and_frequency_scaling),
        cmocka_unit_test(test_added_mass_normal_force_averages_to_zero),
        cmocka_unit_test(test_added_mass_impulse_averages_to_zero),
        cmocka_unit_test(test_unsteady_terms_hover_means),
        cmocka_unit_test(test_dissertation_model_matches_strips_in_hover),
        cmocka_unit_test(test_strip_convergence),
        cmocka_unit_test(test_completion_identities),
        cmocka_unit_test(test_momentum_inflow_hover),
        cmocka_unit_test(test_hover_lift_closed_form),
        cmocka_unit_test(test_body_aerodynamics),
        cmocka_unit_test(test_bad_options),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
