/* Case 5: the two-winged insect with body in hover at the QS-trimmed
 * kinematics (dissertation §7.2.1, Fig. 7.5: fed the QS trim, the CFD
 * gives almost 50 % less vertical force than the QS model predicts).
 *
 * The case file (default: the built-in baseline, which examples/
 * drosophila.ini spells out) is trimmed in hover with its QS model
 * (ft_trim_solve through the aerodynamic contract), then the CFD model
 * (ft_cfd_create, the case's [cfd] options with the grid and cycle
 * counts of the level) is evaluated on the trimmed kinematics through the
 * same contract (ft_aero_evaluate). Reported: the CFD cycle means, their
 * normalised trim residual (forces / W, moments / W R) and the ratio of
 * CFD to QS vertical force. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flaptrim/case.h"
#include "flaptrim/cfd_model.h"
#include "flaptrim/output.h"
#include "flaptrim/qs.h"
#include "flaptrim/trim.h"
#include "validate/internal.h"

typedef struct {
    int n, cycles;
    double tol_ratio;
} insect_plan;

/* Per level (smoke, quick, full): grid and cycles of the CFD run, and the
 * band on CFD/QS vertical force around the dissertation's 0.5. Measured
 * after two or more cycles: 0.453 (48^3), 0.517, 0.532, 0.493 (64^3, 96^3,
 * 128^3; docs/theory.md §9), so +-0.15 holds that spread and the vagueness
 * of "almost 50 %"; one smoke cycle still carries the start transient
 * (+27 % lift; 0.584 at 24^3), hence +-0.25 there. */
static const insect_plan plans[FT_VAL_LEVELS] = {
    [FT_VALIDATE_SMOKE] = {24, 1, 0.25},
    [FT_VALIDATE_QUICK] = {48, 2, 0.15},
    [FT_VALIDATE_FULL] = {128, 5, 0.15},
};

typedef struct {
    ft_val_case vc;
    double t_end; /* cycles */
    /* the progressive history RUN_DIR/NAME/history.csv, one row a step
     * (t/T, total -F_z [N]), flushed at every row; NULL: none */
    FILE *hist;
    char hist_path[FT_VAL_PATH];
    int resuming, opened;
    ft_status hist_status;
} insect_progress;

/* The rows of an earlier process that come before t (a resumed run's
 * first step), kept; the file then reopened for appending. */
static FILE *history_reopen(const char *path, double t)
{
    FILE *in = fopen(path, "r");
    char tmp[FT_VAL_PATH + 16];
    snprintf(tmp, sizeof tmp, "%s.cut", path);
    FILE *out = fopen(tmp, "w");
    if (!out) {
        if (in)
            fclose(in);
        return NULL;
    }
    char line[256];
    int header = 1;
    while (in && fgets(line, sizeof line, in)) {
        if (!header && !(strtod(line, NULL) < t - 1e-9))
            break;
        header = 0;
        fputs(line, out);
    }
    if (in)
        fclose(in);
    if (header)
        fputs("t_over_T,lift_N\n", out);
    if (fclose(out) != 0 || rename(tmp, path) != 0)
        return NULL;
    return fopen(path, "a");
}

static void on_cfd_progress(void *ctx, const ft_cfd_progress_info *p)
{
    insect_progress *ip = ctx;
    if (p->notice) {
        ft_val_case_resumed(&ip->vc, p->t, ip->t_end, p->notice);
        return;
    }
    ip->vc.steps_here++;
    ft_val_case_step(&ip->vc, p->t, ip->t_end, p->steps);
    if (!ip->hist_path[0] || ip->hist_status != FT_OK)
        return;
    if (!ip->opened) {
        ip->opened = 1;
        if (ip->resuming)
            ip->hist = history_reopen(ip->hist_path, p->t);
        else if ((ip->hist = fopen(ip->hist_path, "w")) != NULL)
            fputs("t_over_T,lift_N\n", ip->hist);
    }
    if (!ip->hist || fprintf(ip->hist, "%.10g,%.10g\n", p->t, p->lift_N) < 0 ||
        fflush(ip->hist) != 0)
        ip->hist_status = FT_EIO;
}

static int insect_stop(void *ctx)
{
    const insect_progress *ip = ctx;
    const ft_validate_options *o = ip->vc.opt;
    return (o->stop_requested && o->stop_requested(o->stop_ctx)) ||
           (o->stop_after_steps > 0 && ip->vc.steps_here >= o->stop_after_steps);
}


