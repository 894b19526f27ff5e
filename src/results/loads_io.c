/* Airloads to CSV, JSON and plots (flaptrim/loads_io.h). */
#include "flaptrim/loads_io.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flaptrim/csv.h"
#include "flaptrim/plot.h"

enum { NAME_LEN = 32, MAX_COLS = 96 };

typedef struct {
    char names[MAX_COLS][NAME_LEN];
    const char *ptr[MAX_COLS];
    double row[MAX_COLS];
    size_t n;
} columns;

static void col(columns *c, const char *prefix, const char *name)
{
    snprintf(c->names[c->n], NAME_LEN, "%s%s", prefix, name);
    c->ptr[c->n] = c->names[c->n];
    c->n++;
}

static void cols3(columns *c, const char *prefix, const char *const names[3])
{
    for (int k = 0; k < 3; k++)
        col(c, prefix, names[k]);
}

static const char *const F_NAMES[3] = {"Fx_N", "Fy_N", "Fz_N"};
static const char *const M_NAMES[3] = {"Mx_Nm", "My_Nm", "Mz_Nm"};
static const char *const FI_NAMES[3] = {"FxI_N", "FyI_N", "FzI_N"};
static const char *const MH_NAMES[3] = {"Mhx_Nm", "Mhy_Nm", "Mhz_Nm"};
static const char *const FW_NAMES[3] = {"Fxw_N", "Fyw_N", "Fzw_N"};
static const char *const MW_NAMES[3] = {"Mxw_Nm", "Myw_Nm", "Mzw_Nm"};
static const char *const CW_NAMES[3] = {"Cxw", "Cyw", "Czw"};
static const char *const WING_PREFIX[FT_NWINGS] = {"right_", "left_"};

static void header(columns *c)
{
    c->n = 0;
    col(c, "", "phase");
    col(c, "", "t_s");
    cols3(c, "", F_NAMES);
    cols3(c, "", M_NAMES);
    col(c, "", "P_W");
    cols3(c, "", FI_NAMES);
    for (int s = 0; s < FT_NWINGS; s++) {
        const char *p = WING_PREFIX[s];
        cols3(c, p, F_NAMES);
        cols3(c, p, M_NAMES);
        col(c, p, "P_W");
        cols3(c, p, MH_NAMES);
        cols3(c, p, FW_NAMES);
        cols3(c, p, MW_NAMES);
        cols3(c, p, CW_NAMES);
        col(c, p, "phi_deg");
        col(c, p, "theta_deg");
        col(c, p, "alpha_deg");
    }
    cols3(c, "body_", F_NAMES);
    cols3(c, "body_", M_NAMES);
}

static void put3(double *row, size_t *k, const double v[3])
{
    for (int i = 0; i < 3; i++)
        row[(*k)++] = v[i];
}

/* Geometric angle of attack from the signed pitch: psi on the downstroke
 * side (psi <= 90 deg), 180 deg - psi otherwise. */
static double geometric_alpha(double psi)
{
    double a = fmod(psi, 2.0 * M_PI);
    if (a < 0.0)
        a += 2.0 * M_PI;
    return a <= M_PI ? fmin(a, M_PI - a) : -fmin(a - M_PI, 2.0 * M_PI - a);
}

static void fill_row(const ft_cycle_loads *L, int i, columns *c)
{
    size_t k = 0;
    double *row = c->row;
    double F[3] = {0, 0, 0}, M[3] = {0, 0, 0}, FI[3] = {0, 0, 0}, P = 0.0;
    for (int s = 0; s < FT_NWINGS; s++)
        for (int j = 0; j < 3; j++) {
            F[j] += L->wing[s][i].F_b[j];
            M[j] += L->wing[s][i].M_cg[j];
            FI[j] += L->wing[s][i].F_i[j];
        }
    for (int j = 0; j < 3; j++) {
        F[j] += L->body[i].F_b[j];
        M[j] += L->body[i].M_cg[j];
        FI[j] += L->body[i].F_i[j];
    }
    P = L->wing[0][i].power + L->wing[1][i].power;
    row[k++] = L->phase[i];
    row[k++] = L->time[i];
    put3(row, &k, F);
    put3(row, &k, M);
    row[k++] = P;
    put3(row, &k, FI);
    for (int s = 0; s < FT_NWINGS; s++) {
        const ft_wing_loads *w = &L->wing[s][i];
        const ft_wing_angles *a = &L->state[s][i].angles;
        put3(row, &k, w->F_b);
        put3(row, &k, w->M_cg);
        row[k++] = w->power;
        put3(row, &k, w->M_hinge);
        put3(row, &k, w->F_w);
        put3(row, &k, w->M_w);
        put3(row, &k, w->C_w);
        row[k++] = a->phi * 180.0 / M_PI;
        row[k++] = a->theta * 180.0 / M_PI;
        row[k++] = geometric_alpha(a->psi) * 180.0 / M_PI;
    }
    put3(row, &k, L->body[i].F_b);
    put3(row, &k, L->body[i].M_cg);
}

