/* sweep through the C entry layer (flaptrim/capi.h): the keys of sweep.json
 * and the columns of sweep.csv (flaptrim/results_json.h; docs/cli.md), built from
 * the library's sweep without writing files. */
#include <stdlib.h>

#include "capi/capi_private.h"
#include "flaptrim/qs.h"
#include "flaptrim/sweep.h"
#include "flaptrim/results_json.h"

ft_status ft_capi_sweep(const ft_capi_case *h, const char *vary, char **json, ft_error *err)
{
    if (!ft_capi_args_ok(h, json, "ft_capi_sweep", err))
        return FT_EINVAL;
    if (!vary)
        return ft_error_set(err, FT_EINVAL, "ft_capi_sweep: NULL vary");
    ft_sweep_range range;
    ft_status st = ft_sweep_range_parse(vary, &range, err);
    if (st != FT_OK)
        return st;
    ft_aero_model *m = NULL;
    ft_sweep_point *pts = calloc((size_t)range.n, sizeof *pts);
    ft_trim_result *scratch = malloc(sizeof *scratch);
    st = pts && scratch ? ft_qs_create(&h->c.qs, &m, err)
                        : ft_error_set(err, FT_ENOMEM, "out of memory for %d sweep points", range.n);
    if (st == FT_OK)
        st = ft_sweep_run(&h->c, m, &range, pts, scratch, NULL, NULL, err);
    if (st == FT_OK)
        st = ft_capi_emit(ft_capi_with(ft_sweep_result_json(&h->c, &range, pts), "sweep",
                                       ft_sweep_table_json(&h->c, &range, pts)),
                          "sweep", json, err);
    ft_aero_destroy(&m);
    free(scratch);
    free(pts);
    return st;
}
