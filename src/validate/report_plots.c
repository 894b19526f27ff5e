/* The PNG plots of the validation report (validate/report_plots.h). */
#include "validate/report_plots.h"

#include <math.h>
#include <stdio.h>

#include "flaptrim/plot.h"
#include "io/fsutil.h"

static ft_status plot_path(ft_vr_plots *pl, const char *name, char *path, ft_error *err)
{
    ft_status st = ft_path_join(path, FT_PATH_MAX, pl->dir, name, "", err);
    if (st != FT_OK)
        return st;
    if (pl->n < 16)
        snprintf(pl->names[pl->n++], sizeof pl->names[0], "%s", name);
    return FT_OK;
}

ft_status ft_vr_plot_sphere(ft_vr_plots *pl, const ft_vr_results *R, ft_error *err)
{
    const ft_validate_sphere_result *r = R->sphere;
    char path[FT_PATH_MAX];
    enum { NC = 60 };
    double xr[NC], cd[NC], wk[NC];
    for (int i = 0; i < NC; i++) {
        xr[i] = 8.0 + (110.0 - 8.0) * i / (NC - 1);
        cd[i] = ft_clift_sphere_cd(xr[i]);
        wk[i] = ft_sphere_wake_length_ref(xr[i]);
    }
    ft_plot_series s[1 + FT_VAL_GRIDS];
    double yc[FT_VAL_GRIDS][FT_VAL_SPHERE_RE], yw[FT_VAL_GRIDS][FT_VAL_SPHERE_RE];
    char lab[FT_VAL_GRIDS][32];
    static const ft_plot_marker mk[3] = {FT_MARKER_CIRCLE, FT_MARKER_SQUARE, FT_MARKER_TRIANGLE};
    s[0] = (ft_plot_series){xr, cd, NC, "Clift et al. 1978", FT_MARKER_NONE, FT_LINE_SOLID};
    for (int g = 0; g < r->n_grids; g++) {
        for (int i = 0; i < r->n_re; i++)
            yc[g][i] = r->cd[i][g];
        snprintf(lab[g], sizeof lab[g], "flaptrim %d^3", r->grid[g]);
        s[1 + g] = (ft_plot_series){r->re, yc[g], (size_t)r->n_re, lab[g], mk[g], FT_LINE_NONE};
    }
    ft_status st = plot_path(pl, "sphere_cd.png", path, err);
    ft_plot_spec sp = {path, "Sphere drag coefficient",
                       "Re", "C_D",
                       s,    (size_t)(1 + r->n_grids),
                       true, false,
                       0.0,  0,
                       0,    pl->set};
    if (st == FT_OK)
        st = ft_plot_lines(&sp, err);
    s[0] = (ft_plot_series){xr, wk, NC, "Taneda fit 0.6 ln(Re/20)", FT_MARKER_NONE, FT_LINE_SOLID};
    for (int g = 0; g < r->n_grids; g++) {
        for (int i = 0; i < r->n_re; i++)
            yw[g][i] = r->wake_D[i][g];
        s[1 + g] = (ft_plot_series){r->re, yw[g], (size_t)r->n_re, lab[g], mk[g], FT_LINE_NONE};
    }
    if (st == FT_OK)
        st = plot_path(pl, "sphere_wake.png", path, err);
    ft_plot_spec sw = {path, "Sphere recirculation length",
                       "Re", "L/D",
                       s,    (size_t)(1 + r->n_grids),
                       true, false,
                       0.0,  0,
                       0,    pl->set};
    if (st == FT_OK)
        st = ft_plot_lines(&sw, err);
    /* axial velocity behind the sphere, finest grid */
    ft_plot_series ax[FT_VAL_SPHERE_RE];
    char al[FT_VAL_SPHERE_RE][32];
    for (int i = 0; i < r->n_re; i++) {
        snprintf(al[i], sizeof al[i], "Re %g", r->re[i]);
        ax[i] = (ft_plot_series){r->line_x, r->line_u[i],   (size_t)r->n_line,
                                 al[i],     FT_MARKER_NONE, FT_LINE_SOLID};
    }
    if (st == FT_OK)
        st = plot_path(pl, "sphere_axis.png", path, err);
    ft_plot_spec sa = {path,
                       "Axial velocity on the wake axis (finest grid)",
                       "x/D from the centre",
                       "u/U",
                       ax,
                       (size_t)r->n_re,
                       true,
                       true,
                       0.0,
                       0,
                       0,
                       pl->set};
    if (st == FT_OK)
        st = ft_plot_lines(&sa, err);
    return st;
}

