/* flaptrim optimize: the trimmed kinematics of least power (or greatest
 * L/P) over free case keys (flaptrim/optimize.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cJSON.h>

#include "commands.h"
#include "common.h"
#include "couple_input.h"
#include "report.h"
#include "flaptrim/couple.h"
#include "flaptrim/optimize.h"
#include "flaptrim/qs.h"
#include "flaptrim/csv.h"
#include "flaptrim/output.h"
#include "flaptrim/json_file.h"
#include "flaptrim/results_json.h"
#include "flaptrim/plot.h"

#define DEG (180.0 / M_PI)
enum { MAX_BOUNDS = 32 };

typedef struct {
    const ft_opt_options *o;
    const ft_case *c;
    const ft_opt_result *r;
    cJSON *summary;           /* optimize.json (owned by the caller) */
    int plots;
} outputs_ctx;

static void progress(void *ctx, const ft_opt_point *p)
{
    const ft_opt_options *o = ctx;
    fprintf(stderr, "optimize: evaluation %d: P %.6g uW, L/P %.5g N/W, %s", p->evaluation,
            p->power * 1e6, p->lift_to_power, p->violation > 1e-9 ? "beyond a limit, " : "");
    for (int i = 0; i < o->n_free; i++) {
        int angle = strcmp(o->free[i].unit, "rad") == 0;
        fprintf(stderr, "%s%s %.6g%s", i ? ", " : "", o->free[i].key,
                p->value[i] * (angle ? DEG : 1.0), angle ? " deg" : "");
    }
    fputc('\n', stderr);
}

/* optimize_history.csv: one row per evaluation of the objective (the
 * library's columns and rows, flaptrim/results_json.h). */
static ft_status write_history(const ft_opt_options *o, const ft_opt_result *r, ft_output_set *set,
                               const char *path, ft_error *err)
{
    char names[FT_OPT_HISTORY_COLUMNS][FT_OPT_HISTORY_NAME];
    const char *np[FT_OPT_HISTORY_COLUMNS];
    int ncol = ft_optimize_history_columns(o, r, names);
    for (int i = 0; i < ncol; i++)
        np[i] = names[i];
    ft_csv_writer *w = NULL;
    ft_status st = ft_csv_writer_open(path, (size_t)ncol, np, 0, &w, err);
    for (int e = 0; st == FT_OK && e < r->n_history; e++) {
        double row[FT_OPT_HISTORY_COLUMNS];
        ft_optimize_history_row(o, r, e, row);
        st = ft_csv_writer_row(w, row, err);
    }
    return ft_csv_writer_end_into(&w, set, st, err);
}

/* optimize_history.png: power and the free keys (as fractions of their
 * ranges) against the evaluation. */
static ft_status plot_history(const ft_opt_options *o, const ft_opt_result *r, ft_output_set *set,
                              const char *path, ft_error *err)
{
    int n = r->n_history, nf = o->n_free;
    if (n < 1)
        return FT_OK;
    double *buf = calloc((size_t)(2 + nf) * n, sizeof *buf);
    if (!buf)
        return ft_error_set(err, FT_ENOMEM, "out of memory plotting");
    double *x = buf, *pw = buf + n;
    ft_plot_series ps[1], fs[FT_OPT_MAX_FREE];
    for (int e = 0; e < n; e++) {
        x[e] = r->history[e].evaluation;
        pw[e] = r->history[e].power * 1e6;
    }
    for (int i = 0; i < nf; i++) {
        double *y = buf + (size_t)(2 + i) * n;
        for (int e = 0; e < n; e++)
            y[e] = (r->history[e].value[i] - o->free[i].lo) / (o->free[i].hi - o->free[i].lo);
        fs[i] = (ft_plot_series){x, y, (size_t)n, o->free[i].key, FT_MARKER_CIRCLE, FT_LINE_SOLID};
    }
    ps[0] = (ft_plot_series){x, pw, (size_t)n, "P", FT_MARKER_CIRCLE, FT_LINE_SOLID};
    ft_plot_panel panels[2] = {
        {"P [uW]", ps, 1, false, r->plain_converged, r->plain_power * 1e6},
        {"(value - lo) / (hi - lo)", fs, (size_t)nf, true, false, 0.0}};
    ft_plot_panels_spec spec = {path, "optimize: power and free keys per evaluation (dashed: plain trim)",
                                "evaluation", panels, 2, 0, 0, set};
    ft_status st = ft_plot_panels(&spec, err);
    free(buf);
    return st;
}

