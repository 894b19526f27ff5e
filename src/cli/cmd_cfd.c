/* flaptrim cfd: the Navier–Stokes solver on the case's (or a trim's)
 * kinematics, cycle after cycle until the loads are periodic. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cJSON.h>

#include "cfd_run.h"
#include "levels_report.h"
#include "commands.h"
#include "common.h"
#include "report.h"
#include "trim_input.h"
#include "flaptrim/cfd_model.h"
#include "flaptrim/csv.h"
#include "flaptrim/loads_io.h"
#include "flaptrim/plot.h"

/* Every step of the run as loads at phases t f mod 1, for the history CSV
 * (same columns as qs_history.csv). */
static ft_status step_loads(const ft_case *c, const ft_vehicle *v, const ft_cfd_run *run,
                            ft_cycle_loads **out, ft_error *err)
{
    ft_cycle_loads *L = NULL;
    ft_status st = ft_cycle_loads_create((int)run->steps, &L, err);
    if (st != FT_OK)
        return st;
    ft_flight_state fs;
    st = ft_flight_state_eval(&c->flight, v->spec.gravity, &fs, err);
    double f = c->kinematics.frequency;
    for (long i = 0; st == FT_OK && i < run->steps; i++) {
        L->time[i] = run->t[i];
        L->phase[i] = fmod(run->t[i] * f, 1.0);
        for (int s = 0; s < FT_NWINGS; s++) {
            ft_wing_state *ws = &L->state[s][i];
            ft_kinematics_state(&c->kinematics, (ft_wing_side)s, v->hinge[0], run->t[i], ws);
            double *Fw = L->wing[s][i].F_w, *Mw = L->wing[s][i].M_w;
            for (int a = 0; a < 3; a++) {
                Fw[a] = Mw[a] = 0.0;
                for (int b = 0; b < 3; b++) {
                    Fw[a] += ws->R_bw[b][a] * run->F[s][3 * i + b];
                    Mw[a] += ws->R_bw[b][a] * run->M[s][3 * i + b];
                }
            }
        }
        for (int a = 0; a < 3; a++) {
            L->body[i].F_b[a] = run->F[2][3 * i + a];
            L->body[i].M_cg[a] = run->M[2][3 * i + a];
        }
    }
    if (st == FT_OK) {
        L->frequency = f;
        L->q_ref = ft_reference_pressure(v, &c->flight, &c->kinematics);
        ft_aero_input in = {v, &c->flight, &fs, &c->kinematics};
        ft_cycle_loads_complete(&in, L);
        *out = L;
    } else {
        ft_cycle_loads_destroy(&L);
    }
    return st;
}

typedef struct {
    const ft_cfd_run *run;
    int plots;
    double R;
} more_ctx;

static ft_status write_span(const ft_cfd_run *run, ft_output_set *set, const char *dir, int plots,
                            double R, ft_error *err);
static ft_status write_split(const ft_cfd_run *run, ft_output_set *set, const char *dir, int plots,
                             ft_error *err);

/* cycles.csv: the mean loads of every cycle, to judge periodicity; then
 * the span loads. */
static ft_status write_cycles(void *vctx, ft_output_set *set, const char *dir, ft_error *err)
{
    const more_ctx *mc = vctx;
    const ft_cfd_run *run = mc->run;
    static const char *const names[] = {"cycle", "Fx_N", "Fy_N", "Fz_N", "Mx_Nm",
                                        "My_Nm", "Mz_Nm", "P_W"};
    char path[FT_PATH_MAX];
    if (cli_path(path, dir, "cycles.csv"))
        return ft_error_set(err, FT_EINVAL, "output path too long");
    ft_csv_writer *w = NULL;
    ft_status st = ft_csv_writer_open(path, 8, names, 0, &w, err);
    for (int i = 0; st == FT_OK && i < run->cycles; i++) {
        double row[8] = {i + 1};
        memcpy(row + 1, &run->cycle_mean[7 * i], 7 * sizeof *row);
        st = ft_csv_writer_row(w, row, err);
    }
    st = ft_csv_writer_end_into(&w, set, st, err);
    if (st == FT_OK)
        st = write_span(run, set, dir, mc->plots, mc->R, err);
    if (st == FT_OK)
        st = write_split(run, set, dir, mc->plots, err);
    return st;
}

