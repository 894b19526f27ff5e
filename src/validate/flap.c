/* The single flapping wing of cases 3 and 4 (dissertation §4.3, §5.1):
 * one CFD run and the QS model on the same kinematics.
 *
 * Wing: the blowfly (ARL) planform, R = 3 mm, root offset 0.75 mm,
 * AR = R/c̄ = 2.7, pitch axis at the leading edge, a thin plate of
 * ft_cfd_wing_default_mask(Δx); only the right wing is registered, hinge
 * at the origin of the body frame. Kinematics: the standard law,
 * φ_max = 60°, φ_off = β = 0 (hover), α_mid and f as given, C = 2.7.
 *
 * Solver units: length R, time 1/f, so ν* = ν/(R² f) and the motion is
 * the same for every f; loads back in SI (F ρ R⁴ f², M ρ R⁵ f²). Cubic
 * box of side `box` R with the hinge at (L/2, L/2 − 0.55, L/2), so the
 * swept disc (y from 0.125 to 1 R, x within ±0.87 R) sits in the middle;
 * sponge 0.3 R, C_sp = 0.05 (the CFD model's defaults), fluid at rest.
 * C_η = 0.25 Δx / U_tip (U_tip = 2π φ_max R f, the largest wing speed):
 * with (K Δx)²/ν larger at every Re here, this is ft_val_c_eta's
 * convective branch with K = 0.25, chosen so that the fixed steps of the
 * time study (cfl_tip <= 0.2) stay under 0.9 C_η.
 *
 * Lift L = −F_z (body), drag D = −F·t̂ sign(φ̇) (t̂ the stroke tangent:
 * the force component opposing the stroke velocity), power P = −M_h·ω,
 * per instant; cycle means over the last cycle (periodic trapezoids over
 * the steps), histories at FT_VAL_PHASES phases (periodic linear
 * interpolation). The QS model (blade element, default options) runs on
 * the same vehicle and kinematics at the same phases. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/linalg.h"
#include "flaptrim/case.h"
#include "flaptrim/ns.h"
#include "flaptrim/cfd_masks.h"
#include "flaptrim/qs.h"
#include "validate/internal.h"

static const double PHI_MAX = 60.0 * M_PI / 180.0;

static double tip_speed(void) { return 2.0 * M_PI * PHI_MAX; } /* [R f] */

static double grid_dx(const ft_val_flap_setup *s) { return s->box / s->n; }

double ft_val_flap_work(const ft_val_flap_setup *s)
{
    double dx = grid_dx(s), u = tip_speed();
    double dt =
        s->cfl_tip > 0.0 ? s->cfl_tip * dx / u : fmin(s->cfl * dx / (1.2 * u), 0.225 * dx / u);
    return (double)s->n * s->n * s->n * s->cycles / dt;
}

/* The vehicle, flight and kinematics of the wing (both wings of the
 * kinematics carry the motion; only the right one is used). */
static ft_status flap_model(const ft_val_flap_setup *s, ft_vehicle *v, ft_flight *fl,
                            ft_kinematics *k, ft_error *err)
{
    ft_case c;
    ft_case_default(&c);
    ft_vehicle_spec vs = c.vehicle;
    vs.wing.kind = FT_PLANFORM_BLOWFLY;
    vs.wing.length = 3e-3;
    vs.wing.root_offset = 0.75e-3;
    vs.wing.aspect_ratio = 2.7;
    vs.wing.pitch_axis = 0.0;
    vs.hinge[0] = vs.hinge[1] = vs.hinge[2] = 0.0;
    *fl = c.flight;
    fl->speed = 0.0;
    memset(k, 0, sizeof *k);
    k->frequency = s->freq_hz;
    for (int w = 0; w < FT_NWINGS; w++) {
        ft_wing_motion *m = &k->wing[w];
        m->law = FT_LAW_STANDARD;
        m->phi_max = PHI_MAX;
        m->alpha_mid = s->alpha_deg * M_PI / 180.0;
        m->pitch_sharpness = 2.7;
    }
    return ft_vehicle_init(&vs, v, err);
}

/* Per-instant lift, drag and power of the right wing from its body-frame
 * force and hinge moment at time t [s]. */
