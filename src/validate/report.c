/* The validation report (flaptrim/validate_report.h): the cases of
 * flaptrim/validate.h in one table, each with how it runs, plots, is judged
 * and is described in report.md; report.md and results.json are written
 * with the plots through one output set. */
#include "flaptrim/validate_report.h"
#include "validate/internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cJSON.h>

#include "flaptrim/json_file.h"
#include "io/fsutil.h"
#include "validate/report_plots.h"

struct ft_validate_report {
    ft_validate_options o;
    ft_vr_results R;
    int run[FT_VALIDATE_NCASES];
    double seconds[FT_VALIDATE_NCASES];
};

/* ------------------------------------------------------------------ */
/* The cases                                                          */
/* ------------------------------------------------------------------ */

static ft_status run_sphere(const ft_validate_options *o, ft_vr_results *R, double *s,
                            ft_error *err)
{
    ft_status st = ft_validate_sphere(o, R->sphere, err);
    *s = R->sphere->seconds;
    return st;
}

static ft_status run_wing(const ft_validate_options *o, ft_vr_results *R, double *s, ft_error *err)
{
    ft_status st = ft_validate_impulsive_wing(o, R->wing, err);
    *s = R->wing->seconds;
    return st;
}

static ft_status run_hover(const ft_validate_options *o, ft_vr_results *R, double *s, ft_error *err)
{
    ft_status st = ft_validate_hover(o, R->hover, err);
    *s = R->hover->seconds;
    return st;
}

static ft_status run_conv(const ft_validate_options *o, ft_vr_results *R, double *s, ft_error *err)
{
    ft_status st = ft_validate_convergence(o, R->conv, err);
    *s = R->conv->seconds;
    return st;
}

static ft_status run_insect(const ft_validate_options *o, ft_vr_results *R, double *s,
                            ft_error *err)
{
    ft_status st = ft_validate_insect(o, R->insect, err);
    *s = R->insect->seconds;
    return st;
}

static const ft_validate_checks *checks_sphere(const ft_vr_results *R)
{
    return &R->sphere->checks;
}

static const ft_validate_checks *checks_wing(const ft_vr_results *R)
{
    return &R->wing->checks;
}

static const ft_validate_checks *checks_hover(const ft_vr_results *R)
{
    return &R->hover->checks;
}

static const ft_validate_checks *checks_conv(const ft_vr_results *R)
{
    return &R->conv->checks;
}

static const ft_validate_checks *checks_insect(const ft_vr_results *R)
{
    return &R->insect->checks;
}

/* Each case's own table or paragraph in report.md, after its checks. */
static ft_status details_sphere(ft_atomic_file *f, const ft_vr_results *R, ft_error *err)
{
    const ft_validate_sphere_result *r = R->sphere;
    ft_status st =
        ft_atomic_printf(f, err, "\nBox %g D. C_D per grid:\n\n| Re | Clift |", r->box_D);
    for (int g = 0; st == FT_OK && g < r->n_grids; g++)
        st = ft_atomic_printf(f, err, " %d^3 | L/D %d^3 |", r->grid[g], r->grid[g]);
    if (st == FT_OK)
        st = ft_atomic_printf(f, err, " L/D ref |\n| --- | --- |");
    for (int g = 0; st == FT_OK && g < r->n_grids; g++)
        st = ft_atomic_printf(f, err, " --- | --- |");
    if (st == FT_OK)
        st = ft_atomic_printf(f, err, " --- |\n");
    for (int i = 0; st == FT_OK && i < r->n_re; i++) {
        st = ft_atomic_printf(f, err, "| %g | %.4f |", r->re[i], r->cd_ref[i]);
        for (int g = 0; st == FT_OK && g < r->n_grids; g++)
            st = ft_atomic_printf(f, err, " %.4f | %.3f |", r->cd[i][g], r->wake_D[i][g]);
        if (st == FT_OK)
            st = ft_atomic_printf(f, err, " %.3f |\n", r->wake_ref[i]);
    }
    return st;
}

