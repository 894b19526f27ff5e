/* One coupled trim written to a directory (cli/couple_run.h). */
#include "couple_run.h"
#include "cfd_run.h"
#include "couple_uncertainty.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cJSON.h>

#include "flaptrim/couple.h"
#include "flaptrim/trim.h"
#include "flaptrim/csv.h"
#include "flaptrim/output.h"
#include "flaptrim/json_file.h"
#include "flaptrim/loads_io.h"
#include "flaptrim/plot.h"
#include "flaptrim/results_json.h"

#define DEG (180.0 / M_PI)
enum { MAX_IT = FT_STUDY_MAX_ITERATIONS };

/* What the CLI keeps for the final plots and tables. */
typedef struct {
    const char *dir;
    const ft_case *c;
    int n;                         /* phases                              */
    double *first_hf, *last_hf, *qs0; /* [4][n]: -Fz, Fx, My, P totals     */
    double *delta_n;               /* [MAX_IT][n]: right-wing normal dC  */
    ft_study_couple_log log;       /* HF cycles and times, as recorded    */
} couple_ctx;

static void totals(const ft_cycle_loads *L, double *out, int n)
{
    for (int i = 0; i < n; i++) {
        double fz = 0, fx = 0, my = 0, p = 0;
        for (int s = 0; s < FT_NWINGS; s++) {
            fz += L->wing[s][i].F_b[2];
            fx += L->wing[s][i].F_b[0];
            my += L->wing[s][i].M_cg[1];
            p += L->wing[s][i].power;
        }
        out[i] = -(fz + L->body[i].F_b[2]);
        out[n + i] = fx + L->body[i].F_b[0];
        out[2 * n + i] = my + L->body[i].M_cg[1];
        out[3 * n + i] = p;
    }
}

/* The totals and the right wing's delta of every iteration, for the
 * plots (reused iterations included). */
static ft_status keep(void *vctx, const ft_couple_iteration *it, const ft_kinematics *kin,
                      const ft_cycle_loads *hf, const ft_cycle_loads *qs, const ft_delta *d,
                      ft_error *err)
{
    couple_ctx *cc = vctx;
    int n = cc->n, k = it->iteration;
    if (k == 0) {
        totals(hf, cc->first_hf, n);
        totals(qs, cc->qs0, n);
    }
    totals(hf, cc->last_hf, n);
    for (int i = 0; i < n && k < MAX_IT; i++)
        cc->delta_n[(size_t)k * n + i] = d->dC[0][6 * i + 2];
    return FT_OK;
}

/* couple.csv: per iteration every trim variable (three, or six in a turn:
 * right.phi_max_deg ...), then the residuals, HF means and costs. */
static ft_status write_table(const ft_couple_result *r, const couple_ctx *cc,
                             ft_output_set *set, const char *dir, ft_error *err)
{
    enum { REST = 11 };
    static const char *const rest[REST] = {"qs_trim_residual", "hf_Fx_N", "hf_Fz_N", "hf_My_Nm",
                                           "hf_P_W", "hf_trim_residual", "delta_rms",
                                           "delta_change", "variable_change_deg", "hf_wall_s",
                                           "hf_cycles"};
    int nv = r->iterations ? r->history[0].n : r->trim.n;
    if (nv < 1 || nv > FT_TRIM_MAX_UNKNOWNS)
        nv = r->trim.n;
    char vnames[FT_TRIM_MAX_UNKNOWNS][80];
    const char *names[1 + FT_TRIM_MAX_UNKNOWNS + REST];
    int nc = 0;
    names[nc++] = "iteration";
    for (int i = 0; i < nv; i++) {
        char name[64];
        ft_trim_unknown_name(&r->trim, i, name, sizeof name);
        snprintf(vnames[i], sizeof vnames[i], "%s_deg", name);
        names[nc++] = vnames[i];
    }
    for (int j = 0; j < REST; j++)
        names[nc++] = rest[j];
    char path[FT_PATH_MAX];
    cli_path(path, dir, "couple.csv");
    ft_csv_writer *w = NULL;
    ft_status st = ft_csv_writer_open(path, nc, names, FT_CSV_ALLOW_NONFINITE, &w, err);
    for (int k = 0; st == FT_OK && k < r->iterations; k++) {
        const ft_couple_iteration *it = &r->history[k];
        double row[1 + FT_TRIM_MAX_UNKNOWNS + REST];
        int c = 0;
        row[c++] = k;
        for (int i = 0; i < nv; i++)
            row[c++] = it->x[i] * DEG;
        const double more[REST] = {it->qs_trim_residual, it->hf_mean.F[0], it->hf_mean.F[2],
                                   it->hf_mean.M[1], it->hf_mean.power, it->hf_residual_norm,
                                   it->delta_norm, it->delta_change, it->variable_change * DEG,
                                   k < MAX_IT ? cc->log.seconds[k] : 0.0,
                                   k < MAX_IT ? cc->log.cycles[k] : 0};
        for (int j = 0; j < REST; j++)
            row[c++] = more[j];
        st = ft_csv_writer_row(w, row, err);
    }
    return ft_csv_writer_end_into(&w, set, st, err);
}

