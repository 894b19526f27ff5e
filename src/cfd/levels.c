/* The Navier–Stokes model on a sequence of grids (flaptrim/cfd_levels.h,
 * docs/theory.md §9, "Grid convergence and error bars"). */
#include "flaptrim/cfd_levels.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cfd/levels_impl.h"
#include "core/option_check.h"
#include "flaptrim/cfd_domain.h"
#include "aero/aero_private.h"

typedef struct {
    ft_cfd_options cfd; /* the coarsest level's */
    ft_cfd_levels_options opt;
    ft_cfd_level_factory make; /* one level's model (ft_cfd_create)   */
    void *make_ctx;
    int evaluated;             /* the last evaluation succeeded        */
    ft_aero_model *level[FT_CFD_LEVELS_MAX];
    ft_cycle_loads *loads[FT_CFD_LEVELS_MAX];
    ft_cfd_levels_result res;
} levels_state;

const char *ft_eta_rule_name(ft_eta_rule r)
{
    static const char *const names[FT_ETA_RULE_COUNT] = {"fixed", "k_eta", "linear"};
    return r >= 0 && r < FT_ETA_RULE_COUNT ? names[r] : "?";
}

const char *ft_level_quantity_name(int q)
{
    static const char *const names[FT_LEVEL_Q_COUNT] = {"Fx_N",  "Fy_N",  "Fz_N", "Mx_Nm",
                                                        "My_Nm", "Mz_Nm", "P_W",  "lift_N"};
    return q >= 0 && q < FT_LEVEL_Q_COUNT ? names[q] : "?";
}

/* 1..FT_CFD_LEVELS_MAX levels refined by 1.5 or 2, a known C_eta rule,
 * 0 < p_lo < p_hi and a positive formal order. */
ft_status ft_cfd_levels_options_check(const ft_cfd_levels_options *o, ft_error *err)
{
    if (!o)
        return ft_error_set(err, FT_EINVAL, "ft_cfd_levels_options_check: NULL options");
    ft_status st = ft_option_in("cfd", "levels", o->levels, 1.0, FT_CFD_LEVELS_MAX, 0, err);
    if (st == FT_OK && o->ratio != 1.5 && o->ratio != 2.0)
        st = ft_option_refuse(FT_ERANGE, "cfd", "level_ratio", err,
                              "level_ratio = %g: the levels refine by 1.5 or 2", o->ratio);
    if (st == FT_OK)
        st = ft_option_choice("cfd", "eta_rule", (int)o->eta_rule, FT_ETA_RULE_COUNT, err);
    if (st == FT_OK)
        st = ft_option_in("cfd", "formal_order", o->rich.p_formal, 0.0, HUGE_VAL, FT_LO_OPEN, err);
    if (st == FT_OK && !(o->rich.p_lo > 0.0 && o->rich.p_hi > o->rich.p_lo))
        st = ft_option_refuse(FT_ERANGE, "cfd", "", err, /* the band is no key */
                              "the order band needs 0 < p_lo < p_hi (got %g, %g)", o->rich.p_lo,
                              o->rich.p_hi);
    return st;
}

void ft_level_quantities(const ft_cycle_loads *L, double q[FT_LEVEL_Q_COUNT])
{
    ft_mean_loads m;
    ft_cycle_loads_mean(L, &m);
    for (int k = 0; k < 3; k++) {
        q[k] = m.F[k];
        q[3 + k] = m.M[k];
    }
    q[6] = m.power;
    q[7] = m.lift;
}

/* C_eta of a level from the coarsest one's (header comment). */
double ft_cfd_level_c_eta(const ft_cfd_levels_options *o, double c_eta, double dx0, double dx)
{
    double s = dx / dx0;
    switch (o->eta_rule) {
    case FT_ETA_K_ETA:
        return c_eta * s * s;
    case FT_ETA_LINEAR:
        return c_eta * s;
    default:
        return c_eta;
    }
}

/* Grid multiple of the coarsest level that keeps every level an integer
 * grid: 1.5^2 n = 9 n / 4. */
int ft_cfd_levels_grid_multiple(const ft_cfd_levels_options *o)
{
    if (o->ratio == 2.0)
        return 1;
    return o->levels >= 3 ? 4 : o->levels == 2 ? 2 : 1;
}

static double level_factor(double ratio, int l) { return l == 0 ? 1.0 : l == 1 ? ratio : ratio * ratio; }

static void notify(const ft_cfd_options *o, const char *text)
{
    if (!o->progress)
        return;
    ft_cfd_progress_info pi;
    memset(&pi, 0, sizeof pi);
    pi.notice = text;
    o->progress(o->progress_ctx, &pi);
}

