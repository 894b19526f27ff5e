/* The report of the grid levels of a CFD levels model
 * (cli/levels_report.h). */
#include "levels_report.h"

#include <math.h>
#include <stdio.h>

/* JSON numbers cannot be NaN: null instead. */
static cJSON *number(double x) { return isfinite(x) ? cJSON_CreateNumber(x) : cJSON_CreateNull(); }

cJSON *cli_levels_json(const ft_aero_model *m)
{
    const ft_cfd_levels_result *r = ft_cfd_levels_last(m);
    if (!r)
        return NULL;
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "levels", r->levels);
    cJSON_AddNumberToObject(o, "ratio", r->ratio);
    cJSON_AddBoolToObject(o, "extrapolated", r->extrapolated);
    cJSON_AddBoolToObject(o, "unsettled", r->unsettled);
    cJSON_AddItemToObject(o, "history_order", number(r->history_order));
    cJSON *box = cJSON_AddArrayToObject(o, "box_R");
    for (int a = 0; a < 3; a++)
        cJSON_AddItemToArray(box, cJSON_CreateNumber(r->box[a]));
    cJSON *lv = cJSON_AddArrayToObject(o, "grids");
    for (int l = 0; l < r->levels; l++) {
        cJSON *g = cJSON_CreateObject();
        cJSON *n = cJSON_AddArrayToObject(g, "n");
        for (int a = 0; a < 3; a++)
            cJSON_AddItemToArray(n, cJSON_CreateNumber(r->n[l][a]));
        cJSON_AddNumberToObject(g, "dx_R", r->dx[l]);
        cJSON_AddNumberToObject(g, "c_eta", r->c_eta[l]);
        if (r->run[l]) {
            cJSON_AddNumberToObject(g, "steps", (double)r->run[l]->steps);
            cJSON_AddNumberToObject(g, "cycles", r->run[l]->cycles);
            cJSON_AddBoolToObject(g, "periodic", r->run[l]->periodic);
            cJSON_AddNumberToObject(g, "leak", r->run[l]->leak);
            cJSON_AddStringToObject(g, "scheme", ft_ns_scheme_name(r->run[l]->scheme));
            cJSON_AddNumberToObject(g, "sponge_R", r->run[l]->sponge);
        }
        cJSON *mean = cJSON_AddObjectToObject(g, "mean");
        for (int k = 0; k < FT_LEVEL_Q_COUNT; k++)
            cJSON_AddNumberToObject(mean, ft_level_quantity_name(k), r->mean[l][k]);
        cJSON_AddItemToArray(lv, g);
    }
    cJSON *qs = cJSON_AddObjectToObject(o, "quantities");
    for (int k = 0; k < FT_LEVEL_Q_COUNT; k++) {
        const ft_rich_result *q = &r->q[k];
        cJSON *e = cJSON_AddObjectToObject(qs, ft_level_quantity_name(k));
        cJSON_AddItemToObject(e, "value", number(q->value));
        cJSON_AddItemToObject(e, "error_bar", number(q->error_bar));
        cJSON_AddItemToObject(e, "order", number(q->order));
        cJSON_AddItemToObject(e, "extrapolated", number(q->extrapolated));
        cJSON_AddItemToObject(e, "safety_factor", number(q->safety));
        cJSON_AddStringToObject(e, "status", ft_rich_status_name(q->status));
    }
    return o;
}

/* forces by W, moments by W R, power in uW */
static double scale_of(int k, double W, double R)
{
    return k == 6 ? 1e6 : (k >= 3 && k <= 5) ? 1.0 / (W * R) : 1.0 / W;
}

void cli_levels_print(const ft_aero_model *m, double weight, double length)
{
    const ft_cfd_levels_result *r = ft_cfd_levels_last(m);
    if (!r)
        return;
    fprintf(stderr, "grid convergence (%d levels, ratio %g; forces / W, moments / (W R), P uW)\n",
            r->levels, r->ratio);
    fprintf(stderr, "  %-8s", "");
    for (int l = 0; l < r->levels; l++)
        fprintf(stderr, "  dx=%-8.4g", r->dx[l]);
    fprintf(stderr, "  %-8s %-12s %-10s %s\n", "order", "value", "+-", "status");
    for (int k = 0; k < FT_LEVEL_Q_COUNT; k++) {
        const ft_rich_result *q = &r->q[k];
        double s = scale_of(k, weight, length);
        fprintf(stderr, "  %-8s", ft_level_quantity_name(k));
        for (int l = 0; l < r->levels; l++)
            fprintf(stderr, "  %-11.5g", r->mean[l][k] * s);
        fprintf(stderr, "  %-8.3g %-12.6g %-10.3g %s\n", q->order, q->value * s, q->error_bar * s,
                ft_rich_status_name(q->status));
    }
    if (r->unsettled)
        fprintf(stderr, "  the per-phase loads are the finest grid's: a level is not periodic "
                        "(no extrapolation; raise cfd.max_cycles)\n");
    else if (!r->extrapolated)
        fprintf(stderr, "  the per-phase loads are the finest grid's: the lift's order is not "
                        "in its band (no extrapolation)\n");
}

int cli_levels_write_csv(const ft_aero_model *m, const char *dir)
{
    const ft_cfd_levels_result *r = ft_cfd_levels_last(m);
    if (!r)
        return 0;
    char path[4096];
    if (snprintf(path, sizeof path, "%s/convergence.csv", dir) >= (int)sizeof path)
        return -1;
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    fprintf(f, "quantity");
    for (int l = 0; l < r->levels; l++)
        fprintf(f, ",level%d_dx%.6g", l, r->dx[l]);
    fprintf(f, ",order,extrapolated,value,error_bar,safety_factor,status\n");
    for (int k = 0; k < FT_LEVEL_Q_COUNT; k++) {
        const ft_rich_result *q = &r->q[k];
        fprintf(f, "%s", ft_level_quantity_name(k));
        for (int l = 0; l < r->levels; l++)
            fprintf(f, ",%.17g", r->mean[l][k]);
        fprintf(f, ",%.17g,%.17g,%.17g,%.17g,%.17g,%s\n", q->order, q->extrapolated, q->value,
                q->error_bar, q->safety, ft_rich_status_name(q->status));
    }
    return fclose(f) == 0 ? 0 : -1;
}
