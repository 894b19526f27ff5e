/* flaptrim trim: the kinematics that hold the vehicle in steady flight. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <cJSON.h>

#include "commands.h"
#include "common.h"
#include "report.h"
#include "flaptrim/qs.h"
#include "flaptrim/trim.h"
#include "flaptrim/json_file.h"
#include "flaptrim/results_json.h"

#define DEG (180.0 / M_PI)

static void print_trim(const ft_trim_result *r)
{
    printf("trim %s after %d iterations (%d cycle evaluations), residual %.3g\n",
           r->converged ? "converged" : "FAILED", r->iterations, r->evaluations, r->residual_norm);
    for (int i = 0; i < r->n; i++) {
        char name[64];
        ft_trim_unknown_name(r, i, name, sizeof name);
        printf("  %-16s %10.4f deg\n", name, r->x[i] * DEG);
    }
}

int cmd_trim(int argc, char **argv)
{
    static const cli_command cmd = {
        "trim", "Find the wing kinematics (default phi_max, phi_off, beta) that trim the\n"
                "vehicle in the case's flight condition; write DIR/trim.json, the trimmed\n"
                "cycle DIR/trim_history.csv and its plot.",
        "flaptrim trim CASE [-o DIR] [--set S.K=V]... [--json]", {{0}}, 1};
    cli_args a;
    ft_case c;
    int rc = cli_begin(&cmd, argc, argv, &a, &c);
    if (rc >= 0)
        return rc;
    ft_error err;
    ft_vehicle v;
    ft_aero_model *m = NULL;
    ft_cycle_loads *L = NULL;
    ft_trim_result *r = calloc(1, sizeof *r);
    cJSON *extra = NULL;
    ft_status st = r ? ft_vehicle_init(&c.vehicle, &v, &err)
                     : ft_error_set(&err, FT_ENOMEM, "out of memory");
    if (st == FT_OK)
        st = ft_qs_create(&c.qs, &m, &err);
    if (st == FT_OK)
        st = ft_trim_solve(m, &v, &c.flight, &c.kinematics, &c.trim, r, &err);
    if (st != FT_OK && (!r || r->n == 0)) {
        rc = cli_fail(&err);
        goto cleanup;
    }
    extra = ft_trim_result_json(r);
    if (st != FT_OK) {
        /* not a trim: report the failure and its residual history only */
        const char *dir;
        char path[FT_PATH_MAX];
        ft_error werr;
        if (cli_output_dir(&a, &c, &dir) == EXIT_OK && cli_path(path, dir, "trim.json") == 0)
            if (ft_json_write_file(path, extra, &werr) != FT_OK)
                cli_fail(&werr);
        print_trim(r);
        rc = cli_fail(&err);
        goto cleanup;
    }
    c.kinematics = r->kinematics;
    c.flight = r->flight;
    st = ft_cycle_loads_create(c.trim.samples, &L, &err);
    if (st == FT_OK)
        st = ft_aero_evaluate(m, &v, &c.flight, &c.kinematics, L, &err);
    if (st != FT_OK) {
        rc = cli_fail(&err);
        goto cleanup;
    }
    if (!a.json)
        print_trim(r);
    report_cycle rep = {"trim", &c, &v, L, extra, NULL, NULL, NULL};
    rc = report_write_cycle(&a, &rep, "trim_history", "trim.json");

cleanup:
    cJSON_Delete(extra);
    ft_cycle_loads_destroy(&L);
    ft_aero_destroy(&m);
    free(r);
    return rc;
}
