/* flaptrim stability: flight stability of the trimmed vehicle, averaged
 * and time-periodic (flaptrim/stability.h, docs/cli.md). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cJSON.h>

#include "commands.h"
#include "common.h"
#include "couple_input.h"
#include "sweep_stability.h"
#include "trim_input.h"
#include "flaptrim/qs.h"
#include "flaptrim/stability.h"
#include "flaptrim/trim.h"
#include "flaptrim/csv.h"
#include "flaptrim/output.h"
#include "flaptrim/json_file.h"
#include "flaptrim/results_json.h"
#include "flaptrim/plot.h"

#define DEG (180.0 / M_PI)

/* modes.csv: one row per mode; system 0 longitudinal (u, w, q, theta),
 * 1 lateral (v, p, r, phi); eigenvector components non-dimensional. */
static ft_status write_modes_csv(ft_output_set *set, const char *path, const ft_stability_result *r,
                                 ft_error *err)
{
    static const char *const names[] = {
        "system", "oscillatory", "stable", "re_per_s", "im_per_s", "re_nd", "im_nd",
        "time_to_double_s", "time_to_half_s", "period_s", "damping_ratio",
        "natural_frequency_rad_s", "mag1", "phase1_deg", "mag2", "phase2_deg", "mag3",
        "phase3_deg", "mag4", "phase4_deg"};
    enum { NC = sizeof names / sizeof *names };
    ft_csv_writer *w = NULL;
    ft_status st = ft_csv_writer_open(path, NC, names, 0, &w, err);
    for (int sys = 0; sys < 2 && st == FT_OK; sys++) {
        const ft_mode *m = sys ? r->lat : r->lon;
        for (int i = 0; i < (sys ? r->n_lat : r->n_lon) && st == FT_OK; i++) {
            double row[NC] = {sys,          m[i].oscillatory,   m[i].stable,
                              m[i].re,      m[i].im,            m[i].re_nd,
                              m[i].im_nd,   m[i].time_to_double, m[i].time_to_half,
                              m[i].period,  m[i].damping_ratio, m[i].natural_frequency};
            for (int c = 0; c < 4; c++) {
                row[12 + 2 * c] = m[i].vec_mag[c];
                row[13 + 2 * c] = m[i].vec_phase[c] * DEG;
            }
            st = ft_csv_writer_row(w, row, err);
        }
    }
    return ft_csv_writer_end_into(&w, set, st, err);
}

/* modes.png: per system, the eigenvector magnitude and phase of every mode
 * against the state (1..4), one series per mode. */
static ft_status plot_modes(ft_output_set *set, const char *path, const ft_stability_result *r,
                            ft_error *err)
{
    static const double xs[4] = {1, 2, 3, 4};
    double mag[8][4], ph[8][4];
    char label[8][64];
    ft_plot_series smag[2][4], sph[2][4];
    for (int sys = 0; sys < 2; sys++) {
        const ft_mode *m = sys ? r->lat : r->lon;
        int n = sys ? r->n_lat : r->n_lon;
        for (int i = 0; i < n; i++) {
            int k = 4 * sys + i;
            for (int c = 0; c < 4; c++) {
                mag[k][c] = m[i].vec_mag[c];
                ph[k][c] = m[i].vec_phase[c] * DEG;
            }
            snprintf(label[k], sizeof label[k], "%s %.3g%s%.3gi /s", m[i].kind, m[i].re,
                     m[i].oscillatory ? " +- " : " ", m[i].oscillatory ? m[i].im : 0.0);
            if (!m[i].oscillatory)
                snprintf(label[k], sizeof label[k], "%s %.3g /s", m[i].kind, m[i].re);
            smag[sys][i] = (ft_plot_series){xs, mag[k], 4, label[k], FT_MARKER_CIRCLE, FT_LINE_SOLID};
            sph[sys][i] = (ft_plot_series){xs, ph[k], 4, NULL, FT_MARKER_CIRCLE, FT_LINE_SOLID};
        }
    }
    ft_plot_panel panels[4] = {
        {"lon. |x|", smag[0], (size_t)r->n_lon, true, false, 0.0},
        {"lon. phase, deg", sph[0], (size_t)r->n_lon, false, false, 0.0},
        {"lat. |x|", smag[1], (size_t)r->n_lat, true, false, 0.0},
        {"lat. phase, deg", sph[1], (size_t)r->n_lat, false, false, 0.0}};
    ft_plot_panels_spec spec = {path,   "eigenvectors (non-dimensional, largest = 1)",
                                "state (u+ w+ q+ #gh | v+ p+ r+ #gf): 1 u|v, 2 w|p, 3 q|r, 4 #gh|#gf", panels, 4, 0,
                                1000, set};
    return ft_plot_panels(&spec, err);
}

