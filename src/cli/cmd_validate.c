/* flaptrim validate: the validation cases of flaptrim/validate.h, judged
 * against their references and written up by the library
 * (flaptrim/validate_report.h) as DIR/report.md with PNG plots and
 * DIR/results.json, all through one output set (a run that fails midway
 * leaves nothing); this parses the options and reports progress. Exit 0
 * when every check passes, 3 when one fails. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cfd_run.h"
#include "commands.h"
#include "common.h"
#include "flaptrim/output.h"
#include "flaptrim/validate.h"
#include "flaptrim/validate_report.h"

typedef struct {
    int quiet;
    double last;
} progress_ctx;

/* A line every 5 s of wall time, and at the start of every run. */
static void progress(void *vctx, const ft_validate_progress *p)
{
    progress_ctx *c = vctx;
    if (c->quiet)
        return;
    if (p->steps > 0 && p->elapsed_s - c->last < 5.0)
        return;
    c->last = p->elapsed_s;
    char eta[32] = "?";
    if (isfinite(p->eta_s))
        snprintf(eta, sizeof eta, "%.0f s", p->eta_s);
    if (p->notice) {
        fprintf(stderr, "validate: %s [%s] run %d/%d %s\n", p->case_name, p->run_label,
                p->run + 1, p->runs, p->notice);
        return;
    }
    if (p->steps == 0) {
        fprintf(stderr, "validate: %s [%s] run %d/%d starts  elapsed %.0f s  ETA %s\n",
                p->case_name, p->run_label, p->run + 1, p->runs, p->elapsed_s, eta);
        return;
    }
    fprintf(stderr, "validate: %s [%s] run %d/%d  t %.3g/%.3g  step %ld  elapsed %.0f s  ETA %s\n",
            p->case_name, p->run_label, p->run + 1, p->runs, p->t, p->t_end, p->steps, p->elapsed_s,
            eta);
}

static int parse_only(const char *list, int run[FT_VALIDATE_NCASES])
{
    char buf[256];
    if (snprintf(buf, sizeof buf, "%s", list) >= (int)sizeof buf)
        return -1;
    for (int k = 0; k < FT_VALIDATE_NCASES; k++)
        run[k] = 0;
    int n = 0;
    for (char *save = NULL, *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
        int k = ft_validate_case_find(t);
        if (k < 0) {
            fprintf(stderr,
                    "flaptrim validate: unknown case '%s' (cases: sphere, wing, hover, "
                    "convergence, insect)\n",
                    t);
            return -1;
        }
        run[k] = 1;
        n++;
    }
    return n > 0 ? 0 : -1;
}

static int parse_count(const char *s, long *out)
{
    char *end;
    long v = strtol(s, &end, 10);
    if (*end || end == s || v < 1 || v > 1000000000L)
        return -1;
    *out = v;
    return 0;
}

