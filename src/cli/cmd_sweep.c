/* flaptrim sweep: trims over a range of one case-file key, with
 * continuation, to a CSV table and plots. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cJSON.h>

#include "cfd_run.h"
#include "commands.h"
#include "common.h"
#include "couple_run.h"
#include "sweep_output.h"
#include "sweep_stability.h"
#include "flaptrim/output.h"
#include "flaptrim/qs.h"
#include "flaptrim/sweep.h"

typedef struct {
    const ft_sweep_range *range;
    int quiet;
} progress_ctx;

static void progress(void *vctx, int i, int n, const ft_sweep_point *p)
{
    const progress_ctx *c = vctx;
    if (c->quiet)
        return;
    fprintf(stderr, "sweep: %d/%d %s = %g %s: %s (%d iterations, residual %.2g)\n", i + 1, n,
            c->range->key, p->value, c->range->unit,
            p->converged ? "trimmed" : (p->bound[0] ? p->bound : "no trim"), p->iterations,
            p->residual_norm);
}

/* A coupled sweep varies what the vehicle flies, not how it is modelled:
 * the models are built once from the case. */
static int modelling_key(const char *key)
{
    static const char *const fixed[] = {"cfd.", "coupling.", "qs.", "trim.", "output."};
    for (size_t i = 0; i < sizeof fixed / sizeof *fixed; i++)
        if (!strncmp(key, fixed[i], strlen(fixed[i])))
            return 1;
    return 0;
}

/* The point's result as a sweep row: the high-fidelity means at the final
 * coupled kinematics. */
static void coupled_point(const cli_couple_outcome *o, double value, double value_si,
                          ft_sweep_point *p)
{
    const ft_couple_result *r = &o->result;
    memset(p, 0, sizeof *p);
    p->value = value;
    p->value_si = value_si;
    p->status = r->status;
    p->converged = r->converged;
    p->iterations = r->iterations;
    if (r->iterations > 0) {
        const ft_couple_iteration *last = &r->history[r->iterations - 1];
        p->n = last->n;
        memcpy(p->x, last->x, sizeof p->x);
        p->residual_norm = last->hf_residual_norm;
    }
    if (!r->converged)
        snprintf(p->bound, sizeof p->bound, "%.*s", (int)sizeof p->bound - 1, r->why);
    p->mean = r->hf_mean;
    p->kinematics = r->kinematics;
    p->flight = r->flight;
}

/* sweep --coupled: a coupled trim at every value, each starting from the
 * previous converged point's kinematics and delta (and, through the
 * checkpoint, its flow field), in DIR/point_I/; the table of the
 * high-fidelity trims in DIR/sweep.*, the QS-only sweep in DIR/sweep_qs.*. */