static ft_status write_plots(const couple_ctx *cc, const ft_couple_result *r, ft_output_set *set,
                             ft_error *err)
{
    char path[FT_PATH_MAX];
    int K = r->iterations, n = cc->n;
    double *buf = calloc((size_t)(4 * K + n + 1), sizeof *buf);
    if (!buf)
        return ft_error_set(err, FT_ENOMEM, "out of memory plotting");
    double *it = buf, *v[3] = {buf + K, buf + 2 * K, buf + 3 * K}, *ph = buf + 4 * K;
    for (int k = 0; k < K; k++) {
        it[k] = k;
        for (int q = 0; q < 3; q++)
            v[q][k] = r->history[k].x[q] * DEG;
    }
    for (int i = 0; i < n; i++)
        ph[i] = (double)i / n;
    static const char *const vn[3] = {"phi_max", "phi_off", "beta"};
    ft_plot_series sv[3];
    for (int q = 0; q < 3; q++)
        sv[q] = (ft_plot_series){it, v[q], (size_t)K, vn[q], FT_MARKER_CIRCLE, FT_LINE_SOLID};
    cli_path(path, cc->dir, "couple_convergence.png");
    ft_plot_spec conv = {path, "coupled trim: trim variables per iteration", "coupling iteration",
                         "[deg]", sv, 3, true, false, 0.0, 0, 0, set};
    ft_status st = ft_plot_lines(&conv, err);
    /* histories: QS trim, first and final high-fidelity cycle */
    static const char *const yl[4] = {"-Fz [uN]", "Fx [uN]", "My [nN m]", "P [uW]"};
    static const double scale[4] = {1e6, 1e6, 1e9, 1e6};
    double *hist = calloc((size_t)12 * n, sizeof *hist);
    ft_plot_series hs[4][3];
    ft_plot_panel panels[4];
    if (!hist)
        st = ft_error_set(err, FT_ENOMEM, "out of memory plotting");
    for (int q = 0; st == FT_OK && q < 4; q++) {
        const double *src[3] = {cc->qs0 + (size_t)q * n, cc->first_hf + (size_t)q * n,
                                cc->last_hf + (size_t)q * n};
        static const char *const lab[3] = {"QS trim", "first high-fidelity", "final high-fidelity"};
        for (int m = 0; m < 3; m++) {
            double *y = hist + (size_t)(3 * q + m) * n;
            for (int i = 0; i < n; i++)
                y[i] = src[m][i] * scale[q];
            hs[q][m] = (ft_plot_series){ph, y, (size_t)n, lab[m], FT_MARKER_NONE,
                                        m == 1 ? FT_LINE_DASHED : FT_LINE_SOLID};
        }
        panels[q] = (ft_plot_panel){yl[q], hs[q], 3, q == 0, true, 0.0};
    }
    if (st == FT_OK) {
        cli_path(path, cc->dir, "couple_histories.png");
        ft_plot_panels_spec ps = {path, "QS trim vs high-fidelity loads", "phase t/T", panels, 4,
                                  1000, 1100, set};
        st = ft_plot_panels(&ps, err);
    }
    /* delta of the right wing's normal coefficient per iteration */
    ft_plot_series ds[MAX_IT];
    char labels[MAX_IT][24];
    int nd = K < 12 ? K : 12;
    for (int k = 0; k < nd; k++) {
        snprintf(labels[k], sizeof labels[k], "iteration %d", k);
        ds[k] = (ft_plot_series){ph, cc->delta_n + (size_t)k * n, (size_t)n, labels[k],
                                 FT_MARKER_NONE, FT_LINE_SOLID};
    }
    if (st == FT_OK) {
        cli_path(path, cc->dir, "couple_delta.png");
        ft_plot_spec dp = {path, "delta of the normal force coefficient (right wing)", "phase t/T",
                           "dC_z", ds, (size_t)nd, true, true, 0.0, 0, 0, set};
        st = ft_plot_lines(&dp, err);
    }
    free(hist);
    free(buf);
    return st;
}

