/* info, qs and trim through the C entry layer (flaptrim/capi.h): the same
 * keys as `flaptrim info --json`, summary.json and trim.json (docs/cli.md),
 * built from the library's results without writing files. */
#include <stdlib.h>

#include "capi/capi_private.h"
#include "flaptrim/qs.h"
#include "flaptrim/trim.h"
#include "flaptrim/loads_io.h"
#include "flaptrim/results_json.h"

ft_status ft_capi_info(const ft_capi_case *h, char **json, ft_error *err)
{
    if (!ft_capi_args_ok(h, json, "ft_capi_info", err))
        return FT_EINVAL;
    ft_vehicle v;
    ft_status st = ft_vehicle_init(&h->c.vehicle, &v, err);
    if (st != FT_OK)
        return st;
    return ft_capi_emit(ft_info_json(&h->c, &v), "info", json, err);
}

cJSON *ft_capi_cycle_json(const char *command, const ft_case *c, const ft_vehicle *v,
                          const ft_cycle_loads *L, const char *history_key)
{
    return ft_capi_with(ft_cycle_summary_json(command, c, v, L), history_key, ft_history_json(L));
}

ft_status ft_capi_qs_cycle(const ft_case *c, ft_vehicle *v, ft_aero_model **m,
                           ft_cycle_loads **loads, ft_error *err)
{
    ft_status st = ft_vehicle_init(&c->vehicle, v, err);
    if (st == FT_OK && !*m)
        st = ft_qs_create(&c->qs, m, err);
    if (st == FT_OK)
        st = ft_cycle_loads_create(c->trim.samples, loads, err);
    if (st == FT_OK)
        st = ft_aero_evaluate(*m, v, &c->flight, &c->kinematics, *loads, err);
    return st;
}

ft_status ft_capi_qs(const ft_capi_case *h, char **json, ft_error *err)
{
    if (!ft_capi_args_ok(h, json, "ft_capi_qs", err))
        return FT_EINVAL;
    ft_vehicle v;
    ft_aero_model *m = NULL;
    ft_cycle_loads *L = NULL;
    ft_status st = ft_capi_qs_cycle(&h->c, &v, &m, &L, err);
    if (st == FT_OK)
        st = ft_capi_emit(ft_capi_cycle_json("qs", &h->c, &v, L, "qs_history"), "qs", json, err);
    ft_cycle_loads_destroy(&L);
    ft_aero_destroy(&m);
    return st;
}

cJSON *ft_capi_merge(cJSON *summary, cJSON *extra)
{
    if (!summary || !extra) {
        cJSON_Delete(summary);
        cJSON_Delete(extra);
        return NULL;
    }
    cJSON *item;
    while ((item = extra->child) != NULL) {
        cJSON_DetachItemViaPointer(extra, item);
        cJSON_AddItemToObject(summary, item->string, item);
    }
    cJSON_Delete(extra);
    return summary;
}

ft_status ft_capi_trim(const ft_capi_case *h, char **json, ft_error *err)
{
    if (!ft_capi_args_ok(h, json, "ft_capi_trim", err))
        return FT_EINVAL;
    ft_case *c = malloc(sizeof *c);
    ft_trim_result *r = calloc(1, sizeof *r);
    ft_vehicle v;
    ft_aero_model *m = NULL;
    ft_cycle_loads *L = NULL;
    ft_status st = c && r ? FT_OK : ft_error_set(err, FT_ENOMEM, "out of memory");
    if (st == FT_OK) {
        *c = h->c;
        st = ft_vehicle_init(&c->vehicle, &v, err);
    }
    if (st == FT_OK)
        st = ft_qs_create(&c->qs, &m, err);
    if (st == FT_OK)
        st = ft_trim_solve(m, &v, &c->flight, &c->kinematics, &c->trim, r, err);
    if (st != FT_OK) {
        /* not a trim: the result says how far it got (trim.json of a failure) */
        if (r && r->n > 0)
            (void)ft_capi_emit(ft_trim_result_json(r), "trim", json, NULL); /* NULL if it fails */
        goto cleanup;
    }
    c->kinematics = r->kinematics;
    c->flight = r->flight;
    st = ft_capi_qs_cycle(c, &v, &m, &L, err);
    if (st == FT_OK)
        st = ft_capi_emit(ft_capi_merge(ft_capi_cycle_json("trim", c, &v, L, "trim_history"),
                                        ft_trim_result_json(r)),
                          "trim", json, err);
cleanup:
    ft_cycle_loads_destroy(&L);
    ft_aero_destroy(&m);
    free(r);
    free(c);
    return st;
}
