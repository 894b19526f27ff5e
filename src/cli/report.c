/* Writing and printing one evaluated cycle (cli/report.h). */
#include "report.h"

#include <stdio.h>

#include "flaptrim/loads_io.h"

void report_print_means(const ft_mean_loads *m, double weight)
{
    printf("cycle means (body frame, about the CG)      total      right       left\n");
    static const char *const fn[3] = {"Fx  [uN]  ", "Fy  [uN]  ", "Fz  [uN]  "};
    static const char *const mn[3] = {"Mx  [nN m]", "My  [nN m]", "Mz  [nN m]"};
    for (int k = 0; k < 3; k++)
        printf("  %s                           %10.4f %10.4f %10.4f\n", fn[k], m->F[k] * 1e6,
               m->wing_F[0][k] * 1e6, m->wing_F[1][k] * 1e6);
    for (int k = 0; k < 3; k++)
        printf("  %s                           %10.4f %10.4f %10.4f\n", mn[k], m->M[k] * 1e9,
               m->wing_M[0][k] * 1e9, m->wing_M[1][k] * 1e9);
    printf("  P   [uW]                             %10.4f %10.4f %10.4f\n", m->power * 1e6,
           m->wing_power[0] * 1e6, m->wing_power[1] * 1e6);
    printf("lift %.5g uN (%.4g W), L/D %.4g, L/P %.4g N/W\n", m->lift * 1e6, m->lift / weight,
           m->lift_to_drag, m->lift_to_power);
}

int report_write_cycle(const cli_args *a, const report_cycle *r, const char *stem,
                       const char *summary_name)
{
    const char *dir;
    int rc = cli_output_dir(a, r->c, &dir);
    if (rc != EXIT_OK)
        return rc;
    ft_mean_loads m;
    ft_cycle_loads_mean(r->loads, &m);
    ft_error err;
    ft_output_set *set = NULL;
    cJSON *summary = NULL;
    const ft_cycle_output out = {r->command, r->c,     r->vehicle, r->loads,
                                 r->history, r->extra, stem,       summary_name};
    ft_status st = ft_output_set_create(&set, &err);
    if (st == FT_OK)
        st = ft_write_cycle_outputs(set, dir, &out, &summary, &err);
    if (st == FT_OK && r->more_outputs)
        st = r->more_outputs(r->more_ctx, set, dir, &err);
    if (st == FT_OK)
        st = ft_output_set_commit(&set, &err);
    else
        ft_output_set_abort(&set);
    if (st != FT_OK) {
        cJSON_Delete(summary);
        return cli_fail(&err);
    }
    if (a->json) {
        char *text = cJSON_Print(summary);
        if (text)
            printf("%s\n", text);
        cJSON_free(text);
    } else {
        report_print_means(&m, r->vehicle->weight);
        printf("wrote %s/%s.csv, %s/%s%s\n", dir, stem, dir, summary_name,
               r->c->output.plots ? " and the plot" : "");
    }
    cJSON_Delete(summary);
    return EXIT_OK;
}