static cJSON *summary_json(const ft_couple_result *r, const ft_vehicle *v, const couple_ctx *cc,
                           int hf_cycles, cJSON *jacobians)
{
    cJSON *o = ft_summary_json(&r->hf_mean, v->weight, r->iterations
                                   ? r->history[r->iterations - 1].hf_residual : NULL);
    cJSON_AddStringToObject(o, "command", "couple");
    cJSON_AddStringToObject(o, "case", cc->c->source);
    cJSON_AddBoolToObject(o, "converged", r->converged);
    cJSON_AddStringToObject(o, "status", ft_status_name(r->status));
    cJSON_AddNumberToObject(o, "iterations", r->iterations);
    cJSON *vars = cJSON_AddObjectToObject(o, "variables");
    const ft_couple_iteration *last = &r->history[r->iterations ? r->iterations - 1 : 0];
    for (int i = 0; i < last->n; i++) { /* six in a turn: right.phi_max_deg ... */
        char name[64], key[80];
        ft_trim_unknown_name(&r->trim, i, name, sizeof name);
        snprintf(key, sizeof key, "%s_deg", name);
        cJSON_AddNumberToObject(vars, key, last->x[i] * DEG);
    }
    double seconds = 0.0;
    for (int k = 0; k < r->iterations && k < MAX_IT; k++)
        seconds += cc->log.seconds[k];
    cJSON_AddNumberToObject(o, "hf_wall_time_s", seconds);
    cJSON_AddNumberToObject(o, "hf_cycles", hf_cycles);
    if (jacobians)
        cJSON_AddItemToObject(o, "jacobians", jacobians);
    cJSON_AddStringToObject(o, "high_fidelity", ft_hf_solver_name(cc->c->coupling.solver));
    if (r->why[0])
        cJSON_AddStringToObject(o, "why", r->why);
    return o;
}


/* The trim Jacobians of QS and of QS + delta at the final kinematics
 * (the dissertation's appendix A), and with [coupling] hf_jacobian the HF
 * model's own (n perturbed HF runs; a CFD one starts warm each time);
 * NULL when the QS one fails, a failed HF one is reported in "hf_error". */
static cJSON *jacobians_json(ft_aero_model *qs, ft_aero_model *hf, const ft_delta *delta,
                             const ft_vehicle *v, const ft_case *c, const ft_couple_result *r)
{
    ft_trim_result *J = malloc(sizeof *J);
    ft_aero_model *qsd = NULL;
    ft_error err;
    cJSON *o = NULL;
    if (J && ft_trim_jacobian(qs, v, &r->flight, &r->kinematics, &c->trim, J, &err) == FT_OK) {
        o = cJSON_CreateObject();
        cJSON_AddItemToObject(o, "qs", ft_trim_jacobian_json(J));
        if (ft_qs_delta_create(qs, delta, &qsd, &err) == FT_OK &&
            ft_trim_jacobian(qsd, v, &r->flight, &r->kinematics, &c->trim, J, &err) == FT_OK)
            cJSON_AddItemToObject(o, "qs_delta", ft_trim_jacobian_json(J));
        if (c->coupling.hf_jacobian) {
            ft_trim_options to = c->trim;
            to.fd_step = c->coupling.hf_jacobian_step;
            if (ft_trim_jacobian(hf, v, &r->flight, &r->kinematics, &to, J, &err) == FT_OK)
                cJSON_AddItemToObject(o, "hf", ft_trim_jacobian_json(J));
            else
                cJSON_AddStringToObject(o, "hf_error", err.message);
        }
    }
    ft_aero_destroy(&qsd);
    free(J);
    return o;
}

