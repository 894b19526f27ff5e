/* Cases 3 and 4: the single hovering flapping wing (dissertation §4.3,
 * §5.1, Fig. 5.5, 5.6, 5.11) and the convergence of its cycle-mean lift
 * under grid and time-step refinement (§4.4). The runs are
 * ft_val_flap_run (flap.c); this file plans them and judges them. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "validate/internal.h"

typedef struct {
    int n_alpha, n_freq;
    double alpha[FT_VAL_ALPHAS], freq[FT_VAL_FREQS];
    int grid, cycles;
    double box;
} hover_plan;

/* The α × f sweep of each level (smoke, quick, full): box 3 R. */
static const hover_plan hover_plans[FT_VAL_LEVELS] = {
    [FT_VALIDATE_SMOKE] = {2, 2, {45, 60}, {100, 300}, 24, 1, 3.0},
    [FT_VALIDATE_QUICK] = {3, 3, {30, 45, 60}, {100, 200, 300}, 32, 3, 3.0},
    [FT_VALIDATE_FULL] = {4, 5, {30, 40, 45, 60}, {100, 150, 200, 250, 300}, 96, 4, 3.0},
};

static int index_of(const double *v, int n, double x)
{
    for (int i = 0; i < n; i++)
        if (fabs(v[i] - x) < 1e-9)
            return i;
    return -1;
}