ft_status ft_vr_plot_wing(ft_vr_plots *pl, const ft_vr_results *R, ft_error *err)
{
    const ft_validate_wing_result *r = R->wing;
    char path[FT_PATH_MAX];
    ft_plot_series a = {r->tc, r->cl, (size_t)r->n, NULL, FT_MARKER_NONE, FT_LINE_SOLID};
    ft_plot_series b = {r->tc, r->cd, (size_t)r->n, NULL, FT_MARKER_NONE, FT_LINE_SOLID};
    ft_plot_panel panels[2] = {{"C_L", &a, 1, false, false, 0.0},
                               {"C_D", &b, 1, false, false, 0.0}};
    ft_status st = plot_path(pl, "wing_history.png", path, err);
    ft_plot_panels_spec ps = {
        path, "Impulsively started wing, alpha 30 deg, Re 300", "t U/c", panels, 2, 0, 0, pl->set};
    if (st == FT_OK)
        st = ft_plot_panels(&ps, err);
    return st;
}

ft_status ft_vr_plot_hover(ft_vr_plots *pl, const ft_vr_results *R, ft_error *err)
{
    const ft_validate_hover_result *r = R->hover;
    char path[FT_PATH_MAX];
    /* histories at the frequency nearest 200 Hz, every alpha, CFD and QS */
    int jq = 0;
    for (int j = 0; j < r->n_freq; j++)
        if (fabs(r->freq_hz[j] - 200.0) < fabs(r->freq_hz[jq] - 200.0))
            jq = j;
    ft_plot_series sl[2 * FT_VAL_ALPHAS], sd[2 * FT_VAL_ALPHAS];
    char lab[2 * FT_VAL_ALPHAS][32];
    double buf[4 * FT_VAL_ALPHAS][FT_VAL_PHASES];
    for (int i = 0; i < r->n_alpha; i++) {
        const ft_validate_flap_run *a = &r->sweep[i][jq];
        for (int k = 0; k < FT_VAL_PHASES; k++) {
            buf[4 * i][k] = a->L[k] * 1e6;
            buf[4 * i + 1][k] = a->qs_L[k] * 1e6;
            buf[4 * i + 2][k] = a->D[k] * 1e6;
            buf[4 * i + 3][k] = a->qs_D[k] * 1e6;
        }
        snprintf(lab[2 * i], sizeof lab[0], "CFD alpha %g", r->alpha_deg[i]);
        snprintf(lab[2 * i + 1], sizeof lab[0], "QS alpha %g", r->alpha_deg[i]);
        sl[2 * i] = (ft_plot_series){a->phase,   buf[4 * i],     FT_VAL_PHASES,
                                     lab[2 * i], FT_MARKER_NONE, FT_LINE_SOLID};
        sl[2 * i + 1] = (ft_plot_series){a->phase,       buf[4 * i + 1], FT_VAL_PHASES,
                                         lab[2 * i + 1], FT_MARKER_NONE, FT_LINE_DASHED};
        sd[2 * i] = (ft_plot_series){a->phase, buf[4 * i + 2], FT_VAL_PHASES,
                                     NULL,     FT_MARKER_NONE, FT_LINE_SOLID};
        sd[2 * i + 1] = (ft_plot_series){a->phase, buf[4 * i + 3], FT_VAL_PHASES,
                                         NULL,     FT_MARKER_NONE, FT_LINE_DASHED};
    }
    ft_plot_panel hp[2] = {{"lift [uN]", sl, (size_t)(2 * r->n_alpha), true, true, 0.0},
                           {"drag [uN]", sd, (size_t)(2 * r->n_alpha), false, true, 0.0}};
    char title[96];
    snprintf(title, sizeof title, "Single wing in hover, %g Hz, %d^3: CFD (solid), QS (dashed)",
             r->freq_hz[jq], r->grid_sweep);
    ft_status st = plot_path(pl, "hover_history.png", path, err);
    ft_plot_panels_spec ps = {path, title, "t/T", hp, 2, 0, 0, pl->set};
    if (st == FT_OK)
        st = ft_plot_panels(&ps, err);
    /* Fig. 5.11: means against frequency per alpha, CFD (markers) and QS (dashed) */
    enum { NQ = 5 };
    static const char *const ylab[NQ] = {"lift [uN]", "drag [uN]", "power [uW]", "L/D",
                                         "L/P [N/W]"};
    double y[NQ][2 * FT_VAL_ALPHAS][FT_VAL_FREQS];
    ft_plot_series ss[NQ][2 * FT_VAL_ALPHAS];
    for (int i = 0; i < r->n_alpha; i++)
        for (int j = 0; j < r->n_freq; j++) {
            const ft_validate_flap_run *a = &r->sweep[i][j];
            double c[NQ] = {a->lift_N * 1e6, a->drag_N * 1e6, a->power_W * 1e6,
                            a->lift_N / a->drag_N, a->lift_N / a->power_W};
            double q[NQ] = {a->qs_lift_N * 1e6, a->qs_drag_N * 1e6, a->qs_power_W * 1e6,
                            a->qs_lift_N / a->qs_drag_N, a->qs_lift_N / a->qs_power_W};
            for (int m = 0; m < NQ; m++) {
                y[m][2 * i][j] = c[m];
                y[m][2 * i + 1][j] = q[m];
            }
        }
    ft_plot_panel sp[NQ];
    for (int m = 0; m < NQ; m++) {
        for (int i = 0; i < r->n_alpha; i++) {
            ss[m][2 * i] = (ft_plot_series){r->freq_hz,        y[m][2 * i],
                                            (size_t)r->n_freq, m == 0 ? lab[2 * i] : NULL,
                                            FT_MARKER_CIRCLE,  FT_LINE_SOLID};
            ss[m][2 * i + 1] = (ft_plot_series){r->freq_hz,        y[m][2 * i + 1],
                                                (size_t)r->n_freq, m == 0 ? lab[2 * i + 1] : NULL,
                                                FT_MARKER_NONE,    FT_LINE_DASHED};
        }
        sp[m] = (ft_plot_panel){ylab[m], ss[m], (size_t)(2 * r->n_alpha), m == 0, false, 0.0};
    }
    if (st == FT_OK)
        st = plot_path(pl, "hover_sweep.png", path, err);
    ft_plot_panels_spec pw = {
        path, "Cycle means against frequency (Fig. 5.11)", "f [Hz]", sp, NQ, 1000, 1400, pl->set};
    if (st == FT_OK && r->n_freq > 1)
        st = ft_plot_panels(&pw, err);
    return st;
}

