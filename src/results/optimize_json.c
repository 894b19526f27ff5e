/* optimize.json, the optimum's trim variables and the history
 * (flaptrim/results_json.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "flaptrim/results_json.h"

#define DEG (180.0 / M_PI)

/* The free values as --set options ("--set=KEY=VALUEUNIT": no blanks, so
 * $(cat optimum.set) passes each on whole); n < 0 when they do not apply. */
int ft_optimize_set_options(const ft_opt_options *o, const ft_case *c, const ft_opt_result *r,
                            char out[][FT_OPT_ASSIGN_LEN + 8])
{
    char a[FT_OPT_MAX_FREE][FT_OPT_ASSIGN_LEN];
    ft_error err;
    int n = ft_opt_assignments(o, c, r->value, a, &err);
    for (int i = 0; i < n; i++)
        snprintf(out[i], FT_OPT_ASSIGN_LEN + 8, "--set=%.*s", FT_OPT_ASSIGN_LEN - 1, a[i]);
    return n;
}

cJSON *ft_optimize_result_json(const ft_opt_options *o, const ft_case *c, const ft_opt_result *r,
                               double wall_s, const char *from_couple, int couple_iteration)
{
    cJSON *j = cJSON_CreateObject();
    cJSON_AddStringToObject(j, "status", ft_status_name(r->status));
    cJSON_AddStringToObject(j, "objective", ft_opt_objective_name(o->objective));
    cJSON_AddStringToObject(j, "method", ft_opt_method_name(o->method));
    cJSON *fr = cJSON_AddArrayToObject(j, "free");
    cJSON *sets = cJSON_CreateArray();
    cJSON *active = cJSON_CreateArray();
    for (int i = 0; i < o->n_free; i++) {
        const ft_opt_free *f = &o->free[i];
        cJSON *e = cJSON_CreateObject();
        cJSON_AddStringToObject(e, "key", f->key);
        cJSON_AddStringToObject(e, "unit_SI", f->unit);
        cJSON_AddNumberToObject(e, "lower_SI", f->lo);
        cJSON_AddNumberToObject(e, "upper_SI", f->hi);
        cJSON_AddNumberToObject(e, "start_SI", r->start[i]);
        cJSON_AddNumberToObject(e, "value_SI", r->value[i]);
        cJSON_AddBoolToObject(e, "at_lower_bound", r->at_lower[i]);
        cJSON_AddBoolToObject(e, "at_upper_bound", r->at_upper[i]);
        cJSON_AddItemToArray(fr, e);
        if (r->at_lower[i] || r->at_upper[i])
            cJSON_AddItemToArray(active, cJSON_CreateString(f->key));
    }
    char lines[FT_OPT_MAX_FREE][FT_OPT_ASSIGN_LEN + 8];
    int nl = r->status == FT_OK ? ft_optimize_set_options(o, c, r, lines) : 0;
    for (int i = 0; i < nl; i++)
        cJSON_AddItemToArray(sets, cJSON_CreateString(lines[i]));
    cJSON_AddItemToObject(j, "active_bounds", active);
    cJSON_AddStringToObject(j, "active", r->active);
    if (r->why[0])
        cJSON_AddStringToObject(j, "why", r->why);
    cJSON *plain = cJSON_AddObjectToObject(j, "plain_trim");
    cJSON_AddBoolToObject(plain, "converged", r->plain_converged);
    if (r->plain_converged) {
        cJSON_AddNumberToObject(plain, "P_W", r->plain_power);
        cJSON_AddNumberToObject(plain, "lift_to_power_N_per_W", r->plain_lift_to_power);
    } else {
        cJSON_AddStringToObject(plain, "binding_limit", r->plain.bound);
    }
    if (r->status == FT_OK) {
        cJSON_AddNumberToObject(j, "P_W", r->power);
        cJSON_AddNumberToObject(j, "lift_to_power_N_per_W", r->lift_to_power);
        if (r->plain_converged)
            cJSON_AddNumberToObject(j, "power_saving", r->saving);
        cJSON_AddItemToObject(j, "set", sets);
    } else {
        cJSON_Delete(sets);
    }
    cJSON_AddNumberToObject(j, "evaluations", r->evaluations);
    cJSON_AddNumberToObject(j, "trims", r->trims);
    cJSON_AddNumberToObject(j, "model_evaluations", (double)r->model_evaluations);
    cJSON_AddNumberToObject(j, "wall_s", wall_s);
    if (from_couple) {
        cJSON *fc = cJSON_AddObjectToObject(j, "from_couple");
        cJSON_AddStringToObject(fc, "directory", from_couple);
        cJSON_AddNumberToObject(fc, "delta_iteration", couple_iteration);
    }
    return j;
}