static ft_status more_outputs(void *vctx, ft_output_set *set, const char *dir, ft_error *err)
{
    outputs_ctx *c = vctx;
    char path[FT_PATH_MAX];
    ft_status st = cli_path(path, dir, "optimize_history.csv")
                       ? ft_error_set(err, FT_EINVAL, "output path too long")
                       : write_history(c->o, c->r, set, path, err);
    if (st == FT_OK && !cli_path(path, dir, "optimize.json"))
        st = ft_json_write_into(set, path, c->summary, err);
    if (st == FT_OK && c->plots && !cli_path(path, dir, "optimize_history.png"))
        st = plot_history(c->o, c->r, set, path, err);
    if (st == FT_OK && c->r->status == FT_OK && !cli_path(path, dir, "optimum.set")) {
        /* the free values as --set options, one per line */
        ft_atomic_file *f = NULL;
        char lines[FT_OPT_MAX_FREE][FT_OPT_ASSIGN_LEN + 8];
        int n = ft_optimize_set_options(c->o, c->c, c->r, lines);
        st = ft_output_set_open(set, path, &f, err);
        for (int i = 0; st == FT_OK && i < n; i++)
            st = ft_atomic_printf(f, err, "%s\n", lines[i]);
    }
    return st;
}

static int take_bounds(int argc, char **argv, char **rest, const char **bounds, int *nb)
{
    int n = 0;
    *nb = 0;
    for (int i = 0; i < argc; i++) {
        const char *v = NULL;
        if (!strcmp(argv[i], "--bound"))
            v = i + 1 < argc ? argv[++i] : "";
        else if (!strncmp(argv[i], "--bound=", 8))
            v = argv[i] + 8;
        if (!v) {
            rest[n++] = argv[i];
            continue;
        }
        if (!v[0] || *nb >= MAX_BOUNDS) {
            fprintf(stderr, "flaptrim optimize: %s\n(see 'flaptrim optimize --help')\n",
                    v[0] ? "too many --bound options" : "missing KEY=LO:HI after --bound");
            return -1;
        }
        bounds[(*nb)++] = v;
    }
    return n;
}

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

