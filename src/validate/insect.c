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
#include <string.h>

#include "flaptrim/case.h"
#include "flaptrim/cfd_model.h"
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
} insect_progress;

static void on_cfd_progress(void *ctx, const ft_cfd_progress_info *p)
{
    insect_progress *ip = ctx;
    if (!p->notice)
        ft_val_case_step(&ip->vc, p->t, ip->t_end, p->steps);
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
    /* the 3.5 R cube the dissertation-like runs and the bands above were
     * measured in (the automatic box is 4.4 x 5.4 x 3.3 R and lowers the
     * lift by ~10 %: docs/validation.md, "Box independence") */
    co.box[0] = co.box[1] = co.box[2] = 3.5;
    co.min_cycles = co.max_cycles = p.cycles;
    co.threads = o->threads > 0 ? o->threads : 1;
    co.checkpoint_path[0] = '\0';
    co.fields_dir[0] = '\0';
    co.n_field_phases = 0;
    co.resume = 0;
    /* the full box: the side-force check below tests that the solver keeps
     * the mirror symmetry by itself; on the half box it is zero by
     * construction (tests/cfd/test_cfd_symmetry.c compares the two) */
    co.symmetry = FT_CFD_SYMMETRY_NONE;
    insect_progress ip;
    double work = (double)p.n * p.n * p.n * p.cycles * 550.0 * p.n / 48.0;
    ft_val_case_begin(&ip.vc, o, "insect", 1, work);
    ip.t_end = p.cycles;
    co.progress = on_cfd_progress;
    co.progress_ctx = &ip;
    ft_val_case_run(&ip.vc, 0, work, "hover at the QS trim, %d^3, %d cycles", p.n, p.cycles);
    r->grid = p.n;
    st = ft_cfd_create(&co, &cfd, err);
    if (st == FT_OK)
        st = ft_cycle_loads_create(FT_VAL_PHASES, &Lc, err);
    if (st == FT_OK)
        st = ft_aero_evaluate(cfd, &v, &tr.flight, &tr.kinematics, Lc, err);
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