int cmd_validate(int argc, char **argv)
{
    static const char *only, *threads_s, *insect, *every_s, *stop_s, *ceta_s;
    static int quick, full, smoke, resume;
    static const cli_command cmd = {
        "validate",
        "Run the validation cases of docs/validation.md (sphere, wing, hover, convergence,\n"
        "insect), compare each with its reference and tolerance, and write DIR/report.md,\n"
        "DIR/results.json and PNG plots. Exit status 0 when every check passes, 3 when one\n"
        "fails, 2 for bad usage. --quick (default) takes a few minutes on two cores,\n"
        "--full is publication resolution (hours), --smoke seconds (sanitizer builds).\n"
        "At --full (or with --checkpoint-every or --resume) every CFD run keeps\n"
        "DIR/runs/NAME/checkpoint.h5 and history.csv as it goes; Ctrl-C or SIGTERM stops\n"
        "with a checkpoint (exit 4) and --resume continues: finished runs are read\n"
        "back, the one in flight goes on from its checkpoint, the outputs are those of\n"
        "a run never stopped.",
        "flaptrim validate [--smoke|--quick|--full] [-o DIR] [--only CASE[,CASE]...] "
        "[--threads N] [--insect CASE.ini] [--c-eta-scale F] [--resume] [--checkpoint-every N] "
        "[-q] [--json]",
        {{"quick", NULL, &quick, "quick level (default): coarse grids, minutes"},
         {"full", NULL, &full, "publication level: fine grids, hours"},
         {"smoke", NULL, &smoke, "smoke level: seconds, loose tolerances (sanitizer builds)"},
         {"only", &only, NULL, "comma-separated cases: sphere,wing,hover,convergence,insect"},
         {"threads", &threads_s, NULL, "solver threads (default 1)"},
         {"insect", &insect, NULL,
          "case file of the insect of case 5 (default: the built-in "
          "baseline of examples/drosophila.ini)"},
         {"c-eta-scale", &ceta_s, NULL,
          "multiply every case's penalization constant C_eta by F > 0 (default 1): the "
          "penalization sensitivity of the checks (docs/validation.md)"},
         {"resume", NULL, &resume, "continue the runs of DIR/runs (same level, same outputs)"},
         {"checkpoint-every", &every_s, NULL,
          "steps between checkpoints (default 200); keeps DIR/runs at any level"},
         {"stop-after-steps", &stop_s, NULL,
          "testing: stop as if interrupted once a case has taken N solver steps (exit 4)"}},
        0};
    only = threads_s = insect = every_s = stop_s = ceta_s = NULL;
    quick = full = smoke = resume = 0;
    cli_args a;
    int rc = cli_parse(&cmd, argc, argv, &a);
    if (rc >= 0)
        return rc;
    if (a.case_path || a.n_sets > 0) {
        fprintf(stderr, "flaptrim validate: takes no CASE file or --set (use --insect FILE)\n");
        return EXIT_BAD_INPUT;
    }
    if (quick + full + smoke > 1) {
        fprintf(stderr, "flaptrim validate: choose one of --smoke, --quick, --full\n");
        return EXIT_BAD_INPUT;
    }
    int run[FT_VALIDATE_NCASES];
    for (int k = 0; k < FT_VALIDATE_NCASES; k++)
        run[k] = 1;
    if (only && parse_only(only, run) != 0) {
        fprintf(stderr, "flaptrim validate: bad --only list '%s'\n", only);
        return EXIT_BAD_INPUT;
    }
    ft_validate_options o;
    ft_validate_options_default(&o);
    o.level = full ? FT_VALIDATE_FULL : smoke ? FT_VALIDATE_SMOKE : FT_VALIDATE_QUICK;
    if (threads_s) {
        char *end;
        long t = strtol(threads_s, &end, 10);
        if (*end || t < 1 || t > 1024) {
            fprintf(stderr, "flaptrim validate: --threads needs a whole number >= 1\n");
            return EXIT_BAD_INPUT;
        }
        o.threads = (int)t;
    }
    if (ceta_s) {
        char *end;
        double f = strtod(ceta_s, &end);
        if (end == ceta_s || *end || !(f > 0.0 && f <= 1e3)) {
            fprintf(stderr, "flaptrim validate: --c-eta-scale needs a number in (0, 1000], not '%s'\n",
                    ceta_s);
            return EXIT_BAD_INPUT;
        }
        o.c_eta_scale = f;
    }
    long every = 0, stop_after = 0;
    if ((every_s && parse_count(every_s, &every) != 0) ||
        (stop_s && parse_count(stop_s, &stop_after) != 0)) {
        fprintf(stderr, "flaptrim validate: --%s needs a whole number >= 1\n",
                every_s && parse_count(every_s, &every) != 0 ? "checkpoint-every"
                                                              : "stop-after-steps");
        return EXIT_BAD_INPUT;
    }
    if (insect && !ft_file_exists(insect)) {
        fprintf(stderr, "flaptrim validate: --insect: no such file '%s'\n", insect);
        return EXIT_BAD_INPUT;
    }
    o.insect_case = insect;
    /* the command line, for the report */
    char cmdline[512] = "flaptrim";
    for (int i = 0; i < argc; i++) {
        size_t len = strlen(cmdline);
        snprintf(cmdline + len, sizeof cmdline - len, " %s", argv[i]);
    }
    progress_ctx pc = {a.quiet, -1e30};
    o.progress = progress;
    o.progress_ctx = &pc;
    const char *dir = a.out_dir ? a.out_dir : "validation";
    ft_error err;
    ft_error_clear(&err);
    if (ft_mkdir_p(dir, &err) != FT_OK)
        return cli_fail(&err);
    /* the runs' checkpoints and histories: by default where runs are long */
    char run_dir[1024];
    if (snprintf(run_dir, sizeof run_dir, "%s/runs", dir) >= (int)sizeof run_dir) {
        fprintf(stderr, "flaptrim validate: -o path too long\n");
        return EXIT_BAD_INPUT;
    }
    if (full || resume || every > 0)
        o.run_dir = run_dir;
    o.resume = resume;
    o.checkpoint_every = (int)every;
    o.stop_after_steps = stop_after;
    o.stop_requested = cli_stop_requested;
    cli_signal_guard *sg = cli_catch_stop_signals();

    ft_validate_report *rep = NULL;
    ft_output_set *set = NULL;
    char *js = NULL;
    ft_status st = ft_validate_report_create(&o, &rep, &err);
    for (int k = 0; st == FT_OK && k < FT_VALIDATE_NCASES; k++) {
        if (!run[k])
            continue;
        if (!a.quiet)
            fprintf(stderr, "validate: case %s (%s level)\n", ft_validate_case_name(k),
                    ft_validate_level_name(o.level));
        pc.last = -1e30;
        st = ft_validate_report_run(rep, k, &err);
        if (st == FT_OK && !a.quiet) {
            const ft_validate_checks *c = ft_validate_report_checks(rep, k);
            int p = 0;
            for (int i = 0; i < c->n; i++)
                p += c->c[i].pass;
            fprintf(stderr, "validate: %s: %d of %d checks passed (%.1f s)\n",
                    ft_validate_case_name(k), p, c->n, ft_validate_report_seconds(rep, k));
        }
    }
    int all_pass = 0;
    if (st == FT_OK)
        st = ft_output_set_create(&set, &err);
    if (st == FT_OK)
        st = ft_validate_report_write(rep, set, dir, cmdline, FLAPTRIM_VERSION, &all_pass,
                                      a.json ? &js : NULL, &err);
    if (st == FT_OK)
        st = ft_output_set_commit(&set, &err);
    if (st != FT_OK) {
        rc = cli_fail(&err);
        goto cleanup;
    }
    if (a.json) {
        printf("%s\n", js);
    } else {
        for (int k = 0; k < FT_VALIDATE_NCASES; k++) {
            const ft_validate_checks *c = ft_validate_report_checks(rep, k);
            if (!c)
                continue;
            for (int i = 0; i < c->n; i++)
                if (!c->c[i].pass)
                    printf("FAIL  %-12s %s: computed %.4g, reference %.4g\n",
                           ft_validate_case_name(k), c->c[i].quantity, c->c[i].computed,
                           c->c[i].reference);
            printf("%-12s %s\n", ft_validate_case_name(k),
                   ft_validate_all_pass(c) ? "pass" : "FAIL");
        }
        printf("report: %s/report.md\n", dir);
    }
    rc = all_pass ? EXIT_OK : EXIT_NO_CONVERGENCE;
cleanup:
    cli_release_stop_signals(&sg);
    ft_output_set_abort(&set);
    free(js);
    ft_validate_report_destroy(&rep);
    return rc;
}
