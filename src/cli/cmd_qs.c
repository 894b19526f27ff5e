/* flaptrim qs: one cycle of quasi-steady airloads for the case's kinematics. */
#include <math.h>
#include <stdio.h>

#include <cJSON.h>

#include "commands.h"
#include "common.h"
#include "report.h"
#include "flaptrim/qs.h"

int cmd_qs(int argc, char **argv)
{
    static const cli_command cmd = {
        "qs", "Evaluate the quasi-steady model over one cycle of the case's kinematics and\n"
              "write DIR/qs_history.csv, DIR/summary.json (and DIR/qs_history.png).",
        "flaptrim qs CASE [-o DIR] [--set S.K=V]... [--json]", {{0}}, 1};
    cli_args a;
    ft_case c;
    int rc = cli_begin(&cmd, argc, argv, &a, &c);
    if (rc >= 0)
        return rc;

    ft_error err;
    ft_vehicle v;
    ft_aero_model *m = NULL;
    ft_cycle_loads *L = NULL;
    ft_status st = ft_vehicle_init(&c.vehicle, &v, &err);
    if (st == FT_OK)
        st = ft_qs_create(&c.qs, &m, &err);
    if (st == FT_OK)
        st = ft_cycle_loads_create(c.trim.samples, &L, &err);
    if (st == FT_OK)
        st = ft_aero_evaluate(m, &v, &c.flight, &c.kinematics, L, &err);
    if (st != FT_OK) {
        rc = cli_fail(&err);
        goto cleanup;
    }
    report_cycle rep = {"qs", &c, &v, L, NULL, NULL, NULL, NULL};
    rc = report_write_cycle(&a, &rep, "qs_history", "summary.json");

cleanup:
    ft_cycle_loads_destroy(&L);
    ft_aero_destroy(&m);
    return rc;
}