/* Total vertical force −F_z [N] (wings + body) at each sample. */
static void vertical_history(const ft_cycle_loads *L, double *out)
{
    for (int i = 0; i < L->n && i < FT_VAL_PHASES; i++) {
        double fz = L->body[i].F_b[2];
        for (int w = 0; w < FT_NWINGS; w++)
            fz += L->wing[w][i].F_b[2];
        out[i] = -fz;
    }
}

ft_status ft_validate_insect(const ft_validate_options *o, ft_validate_insect_result *r,
                             ft_error *err)
{
    insect_plan p;
    FT_VAL_PLAN_OF(plans, o->level, &p);
    memset(r, 0, sizeof *r);
    ft_status ost = ft_val_options_check(o, err);
    if (ost != FT_OK)
        return ost;
    ft_case c;
    ft_status st = FT_OK;
    if (o->insect_case && o->insect_case[0])
        st = ft_case_load(o->insect_case, NULL, 0, &c, err);
    else
        ft_case_default(&c);
    if (st != FT_OK)
        return st;
    ft_vehicle v;
    if ((st = ft_vehicle_init(&c.vehicle, &v, err)) != FT_OK)
        return st;
    c.flight.speed = 0.0;
    c.flight.turn_rate = 0.0;
    c.flight.path_angle = 0.0;
    r->weight_N = v.weight;
    ft_aero_model *qs = NULL, *cfd = NULL;
    ft_cycle_loads *Lq = NULL, *Lc = NULL;
    ft_trim_result tr;
    st = ft_qs_create(&c.qs, &qs, err);
    if (st == FT_OK)
        st = ft_trim_solve(qs, &v, &c.flight, &c.kinematics, &c.trim, &tr, err);
    if (st != FT_OK) {
        ft_error_prefix(err, "insect: QS trim: ");
        goto cleanup;
    }
    r->phi_max_deg = tr.kinematics.wing[0].phi_max * 180.0 / M_PI;
    r->phi_off_deg = tr.kinematics.wing[0].phi_off * 180.0 / M_PI;
    r->beta_deg = tr.kinematics.wing[0].beta * 180.0 / M_PI;
    r->qs_residual = tr.residual_norm;
    memcpy(r->qs_F_N, tr.mean.F, sizeof r->qs_F_N);
    r->qs_My_Nm = tr.mean.M[1];
    st = ft_cycle_loads_create(FT_VAL_PHASES, &Lq, err);
    if (st == FT_OK)
        st = ft_aero_evaluate(qs, &v, &tr.flight, &tr.kinematics, Lq, err);
    if (st != FT_OK)
        goto cleanup;
    vertical_history(Lq, r->qs_Fz);

    ft_cfd_options co = c.cfd;
    co.n[0] = co.n[1] = co.n[2] = p.n;
    /* the set-up the bands were measured with: the case's c_eta (0.002 T
     * by default) as given, not the default cfd.leak, and the explicit ab2
     * (docs/validation.md case 5) */
    co.leak = 0.0;
    co.scheme = FT_NS_SCHEME_AB2;
    co.c_eta *= o->c_eta_scale;
    /* the 3.5 R cube the dissertation-like runs and the bands above were
     * measured in (the automatic box is 4.4 x 5.4 x 3.3 R and lowers the
     * lift by ~10 %: docs/validation.md, "Box independence") */
    co.box[0] = co.box[1] = co.box[2] = 3.5;
    co.min_cycles = co.max_cycles = p.cycles;
    co.threads = o->threads > 0 ? o->threads : 1;
    co.fields_dir[0] = '\0';
    co.n_field_phases = 0;
    /* the full box: the side-force check below tests that the solver keeps
     * the mirror symmetry by itself; on the half box it is zero by
     * construction (tests/cfd/test_cfd_symmetry.c compares the two) */
    co.symmetry = FT_CFD_SYMMETRY_NONE;
    insect_progress ip;
    memset(&ip, 0, sizeof ip);
    double work = (double)p.n * p.n * p.n * p.cycles * 550.0 * p.n / 48.0;
    ft_val_case_begin(&ip.vc, o, "insect", 1, work);
    ip.t_end = p.cycles;
    co.progress = on_cfd_progress;
    co.progress_ctx = &ip;
    /* checkpoints (flaptrim/validate.h run_dir): the CFD model's own, of
     * this run only (no warm start from another one); resumed when asked
     * and there */
    co.checkpoint_path[0] = '\0';
    co.resume = co.warm_start = 0;
    co.stop_requested = insect_stop;
    co.stop_ctx = &ip;
    co.stop_after_steps = 0;
    co.case_hash = ft_case_run_hash(&c);
    if (o->run_dir && o->run_dir[0]) {
        char dir[FT_VAL_PATH], prev[FT_VAL_PATH + 8];
        if (snprintf(dir, sizeof dir, "%s/insect_n%d_c%d", o->run_dir, p.n, p.cycles) >=
                (int)sizeof dir ||
            snprintf(co.checkpoint_path, sizeof co.checkpoint_path, "%s/checkpoint.h5", dir) >=
                (int)sizeof co.checkpoint_path ||
            snprintf(ip.hist_path, sizeof ip.hist_path, "%s/history.csv", dir) >=
                (int)sizeof ip.hist_path)
            st = ft_error_set(err, FT_EINVAL, "insect: run directory path too long: %s", dir);
        if (st == FT_OK)
            st = ft_mkdir_p(dir, err);
        snprintf(prev, sizeof prev, "%s.prev", co.checkpoint_path);
        co.resume = ip.resuming =
            o->resume && (ft_file_exists(co.checkpoint_path) || ft_file_exists(prev));
        co.checkpoint_every = o->checkpoint_every > 0 ? o->checkpoint_every : 200;
    }
    ft_val_case_run(&ip.vc, 0, work, "hover at the QS trim, %d^3, %d cycles", p.n, p.cycles);
    r->grid = p.n;
    if (st == FT_OK)
        st = ft_cfd_create(&co, &cfd, err);
    if (st == FT_OK)
        st = ft_cycle_loads_create(FT_VAL_PHASES, &Lc, err);
    if (st == FT_OK)
        st = ft_aero_evaluate(cfd, &v, &tr.flight, &tr.kinematics, Lc, err);
    if (ip.hist && fclose(ip.hist) != 0)
        ip.hist_status = FT_EIO;
    ip.hist = NULL;
    if (st == FT_OK && ip.hist_status != FT_OK)
        st = ft_error_set(err, FT_EIO, "insect: cannot write %s", ip.hist_path);
    ft_val_case_run_done(&ip.vc);
    if (st != FT_OK) {
        ft_error_prefix(err, "insect: CFD: ");
        goto cleanup;
    }
    ft_mean_loads m;
    ft_cycle_loads_mean(Lc, &m);
    memcpy(r->cfd_F_N, m.F, sizeof r->cfd_F_N);
    memcpy(r->cfd_M_Nm, m.M, sizeof r->cfd_M_Nm);
    r->cfd_power_W = m.power;
    ft_flight_state fs;
    if ((st = ft_flight_state_eval(&tr.flight, v.spec.gravity, &fs, err)) != FT_OK)
        goto cleanup;
    ft_trim_residual(&v, &fs, &m, r->cfd_residual);
    r->vertical_ratio = m.F[2] / tr.mean.F[2];
    const ft_cfd_run *run = ft_cfd_last_run(cfd);
    if (run) {
        r->cycles = run->cycles;
        r->periodic = run->periodic;
    }
    for (int i = 0; i < FT_VAL_PHASES; i++)
        r->phase[i] = Lc->phase[i];
    vertical_history(Lc, r->cfd_Fz);

    ft_validate_add_check(&r->checks, FT_CHECK_BELOW, "QS trim residual (max |r|)",
                          "trim converged (tolerance 1e-10)", 1e-8, r->qs_residual, 0.0);
    char q[FT_VALIDATE_LABEL];
    snprintf(q, sizeof q, "CFD / QS vertical force at the QS trim, %d^3", p.n);
    ft_validate_add_check(&r->checks, FT_CHECK_ABSOLUTE, q,
                          "dissertation 7.2.1 (Fig. 7.5a): almost 50 % less", 0.5,
                          r->vertical_ratio, p.tol_ratio);
    ft_validate_add_check(&r->checks, FT_CHECK_BELOW, "CFD |mean side force| / W",
                          "mirror-symmetric wings", 1e-3, fabs(r->cfd_residual[1]), 0.0);
    r->seconds = ft_val_case_elapsed(&ip.vc);
cleanup:
    ft_cycle_loads_destroy(&Lq);
    ft_cycle_loads_destroy(&Lc);
    ft_aero_destroy(&qs);
    ft_aero_destroy(&cfd);
    return st;
}