/* Whether trim.json's "variables" carries free key `key` to --kinematics:
 * the kinematics angles phi_max, phi_off, beta, alpha_mid and the body
 * pitch. */
int ft_optimize_carried(const char *key)
{
    static const char *const names[] = {"phi_max", "phi_off", "beta", "alpha_mid"};
    const char *dot = strrchr(key, '.');
    if (!strcmp(key, "flight.body_pitch"))
        return 1;
    for (size_t q = 0; strncmp(key, "kinematics", 10) == 0 && q < sizeof names / sizeof *names; q++)
        if (!strcmp(dot + 1, names[q]))
            return 1;
    return 0;
}

/* The carried free kinematics keys into trim.json's "variables" (the
 * right/left object for a per-wing key), so --kinematics applies them. */
void ft_optimize_free_variables(const ft_opt_options *o, const ft_opt_result *r, cJSON *trim)
{
    cJSON *vars = cJSON_GetObjectItemCaseSensitive(trim, "variables");
    for (int i = 0; vars && i < o->n_free; i++) {
        const char *key = o->free[i].key;
        /* body_pitch_deg is written by ft_trim_result_json */
        if (!ft_optimize_carried(key) || !strcmp(key, "flight.body_pitch"))
            continue;
        cJSON *dst = vars;
        if (!strncmp(key, "kinematics.right.", 17) || !strncmp(key, "kinematics.left.", 16)) {
            const char *side = key[11] == 'r' ? "right" : "left";
            dst = cJSON_GetObjectItemCaseSensitive(vars, side);
            if (!dst)
                dst = cJSON_AddObjectToObject(vars, side);
        }
        char name[64];
        snprintf(name, sizeof name, "%s_deg", strrchr(key, '.') + 1);
        cJSON_AddNumberToObject(dst, name, r->value[i] * DEG);
    }
}

/* optimize_history.csv's columns, one value per evaluation of J. */
int ft_optimize_history_columns(const ft_opt_options *o, const ft_opt_result *r,
                                char names[][FT_OPT_HISTORY_NAME])
{
    const ft_trim_result *t = &r->plain;
    int k = 0;
    snprintf(names[k++], FT_OPT_HISTORY_NAME, "evaluation");
    for (int i = 0; i < o->n_free; i++)
        snprintf(names[k++], FT_OPT_HISTORY_NAME, "%.100s%s%.20s", o->free[i].key,
                 o->free[i].unit[0] ? "_" : "", o->free[i].unit);
    for (int i = 0; i < t->n; i++) {
        char v[64];
        ft_trim_unknown_name(t, i, v, sizeof v);
        snprintf(names[k++], FT_OPT_HISTORY_NAME, "%s_deg", v);
    }
    static const char *const tail[6] = {"P_W", "lift_to_power_N_per_W", "objective",
                                        "limit_excess_deg", "trim_residual", "trimmed"};
    for (int i = 0; i < 6; i++)
        snprintf(names[k++], FT_OPT_HISTORY_NAME, "%s", tail[i]);
    return k;
}

void ft_optimize_history_row(const ft_opt_options *o, const ft_opt_result *r, int e, double *row)
{
    const ft_opt_point *p = &r->history[e];
    int k = 0;
    row[k++] = p->evaluation;
    for (int i = 0; i < o->n_free; i++)
        row[k++] = p->value[i];
    for (int i = 0; i < r->plain.n; i++)
        row[k++] = p->x[i] * DEG;
    row[k++] = p->power;
    row[k++] = p->lift_to_power;
    row[k++] = p->objective;
    row[k++] = p->violation * DEG;
    row[k++] = p->residual_norm;
    row[k++] = p->trimmed;
}

cJSON *ft_optimize_history_json(const ft_opt_options *o, const ft_opt_result *r)
{
    char names[FT_OPT_HISTORY_COLUMNS][FT_OPT_HISTORY_NAME];
    int ncol = ft_optimize_history_columns(o, r, names);
    cJSON *tab = cJSON_CreateObject(), *col[FT_OPT_HISTORY_COLUMNS];
    int ok = tab != NULL;
    for (int j = 0; ok && j < ncol; j++)
        ok = (col[j] = cJSON_AddArrayToObject(tab, names[j])) != NULL;
    for (int e = 0; ok && e < r->n_history; e++) {
        double row[FT_OPT_HISTORY_COLUMNS];
        ft_optimize_history_row(o, r, e, row);
        for (int j = 0; ok && j < ncol; j++)
            ok = cJSON_AddItemToArray(col[j], cJSON_CreateNumber(row[j]));
    }
    if (!ok) {
        cJSON_Delete(tab);
        return NULL;
    }
    return tab;
}