static ft_status details_wing(ft_atomic_file *f, const ft_vr_results *R, ft_error *err)
{
    const ft_validate_wing_result *r = R->wing;
    ft_status st = ft_atomic_printf(f, err,
                                    "\nGrid %dx%dx%d, mean chord %.1f cells; largest C_L after "
                                    "t U/c = 0.5: %.3f at t U/c = %.2f; late means C_L %.3f, "
                                    "C_D %.3f.\n",
                                    r->grid[0], r->grid[1], r->grid[2], r->chord_cells, r->peak_cl,
                                    r->peak_tc, r->cl_late, r->cd_late);
    return st;
}

static ft_status details_hover(ft_atomic_file *f, const ft_vr_results *R, ft_error *err)
{
    const ft_validate_hover_result *r = R->hover;
    ft_status st =
        ft_atomic_printf(f, err,
                         "\nSweep on %d^3 (single right wing). Cycle means, CFD / QS:\n\n"
                         "| alpha [deg] | f [Hz] | Re | lift [uN] | drag [uN] | power [uW] "
                         "| L/D | L/P [N/W] |\n| --- | --- | --- | --- | --- | --- | --- "
                         "| --- |\n",
                         r->grid_sweep);
    for (int i = 0; st == FT_OK && i < r->n_alpha; i++)
        for (int j = 0; st == FT_OK && j < r->n_freq; j++) {
            const ft_validate_flap_run *a = &r->sweep[i][j];
            st = ft_atomic_printf(
                f, err,
                "| %g | %g | %.0f | %.3f / %.3f | %.3f / %.3f | %.2f / %.2f | %.3f / "
                "%.3f | %.4f / %.4f |\n",
                a->alpha_deg, a->freq_hz, a->re, a->lift_N * 1e6, a->qs_lift_N * 1e6,
                a->drag_N * 1e6, a->qs_drag_N * 1e6, a->power_W * 1e6, a->qs_power_W * 1e6,
                a->lift_N / a->drag_N, a->qs_lift_N / a->qs_drag_N, a->lift_N / a->power_W,
                a->qs_lift_N / a->qs_power_W);
        }
    return st;
}

static ft_status details_conv(ft_atomic_file *f, const ft_vr_results *R, ft_error *err)
{
    const ft_validate_convergence_result *r = R->conv;
    ft_status st =
        ft_atomic_printf(f, err,
                         "\nalpha %g deg, %g Hz. Observed order in dx %.3g, Richardson "
                         "limit %.4f uN; in dt %.3g, limit %.5f uN.\n\n"
                         "| run | dx/R | dt f | steps | lift [uN] | error vs limit |\n"
                         "| --- | --- | --- | --- | --- | --- |\n",
                         r->alpha_deg, r->freq_hz, r->order_space, r->lift_extrap_space * 1e6,
                         r->order_time, r->lift_extrap_time * 1e6);
    for (int g = 0; st == FT_OK && g < 3; g++)
        st = ft_atomic_printf(f, err, "| %d^3 | %.4f | adaptive | %ld | %.4f | %+.2f %% |\n",
                              r->grid[g], r->dx[g], r->space[g].steps, r->space[g].lift_N * 1e6,
                              100.0 * (r->space[g].lift_N / r->lift_extrap_space - 1.0));
    for (int g = 0; st == FT_OK && g < 3; g++)
        st = ft_atomic_printf(
            f, err, "| %d^3, tip CFL %g | %.4f | %.3e | %ld | %.5f | %+.3f %% |\n", r->grid_time,
            r->cfl[g], r->time[g].dx_R, r->time[g].dt_fixed, r->time[g].steps,
            r->time[g].lift_N * 1e6, 100.0 * (r->time[g].lift_N / r->lift_extrap_time - 1.0));
    return st;
}

static ft_status details_insect(ft_atomic_file *f, const ft_vr_results *R, ft_error *err)
{
    const ft_validate_insect_result *r = R->insect;
    ft_status st = ft_atomic_printf(
        f, err,
        "\nQS trim: phi_max %.2f deg, phi_off %.2f deg, beta %.2f deg (residual %.1e). "
        "CFD on %d^3, %d cycles%s: mean Fx %.3f, Fz %.3f uN (QS %.3f, %.3f; W = %.3f "
        "uN); normalised residual Fx %.3f, Fz %.3f, My %.3f; CFD/QS vertical force "
        "%.3f; power %.3f uW.\n",
        r->phi_max_deg, r->phi_off_deg, r->beta_deg, r->qs_residual, r->grid, r->cycles,
        r->periodic ? " (periodic)" : "", r->cfd_F_N[0] * 1e6, r->cfd_F_N[2] * 1e6,
        r->qs_F_N[0] * 1e6, r->qs_F_N[2] * 1e6, r->weight_N * 1e6, r->cfd_residual[0],
        r->cfd_residual[2], r->cfd_residual[4], r->vertical_ratio, r->cfd_power_W * 1e6);
    return st;
}

