/* Error bars of a coupled trim (cli/couple_uncertainty.h). */
#include "couple_uncertainty.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "flaptrim/cfd_levels.h"
#include "flaptrim/trim_uncertainty.h"

void cli_hf_error_bars_get(const ft_aero_model *hf, cli_hf_error_bars *e)
{
    memset(e, 0, sizeof *e);
    const ft_cfd_levels_result *r = ft_cfd_levels_last(hf);
    if (!r || r->levels < 2)
        return;
    e->have = 1;
    for (int k = 0; k < 6; k++)
        e->U[k] = r->q[k].error_bar;
    e->P = r->q[6].value;
    e->P_err = r->q[6].error_bar;
    for (int k = 0; k < 8; k++)
        snprintf(e->status[k], sizeof e->status[k], "%s", ft_rich_status_name(r->q[k].status));
}

void cli_couple_uncertainty_add(cJSON *summary, const cli_hf_error_bars *e,
                                const ft_couple_result *r, int quiet)
{
    if (!e->have || !summary)
        return;
    cJSON *o = cJSON_AddObjectToObject(summary, "uncertainty");
    cJSON_AddStringToObject(o, "source", "cfd grid levels (docs/theory.md §9), through the "
                                         "final QS + delta trim Jacobian");
    double sigma[FT_TRIM_MAX_UNKNOWNS], worst[FT_TRIM_MAX_UNKNOWNS];
    ft_error err;
    if (ft_trim_uncertainty(&r->trim, e->U, sigma, worst, &err) != FT_OK) {
        cJSON_AddStringToObject(o, "error", err.message);
        return;
    }
    cJSON *vars = cJSON_AddObjectToObject(o, "variables_deg");
    if (!quiet)
        fprintf(stderr, "uncertainty (grid levels, through the QS + delta trim Jacobian):\n");
    for (int i = 0; i < r->trim.n; i++) {
        char name[64];
        ft_trim_unknown_name(&r->trim, i, name, sizeof name);
        cJSON *v = cJSON_AddObjectToObject(vars, name);
        cJSON_AddNumberToObject(v, "sigma", sigma[i]);
        cJSON_AddNumberToObject(v, "worst_case", worst[i]);
        if (!quiet)
            fprintf(stderr, "  %-18s +- %.3g deg (worst case %.3g)\n", name, sigma[i], worst[i]);
    }
    cJSON *loads = cJSON_AddObjectToObject(o, "loads_error_bar");
    static const char *const names[6] = {"Fx_N", "Fy_N", "Fz_N", "Mx_Nm", "My_Nm", "Mz_Nm"};
    for (int k = 0; k < 6; k++)
        cJSON_AddNumberToObject(loads, names[k], e->U[k]);
    cJSON_AddNumberToObject(o, "P_W", e->P);
    cJSON_AddNumberToObject(o, "P_error_bar_W", e->P_err);
    if (!quiet)
        fprintf(stderr, "  %-18s %.4g +- %.3g uW (%s)\n", "power", e->P * 1e6, e->P_err * 1e6,
                e->status[6]);
}