/* span_loads.csv: per phase and strip, both wings' force and power per
 * unit span; span_loads.png: the right wing's vertical force -Fz per unit
 * span against r/R at each phase. */
static ft_status write_span(const ft_cfd_run *run, ft_output_set *set, const char *dir, int plots,
                            double R, ft_error *err)
{
    if (!run->span_F)
        return FT_OK;
    static const char *const names[] = {
        "phase",           "r_over_R",          "right_Fx_N_per_m",   "right_Fz_N_per_m",
        "left_Fx_N_per_m", "left_Fz_N_per_m",   "right_P_W_per_m",    "left_P_W_per_m",
        "right_Fz_p_N_per_m", "right_Fz_v_N_per_m", "left_Fz_p_N_per_m", "left_Fz_v_N_per_m",
        "right_P_p_W_per_m",  "right_P_v_W_per_m",  "left_P_p_W_per_m",  "left_P_v_W_per_m"};
    enum { NCOL = sizeof names / sizeof *names };
    char path[FT_PATH_MAX];
    cli_path(path, dir, "span_loads.csv");
    ft_csv_writer *w = NULL;
    ft_status st = ft_csv_writer_open(path, NCOL, names, 0, &w, err);
    const int nb = run->span_bins;
    for (int k = 0; st == FT_OK && k < run->span_phases; k++)
        for (int j = 0; st == FT_OK && j < nb; j++) {
            const double *Fr = &run->span_F[((size_t)(k * 2) * nb + j) * 3];
            const double *Fl = &run->span_F[((size_t)(k * 2 + 1) * nb + j) * 3];
            const double *Sr = &run->split_F[((size_t)(k * 2) * nb + j) * 6];
            const double *Sl = &run->split_F[((size_t)(k * 2 + 1) * nb + j) * 6];
            const double *Qr = &run->split_P[((size_t)(k * 2) * nb + j) * 2];
            const double *Ql = &run->split_P[((size_t)(k * 2 + 1) * nb + j) * 2];
            double row[NCOL] = {(double)k / run->span_phases, run->span_r[j] / R, Fr[0], Fr[2],
                                Fl[0], Fl[2], run->span_P[(size_t)(k * 2) * nb + j],
                                run->span_P[(size_t)(k * 2 + 1) * nb + j], Sr[2], Sr[5], Sl[2],
                                Sl[5], Qr[0], Qr[1], Ql[0], Ql[1]};
            st = ft_csv_writer_row(w, row, err);
        }
    st = ft_csv_writer_end_into(&w, set, st, err);
    if (st != FT_OK || !plots)
        return st;
    enum { MAXP = 16 };
    int np = run->span_phases < MAXP ? run->span_phases : MAXP;
    double *buf = calloc((size_t)(np + 1) * nb, sizeof *buf);
    if (!buf)
        return ft_error_set(err, FT_ENOMEM, "out of memory");
    double *x = buf;
    ft_plot_series series[MAXP];
    char labels[MAXP][32];
    for (int j = 0; j < nb; j++)
        x[j] = run->span_r[j] / R;
    for (int k = 0; k < np; k++) {
        double *y = buf + (size_t)(k + 1) * nb;
        for (int j = 0; j < nb; j++)
            y[j] = -run->span_F[((size_t)(k * 2) * nb + j) * 3 + 2] * 1e3;
        snprintf(labels[k], sizeof labels[k], "t/T = %.3g", (double)k / run->span_phases);
        series[k] = (ft_plot_series){x, y, (size_t)nb, labels[k], FT_MARKER_NONE, FT_LINE_SOLID};
    }
    cli_path(path, dir, "span_loads.png");
    ft_plot_spec spec = {path,  "right wing: vertical force per unit span", "r/R",
                         "-Fz per span [mN/m]", series, (size_t)np, true, true, 0.0, 0, 0, set};
    st = ft_plot_lines(&spec, err);
    free(buf);
    return st;
}