static const char *kind_text(ft_check_kind k)
{
    switch (k) {
    case FT_CHECK_RELATIVE:
        return "relative";
    case FT_CHECK_ABSOLUTE:
        return "absolute";
    case FT_CHECK_BELOW:
        return "below";
    default:
        return "above";
    }
}

static void fmt_num(char *b, size_t n, double x)
{
    if (!isfinite(x))
        snprintf(b, n, "n/a");
    else
        snprintf(b, n, "%.4g", x);
}

static ft_status write_table(ft_atomic_file *f, const ft_validate_checks *c, ft_error *err)
{
    ft_status st = ft_atomic_printf(f, err,
                                    "| quantity | reference | computed | error | tolerance "
                                    "| pass | reference source |\n"
                                    "| --- | --- | --- | --- | --- | --- | --- |\n");
    for (int i = 0; st == FT_OK && i < c->n; i++) {
        const ft_validate_check *k = &c->c[i];
        char r[32], v[32], e[40], t[40];
        fmt_num(r, sizeof r, k->reference);
        fmt_num(v, sizeof v, k->computed);
        if (k->kind == FT_CHECK_RELATIVE) {
            snprintf(e, sizeof e, "%+.1f %%", 100.0 * k->error);
            snprintf(t, sizeof t, "±%.0f %%", 100.0 * k->tolerance);
        } else if (k->kind == FT_CHECK_ABSOLUTE) {
            snprintf(e, sizeof e, "%+.3g", k->error);
            snprintf(t, sizeof t, "±%.3g", k->tolerance);
        } else {
            snprintf(e, sizeof e, "%+.3g", k->error);
            snprintf(t, sizeof t, "%s reference", k->kind == FT_CHECK_BELOW ? "<" : ">");
        }
        st = ft_atomic_printf(f, err, "| %s | %s | %s | %s | %s | %s | %s |\n", k->quantity, r, v,
                              e, t, k->pass ? "pass" : "**FAIL**", k->source);
    }
    return st;
}

typedef struct {
    const char *name;
    const char *title; /* report.md's section */
    ft_status (*run)(const ft_validate_options *o, ft_vr_results *R, double *seconds,
                     ft_error *err);
    ft_status (*plot)(ft_vr_plots *pl, const ft_vr_results *R, ft_error *err);
    const ft_validate_checks *(*checks)(const ft_vr_results *R);
    ft_status (*details)(ft_atomic_file *f, const ft_vr_results *R, ft_error *err);
} vr_case;

static const vr_case cases[FT_VALIDATE_NCASES] = {
    {"sphere", "1. Sphere: drag and recirculation length (dissertation 4.1)", run_sphere,
     ft_vr_plot_sphere, checks_sphere, details_sphere},
    {"wing", "2. Impulsively started wing, AR 2.8, alpha 30 deg, Re 300 (dissertation 4.2)",
     run_wing, ft_vr_plot_wing, checks_wing, details_wing},
    {"hover", "3. Single hovering flapping wing, CFD and QS (dissertation 4.3, 5.1, 5.2)",
     run_hover, ft_vr_plot_hover, checks_hover, details_hover},
    {"convergence", "4. Grid and time-step convergence of case 3 (dissertation 4.4)", run_conv,
     ft_vr_plot_conv, checks_conv, details_conv},
    {"insect", "5. Insect with body at the QS-trimmed hover kinematics (dissertation 7.2.1)",
     run_insect, ft_vr_plot_insect, checks_insect, details_insect}};

const char *ft_validate_case_name(int k)
{
    return k >= 0 && k < FT_VALIDATE_NCASES ? cases[k].name : NULL;
}