ft_status ft_vr_plot_conv(ft_vr_plots *pl, const ft_vr_results *R, ft_error *err)
{
    const ft_validate_convergence_result *r = R->conv;
    char path[FT_PATH_MAX];
    double xs[3], ys[3], xt[3], yt[3];
    for (int g = 0; g < 3; g++) {
        xs[g] = r->dx[g];
        ys[g] = r->space[g].lift_N * 1e6;
        xt[g] = r->time[g].dt_fixed;
        yt[g] = r->time[g].lift_N * 1e6;
    }
    ft_plot_series a = {xs, ys, 3, "cycle-mean lift", FT_MARKER_CIRCLE, FT_LINE_SOLID};
    ft_status st = plot_path(pl, "convergence_space.png", path, err);
    ft_plot_spec s1 = {path,
                       "Grid convergence (dashed: Richardson limit)",
                       "dx/R",
                       "lift [uN]",
                       &a,
                       1,
                       false,
                       isfinite(r->lift_extrap_space),
                       r->lift_extrap_space * 1e6,
                       0,
                       0,
                       pl->set};
    if (st == FT_OK)
        st = ft_plot_lines(&s1, err);
    ft_plot_series b = {xt, yt, 3, "cycle-mean lift", FT_MARKER_CIRCLE, FT_LINE_SOLID};
    if (st == FT_OK)
        st = plot_path(pl, "convergence_time.png", path, err);
    ft_plot_spec s2 = {path,
                       "Time-step convergence (dashed: Richardson limit)",
                       "dt f",
                       "lift [uN]",
                       &b,
                       1,
                       false,
                       isfinite(r->lift_extrap_time),
                       r->lift_extrap_time * 1e6,
                       0,
                       0,
                       pl->set};
    if (st == FT_OK)
        st = ft_plot_lines(&s2, err);
    return st;
}

ft_status ft_vr_plot_insect(ft_vr_plots *pl, const ft_vr_results *R, ft_error *err)
{
    const ft_validate_insect_result *r = R->insect;
    char path[FT_PATH_MAX];
    double q[FT_VAL_PHASES], c[FT_VAL_PHASES];
    for (int i = 0; i < FT_VAL_PHASES; i++) {
        q[i] = r->qs_Fz[i] * 1e6;
        c[i] = r->cfd_Fz[i] * 1e6;
    }
    ft_plot_series s[2] = {{r->phase, c, FT_VAL_PHASES, "CFD", FT_MARKER_NONE, FT_LINE_SOLID},
                           {r->phase, q, FT_VAL_PHASES, "QS", FT_MARKER_NONE, FT_LINE_DASHED}};
    ft_status st = plot_path(pl, "insect_vertical.png", path, err);
    ft_plot_spec sp = {path,
                       "Insect at the QS trim: vertical force (dashed line: weight)",
                       "t/T",
                       "-Fz [uN]",
                       s,
                       2,
                       true,
                       true,
                       r->weight_N * 1e6,
                       0,
                       0,
                       pl->set};
    if (st == FT_OK)
        st = ft_plot_lines(&sp, err);
    return st;
}