ft_status ft_write_history_csv(ft_output_set *set, const char *path, const ft_cycle_loads *L,
                               ft_error *err)
{
    columns *c = calloc(1, sizeof *c);
    if (!c)
        return ft_error_set(err, FT_ENOMEM, "out of memory writing %s", path);
    header(c);
    ft_csv_writer *w = NULL;
    ft_status st = ft_csv_writer_open(path, c->n, c->ptr, 0, &w, err);
    for (int i = 0; st == FT_OK && i < L->n; i++) {
        fill_row(L, i, c);
        st = ft_csv_writer_row(w, c->row, err);
    }
    st = ft_csv_writer_end_into(&w, set, st, err);
    free(c);
    return st;
}

cJSON *ft_history_json(const ft_cycle_loads *L)
{
    columns *c = calloc(1, sizeof *c);
    cJSON *o = cJSON_CreateObject();
    cJSON *arr[MAX_COLS];
    int ok = c && o;
    if (ok) {
        header(c);
        for (size_t j = 0; ok && j < c->n; j++)
            ok = (arr[j] = cJSON_AddArrayToObject(o, c->names[j])) != NULL;
    }
    for (int i = 0; ok && i < L->n; i++) {
        fill_row(L, i, c);
        for (size_t j = 0; ok && j < c->n; j++)
            ok = cJSON_AddItemToArray(arr[j], cJSON_CreateNumber(c->row[j]));
    }
    free(c);
    if (!ok) {
        cJSON_Delete(o);
        return NULL;
    }
    return o;
}

static void add3(cJSON *o, const char *const names[3], const double v[3])
{
    for (int k = 0; k < 3; k++)
        cJSON_AddNumberToObject(o, names[k], v[k]);
}

cJSON *ft_mean_loads_json(const ft_mean_loads *m)
{
    cJSON *o = cJSON_CreateObject();
    if (!o)
        return NULL;
    add3(o, F_NAMES, m->F);
    add3(o, M_NAMES, m->M);
    cJSON_AddNumberToObject(o, "P_W", m->power);
    return o;
}

/* Finite numbers only: JSON has no NaN (cJSON would write null). */
static double finite_or_zero(double v) { return isfinite(v) ? v : 0.0; }

cJSON *ft_summary_json(const ft_mean_loads *m, double weight, const double residual[6])
{
    cJSON *o = cJSON_CreateObject();
    cJSON *mean = ft_mean_loads_json(m);
    cJSON *wings = cJSON_CreateObject();
    if (!o || !mean || !wings) {
        cJSON_Delete(o);
        cJSON_Delete(mean);
        cJSON_Delete(wings);
        return NULL;
    }
    cJSON_AddItemToObject(o, "mean", mean);
    for (int s = 0; s < FT_NWINGS; s++) {
        cJSON *w = cJSON_CreateObject();
        add3(w, F_NAMES, m->wing_F[s]);
        add3(w, M_NAMES, m->wing_M[s]);
        cJSON_AddNumberToObject(w, "P_W", m->wing_power[s]);
        cJSON_AddItemToObject(wings, s == 0 ? "right" : "left", w);
    }
    cJSON_AddItemToObject(o, "wings", wings);
    cJSON *body = cJSON_CreateObject();
    add3(body, F_NAMES, m->body_F);
    add3(body, M_NAMES, m->body_M);
    cJSON_AddItemToObject(o, "body", body);
    cJSON_AddNumberToObject(o, "lift_N", m->lift);
    cJSON_AddNumberToObject(o, "drag_N", m->drag);
    cJSON_AddNumberToObject(o, "lift_to_drag", finite_or_zero(m->lift_to_drag));
    cJSON_AddNumberToObject(o, "lift_to_power_N_per_W", finite_or_zero(m->lift_to_power));
    cJSON_AddNumberToObject(o, "P_W", m->power);
    cJSON_AddNumberToObject(o, "weight_N", weight);
    if (residual) {
        static const char *const names[6] = {"Fx", "Fy", "Fz", "Mx", "My", "Mz"};
        cJSON *r = cJSON_CreateObject();
        for (int k = 0; k < 6; k++)
            cJSON_AddNumberToObject(r, names[k], residual[k]);
        cJSON_AddItemToObject(o, "trim_residual", r);
    }
    return o;
}