static void instant(const ft_kinematics *k, double t, const double F[3], const double M[3],
                    double *L, double *D, double *P)
{
    ft_wing_state ws;
    const double h0[3] = {0, 0, 0};
    ft_kinematics_state(k, FT_WING_RIGHT, h0, t, &ws);
    double sg = ws.angles.phi_dot >= 0.0 ? 1.0 : -1.0;
    *L = -F[2];
    *D = -v3_dot(F, ws.tangent) * sg;
    *P = -v3_dot(M, ws.omega);
}

static ft_status run_qs(const ft_vehicle *v, const ft_flight *fl, const ft_kinematics *k,
                        ft_validate_flap_run *out, ft_error *err)
{
    ft_qs_options qo;
    ft_qs_options_default(&qo);
    ft_aero_model *m = NULL;
    ft_cycle_loads *L = NULL;
    ft_status st = ft_qs_create(&qo, &m, err);
    if (st == FT_OK)
        st = ft_cycle_loads_create(FT_VAL_PHASES, &L, err);
    if (st == FT_OK)
        st = ft_aero_evaluate(m, v, fl, k, L, err);
    if (st == FT_OK) {
        double sl = 0, sd = 0, sp = 0;
        for (int i = 0; i < FT_VAL_PHASES; i++) {
            const ft_wing_loads *wl = &L->wing[FT_WING_RIGHT][i];
            instant(k, L->time[i], wl->F_b, wl->M_hinge, &out->qs_L[i], &out->qs_D[i],
                    &out->qs_P[i]);
            sl += out->qs_L[i];
            sd += out->qs_D[i];
            sp += out->qs_P[i];
        }
        out->qs_lift_N = sl / FT_VAL_PHASES;
        out->qs_drag_N = sd / FT_VAL_PHASES;
        out->qs_power_W = sp / FT_VAL_PHASES;
    }
    ft_cycle_loads_destroy(&L);
    ft_aero_destroy(&m);
    return st;
}

/* First sample index with t >= t0. */
static long first_at(const ft_val_series *s, double t0)
{
    long i = 0;
    while (i < s->n && s->col[0][i] < t0 - 1e-12)
        i++;
    return i;
}