int cli_couple_point(const cli_args *a, const ft_case *c, const ft_vehicle *v, const char *dir,
                     ft_aero_model *qs, ft_aero_model *hf, int resume, const ft_delta *delta0,
                     ft_delta *delta_out, cli_couple_outcome *out)
{
    memset(out, 0, sizeof *out);
    int n = c->trim.samples, rc = EXIT_OK;
    couple_ctx *cc = calloc(1, sizeof *cc);
    double *mem = calloc((size_t)(12 + MAX_IT) * n, sizeof *mem);
    ft_delta *last = NULL;
    ft_error err;
    ft_status st = (cc && mem) ? ft_delta_create(n, &last, &err)
                               : ft_error_set(&err, FT_ENOMEM, "out of memory");
    if (st != FT_OK) {
        rc = cli_fail(&err);
        goto cleanup;
    }
    for (int i = 0; i < n; i++)
        last->phase[i] = (double)i / n;
    *cc = (couple_ctx){.dir = dir, .c = c, .n = n, .first_hf = mem, .last_hf = mem + 4 * n,
                       .qs0 = mem + 8 * n, .delta_n = mem + 12 * n};
    ft_couple_result *r = &out->result;
    cli_cfd_progress pc = {a->quiet, -1e30};
    ft_study_hooks h;
    cli_study_hooks(&pc, &h);
    st = ft_study_couple(c, v, dir, qs, hf, resume, delta0, last, &h, keep, cc, &cc->log, r, &err);
    if (st != FT_OK && r->iterations == 0) {
        rc = cli_fail(&err);
        goto cleanup;
    }
    out->cached = cc->log.reused;
    for (int k = 0; k < r->iterations && k < MAX_IT; k++)
        out->hf_cycles += cc->log.cycles[k];
    if (delta_out && ft_delta_resample(last, delta_out, &err) != FT_OK) {
        rc = cli_fail(&err);
        goto cleanup;
    }
    cli_hf_error_bars bars; /* before the Jacobians' HF runs replace them */
    cli_hf_error_bars_get(hf, &bars);
    cJSON *summary = summary_json(r, v, cc, out->hf_cycles, jacobians_json(qs, hf, last, v, c, r));
    cli_couple_uncertainty_add(summary, &bars, r, a->quiet);
    ft_output_set *set = NULL;
    ft_error werr;
    char path[FT_PATH_MAX];
    ft_status ws = FT_OK;
    if (cli_mpi_rank() == 0) { /* under mpiexec rank 0 writes */
        ws = ft_output_set_create(&set, &werr);
        if (ws == FT_OK)
            ws = write_table(r, cc, set, dir, &werr);
        if (ws == FT_OK && !cli_path(path, dir, "summary.json"))
            ws = ft_json_write_into(set, path, summary, &werr);
        if (ws == FT_OK && c->output.plots)
            ws = write_plots(cc, r, set, &werr);
        if (ws == FT_OK)
            ws = ft_output_set_commit(&set, &werr);
        else
            ft_output_set_abort(&set);
    }
    ws = cli_mpi_agree(ws, &werr);
    if (ws == FT_OK && a->json) {
        /* what this invocation did is printed, not part of the results */
        cJSON_AddNumberToObject(summary, "hf_runs_reused", cc->log.reused);
        char *t = cJSON_Print(summary);
        if (t)
            printf("%s\n", t);
        cJSON_free(t);
    }
    cJSON_Delete(summary);
    if (ws != FT_OK)
        rc = cli_fail(&werr);
    else if (st != FT_OK)
        rc = cli_fail(&err);
cleanup:
    ft_delta_destroy(&last);
    free(mem);
    free(cc);
    return rc;
}
