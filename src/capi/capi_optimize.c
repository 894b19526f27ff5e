/* optimize through the C entry layer (flaptrim/capi.h): the least-power
 * (or greatest-L/P) trim over free case keys with the case's QS model, as
 * `flaptrim optimize` does; optimize.json's keys, the optimum's trim.json
 * and the history. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "capi/capi_private.h"
#include "flaptrim/optimize.h"
#include "flaptrim/qs.h"
#include "flaptrim/results_json.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* Index of `name` among n names given by `name_of`; n when absent. */
static int lookup(const char *name, int n, const char *(*name_of)(int))
{
    int k = 0;
    while (k < n && strcmp(name, name_of(k)))
        k++;
    return k;
}

static const char *objective_name(int k) { return ft_opt_objective_name((ft_opt_objective)k); }
static const char *method_name(int k) { return ft_opt_method_name((ft_opt_method)k); }

/* Free keys, bounds, objective and method, checked as the --free, --bound,
 * --objective and --method options are. */
static ft_status options(const ft_case *c, const char *free_keys, const char *const *bounds,
                         int n_bounds, const char *objective, const char *method,
                         ft_opt_options *o, ft_error *err)
{
    ft_opt_options_default(o);
    if (!free_keys || n_bounds < 0 || (n_bounds > 0 && !bounds))
        return ft_error_set(err, FT_EINVAL, "ft_capi_optimize: free keys are required");
    ft_status st = ft_opt_add_free_list(o, c, free_keys, err);
    if (st == FT_OK && objective) {
        int k = lookup(objective, FT_OPT_OBJECTIVE_COUNT, objective_name);
        if (k == FT_OPT_OBJECTIVE_COUNT)
            st = ft_error_set_at(err, FT_EINVAL, "objective", 0, objective,
                                 "expected power or lift_to_power");
        o->objective = (ft_opt_objective)k;
    }
    if (st == FT_OK && method) {
        int k = lookup(method, FT_OPT_METHOD_COUNT, method_name);
        if (k == FT_OPT_METHOD_COUNT)
            st = ft_error_set_at(err, FT_EINVAL, "method", 0, method,
                                 "expected nested or simultaneous");
        o->method = (ft_opt_method)k;
    }
    for (int i = 0; st == FT_OK && i < n_bounds; i++)
        st = ft_opt_set_bound(o, c, bounds[i], err);
    return st;
}

/* trim.json of the optimum: the trimmed cycle's summary, the trim's keys,
 * the free kinematics among the variables, and optimize.json under
 * "optimization" (cli/cmd_optimize.c). */
static ft_status optimum_json(const ft_case *c, ft_aero_model *m, const ft_opt_options *o,
                              const ft_opt_result *r, const cJSON *summary, cJSON **out,
                              ft_error *err)
{
    ft_case *best = malloc(sizeof *best);
    ft_vehicle v;
    ft_cycle_loads *L = NULL;
    ft_status st = best ? FT_OK : ft_error_set(err, FT_ENOMEM, "out of memory");
    if (st == FT_OK) {
        *best = *c;
        st = ft_opt_apply(o, r->value, best, err);
    }
    if (st == FT_OK) {
        best->kinematics = r->trim.kinematics;
        best->flight = r->trim.flight;
        st = ft_capi_qs_cycle(best, &v, &m, &L, err);
    }
    if (st == FT_OK) {
        cJSON *extra = ft_trim_result_json(&r->trim);
        ft_optimize_free_variables(o, r, extra);
        cJSON_AddItemToObject(extra, "optimization", cJSON_Duplicate(summary, 1));
        *out = ft_capi_merge(ft_capi_cycle_json("optimize", best, &v, L, "trim_history"), extra);
        if (!*out)
            st = ft_error_set(err, FT_ENOMEM, "out of memory building the optimum's trim.json");
    }
    ft_cycle_loads_destroy(&L);
    free(best);
    return st;
}

ft_status ft_capi_optimize(const ft_capi_case *h, const char *free_keys, const char *const *bounds,
                           int n_bounds, const char *objective, const char *method, char **json,
                           ft_error *err)
{
    if (!ft_capi_args_ok(h, json, "ft_capi_optimize", err))
        return FT_EINVAL;
    ft_opt_options o;
    ft_status st = options(&h->c, free_keys, bounds, n_bounds, objective, method, &o, err);
    if (st != FT_OK)
        return st;
    ft_aero_model *m = NULL;
    ft_opt_result *r = calloc(1, sizeof *r);
    cJSON *summary = NULL, *trim = NULL;
    st = r ? ft_qs_create(&h->c.qs, &m, err) : ft_error_set(err, FT_ENOMEM, "out of memory");
    if (st != FT_OK)
        goto cleanup;
    double t0 = now();
    ft_status opt = ft_optimize(&h->c, m, &o, NULL, NULL, r, err);
    double wall = now() - t0;
    /* no optimum (FT_EBOUND, FT_ENOCONV): optimize.json and the history
     * still say why; any other failure has no result */
    if (opt != FT_OK && opt != FT_EBOUND && opt != FT_ENOCONV) {
        st = opt;
        goto cleanup;
    }
    summary = ft_optimize_result_json(&o, &h->c, r, wall, NULL, -1);
    /* the optimum's trim.json holds optimize.json as the program writes it,
     * so it is built before the history joins the summary */
    if (summary && opt == FT_OK && (st = optimum_json(&h->c, m, &o, r, summary, &trim, err)) != FT_OK)
        goto cleanup;
    summary = ft_capi_with(summary, "optimize_history", ft_optimize_history_json(&o, r));
    if (trim) {
        summary = ft_capi_with(summary, "trim", trim); /* deletes trim if summary is NULL */
        trim = NULL;
    }
    st = ft_capi_emit(summary, "optimize", json, err); /* NULL summary: FT_ENOMEM */
    summary = NULL;
    if (st == FT_OK)
        st = opt;
cleanup:
    cJSON_Delete(summary);
    cJSON_Delete(trim);
    ft_aero_destroy(&m);
    free(r);
    return st;
}