int ft_validate_case_find(const char *name)
{
    for (int k = 0; k < FT_VALIDATE_NCASES; k++)
        if (strcmp(name, cases[k].name) == 0)
            return k;
    return -1;
}

ft_status ft_validate_report_create(const ft_validate_options *o, ft_validate_report **out,
                                    ft_error *err)
{
    *out = NULL;
    ft_status st = ft_val_options_check(o, err);
    if (st != FT_OK)
        return st;
    ft_validate_report *r = calloc(1, sizeof *r);
    if (r) {
        r->o = *o;
        r->R.sphere = calloc(1, sizeof *r->R.sphere);
        r->R.wing = calloc(1, sizeof *r->R.wing);
        r->R.hover = calloc(1, sizeof *r->R.hover);
        r->R.conv = calloc(1, sizeof *r->R.conv);
        r->R.insect = calloc(1, sizeof *r->R.insect);
    }
    if (!r || !r->R.sphere || !r->R.wing || !r->R.hover || !r->R.conv || !r->R.insect) {
        ft_validate_report_destroy(&r);
        return ft_error_set(err, FT_ENOMEM, "out of memory");
    }
    *out = r;
    return FT_OK;
}

void ft_validate_report_destroy(ft_validate_report **r)
{
    if (!r || !*r)
        return;
    free((*r)->R.sphere);
    free((*r)->R.wing);
    free((*r)->R.hover);
    free((*r)->R.conv);
    free((*r)->R.insect);
    free(*r);
    *r = NULL;
}

ft_status ft_validate_report_run(ft_validate_report *r, int k, ft_error *err)
{
    if (k < 0 || k >= FT_VALIDATE_NCASES)
        return ft_error_set(err, FT_EINVAL, "no validation case %d", k);
    r->run[k] = 1;
    return cases[k].run(&r->o, &r->R, &r->seconds[k], err);
}

const ft_validate_checks *ft_validate_report_checks(const ft_validate_report *r, int k)
{
    return k >= 0 && k < FT_VALIDATE_NCASES && r->run[k] ? cases[k].checks(&r->R) : NULL;
}

double ft_validate_report_seconds(const ft_validate_report *r, int k)
{
    return k >= 0 && k < FT_VALIDATE_NCASES && r->run[k] ? r->seconds[k] : 0.0;
}

/* ------------------------------------------------------------------ */
/* report.md and results.json                                         */
/* ------------------------------------------------------------------ */

static ft_status write_report(const ft_validate_report *r, const ft_vr_plots *pl,
                              ft_output_set *set, const char *dir, const char *command,
                              const char *version, ft_error *err)
{
    char path[FT_PATH_MAX];
    ft_atomic_file *f = NULL;
    ft_status st = ft_path_join(path, sizeof path, dir, "report.md", "", err);
    if (st == FT_OK)
        st = ft_output_set_open(set, path, &f, err);
    if (st != FT_OK)
        return st;
    int total = 0, passed = 0;
    for (int k = 0; k < FT_VALIDATE_NCASES; k++)
        if (r->run[k]) {
            const ft_validate_checks *c = cases[k].checks(&r->R);
            total += c->n;
            for (int i = 0; i < c->n; i++)
                passed += c->c[i].pass;
        }
    /* a sensitivity run says so: its numbers are not the documented rules' */
    char scale_note[160] = "";
    if (r->o.c_eta_scale != 1.0)
        snprintf(scale_note, sizeof scale_note,
                 " Sensitivity run: every case's C_η × %g (the references and tolerances "
                 "are those of the documented C_η).",
                 r->o.c_eta_scale);
    time_t now = time(NULL);
    struct tm utc;
    char when[64];
    strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S UTC", gmtime_r(&now, &utc));
    st = ft_atomic_printf(f, err,
                          "# flaptrim validation report\n\n"
                          "Level: **%s**. Generated %s by `%s` (flaptrim %s, %d solver "
                          "thread%s).%s\n"
                          "Result: **%d of %d checks passed**%s. What each case checks, where "
                          "the references come from and why the tolerances are what they are: "
                          "docs/validation.md.\n\n",
                          ft_validate_level_name(r->o.level), when, command, version, r->o.threads,
                          r->o.threads == 1 ? "" : "s", scale_note, passed, total,
                          passed == total ? "" : " (exit status 3)");
    for (int k = 0; st == FT_OK && k < FT_VALIDATE_NCASES; k++) {
        if (!r->run[k])
            continue;
        st = ft_atomic_printf(f, err, "## %s\n\nWall time %.1f s.\n\n", cases[k].title,
                              r->seconds[k]);
        if (st == FT_OK)
            st = write_table(f, cases[k].checks(&r->R), err);
        if (st == FT_OK)
            st = cases[k].details(f, &r->R, err);
        if (st == FT_OK)
            st = ft_atomic_printf(f, err, "\n");
    }
    if (st == FT_OK && pl->n > 0) {
        st = ft_atomic_printf(f, err, "## Plots\n\n");
        for (int i = 0; st == FT_OK && i < pl->n; i++)
            st = ft_atomic_printf(f, err, "![%s](%s)\n\n", pl->names[i], pl->names[i]);
    }
    return st;
}