/* Options of level l in the planned box r0 (the coarsest grid). */
static ft_status level_options(const levels_state *q, const ft_cfd_options *r0, int l,
                               ft_cfd_options *o, ft_error *err)
{
    *o = r0[0];
    double f = level_factor(q->opt.ratio, l);
    for (int a = 0; a < 3; a++) {
        double n = r0->n[a] * f;
        if (fabs(n - round(n)) > 1e-9)
            return ft_error_set(err, FT_ERANGE,
                                "cfd.nx, cfd.ny, cfd.nz: %d points along axis %c do not refine "
                                "by %g to an integer grid on level %d (with cfd.levels = %d and "
                                "cfd.level_ratio = 1.5 give multiples of %d, or 0)",
                                r0->n[a], "xyz"[a], f, l, q->opt.levels,
                                ft_cfd_levels_grid_multiple(&q->opt));
        o->n[a] = (int)round(n);
    }
    /* r0->c_eta is the coarsest level's (from cfd.leak when set, applied
     * by the caller); the finer ones follow the rule, so none applies the
     * leak again */
    double dx0 = ft_cfd_grid_dx(r0);
    o->c_eta = ft_cfd_level_c_eta(&q->opt, r0->c_eta, dx0, dx0 / f);
    o->leak = 0.0;
    /* the plate (thickness 0: 1 dx thick, dx/2 edges) refines with the
     * level by itself; each level has its own checkpoint, fields the
     * finest only */
    if (q->cfd.checkpoint_path[0]) {
        int m = snprintf(o->checkpoint_path, sizeof o->checkpoint_path, "%s.L%d",
                         q->cfd.checkpoint_path, l);
        if (m < 0 || (size_t)m >= sizeof o->checkpoint_path)
            return ft_error_set(err, FT_EINVAL, "cfd levels: checkpoint path too long");
    }
    if (l != q->opt.levels - 1) {
        o->fields_dir[0] = '\0';
        o->n_field_phases = 0;
    }
    return FT_OK;
}

/* Per phase, wing and component: the finest loads, extrapolated with p
 * when p is finite. */
static void combine(const levels_state *q, double p, ft_cycle_loads *L)
{
    int f = q->opt.levels - 1;
    const ft_cycle_loads *A = q->loads[f], *B = f > 0 ? q->loads[f - 1] : NULL;
    double h1 = q->res.dx[f], h2 = f > 0 ? q->res.dx[f - 1] : 0.0;
#define MIX(field) (isfinite(p) ? ft_gci_apply(h1, h2, A->field, B->field, p) : A->field)
    for (int i = 0; i < L->n; i++) {
        for (int s = 0; s < FT_NWINGS; s++)
            for (int c = 0; c < 3; c++) {
                L->wing[s][i].F_w[c] = MIX(wing[s][i].F_w[c]);
                L->wing[s][i].M_w[c] = MIX(wing[s][i].M_w[c]);
            }
        for (int c = 0; c < 3; c++) {
            L->body[i].F_b[c] = MIX(body[i].F_b[c]);
            L->body[i].M_cg[c] = MIX(body[i].M_cg[c]);
        }
    }
#undef MIX
}

static void drop_levels(levels_state *q)
{
    for (int l = 0; l < FT_CFD_LEVELS_MAX; l++) {
        ft_aero_destroy(&q->level[l]);
        ft_cycle_loads_destroy(&q->loads[l]);
        q->res.run[l] = NULL;
    }
}

