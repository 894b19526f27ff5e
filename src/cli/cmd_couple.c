/* flaptrim couple: CFD/QS delta-airloads coupled trim. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "commands.h"
#include "cfd_run.h"
#include "couple_run.h"
#include "flaptrim/qs.h"

#define DEG (180.0 / M_PI)

int cmd_couple(int argc, char **argv)
{
    static int resume;
    static const cli_command cmd = {
        "couple", "Trim with QS corrected by high-fidelity delta airloads ([coupling] solver:\n"
                  "cfd, a second qs model, or an external command) until the high-fidelity\n"
                  "loads trim. Writes\n"
                  "DIR/couple.csv, DIR/summary.json, DIR/iter_K/ and plots.",
        "flaptrim couple CASE [-o DIR] [--resume] [--set S.K=V]... [--json]",
        {{"resume", NULL, &resume, "reuse the finished iterations found in DIR"}}, 1};
    resume = 0;
    cli_args a;
    ft_case c;
    int rc = cli_begin(&cmd, argc, argv, &a, &c);
    if (rc >= 0)
        return rc;
    const char *dir;
    ft_error err;
    ft_vehicle v;
    if (ft_vehicle_init(&c.vehicle, &v, &err) != FT_OK)
        return cli_fail(&err);
    if ((rc = cli_output_dir(&a, &c, &dir)) != EXIT_OK)
        return rc;
    ft_aero_model *qs = NULL, *hf = NULL;
    cli_couple_outcome *out = calloc(1, sizeof *out);
    if (!out) {
        fprintf(stderr, "flaptrim: error: out of memory\n");
        return EXIT_FAILURE_OTHER;
    }
    cli_cfd_progress pc = {a.quiet, -1e30};
    ft_study_hooks h;
    cli_study_hooks(&pc, &h);
    if (ft_qs_create(&c.qs, &qs, &err) != FT_OK ||
        ft_study_hf_model_create(&c, &v, dir, &h, &hf, &err) != FT_OK)
        rc = cli_fail(&err);
    if (rc == EXIT_OK) {
        cli_signal_guard *sg = cli_catch_stop_signals();
        rc = cli_couple_point(&a, &c, &v, dir, qs, hf, resume, NULL, NULL, out);
        cli_release_stop_signals(&sg);
    }
    const ft_couple_result *r = &out->result;
    if ((rc == EXIT_OK || rc == EXIT_NO_CONVERGENCE) && !a.json && r->iterations > 0) {
        const ft_couple_iteration *last = &r->history[r->iterations - 1];
        printf("coupled trim %s after %d iterations (%d high-fidelity runs reused, %d CFD "
               "cycles), %.1f s of high-fidelity time\n",
               r->converged ? "converged" : "FAILED", r->iterations, out->cached, out->hf_cycles,
               r->hf_seconds);
        /* every trim variable: six in a turn (both wings' own) */
        printf(" ");
        for (int i = 0; i < last->n; i++) {
            char name[64];
            ft_trim_unknown_name(&r->trim, i, name, sizeof name);
            printf(" %s %.4f deg%s", name, last->x[i] * DEG, i + 1 < last->n ? "," : ";");
        }
        printf(" HF trim residual %.3g\n", last->hf_residual_norm);
        printf("  HF lift %.5g uN (%.4g W), P %.5g uW, L/P %.4g N/W\n", r->hf_mean.lift * 1e6,
               r->hf_mean.lift / v.weight, r->hf_mean.power * 1e6, r->hf_mean.lift_to_power);
        printf("wrote %s/couple.csv, %s/summary.json, %s/iter_*/\n", dir, dir, dir);
    }
    ft_aero_destroy(&qs);
    ft_aero_destroy(&hf);
    free(out);
    return rc;
}