ft_status ft_validate_hover(const ft_validate_options *o, ft_validate_hover_result *r,
                            ft_error *err)
{
    hover_plan p;
    FT_VAL_PLAN_OF(hover_plans, o->level, &p);
    memset(r, 0, sizeof *r);
    ft_status ost = ft_val_options_check(o, err);
    if (ost != FT_OK)
        return ost;
    r->n_alpha = p.n_alpha;
    r->n_freq = p.n_freq;
    r->grid_sweep = p.grid;
    memcpy(r->alpha_deg, p.alpha, sizeof r->alpha_deg);
    memcpy(r->freq_hz, p.freq, sizeof r->freq_hz);
    ft_val_flap_setup su = {0, 0, p.grid, p.box, 0.2, 0.0, p.cycles};
    double work = ft_val_flap_work(&su);
    ft_val_case vc;
    ft_val_case_begin(&vc, o, "hover", p.n_alpha * p.n_freq, work * p.n_alpha * p.n_freq);
    ft_status st = FT_OK;
    for (int i = 0; i < p.n_alpha && st == FT_OK; i++)
        for (int j = 0; j < p.n_freq && st == FT_OK; j++) {
            su.alpha_deg = p.alpha[i];
            su.freq_hz = p.freq[j];
            ft_val_case_run(&vc, i * p.n_freq + j, work, "alpha %g, %g Hz, %d^3", p.alpha[i],
                            p.freq[j], p.grid);
            st = ft_val_flap_run(&vc, &su, &r->sweep[i][j], err);
            ft_val_case_run_done(&vc);
        }
    if (st != FT_OK)
        return st;

    const char *s511 = "dissertation 5.2.4 (Fig. 5.11 text)";
    char q[FT_VALIDATE_LABEL];
    int i45 = index_of(p.alpha, p.n_alpha, 45), i60 = index_of(p.alpha, p.n_alpha, 60);
    int j100 = index_of(p.freq, p.n_freq, 100), j200 = index_of(p.freq, p.n_freq, 200);
    int j300 = index_of(p.freq, p.n_freq, 300);
    if (i45 >= 0 && j100 >= 0 && j300 >= 0) {
        snprintf(q, sizeof q, "mean lift 300 Hz / 100 Hz, alpha 45, %d^3", p.grid);
        /* the f^2 law of the same kinematics (lift ~ rho U^2 S C_L, U ~ f):
         * 9, with C_L free to move 15 % over Re 96-287 (the dissertation's
         * "eight times" is such a Re effect, -11 %; ours is +9 %) */
        ft_validate_add_check(&r->checks, FT_CHECK_RELATIVE, q,
                              "f^2 scaling at fixed kinematics (dissertation 5.2.2: eight)", 9.0,
                              r->sweep[i45][j300].lift_N / r->sweep[i45][j100].lift_N, 0.15);
    }
    double ld_max = -INFINITY, lp_ratio_max = -INFINITY, p_ratio_min = INFINITY;
    for (int i = 0; i < p.n_alpha; i++)
        for (int j = 0; j < p.n_freq; j++) {
            const ft_validate_flap_run *a = &r->sweep[i][j];
            ld_max = fmax(ld_max, a->lift_N / a->drag_N);
            if (j + 1 < p.n_freq) {
                const ft_validate_flap_run *b = &r->sweep[i][j + 1];
                lp_ratio_max =
                    fmax(lp_ratio_max, (b->lift_N / b->power_W) / (a->lift_N / a->power_W));
            }
            if (i + 1 < p.n_alpha)
                p_ratio_min = fmin(p_ratio_min, r->sweep[i + 1][j].power_W / a->power_W);
        }
    ft_validate_add_check(&r->checks, FT_CHECK_BELOW, "largest cycle-mean L/D of the sweep", s511,
                          1.0, ld_max, 0.0);
    if (p.n_freq > 1)
        ft_validate_add_check(&r->checks, FT_CHECK_BELOW,
                              "largest (L/P)(next f) / (L/P)(f): L/P falls with f", s511, 1.0,
                              lp_ratio_max, 0.0);
    /* full level only: at the quick grids (c̄ = 4–6 Δx, plate 1 Δx thick)
     * alpha 30 costs more power than 45 and the CFD mid-stroke lift is
     * 40 % of the QS one, both moving the right way under refinement
     * (measured, docs/validation.md) */
    const int full = o->level == FT_VALIDATE_FULL;
    if (p.n_alpha > 1 && full)
        ft_validate_add_check(&r->checks, FT_CHECK_ABOVE,
                              "smallest P(next alpha) / P(alpha): power rises with alpha", s511,
                              1.0, p_ratio_min, 0.0);
    if (i45 >= 0 && i60 >= 0) {
        double dmin = INFINITY;
        for (int j = 0; j < p.n_freq; j++)
            dmin = fmin(dmin, r->sweep[i60][j].drag_N / r->sweep[i45][j].drag_N);
        ft_validate_add_check(&r->checks, FT_CHECK_ABOVE,
                              "smallest D(alpha 60) / D(alpha 45) over f", s511, 1.0, dmin, 0.0);
    }
    int jq = j200 >= 0 ? j200 : p.n_freq - 1;
    if (i45 >= 0) {
        const ft_validate_flap_run *a = &r->sweep[i45][jq];
        /* mid-downstroke lift, phase 0.25 (index FT_VAL_PHASES/4) */
        snprintf(q, sizeof q, "lift at t/T = 0.25, CFD vs QS, alpha 45, %g Hz", p.freq[jq]);
        if (full)
            ft_validate_add_check(&r->checks, FT_CHECK_RELATIVE, q,
                                  "dissertation 5.2.2 (Fig. 5.5): QS close in translation",
                                  a->qs_L[FT_VAL_PHASES / 4], a->L[FT_VAL_PHASES / 4], 0.35);
        snprintf(q, sizeof q, "mean power, CFD vs QS, alpha 45, %g Hz", p.freq[jq]);
        if (o->level != FT_VALIDATE_SMOKE)
            ft_validate_add_check(&r->checks, FT_CHECK_RELATIVE, q,
                                  "dissertation 5.2.2 (Fig. 5.6c): similar magnitudes",
                                  a->qs_power_W, a->power_W, 0.35);
        if (p.cycles >= 2) {
            snprintf(q, sizeof q, "mean-lift change, last two cycles, alpha 45, %g Hz", p.freq[jq]);
            ft_validate_add_check(&r->checks, FT_CHECK_BELOW, q, "periodic state (4.4.3)", 0.05,
                                  a->periodic_change, 0.0);
        }
    }
    r->seconds = ft_val_case_elapsed(&vc);
    return FT_OK;
}

typedef struct {
    int grid[3], grid_time, cycles;
    double cfl[3], box;
} conv_plan;

/* Three grids at tip CFL 0.2 and three tip CFLs on one grid, per level
 * (smoke, quick, full): box 3 R. */
static const conv_plan conv_plans[FT_VAL_LEVELS] = {
    [FT_VALIDATE_SMOKE] = {{16, 20, 24}, 20, 1, {0.2, 0.1, 0.05}, 3.0},
    [FT_VALIDATE_QUICK] = {{32, 40, 50}, 32, 3, {0.2, 0.1, 0.05}, 3.0},
    [FT_VALIDATE_FULL] = {{64, 96, 144}, 96, 4, {0.2, 0.1, 0.05}, 3.0},
};