static int coupled_sweep(const cli_args *a, ft_case *c, const ft_sweep_range *range, int resume,
                         ft_sweep_point *pts)
{
    if (modelling_key(range->key)) {
        fprintf(stderr, "flaptrim sweep --coupled: --vary %s: a coupled sweep varies the flight, "
                        "vehicle or kinematics; [cfd], [coupling], [qs], [trim] and [output] "
                        "stay as the case sets them\n",
                range->key);
        return EXIT_BAD_INPUT;
    }
    ft_error err;
    ft_case *ci = malloc(sizeof *ci);
    cli_couple_outcome *out = malloc(sizeof *out);
    ft_delta *carry = NULL, *next = NULL;
    ft_aero_model *qs = NULL, *hf = NULL;
    const char *dir;
    int rc = (ci && out) ? EXIT_OK : EXIT_FAILURE_OTHER;
    if (rc != EXIT_OK)
        fprintf(stderr, "flaptrim: error: out of memory\n");
    /* every value is checked before any work */
    for (int i = 0; rc == EXIT_OK && i < range->n; i++)
        if (ft_sweep_case_at(c, range, i, NULL, ci, NULL, &err) != FT_OK)
            rc = cli_fail(&err);
    if (rc == EXIT_OK)
        rc = cli_output_dir(a, c, &dir);
    ft_vehicle v;
    if (rc == EXIT_OK && (ft_vehicle_init(&c->vehicle, &v, &err) != FT_OK ||
                          ft_qs_create(&c->qs, &qs, &err) != FT_OK ||
                          ft_delta_create(c->trim.samples, &carry, &err) != FT_OK ||
                          ft_delta_create(c->trim.samples, &next, &err) != FT_OK))
        rc = cli_fail(&err);
    cli_cfd_progress pc = {a->quiet, -1e30};
    ft_study_hooks h;
    cli_study_hooks(&pc, &h);
    if (rc == EXIT_OK && ft_study_hf_model_create(c, &v, dir, &h, &hf, &err) != FT_OK)
        rc = cli_fail(&err);
    for (int i = 0; rc == EXIT_OK && carry && i < carry->n; i++)
        carry->phase[i] = next->phase[i] = (double)i / carry->n;
    int have_carry = 0, failed = 0;
    cli_signal_guard *sg = rc == EXIT_OK ? cli_catch_stop_signals() : NULL;
    for (int i = 0; rc == EXIT_OK && i < range->n; i++) {
        double si = 0.0, value = ft_sweep_value(range, i);
        const ft_sweep_point *prev = i > 0 && pts[i - 1].converged ? &pts[i - 1] : NULL;
        char pdir[FT_PATH_MAX], name[32];
        snprintf(name, sizeof name, "point_%d", i);
        if (ft_sweep_case_at(c, range, i, prev, ci, &si, &err) != FT_OK ||
            ft_vehicle_init(&ci->vehicle, &v, &err) != FT_OK) {
            rc = cli_fail(&err);
            break;
        }
        if (cli_path(pdir, dir, name) || ft_mkdir_p(pdir, &err) != FT_OK) {
            fprintf(stderr, "flaptrim: error: cannot create %s/%s\n", dir, name);
            rc = EXIT_FAILURE_OTHER;
            break;
        }
        if (!a->quiet)
            fprintf(stderr, "sweep: %d/%d %s = %g %s: coupled trim in %s%s\n", i + 1, range->n,
                    range->key, value, range->unit, pdir,
                    have_carry ? " (delta and flow of the previous point)" : "");
        int prc = cli_couple_point(a, ci, &v, pdir, qs, hf, resume, have_carry ? carry : NULL,
                                   next, out);
        if (prc != EXIT_OK && prc != EXIT_NO_CONVERGENCE) {
            rc = prc; /* could not run, or interrupted: stop here */
            break;
        }
        coupled_point(out, value, si, &pts[i]);
        failed += !pts[i].converged;
        if (pts[i].converged) {
            ft_delta *t = carry;
            carry = next;
            next = t;
            have_carry = 1;
        }
        if (!a->quiet)
            fprintf(stderr, "sweep: %d/%d %s = %g %s: %s after %d iterations (%d CFD cycles)\n",
                    i + 1, range->n, range->key, value, range->unit,
                    pts[i].converged ? "coupled trim" : "no coupled trim", pts[i].iterations,
                    out->hf_cycles);
    }
    cli_release_stop_signals(&sg);
    if (rc == EXIT_INTERRUPTED)
        fprintf(stderr, "flaptrim: sweep stopped; run it again with --resume to continue\n");
    if (rc == EXIT_OK) {
        cli_args qa = *a;
        qa.out_dir = dir;
        rc = cli_mpi_rank() == 0 ? sweep_write(&qa, c, range, pts, "sweep") : EXIT_OK;
    }
    if (rc == EXIT_OK) {
        /* the QS-only sweep beside it, for comparison */
        ft_trim_result *scratch = malloc(sizeof *scratch);
        ft_sweep_point *qpts = calloc((size_t)range->n, sizeof *qpts);
        cli_args qa = *a;
        qa.out_dir = dir;
        qa.json = 0;
        if (!scratch || !qpts || ft_sweep_run(c, qs, range, qpts, scratch, NULL, NULL, &err) != FT_OK)
            rc = scratch && qpts ? cli_fail(&err) : EXIT_FAILURE_OTHER;
        else
            rc = cli_mpi_rank() == 0 ? sweep_write(&qa, c, range, qpts, "sweep_qs") : EXIT_OK;
        free(scratch);
        free(qpts);
    }
    if (rc == EXIT_OK) {
        if (!a->json)
            sweep_print(c, range, pts);
        if (failed) {
            fprintf(stderr, "flaptrim: %d of %d coupled sweep points did not trim (see "
                            "sweep.csv and point_I/)\n",
                    failed, range->n);
            rc = EXIT_NO_CONVERGENCE;
        }
    }
    ft_aero_destroy(&qs);
    ft_aero_destroy(&hf);
    ft_delta_destroy(&carry);
    ft_delta_destroy(&next);
    free(ci);
    free(out);
    return rc;
}