static void print_modes(const char *title, const ft_mode *m, int n)
{
    printf("%s\n  %-12s %-24s %-22s %-18s %-10s %s\n", title, "kind", "lambda [1/s]",
           "lambda t_ref [-]", "t_double/half [s]", "period [s]", "zeta");
    for (int i = 0; i < n; i++) {
        char lam[48], nd[48], t[32], per[24];
        if (m[i].oscillatory) {
            snprintf(lam, sizeof lam, "%.4g +- %.4gi", m[i].re, m[i].im);
            snprintf(nd, sizeof nd, "%.4g +- %.4gi", m[i].re_nd, m[i].im_nd);
            snprintf(per, sizeof per, "%.4g", m[i].period);
        } else {
            snprintf(lam, sizeof lam, "%.4g", m[i].re);
            snprintf(nd, sizeof nd, "%.4g", m[i].re_nd);
            snprintf(per, sizeof per, "-");
        }
        if (m[i].stable)
            snprintf(t, sizeof t, "half %.4g", m[i].time_to_half);
        else if (m[i].re > 0.0)
            snprintf(t, sizeof t, "double %.4g", m[i].time_to_double);
        else
            snprintf(t, sizeof t, "neutral");
        printf("  %-12s %-24s %-22s %-18s %-10s %.3f%s\n", m[i].kind, lam, nd, t, per,
               m[i].damping_ratio, m[i].stable ? "" : "  UNSTABLE");
    }
}

static void print_summary(const ft_case *c, const char *model, const ft_stability_result *r)
{
    printf("stability (%s model, %d cycle evaluations): U_ref %.4g m/s, t_ref %.4g ms, "
           "f %.4g Hz\n",
           model, r->evaluations, r->u_ref, r->t_ref * 1e3, c->kinematics.frequency);
    print_modes("longitudinal (u, w, q, theta):", r->lon, r->n_lon);
    print_modes("lateral (v, p, r, phi):", r->lat, r->n_lat);
    if (r->coupling > 1e-6)
        printf("note: longitudinal-lateral coupling %.3g (asymmetric flight): the blocks are "
               "approximate, the full eigenvalues are in stability.json\n",
               r->coupling);
    if (r->floquet) {
        double rmax = 0.0;
        for (int i = 0; i < FT_SX_N; i++)
            rmax = fmax(rmax, hypot(r->rho_re[i], r->rho_im[i]));
        printf("Floquet (one cycle, %d RK4 steps): largest |multiplier| %.6g; max |lambda| / "
               "(2 pi f) = %.3g\n",
               r->samples / 2, rmax, r->mode_to_flap_ratio);
        static const char *const sysname[2] = {"longitudinal", "lateral"};
        for (int sys = 0; sys < 2; sys++) {
            printf("  %-12s exponents [1/s]:", sysname[sys]);
            for (int i = 0; i < 4; i++) {
                if (r->block_mu_im[sys][i] < 0.0)
                    continue;
                if (r->block_mu_im[sys][i] > 0.0)
                    printf(" %.4g +- %.4gi", r->block_mu_re[sys][i], r->block_mu_im[sys][i]);
                else
                    printf(" %.4g", r->block_mu_re[sys][i]);
            }
            printf("; largest relative change %.2g: averaged model %s\n",
                   r->block_difference[sys],
                   ft_stability_adequate(r, sys) ? "adequate" : "NOT adequate");
        }
    }
}

/* Trim with model m from the case's kinematics; c takes the trim. */
static int trim_first(ft_case *c, const ft_vehicle *v, ft_aero_model *m)
{
    ft_error err;
    ft_trim_result *tr = calloc(1, sizeof *tr);
    if (!tr) {
        ft_error_set(&err, FT_ENOMEM, "out of memory");
        return cli_fail(&err);
    }
    ft_status st = ft_trim_solve(m, v, &c->flight, &c->kinematics, &c->trim, tr, &err);
    int rc = EXIT_OK;
    if (st != FT_OK) {
        ft_error_prefix(&err, "trim before the stability analysis: ");
        rc = cli_fail(&err);
    } else {
        c->kinematics = tr->kinematics;
        c->flight = tr->flight;
    }
    free(tr);
    return rc;
}