/* split_loads.csv: per phase and wing, the pressure and viscous force
 * (body axes) and power, summed over the strips, with the penalization
 * force of the strips for comparison; split_loads.png: the right wing's
 * vertical force -Fz and power, pressure and viscous, against phase. */
static ft_status write_split(const ft_cfd_run *run, ft_output_set *set, const char *dir, int plots,
                             ft_error *err)
{
    if (!run->span_F || !run->split_F)
        return FT_OK;
    static const char *const names[] = {
        "phase",       "right_Fx_p_N", "right_Fy_p_N", "right_Fz_p_N", "right_Fx_v_N",
        "right_Fy_v_N", "right_Fz_v_N", "right_P_p_W", "right_P_v_W", "right_Fz_penal_N",
        "left_Fx_p_N", "left_Fy_p_N",  "left_Fz_p_N",  "left_Fx_v_N",  "left_Fy_v_N",
        "left_Fz_v_N", "left_P_p_W",   "left_P_v_W",   "left_Fz_penal_N"};
    enum { NCOL = sizeof names / sizeof *names, MAXP = 64 };
    const int nb = run->span_bins, np = run->span_phases < MAXP ? run->span_phases : MAXP;
    const double dr = nb > 1 ? run->span_r[1] - run->span_r[0] : 1.0; /* strip width [m] */
    double tab[MAXP][NCOL];
    for (int k = 0; k < np; k++) {
        double *row = tab[k];
        memset(row, 0, sizeof tab[k]);
        row[0] = (double)k / run->span_phases;
        for (int wing = 0; wing < 2; wing++) {
            double *o = row + 1 + 9 * wing;
            for (int j = 0; j < nb; j++) {
                const double *F = &run->split_F[((size_t)(k * 2 + wing) * nb + j) * 6];
                const double *P = &run->split_P[((size_t)(k * 2 + wing) * nb + j) * 2];
                for (int c = 0; c < 6; c++)
                    o[c] += F[c] * dr;
                o[6] += P[0] * dr;
                o[7] += P[1] * dr;
                o[8] += run->span_F[((size_t)(k * 2 + wing) * nb + j) * 3 + 2] * dr;
            }
        }
    }
    char path[FT_PATH_MAX];
    cli_path(path, dir, "split_loads.csv");
    ft_csv_writer *w = NULL;
    ft_status st = ft_csv_writer_open(path, NCOL, names, 0, &w, err);
    for (int k = 0; st == FT_OK && k < np; k++)
        st = ft_csv_writer_row(w, tab[k], err);
    st = ft_csv_writer_end_into(&w, set, st, err);
    if (st != FT_OK || !plots)
        return st;
    double x[MAXP + 1], y[4][MAXP + 1];
    for (int k = 0; k <= np; k++) { /* closed over the cycle: phase 1 = phase 0 */
        const double *row = tab[k % np];
        x[k] = k == np ? 1.0 : row[0];
        y[0][k] = -row[3] * 1e6;
        y[1][k] = -row[6] * 1e6;
        y[2][k] = row[7] * 1e6;
        y[3][k] = row[8] * 1e6;
    }
    const ft_plot_series fs[2] = {
        {x, y[0], (size_t)np + 1, "pressure", FT_MARKER_CIRCLE, FT_LINE_SOLID},
        {x, y[1], (size_t)np + 1, "viscous", FT_MARKER_SQUARE, FT_LINE_SOLID}};
    const ft_plot_series ps[2] = {
        {x, y[2], (size_t)np + 1, "pressure", FT_MARKER_CIRCLE, FT_LINE_SOLID},
        {x, y[3], (size_t)np + 1, "viscous", FT_MARKER_SQUARE, FT_LINE_SOLID}};
    const ft_plot_panel panels[2] = {{"-Fz [uN]", fs, 2, true, true, 0.0},
                                     {"power [uW]", ps, 2, true, true, 0.0}};
    cli_path(path, dir, "split_loads.png");
    ft_plot_panels_spec spec = {path, "right wing: pressure and viscous loads", "t/T", panels, 2,
                                0, 0, set};
    return ft_plot_panels(&spec, err);
}

