/* stability through the C entry layer (flaptrim/capi.h): trim with the
 * case's QS model, then the stability analysis of that trim, as
 * `flaptrim stability CASE` does; stability.json's keys. */
#include <stdlib.h>

#include "capi/capi_private.h"
#include "flaptrim/qs.h"
#include "flaptrim/stability.h"
#include "flaptrim/trim.h"
#include "flaptrim/results_json.h"

ft_status ft_capi_stability(const ft_capi_case *h, char **json, ft_error *err)
{
    if (!ft_capi_args_ok(h, json, "ft_capi_stability", err))
        return FT_EINVAL;
    ft_case *c = malloc(sizeof *c);
    ft_trim_result *tr = calloc(1, sizeof *tr);
    ft_stability_result *r = calloc(1, sizeof *r);
    ft_vehicle v;
    ft_aero_model *m = NULL;
    ft_status st = c && tr && r ? FT_OK : ft_error_set(err, FT_ENOMEM, "out of memory");
    if (st == FT_OK) {
        *c = h->c;
        st = ft_vehicle_init(&c->vehicle, &v, err);
    }
    if (st == FT_OK)
        st = ft_qs_create(&c->qs, &m, err);
    if (st == FT_OK) {
        st = ft_trim_solve(m, &v, &c->flight, &c->kinematics, &c->trim, tr, err);
        if (st != FT_OK)
            ft_error_prefix(err, "trim before the stability analysis: ");
    }
    if (st == FT_OK) {
        c->kinematics = tr->kinematics;
        c->flight = tr->flight;
        /* the trim's own phases (even, >= 8), so the trim state is an
         * equilibrium of the sampled model (cli/sweep_stability.c) */
        ft_stability_options opt;
        ft_stability_options_default(&opt);
        opt.samples = c->trim.samples + c->trim.samples % 2;
        if (opt.samples < 8)
            opt.samples = 8;
        st = ft_stability_analyse(m, &v, &c->flight, &c->kinematics, &opt, r, err);
    }
    if (st == FT_OK)
        st = ft_capi_emit(ft_stability_result_json(c, ft_aero_name(m), r), "stability", json, err);
    ft_aero_destroy(&m);
    free(r);
    free(tr);
    free(c);
    return st;
}