int cmd_sweep(int argc, char **argv)
{
    static const char *vary = NULL;
    static int coupled, resume, stability;
    static const cli_command cmd = {
        "sweep", "Trim at every value of one numeric case-file key, each point starting from\n"
                 "the previous solution (continuation). Writes DIR/sweep.csv, DIR/sweep.json\n"
                 "and DIR/sweep.png (trim variables, power and L/P against the swept value).\n"
                 "--coupled: a coupled trim ([coupling]) at every value, carrying each point's\n"
                 "delta and flow field into the next; DIR/point_I/ per point, DIR/sweep_qs.* the\n"
                 "QS-only sweep beside it. --stability: the stability analysis at every\n"
                 "trimmed point, DIR/stability_sweep.csv and the root locus DIR/root_locus.png.",
        "flaptrim sweep CASE --vary SECTION.KEY=START:STEP:STOP[ UNIT] [--coupled [--resume]] "
        "[--stability] [-o DIR] [--set S.K=V]...",
        {{"vary", &vary, NULL, "SECTION.KEY=START:STEP:STOP[ UNIT], e.g. 'flight.speed=0:0.1:1.8 m/s'"},
         {"coupled", NULL, &coupled, "coupled (QS + high-fidelity delta) trim at every point"},
         {"resume", NULL, &resume, "with --coupled: reuse the finished iterations in DIR/point_I/"},
         {"stability", NULL, &stability, "flaptrim stability at every trimmed point, root locus"}},
        1};
    cli_args a;
    vary = NULL;
    coupled = resume = stability = 0;
    int rc = cli_parse(&cmd, argc, argv, &a);
    if (rc >= 0)
        return rc;
    ft_error err;
    ft_sweep_range range;
    if (!vary) {
        fprintf(stderr, "flaptrim sweep: --vary SECTION.KEY=START:STEP:STOP is required\n");
        return EXIT_BAD_INPUT;
    }
    if (ft_sweep_range_parse(vary, &range, &err) != FT_OK)
        return cli_fail(&err);
    if (resume && !coupled) {
        fprintf(stderr, "flaptrim sweep: --resume needs --coupled (a QS sweep takes milliseconds)\n");
        return EXIT_BAD_INPUT;
    }
    if (stability && coupled) {
        fprintf(stderr, "flaptrim sweep: --stability is for QS sweeps; for a coupled point run "
                        "flaptrim stability --from-couple DIR/point_I\n");
        return EXIT_BAD_INPUT;
    }
    ft_case c;
    if ((rc = cli_load_case(&a, &c)) != EXIT_OK)
        return rc;
    if (coupled) {
        ft_sweep_point *cp = calloc((size_t)range.n, sizeof *cp);
        if (!cp) {
            fprintf(stderr, "flaptrim: error: out of memory\n");
            return EXIT_FAILURE_OTHER;
        }
        rc = coupled_sweep(&a, &c, &range, resume, cp);
        free(cp);
        return rc;
    }
    ft_aero_model *m = NULL;
    ft_sweep_point *pts = calloc((size_t)range.n, sizeof *pts);
    ft_trim_result *scratch = malloc(sizeof *scratch);
    ft_status st = (pts && scratch) ? ft_qs_create(&c.qs, &m, &err)
                                    : ft_error_set(&err, FT_ENOMEM, "out of memory");
    progress_ctx pc = {&range, a.quiet};
    if (st == FT_OK)
        st = ft_sweep_run(&c, m, &range, pts, scratch, progress, &pc, &err);
    if (st != FT_OK) {
        rc = cli_fail(&err);
        goto cleanup;
    }
    /* under mpiexec (a coupled sweep's ranks, or a QS one) rank 0 writes */
    rc = cli_mpi_rank() == 0 ? sweep_write(&a, &c, &range, pts, "sweep") : EXIT_OK;
    if (rc == EXIT_OK && stability)
        rc = sweep_stability(&a, &c, &range, pts, m);
    if (rc == EXIT_OK) {
        int failed = 0;
        for (int i = 0; i < range.n; i++)
            failed += !pts[i].converged;
        if (!a.json)
            sweep_print(&c, &range, pts);
        if (failed) {
            fprintf(stderr, "flaptrim: %d of %d sweep points did not trim (see sweep.csv)\n",
                    failed, range.n);
            rc = EXIT_NO_CONVERGENCE;
        }
    }
cleanup:
    ft_aero_destroy(&m);
    free(pts);
    free(scratch);
    return rc;
}