static cJSON *run_json(const ft_cfd_run *run)
{
    cJSON *o = cJSON_CreateObject();
    cJSON *g = cJSON_AddArrayToObject(o, "grid");
    for (int k = 0; k < 3; k++)
        cJSON_AddItemToArray(g, cJSON_CreateNumber(run->grid.n[k]));
    cJSON_AddNumberToObject(o, "dx_R", run->grid.dx[0]);
    cJSON_AddNumberToObject(o, "steps", (double)run->steps);
    cJSON_AddNumberToObject(o, "cycles", run->cycles);
    cJSON_AddStringToObject(o, "start", ft_cfd_start_name(run->start));
    cJSON_AddBoolToObject(o, "warm_started", run->warm);
    cJSON_AddNumberToObject(o, "cycles_run", run->cycles_run);
    cJSON_AddBoolToObject(o, "periodic", run->periodic);
    cJSON_AddNumberToObject(o, "ranks", run->grid.ranks);
    cJSON_AddBoolToObject(o, "half_box", run->half_box);
    cJSON_AddStringToObject(o, "precision", ft_ns_precision_name(run->precision));
    cJSON *b = cJSON_AddArrayToObject(o, "box_R");
    for (int k = 0; k < 3; k++)
        cJSON_AddItemToArray(b, cJSON_CreateNumber(run->grid.length[k]));
    cJSON_AddNumberToObject(o, "sponge_R", run->sponge);
    cJSON_AddNumberToObject(o, "c_sponge_T", run->c_sponge);
    cJSON_AddNumberToObject(o, "c_eta_T", run->c_eta);
    cJSON_AddNumberToObject(o, "leak", run->leak);
    cJSON_AddStringToObject(o, "scheme", ft_ns_scheme_name(run->scheme));
    cJSON_AddNumberToObject(o, "wall_time_s", run->wall_seconds);
    cJSON_AddNumberToObject(o, "fft_time_s", run->stats.fft_seconds);
    return o;
}