cJSON *ft_kinematics_json(const ft_kinematics *kin)
{
    const double deg = 180.0 / M_PI;
    cJSON *o = cJSON_CreateObject();
    if (!o)
        return NULL;
    cJSON_AddNumberToObject(o, "frequency_Hz", kin->frequency);
    for (int s = 0; s < FT_NWINGS; s++) {
        const ft_wing_motion *m = &kin->wing[s];
        cJSON *w = cJSON_CreateObject();
        cJSON_AddStringToObject(w, "law", ft_law_name(m->law));
        cJSON_AddNumberToObject(w, "phi_max_deg", m->phi_max * deg);
        cJSON_AddNumberToObject(w, "phi_off_deg", m->phi_off * deg);
        cJSON_AddNumberToObject(w, "beta_deg", m->beta * deg);
        cJSON_AddNumberToObject(w, "alpha_mid_deg", m->alpha_mid * deg);
        cJSON_AddNumberToObject(w, "pitch_sharpness", m->pitch_sharpness);
        cJSON_AddItemToObject(o, s == 0 ? "right" : "left", w);
    }
    return o;
}

ft_status ft_plot_history(ft_output_set *set, const char *path, const char *title,
                          const ft_cycle_loads *L, ft_error *err)
{
    int n = L->n + 1; /* close the cycle: repeat phase 0 at phase 1 */
    double *buf = calloc((size_t)n * 13, sizeof *buf);
    if (!buf)
        return ft_error_set(err, FT_ENOMEM, "out of memory plotting %s", path);
    double *x = buf, *v[4][3];
    for (int q = 0; q < 4; q++)
        for (int s = 0; s < 3; s++)
            v[q][s] = buf + (size_t)n * (1 + 3 * q + s);
    for (int j = 0; j < n; j++) {
        int i = j % L->n;
        x[j] = j < L->n ? L->phase[i] : 1.0;
        for (int s = 0; s < FT_NWINGS; s++) {
            const ft_wing_loads *w = &L->wing[s][i];
            v[0][s + 1][j] = -w->F_b[2] * 1e6;
            v[1][s + 1][j] = w->F_b[0] * 1e6;
            v[2][s + 1][j] = w->M_cg[1] * 1e9;
            v[3][s + 1][j] = w->power * 1e6;
        }
        for (int q = 0; q < 4; q++)
            v[q][0][j] = v[q][1][j] + v[q][2][j];
        v[0][0][j] += -L->body[i].F_b[2] * 1e6;
        v[1][0][j] += L->body[i].F_b[0] * 1e6;
        v[2][0][j] += L->body[i].M_cg[1] * 1e9;
    }
    static const char *const ylabels[4] = {"-Fz [uN]", "Fx [uN]", "My [nN m]", "P [uW]"};
    ft_plot_series series[4][3];
    ft_plot_panel panels[4];
    for (int q = 0; q < 4; q++) {
        for (int s = 0; s < 3; s++)
            series[q][s] = (ft_plot_series){x, v[q][s], (size_t)n,
                                            s == 0 ? "total" : (s == 1 ? "right" : "left"),
                                            FT_MARKER_NONE, s == 2 ? FT_LINE_DASHED : FT_LINE_SOLID};
        panels[q] = (ft_plot_panel){ylabels[q], series[q], 3, q == 0, true, 0.0};
    }
    ft_plot_panels_spec spec = {path, title, "phase t/T", panels, 4, 1000, 1100, set};
    ft_status st = ft_plot_panels(&spec, err);
    free(buf);
    return st;
}