static ft_status levels_evaluate(void *state, const ft_aero_input *in, ft_cycle_loads *L,
                                 ft_error *err)
{
    levels_state *q = state;
    drop_levels(q);
    q->evaluated = 0;
    ft_cfd_levels_result *res = &q->res;
    memset(res, 0, sizeof *res);
    res->levels = q->opt.levels;
    res->ratio = q->opt.ratio;
    res->history_order = NAN;
    ft_cfd_options r0;
    ft_cfd_clearance clear;
    ft_status st = ft_cfd_domain_resolve(&q->cfd, in->vehicle, in->kinematics,
                                         ft_cfd_levels_grid_multiple(&q->opt), &r0, &clear, err);
    if (st != FT_OK)
        return st;
    /* the coarsest level's C_eta from the plate's leak (flaptrim/cfd_domain.h) */
    ft_cfd_apply_leak(&r0, in->vehicle, in->kinematics, in->flight->speed);
    memcpy(res->box, r0.box, sizeof res->box);
    memcpy(res->origin, r0.origin, sizeof res->origin);
    for (int l = 0; l < q->opt.levels && st == FT_OK; l++) {
        ft_cfd_options o;
        st = level_options(q, &r0, l, &o, err);
        if (st != FT_OK)
            break;
        memcpy(res->n[l], o.n, sizeof o.n);
        res->dx[l] = ft_cfd_grid_dx(&o);
        res->c_eta[l] = o.c_eta;
        char line[256];
        snprintf(line, sizeof line, "level %d of %d: grid %d x %d x %d, dx = %.4g R, C_eta = %.4g T",
                 l + 1, q->opt.levels, o.n[0], o.n[1], o.n[2], res->dx[l], o.c_eta);
        notify(&q->cfd, line);
        st = q->make(q->make_ctx, &o, &q->level[l], err);
        if (st == FT_OK)
            st = ft_cycle_loads_create(L->n, &q->loads[l], err);
        if (st == FT_OK) {
            memcpy(q->loads[l]->phase, L->phase, (size_t)L->n * sizeof *L->phase);
            st = ft_aero_evaluate(q->level[l], in->vehicle, in->flight, in->kinematics,
                                  q->loads[l], err);
        }
        res->run[l] = q->level[l] ? ft_cfd_last_run(q->level[l]) : NULL;
        if (st == FT_OK)
            ft_level_quantities(q->loads[l], res->mean[l]);
        /* a level stopped by the cycle limit carries a start-up error that
         * no power law of dx describes (docs/validation.md, "Where the grid
         * sits": 4 %/cycle at c/dx 5.25 after 4 cycles), so the levels are
         * then not extrapolated (ft_rich_options.unsettled) */
        if (st == FT_OK && res->run[l] && !res->run[l]->periodic) {
            res->unsettled = 1;
            snprintf(line, sizeof line,
                     "warning: level %d of %d is not periodic after %d cycles (cfd.max_cycles); "
                     "its means still carry the start-up, so the levels are not extrapolated",
                     l + 1, q->opt.levels, res->run[l]->cycles);
            notify(&q->cfd, line);
        }
    }
    if (st != FT_OK)
        return st;
    /* finest first for ft_gci */
    int n = q->opt.levels;
    for (int k = 0; k < FT_LEVEL_Q_COUNT && st == FT_OK; k++) {
        double h[FT_RICH_MAX], phi[FT_RICH_MAX];
        for (int i = 0; i < n; i++) {
            h[i] = res->dx[n - 1 - i];
            phi[i] = res->mean[n - 1 - i][k];
        }
        /* round-off of what vanishes by symmetry: 1e-9 of W, W R, W U_ref */
        ft_rich_options ro = q->opt.rich;
        ro.unsettled = ro.unsettled || res->unsettled;
        double W = in->vehicle->weight, R = in->vehicle->wing.spec.length;
        ro.floor = 1e-9 * W * (k >= 3 && k <= 5 ? R : k == 6 ? 2.0 * R * in->kinematics->frequency : 1.0);
        st = ft_gci(n, h, phi, &ro, &res->q[k], err);
    }
    if (st != FT_OK)
        return st;
    const ft_rich_result *lift = &res->q[7];
    if (lift->status == FT_RICH_THREE_GRID || lift->status == FT_RICH_TWO_GRID) {
        res->history_order = lift->order;
        res->extrapolated = 1;
    }
    combine(q, res->history_order, L);
    q->evaluated = 1;
    return FT_OK;
}

static void levels_destroy(void *state)
{
    levels_state *q = state;
    if (!q)
        return;
    drop_levels(q);
    free(q);
}

static const ft_aero_model_type levels_type = {"cfd-levels", levels_evaluate, levels_destroy, 0};

static ft_status make_cfd(void *ctx, const ft_cfd_options *o, ft_aero_model **out,
                         ft_error *err)
{
    (void)ctx;
    return ft_cfd_create(o, out, err);
}

ft_status ft_cfd_levels_create(const ft_cfd_options *cfd, const ft_cfd_levels_options *o,
                               ft_aero_model **out, ft_error *err)
{
    return ft_cfd_levels_create_with(cfd, o, make_cfd, NULL, out, err);
}

ft_status ft_cfd_levels_create_with(const ft_cfd_options *cfd, const ft_cfd_levels_options *o,
                                    ft_cfd_level_factory make, void *make_ctx,
                                    ft_aero_model **out, ft_error *err)
{
    if (!cfd || !o || !make || !out)
        return ft_error_set(err, FT_EINVAL, "ft_cfd_levels_create: NULL argument");
    *out = NULL;
    ft_status st = ft_cfd_levels_options_check(o, err);
    if (st != FT_OK)
        return st;
    /* the level options are checked now, as each level's model will be */
    ft_aero_model *probe = NULL;
    st = make(make_ctx, cfd, &probe, err);
    ft_aero_destroy(&probe);
    if (st != FT_OK)
        return st;
    levels_state *q = calloc(1, sizeof *q);
    if (!q)
        return ft_error_set(err, FT_ENOMEM, "cfd levels: out of memory");
    q->cfd = *cfd;
    q->opt = *o;
    q->make = make;
    q->make_ctx = make_ctx;
    return ft_aero_create(&levels_type, q, out, err);
}

const ft_cfd_levels_result *ft_cfd_levels_last(const ft_aero_model *m)
{
    if (ft_aero_type_of(m) != &levels_type)
        return NULL;
    const levels_state *q = ft_aero_state_of(m);
    return q->evaluated ? &q->res : NULL;
}