int cmd_cfd(int argc, char **argv)
{
    static const char *kin_file, *levels;
    static int resume, force;
    static const cli_command cmd = {
        "cfd", "Run the Navier–Stokes solver on the case's kinematics (or those of a trim.json)\n"
               "until the cycle-mean loads are periodic. Writes DIR/cfd_history.csv (every\n"
               "step), DIR/cycles.csv (per-cycle means), DIR/summary.json (last cycle),\n"
               "DIR/span_loads.csv and DIR/split_loads.csv (spanwise and pressure/viscous\n"
               "loads at phases k/8) and plots. Without --resume a run starts from DIR's\n"
               "checkpoint when it fits (cfd.warm_start). Under mpiexec the ranks split\n"
               "the grid.",
        "flaptrim cfd CASE [-o DIR] [--kinematics trim.json] [--resume] [--set S.K=V]... "
        "[--force] [--levels N] [--json]",
        {{"kinematics", &kin_file, NULL, "take the trim variables from a trim.json"},
         {"levels", &levels, NULL, "run on N = 1..3 grids: error bars, extrapolated loads"},
         {"force", NULL, &force, "accept a --kinematics trim.json that did not converge"},
         {"resume", NULL, &resume, "continue from DIR's checkpoint (same case, same outputs)"}},
        1};
    kin_file = levels = NULL;
    resume = force = 0;
    cli_args a;
    ft_case c;
    int rc = cli_begin(&cmd, argc, argv, &a, &c);
    if (rc >= 0)
        return rc;
    ft_error err;
    if (levels) { /* as --set cfd.levels=N, with the same checks */
        char set[64];
        snprintf(set, sizeof set, "cfd.levels=%.40s", levels);
        if (ft_case_set(&c, set, &err) != FT_OK)
            return cli_fail(&err);
    }
    if (kin_file && cli_apply_trim_json(kin_file, force, &c, &err) != FT_OK)
        return cli_fail_input(&err);
    ft_vehicle v;
    if (ft_vehicle_init(&c.vehicle, &v, &err) != FT_OK)
        return cli_fail(&err);
    const char *dir;
    if ((rc = cli_output_dir(&a, &c, &dir)) != EXIT_OK)
        return rc;
    cli_cfd_progress pc = {a.quiet, -1e30};
    if ((rc = cli_cfd_prepare(&c, &v, dir, resume, &pc)) != EXIT_OK)
        return rc;

    ft_aero_model *m = NULL;
    ft_cycle_loads *L = NULL, *H = NULL;
    cJSON *extra = NULL;
    ft_status st = ft_study_cfd_model_create(&c, &m, &err);
    if (st == FT_OK)
        st = ft_cycle_loads_create(c.trim.samples, &L, &err);
    cli_signal_guard *sg = cli_catch_stop_signals();
    if (st == FT_OK)
        st = ft_aero_evaluate(m, &v, &c.flight, &c.kinematics, L, &err);
    cli_release_stop_signals(&sg);
    const ft_cfd_run *run = ft_study_cfd_run_of(m);
    if (st == FT_OK && run)
        st = step_loads(&c, &v, run, &H, &err);
    if (st != FT_OK) {
        rc = cli_fail(&err);
        goto cleanup;
    }
    extra = run_json(run);
    cJSON *conv = cli_levels_json(m);
    if (conv)
        cJSON_AddItemToObject(extra, "convergence", conv);
    more_ctx mc = {run, c.output.plots, v.wing.spec.length};
    report_cycle rep = {"cfd", &c, &v, L, extra, H, write_cycles, &mc};
    /* under mpiexec every rank has the run; rank 0 writes it */
    rc = cli_mpi_rank() == 0 ? report_write_cycle(&a, &rep, "cfd_history", "summary.json")
                             : EXIT_OK;
    if (rc == EXIT_OK && cli_mpi_rank() == 0 && cli_levels_write_csv(m, dir) != 0) {
        fprintf(stderr, "flaptrim: error: cannot write %s/convergence.csv: %s\n", dir,
                strerror(errno));
        rc = EXIT_FAILURE_OTHER;
    }
    if (rc == EXIT_OK && !a.quiet)
        cli_levels_print(m, v.weight, v.wing.spec.length);
    if (rc == EXIT_OK && !a.quiet) {
        fprintf(stderr, "cfd: %ld steps, %d cycles (%s; %s start%s, %d cycles run now), %.1f s\n",
                run->steps, run->cycles, run->periodic ? "periodic" : "cycle limit reached",
                ft_cfd_start_name(run->start),
                run->start == FT_CFD_START_RESUMED && run->warm ? " of a warm-started run" : "",
                run->cycles_run, run->wall_seconds);
        if (run->field_frames > 0)
            fprintf(stderr,
                    "cfd: fields of the last cycle at %d phases in %s (open %s/fields.xmf)\n",
                    run->field_frames, c.cfd.fields_dir, c.cfd.fields_dir);
    }
cleanup:
    cJSON_Delete(extra);
    ft_cycle_loads_destroy(&L);
    ft_cycle_loads_destroy(&H);
    ft_aero_destroy(&m);
    return rc;
}