int cmd_optimize(int argc, char **argv)
{
    const char *free_list = NULL, *objective = NULL, *method = NULL, *from_couple = NULL,
               *bound_help = NULL;
    const cli_command cmd = {
        "optimize",
        "The trimmed kinematics of least aerodynamic power (or greatest L/P) over\n"
        "free case keys, each within bounds: an SQP over the free keys with the\n"
        "Newton trim inside. Writes DIR/trim.json (as trim does, usable by\n"
        "--kinematics), DIR/optimize.json (saving against the plain trim, active\n"
        "bounds), DIR/optimize_history.csv and its plot, DIR/optimum.set (the free\n"
        "values as --set options). Exit 3 when nothing trims within the limits.",
        "flaptrim optimize CASE --free KEY[,KEY...] [--bound KEY=LO:HI[ UNIT]]...\n"
        "       [--objective power|lift_to_power] [--from-couple DIR] [-o DIR] [--set S.K=V]...",
        {{"free", &free_list, NULL, "KEY[,KEY...] case keys to optimise over (section.key)"},
         {"bound", &bound_help, NULL, "KEY=LO:HI[ UNIT] bounds of a free key (repeatable;\n"
                                      "                       default: the key's range)"},
         {"objective", &objective, NULL, "power (default) or lift_to_power"},
         {"method", &method, NULL, "nested (default) or simultaneous"},
         {"from-couple", &from_couple, NULL,
          "DIR a converged coupled trim: optimise QS + its delta (frozen)"}},
        1};
    char **rest = malloc((size_t)(argc + 1) * sizeof *rest);
    const char *bounds[MAX_BOUNDS];
    int nb = 0, nrest = rest ? take_bounds(argc, argv, rest, bounds, &nb) : -1;
    if (nrest < 0) {
        free(rest);
        return rest ? EXIT_BAD_INPUT : EXIT_FAILURE_OTHER;
    }
    cli_args a;
    ft_case c;
    int rc = cli_begin(&cmd, nrest, rest, &a, &c);
    free(rest);
    if (rc >= 0)
        return rc;
    ft_error err;
    ft_error_clear(&err);
    ft_opt_options o;
    ft_opt_options_default(&o);
    if (!free_list) {
        fprintf(stderr, "flaptrim optimize: --free KEY[,KEY...] is required\n"
                        "(see 'flaptrim optimize --help')\n");
        return EXIT_BAD_INPUT;
    }
    ft_status st = ft_opt_add_free_list(&o, &c, free_list, &err);
    if (st == FT_OK && objective) {
        int k = 0;
        while (k < FT_OPT_OBJECTIVE_COUNT && strcmp(objective, ft_opt_objective_name(k)))
            k++;
        if (k == FT_OPT_OBJECTIVE_COUNT)
            st = ft_error_set_at(&err, FT_EINVAL, "--objective", 0, objective,
                                 "expected power or lift_to_power");
        o.objective = (ft_opt_objective)k;
    }
    if (st == FT_OK && method) {
        int k = 0;
        while (k < FT_OPT_METHOD_COUNT && strcmp(method, ft_opt_method_name(k)))
            k++;
        if (k == FT_OPT_METHOD_COUNT)
            st = ft_error_set_at(&err, FT_EINVAL, "--method", 0, method,
                                 "expected nested or simultaneous");
        o.method = (ft_opt_method)k;
    }
    for (int i = 0; i < nb && st == FT_OK; i++)
        st = ft_opt_set_bound(&o, &c, bounds[i], &err);
    if (st != FT_OK)
        return cli_fail(&err);

    ft_aero_model *qs = NULL, *qsd = NULL;
    ft_delta *delta = NULL;
    ft_opt_result *r = calloc(1, sizeof *r);
    ft_cycle_loads *L = NULL;
    cJSON *summary = NULL, *extra = NULL;
    int couple_iteration = -1;
    st = r ? ft_qs_create(&c.qs, &qs, &err) : ft_error_set(&err, FT_ENOMEM, "out of memory");
    if (st == FT_OK && from_couple) {
        st = cli_load_couple_delta(from_couple, &c, &delta, &couple_iteration, &err);
        if (st == FT_OK)
            st = ft_qs_delta_create(qs, delta, &qsd, &err);
    }
    if (st != FT_OK) {
        rc = cli_fail(&err);
        goto cleanup;
    }
    ft_aero_model *m = qsd ? qsd : qs;
    double t0 = now();
    st = ft_optimize(&c, m, &o, a.quiet ? NULL : progress, &o, r, &err);
    double wall = now() - t0;
    if (st != FT_OK && st != FT_EBOUND && st != FT_ENOCONV) {
        rc = cli_fail(&err);
        goto cleanup;
    }
    summary = ft_optimize_result_json(&o, &c, r, wall, from_couple, couple_iteration);
    outputs_ctx oc = {&o, &c, r, summary, c.output.plots};
    if (st != FT_OK) {
        /* no optimum: optimize.json and the history say why; no trim.json */
        const char *dir;
        ft_output_set *set = NULL;
        ft_error werr;
        if (cli_output_dir(&a, &c, &dir) == EXIT_OK && ft_output_set_create(&set, &werr) == FT_OK) {
            if (more_outputs(&oc, set, dir, &werr) == FT_OK)
                ft_output_set_commit(&set, &werr);
            else
                ft_output_set_abort(&set);
        }
        rc = cli_fail(&err);
        goto cleanup;
    }
    ft_vehicle v;
    ft_case best = c;
    st = ft_opt_apply(&o, r->value, &best, &err);
    if (st == FT_OK)
        st = ft_vehicle_init(&best.vehicle, &v, &err);
    best.kinematics = r->trim.kinematics;
    best.flight = r->trim.flight;
    if (st == FT_OK)
        st = ft_cycle_loads_create(best.trim.samples, &L, &err);
    if (st == FT_OK)
        st = ft_aero_evaluate(m, &v, &best.flight, &best.kinematics, L, &err);
    if (st != FT_OK) {
        rc = cli_fail(&err);
        goto cleanup;
    }
    extra = ft_trim_result_json(&r->trim);
    ft_optimize_free_variables(&o, r, extra);
    cJSON_AddItemToObject(extra, "optimization", cJSON_Duplicate(summary, 1));
    if (!a.json) {
        printf("optimum (%s, %d evaluations, %d trims, %.3g s): P %.6g uW", ft_opt_method_name(o.method),
               r->evaluations, r->trims, wall, r->power * 1e6);
        if (r->plain_converged)
            printf(", %.4g %% below the plain trim's %.6g uW", 100.0 * r->saving,
                   r->plain_power * 1e6);
        printf("\n");
        for (int i = 0; i < o.n_free; i++) {
            int angle = strcmp(o.free[i].unit, "rad") == 0;
            printf("  %-28s %12.6g %s%s\n", o.free[i].key, r->value[i] * (angle ? DEG : 1.0),
                   angle ? "deg" : o.free[i].unit,
                   r->at_lower[i] ? "  (lower bound)" : r->at_upper[i] ? "  (upper bound)" : "");
        }
        for (int i = 0; i < r->trim.n; i++) {
            char name[64];
            ft_trim_unknown_name(&r->trim, i, name, sizeof name);
            printf("  %-28s %12.6g deg (trimmed)\n", name, r->trim.x[i] * DEG);
        }
        printf("active: %s\n", r->active[0] ? r->active : "none (interior optimum)");
        for (int i = 0; i < o.n_free; i++)
            if (!ft_optimize_carried(o.free[i].key))
                printf("note: %s is not a trim.json variable: give other commands the free "
                       "values with $(cat DIR/optimum.set)\n",
                       o.free[i].key);
    }
    report_cycle rep = {"optimize", &best, &v, L, extra, NULL, more_outputs, &oc};
    rc = report_write_cycle(&a, &rep, "trim_history", "trim.json");

cleanup:
    cJSON_Delete(extra);
    cJSON_Delete(summary);
    ft_cycle_loads_destroy(&L);
    ft_aero_destroy(&qsd);
    ft_aero_destroy(&qs);
    ft_delta_destroy(&delta);
    free(r);
    return rc;
}