int cmd_stability(int argc, char **argv)
{
    static const char *kin_file, *from_couple;
    static int force;
    static const cli_command cmd = {
        "stability", "Flight stability of the trimmed vehicle: stability derivatives of the\n"
                     "case's QS model by central differences in body velocity and rate, the\n"
                     "linearised 6-DOF rigid body, longitudinal and lateral modes, and the\n"
                     "Floquet multipliers of the time-periodic system over one cycle. Trims\n"
                     "first (with QS + the frozen delta of a coupled trim under --from-couple)\n"
                     "unless --kinematics gives a trim.json. Writes DIR/stability.json,\n"
                     "DIR/modes.csv and DIR/modes.png.",
        "flaptrim stability CASE [-o DIR] [--kinematics trim.json [--force]] [--from-couple DIR]\n"
        "       [--set S.K=V]... [--json]",
        {{"kinematics", &kin_file, NULL, "take the trimmed kinematics from a trim.json"},
         {"force", NULL, &force, "accept a --kinematics trim.json that did not converge"},
         {"from-couple", &from_couple, NULL,
          "DIR a converged coupled trim: the model is QS + its delta (frozen)"}},
        1};
    kin_file = from_couple = NULL;
    force = 0;
    cli_args a;
    ft_case c;
    int rc = cli_begin(&cmd, argc, argv, &a, &c);
    if (rc >= 0)
        return rc;
    ft_error err;
    if (kin_file && cli_apply_trim_json(kin_file, force, &c, &err) != FT_OK)
        return cli_fail_input(&err);
    ft_vehicle v;
    ft_aero_model *qs = NULL, *qsd = NULL, *m = NULL;
    ft_delta *delta = NULL;
    int couple_iteration = -1;
    ft_stability_result *r = calloc(1, sizeof *r);
    cJSON *o = NULL;
    ft_output_set *set = NULL;
    ft_status st = r ? ft_vehicle_init(&c.vehicle, &v, &err)
                     : ft_error_set(&err, FT_ENOMEM, "out of memory");
    if (st == FT_OK)
        st = ft_qs_create(&c.qs, &qs, &err);
    m = qs;
    if (st == FT_OK && from_couple) {
        st = cli_load_couple_delta(from_couple, &c, &delta, &couple_iteration, &err);
        if (st != FT_OK) { /* a missing or unfinished coupled trim is bad input */
            rc = cli_fail_input(&err);
            goto cleanup;
        }
        st = ft_qs_delta_create(qs, delta, &qsd, &err);
        m = qsd;
    }
    if (st != FT_OK) {
        rc = cli_fail(&err);
        goto cleanup;
    }
    if (!kin_file && (rc = trim_first(&c, &v, m)) != EXIT_OK)
        goto cleanup;
    ft_stability_options opt;
    cli_stability_options(&c, &opt);
    st = ft_stability_analyse(m, &v, &c.flight, &c.kinematics, &opt, r, &err);
    if (st != FT_OK) {
        rc = cli_fail(&err);
        goto cleanup;
    }
    const char *dir;
    if ((rc = cli_output_dir(&a, &c, &dir)) != EXIT_OK)
        goto cleanup;
    o = ft_stability_result_json(&c, ft_aero_name(m), r);
    if (from_couple) {
        cJSON *fc = cJSON_AddObjectToObject(o, "from_couple");
        cJSON_AddStringToObject(fc, "directory", from_couple);
        cJSON_AddNumberToObject(fc, "delta_iteration", couple_iteration);
    }
    char path[FT_PATH_MAX];
    st = ft_output_set_create(&set, &err);
    if (st == FT_OK && !cli_path(path, dir, "modes.csv"))
        st = write_modes_csv(set, path, r, &err);
    if (st == FT_OK && c.output.plots && !cli_path(path, dir, "modes.png"))
        st = plot_modes(set, path, r, &err);
    if (st == FT_OK && !cli_path(path, dir, "stability.json"))
        st = ft_json_write_into(set, path, o, &err);
    if (st == FT_OK)
        st = ft_output_set_commit(&set, &err);
    if (st != FT_OK) {
        rc = cli_fail(&err);
        goto cleanup;
    }
    if (a.json) {
        char *t = cJSON_Print(o);
        if (t)
            printf("%s\n", t);
        cJSON_free(t);
    } else {
        print_summary(&c, ft_aero_name(m), r);
        printf("wrote %s/stability.json, modes.csv%s\n", dir, c.output.plots ? ", modes.png" : "");
    }

cleanup:
    ft_output_set_abort(&set);
    cJSON_Delete(o);
    ft_aero_destroy(&qsd);
    ft_aero_destroy(&qs);
    ft_delta_destroy(&delta);
    free(r);
    return rc;
}