ft_status ft_validate_convergence(const ft_validate_options *o, ft_validate_convergence_result *r,
                                  ft_error *err)
{
    conv_plan p;
    FT_VAL_PLAN_OF(conv_plans, o->level, &p);
    memset(r, 0, sizeof *r);
    ft_status ost = ft_val_options_check(o, err);
    if (ost != FT_OK)
        return ost;
    r->alpha_deg = 45.0;
    r->freq_hz = 200.0;
    r->grid_time = p.grid_time;
    ft_val_flap_setup su[6];
    double total = 0.0;
    for (int g = 0; g < 3; g++) {
        su[g] = (ft_val_flap_setup){45.0, 200.0, p.grid[g], p.box, 0.2, 0.0, p.cycles};
        su[3 + g] = (ft_val_flap_setup){45.0, 200.0, p.grid_time, p.box, 0.2, p.cfl[g], p.cycles};
        r->grid[g] = p.grid[g];
        r->dx[g] = p.box / p.grid[g];
        r->cfl[g] = p.cfl[g];
    }
    for (int i = 0; i < 6; i++)
        total += ft_val_flap_work(&su[i]);
    ft_val_case vc;
    ft_val_case_begin(&vc, o, "convergence", 6, total);
    ft_status st = FT_OK;
    for (int i = 0; i < 6 && st == FT_OK; i++) {
        if (i < 3)
            ft_val_case_run(&vc, i, ft_val_flap_work(&su[i]), "grid %d^3", su[i].n);
        else
            ft_val_case_run(&vc, i, ft_val_flap_work(&su[i]), "%d^3, tip CFL %g", su[i].n,
                            su[i].cfl_tip);
        st = ft_val_flap_run(&vc, &su[i], i < 3 ? &r->space[i] : &r->time[i - 3], err);
        ft_val_case_run_done(&vc);
    }
    if (st != FT_OK)
        return st;
    double h[3], f[3], ht[3], ft[3];
    for (int g = 0; g < 3; g++) {
        h[g] = r->dx[g];
        f[g] = r->space[g].lift_N;
        ht[g] = r->time[g].dt_fixed;
        ft[g] = r->time[g].lift_N;
    }
    ft_error e2;
    ft_richardson(h, f, &r->order_space, &r->lift_extrap_space, &e2);
    ft_richardson(ht, ft, &r->order_time, &r->lift_extrap_time, &e2);
    const char *s44 = "dissertation 4.4; Roache 1998 (GCI)";
    char q[FT_VALIDATE_LABEL];
    /* smoke level (16^3 to 24^3, one cycle): the orders are not yet
     * asymptotic (measured: no monotone sequence in dx, order 3.3 in dt);
     * it checks the signs and the time-step sensitivity only */
    const int smoke = o->level == FT_VALIDATE_SMOKE;
    snprintf(q, sizeof q, "observed order, grids %d/%d/%d", p.grid[0], p.grid[1], p.grid[2]);
    if (!smoke)
        ft_validate_add_check(&r->checks, FT_CHECK_ABSOLUTE, q,
                              "volume penalization: first order (Angot et al. 1999)", 1.0,
                              r->order_space, 0.75);
    else
        ft_validate_add_check(&r->checks, FT_CHECK_ABOVE, "smallest mean lift of the three grids",
                              "lift up", 0.0, fmin(f[0], fmin(f[1], f[2])), 0.0);
    /* publication criterion, full level only: the finest grid within 10 %
     * of its Richardson limit (the quick grids are 28 % off, measured) */
    snprintf(q, sizeof q, "mean lift %d^3 vs Richardson limit", p.grid[2]);
    if (o->level == FT_VALIDATE_FULL)
        ft_validate_add_check(&r->checks, FT_CHECK_RELATIVE, q, s44, r->lift_extrap_space, f[2],
                              0.10);
    snprintf(q, sizeof q, "observed order in dt, %d^3, tip CFL 0.2/0.1/0.05", p.grid_time);
    if (!smoke)
        ft_validate_add_check(&r->checks, FT_CHECK_ABSOLUTE, q, "AB2: second order", 2.0,
                              r->order_time, 0.5);
    snprintf(q, sizeof q, "mean lift tip CFL 0.2 vs dt limit, %d^3", p.grid_time);
    ft_validate_add_check(&r->checks, FT_CHECK_RELATIVE, q, s44, r->lift_extrap_time, ft[0], 0.02);
    r->seconds = ft_val_case_elapsed(&vc);
    return FT_OK;
}