ft_status ft_val_flap_run(ft_val_case *vc, const ft_val_flap_setup *su, ft_validate_flap_run *out,
                          ft_error *err)
{
    memset(out, 0, sizeof *out);
    out->alpha_deg = su->alpha_deg;
    out->freq_hz = su->freq_hz;
    out->grid = su->n;
    ft_vehicle v;
    ft_flight fl;
    ft_kinematics k;
    ft_status st = flap_model(su, &v, &fl, &k, err);
    if (st != FT_OK)
        return st;
    const double R = v.wing.spec.length, f = su->freq_hz, rho = fl.air.density;
    out->re = ft_reference_velocity(&v, &k) * v.wing.mean_chord / fl.air.kinematic_viscosity;
    if ((st = run_qs(&v, &fl, &k, out, err)) != FT_OK)
        return st;
    double t_start = ft_val_wall();
    const double dx = grid_dx(su), ut = tip_speed();
    ft_ns_options so;
    ft_ns_options_default(&so);
    for (int a = 0; a < 3; a++) {
        so.n[a] = su->n;
        so.length[a] = su->box;
        so.sponge_thickness[a] = 0.3;
    }
    so.nu = fl.air.kinematic_viscosity / (R * R * f);
    so.c_eta = vc->opt->c_eta_scale * 0.25 * dx / ut;
    so.c_sponge = 0.05;
    so.cfl = su->cfl > 0.0 ? su->cfl : 0.2;
    so.dt_max = 0.01;
    if (su->cfl_tip > 0.0)
        so.dt_fixed = su->cfl_tip * dx / ut;
    so.impose_mean_flow = 1;
    so.threads = vc->opt->threads > 0 ? vc->opt->threads : 1;
    out->dx_R = dx;
    out->dt_fixed = so.dt_fixed;
    ft_cfd_wing w;
    memset(&w, 0, sizeof w);
    w.planform = v.wing;
    w.motion = k.wing[FT_WING_RIGHT];
    w.frequency = f;
    w.side = FT_WING_RIGHT;
    w.origin[0] = w.origin[2] = 0.5 * su->box;
    w.origin[1] = 0.5 * su->box - 0.55;
    ft_cfd_wing_default_mask(dx, &w.thickness, &w.smoothing);
    const double Fs = rho * R * R * R * R * f * f, Ms = Fs * R;
    const double T = su->cycles;
    /* one run per set-up: case 4's grid or time-step run that is also a
     * case 3 run shares its files, and a resume takes it whole */
    char name[96];
    snprintf(name, sizeof name, "flap_a%g_f%g_n%d_c%d", su->alpha_deg, su->freq_hz, su->n,
             su->cycles);
    if (su->cfl_tip > 0.0) {
        size_t len = strlen(name);
        snprintf(name + len, sizeof name - len, "_tip%g", su->cfl_tip);
    }
    const double idv[] = {su->alpha_deg, su->freq_hz, su->box, T,           w.thickness,
                          w.smoothing,   w.origin[0], w.origin[1], w.origin[2], Fs, Ms};
    ft_val_series sr = {.m = 4, .header = "t_over_T,lift_N,drag_N,power_W"};
    ft_val_store store;
    ft_ns_solver *s = NULL;
    int id = 0, finished = 0;
    const ft_val_run run = {name, ft_val_run_hash("flap", &so, idv, 11), NULL, 0, &so,
                            ft_val_add_wing, &w, T, "t/T", 1.0};
    st = ft_val_store_begin(&store, vc, &run, &sr, &s, &id, &finished, err);
    while (st == FT_OK && !finished && ft_ns_time(s) < T - 1e-8) {
        /* land on every cycle boundary */
        double t = ft_ns_time(s), next = floor(t + 1e-8) + 1.0;
        st = ft_ns_step(s, fmin(next, T) - t, err);
        ft_ns_loads l;
        if (st == FT_OK)
            st = ft_ns_part_loads(s, id, &l, err);
        if (st == FT_OK) {
            double F[3], M[3], row[4];
            for (int a = 0; a < 3; a++) {
                F[a] = l.force[a] * Fs;
                M[a] = l.moment[a] * Ms;
            }
            row[0] = l.t;
            instant(&k, l.t / f, F, M, &row[1], &row[2], &row[3]);
            st = ft_val_series_push(&sr, row, err);
        }
        const int cycle_end = fabs(ft_ns_time(s) - fmin(next, T)) < 1e-8;
        if (st == FT_OK)
            st = ft_val_store_step(&store, s, &sr, cycle_end ? FT_VAL_AT_CYCLE : 0, err);
        ft_val_case_step(vc, ft_ns_time(s), T, store.steps);
    }
    ft_ns_destroy(&s);
    if (st == FT_OK) {
        long i0 = first_at(&sr, T - 1.0), ip = first_at(&sr, T - 2.0);
        int n = (int)(sr.n - i0);
        if (n < 8)
            st = ft_error_set(err, FT_EINVAL, "flapping wing: too few steps in the last cycle");
        else {
            const double *ts = sr.col[0], *Ls = sr.col[1], *Ds = sr.col[2], *Ps = sr.col[3];
            out->lift_N = ft_periodic_mean(ts + i0, Ls + i0, n, 1.0);
            out->drag_N = ft_periodic_mean(ts + i0, Ds + i0, n, 1.0);
            out->power_W = ft_periodic_mean(ts + i0, Ps + i0, n, 1.0);
            for (int j = 0; j < FT_VAL_PHASES; j++) {
                double ph = (double)j / FT_VAL_PHASES, tq = T - 1.0 + ph;
                out->phase[j] = ph;
                out->L[j] = ft_periodic_interp(ts + i0, Ls + i0, n, 1.0, tq);
                out->D[j] = ft_periodic_interp(ts + i0, Ds + i0, n, 1.0, tq);
                out->P[j] = ft_periodic_interp(ts + i0, Ps + i0, n, 1.0, tq);
            }
            out->periodic_change = NAN;
            if (su->cycles >= 2 && i0 - ip >= 8) {
                double prev = ft_periodic_mean(ts + ip, Ls + ip, (int)(i0 - ip), 1.0);
                out->periodic_change = fabs(out->lift_N - prev) / fabs(out->lift_N);
            }
        }
    }
    if (st == FT_OK && !finished)
        st = ft_val_store_finish(&store, &sr, err);
    out->steps = store.steps;
    out->seconds = ft_val_wall() - t_start;
    ft_val_series_free(&sr);
    if (st != FT_OK)
        ft_error_prefix(err, "flapping wing alpha %g deg, %g Hz, %d^3: ", su->alpha_deg, su->freq_hz,
                        su->n);
    return st;
}
