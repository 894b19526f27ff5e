/* sweep.csv's columns and sweep.json (flaptrim/results_json.h; docs/cli.md). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "flaptrim/results_json.h"

#define DEG (180.0 / M_PI)

/* The trim variables' values for each wing (body pitch once). */
double ft_sweep_var_value(const ft_sweep_point *p, ft_trim_var v, int side)
{
    const ft_wing_motion *w = &p->kinematics.wing[side];
    switch (v) {
    case FT_TRIM_PHI_MAX:
        return w->phi_max * DEG;
    case FT_TRIM_PHI_OFF:
        return w->phi_off * DEG;
    case FT_TRIM_BETA:
        return w->beta * DEG;
    case FT_TRIM_ALPHA_MID:
        return w->alpha_mid * DEG;
    case FT_TRIM_BODY_PITCH:
        return p->flight.body_pitch * DEG;
    default:
        return NAN;
    }
}

/* Column "<a><b><c>", truncated to FT_SWEEP_NAME_LEN - 1 characters. */
static void add(ft_sweep_header *h, const char *a, const char *b, const char *c)
{
    snprintf(h->names[h->n], FT_SWEEP_NAME_LEN, "%.20s%.30s%.10s", a, b, c);
    h->ptr[h->n] = h->names[h->n];
    h->n++;
}

/* Columns: the swept key (named with its unit), then for each trim
 * variable its value (right wing; equal to the left in symmetric flight)
 * and the left wing's, power, lift, L/P, L/D, converged, residual,
 * iterations. */
void ft_sweep_header_make(const ft_case *c, const ft_sweep_range *r, ft_sweep_header *h)
{
    h->n = 0;
    snprintf(h->names[0], FT_SWEEP_NAME_LEN, "%.40s%s%.20s", r->key, r->unit[0] ? "_" : "", r->unit);
    h->ptr[0] = h->names[0];
    h->n = 1;
    for (int v = 0; v < c->trim.n_vars; v++) {
        const char *name = ft_trim_var_name(c->trim.vars[v]);
        add(h, "", name, "_deg");
        if (c->trim.vars[v] != FT_TRIM_BODY_PITCH)
            add(h, "left_", name, "_deg");
    }
    static const char *const tail[] = {"P_W",       "lift_N",   "lift_to_power_N_per_W",
                                       "lift_to_drag", "converged", "residual", "iterations"};
    for (size_t i = 0; i < sizeof tail / sizeof *tail; i++)
        add(h, "", tail[i], "");
}

/* A point that did not trim has no trim values: NaN, flagged converged = 0. */
void ft_sweep_row(const ft_case *c, const ft_sweep_point *p, double *row)
{
    size_t k = 0;
    row[k++] = p->value;
    if (!p->converged) {
        size_t ncol = 1 + 7;
        for (int v = 0; v < c->trim.n_vars; v++)
            ncol += c->trim.vars[v] == FT_TRIM_BODY_PITCH ? 1 : 2;
        while (k < ncol)
            row[k++] = NAN;
        row[ncol - 3] = 0.0;
        row[ncol - 2] = p->residual_norm;
        row[ncol - 1] = p->iterations;
        return;
    }
    for (int v = 0; v < c->trim.n_vars; v++) {
        row[k++] = ft_sweep_var_value(p, c->trim.vars[v], FT_WING_RIGHT);
        if (c->trim.vars[v] != FT_TRIM_BODY_PITCH)
            row[k++] = ft_sweep_var_value(p, c->trim.vars[v], FT_WING_LEFT);
    }
    row[k++] = p->mean.power;
    row[k++] = p->mean.lift;
    row[k++] = p->mean.lift_to_power;
    row[k++] = p->mean.lift_to_drag;
    row[k++] = p->converged;
    row[k++] = p->residual_norm;
    row[k++] = p->iterations;
}

cJSON *ft_sweep_result_json(const ft_case *c, const ft_sweep_range *r, const ft_sweep_point *pts)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "case", c->source);
    cJSON_AddStringToObject(o, "key", r->key);
    cJSON_AddStringToObject(o, "unit", r->unit);
    int conv = 0;
    for (int i = 0; i < r->n; i++)
        conv += pts[i].converged;
    cJSON_AddNumberToObject(o, "points", r->n);
    cJSON_AddNumberToObject(o, "converged", conv);
    cJSON *arr = cJSON_AddArrayToObject(o, "failures");
    for (int i = 0; i < r->n; i++)
        if (!pts[i].converged) {
            cJSON *f = cJSON_CreateObject();
            cJSON_AddNumberToObject(f, "value", pts[i].value);
            cJSON_AddStringToObject(f, "status", ft_status_name(pts[i].status));
            cJSON_AddStringToObject(f, "reason", pts[i].bound);
            cJSON_AddItemToArray(arr, f);
        }
    return o;
}

/* sweep.csv's columns in memory: {"COLUMN": [value per point]}; a point
 * that did not trim has NaN trim values (null in JSON). */
cJSON *ft_sweep_table_json(const ft_case *c, const ft_sweep_range *r, const ft_sweep_point *pts)
{
    ft_sweep_header *h = calloc(1, sizeof *h);
    cJSON *t = cJSON_CreateObject(), *col[FT_SWEEP_MAX_COLUMNS];
    int ok = h && t;
    if (ok) {
        ft_sweep_header_make(c, r, h);
        for (size_t j = 0; ok && j < h->n; j++)
            ok = (col[j] = cJSON_AddArrayToObject(t, h->names[j])) != NULL;
    }
    for (int i = 0; ok && i < r->n; i++) {
        double row[FT_SWEEP_MAX_COLUMNS];
        ft_sweep_row(c, &pts[i], row);
        for (size_t j = 0; ok && j < h->n; j++)
            ok = cJSON_AddItemToArray(col[j], cJSON_CreateNumber(row[j]));
    }
    free(h);
    if (!ok) {
        cJSON_Delete(t);
        return NULL;
    }
    return t;
}