static cJSON *checks_json(const ft_validate_checks *c)
{
    cJSON *a = cJSON_CreateArray();
    for (int i = 0; i < c->n; i++) {
        const ft_validate_check *k = &c->c[i];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "quantity", k->quantity);
        cJSON_AddStringToObject(o, "kind", kind_text(k->kind));
        if (isfinite(k->reference))
            cJSON_AddNumberToObject(o, "reference", k->reference);
        if (isfinite(k->computed))
            cJSON_AddNumberToObject(o, "computed", k->computed);
        if (isfinite(k->error))
            cJSON_AddNumberToObject(o, "error", k->error);
        cJSON_AddNumberToObject(o, "tolerance", k->tolerance);
        cJSON_AddBoolToObject(o, "pass", k->pass);
        cJSON_AddStringToObject(o, "source", k->source);
        cJSON_AddItemToArray(a, o);
    }
    return a;
}

static cJSON *results_json(const ft_validate_report *r, int *all_pass)
{
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "level", ft_validate_level_name(r->o.level));
    cJSON *cs = cJSON_AddObjectToObject(root, "cases");
    *all_pass = 1;
    for (int k = 0; k < FT_VALIDATE_NCASES; k++) {
        if (!r->run[k])
            continue;
        const ft_validate_checks *c = cases[k].checks(&r->R);
        int pass = ft_validate_all_pass(c);
        *all_pass &= pass;
        cJSON *o = cJSON_AddObjectToObject(cs, cases[k].name);
        cJSON_AddBoolToObject(o, "pass", pass);
        cJSON_AddNumberToObject(o, "wall_time_s", r->seconds[k]);
        cJSON_AddItemToObject(o, "checks", checks_json(c));
    }
    cJSON_AddBoolToObject(root, "pass", *all_pass);
    return root;
}

ft_status ft_validate_report_write(const ft_validate_report *r, ft_output_set *set, const char *dir,
                                   const char *command, const char *version, int *all_pass,
                                   char **json_text, ft_error *err)
{
    *all_pass = 0;
    if (json_text)
        *json_text = NULL;
    ft_vr_plots pl;
    memset(&pl, 0, sizeof pl);
    pl.set = set;
    pl.dir = dir;
    ft_status st = FT_OK;
    for (int k = 0; st == FT_OK && k < FT_VALIDATE_NCASES; k++)
        if (r->run[k])
            st = cases[k].plot(&pl, &r->R, err);
    if (st == FT_OK)
        st = write_report(r, &pl, set, dir, command, version, err);
    if (st != FT_OK)
        return st;
    int pass = 0;
    cJSON *js = results_json(r, &pass);
    char path[FT_PATH_MAX];
    st = ft_path_join(path, sizeof path, dir, "results.json", "", err);
    if (st == FT_OK)
        st = ft_json_write_into(set, path, js, err);
    if (st == FT_OK && json_text) {
        *json_text = cJSON_Print(js);
        if (!*json_text)
            st = ft_error_set(err, FT_ENOMEM, "out of memory");
    }
    cJSON_Delete(js);
    if (st == FT_OK)
        *all_pass = pass;
    return st;
}
