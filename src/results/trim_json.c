/* trim.json's own keys (flaptrim/results_json.h). */
#include <math.h>
#include <stdio.h>

#include "flaptrim/results_json.h"

#define DEG (180.0 / M_PI)

static const char *const EQ_NAMES[6] = {"Fx", "Fy", "Fz", "Mx", "My", "Mz"};

cJSON *ft_trim_jacobian_json(const ft_trim_result *r)
{
    cJSON *jac = cJSON_CreateObject();
    cJSON *rows = cJSON_AddArrayToObject(jac, "rows");
    cJSON *cols = cJSON_AddArrayToObject(jac, "columns");
    cJSON *mat = cJSON_AddArrayToObject(jac, "SI_per_deg");
    for (int i = 0; i < r->n; i++) {
        char name[64];
        ft_trim_unknown_name(r, i, name, sizeof name);
        cJSON_AddItemToArray(cols, cJSON_CreateString(name));
        cJSON_AddItemToArray(rows, cJSON_CreateString(EQ_NAMES[r->equation[i]]));
        cJSON *row = cJSON_CreateArray();
        for (int j = 0; j < r->n; j++)
            cJSON_AddItemToArray(row, cJSON_CreateNumber(r->jacobian[i][j]));
        cJSON_AddItemToArray(mat, row);
    }
    return jac;
}

cJSON *ft_trim_result_json(const ft_trim_result *r)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddBoolToObject(o, "converged", r->converged);
    cJSON_AddStringToObject(o, "status", ft_status_name(r->status));
    cJSON_AddNumberToObject(o, "iterations", r->iterations);
    cJSON_AddNumberToObject(o, "evaluations", r->evaluations);
    cJSON_AddNumberToObject(o, "residual_norm", r->residual_norm);
    cJSON *res = cJSON_AddObjectToObject(o, "residual");
    for (int i = 0; i < r->n; i++)
        cJSON_AddNumberToObject(res, EQ_NAMES[r->equation[i]], r->residual[r->equation[i]]);
    cJSON *hist = cJSON_AddArrayToObject(o, "residual_history");
    for (int i = 0; i < r->n_history; i++)
        cJSON_AddItemToArray(hist, cJSON_CreateNumber(r->history[i]));
    if (r->bound[0])
        cJSON_AddStringToObject(o, "binding_limit", r->bound);
    cJSON *vars = cJSON_AddObjectToObject(o, "variables");
    for (int i = 0; i < r->n; i++) {
        char name[64];
        snprintf(name, sizeof name, "%s_deg", ft_trim_var_name(r->var[i]));
        cJSON *dst = vars;
        if (r->var_wing[i] >= 0) {
            const char *side = r->var_wing[i] == FT_WING_RIGHT ? "right" : "left";
            dst = cJSON_GetObjectItemCaseSensitive(vars, side);
            if (!dst)
                dst = cJSON_AddObjectToObject(vars, side);
        }
        cJSON_AddNumberToObject(dst, name, r->x[i] * DEG);
    }
    cJSON_AddItemToObject(o, "jacobian", ft_trim_jacobian_json(r));
    cJSON_AddNumberToObject(o, "body_pitch_deg", r->flight.body_pitch * DEG);
    return o;
}
