/* Private unit on purpose (src/cfd/levels_impl.h): the multi-level model of
 * flaptrim/cfd_levels.h on a manufactured problem of known convergence
 * order. Each level's "CFD" is the QS model with a grid and penalization
 * error put on every load of every phase,
 *   F_l = F_QS (1 + A (Δx_l/Δx_0)^p + B (Δx_l/Δx_0)^(p+1) + E √(C_η,l/C_η,0)),
 * so the exact limit (Δx → 0, C_η → 0) is the QS loads. The machinery must
 * plan the levels' grids and C_η by its rule, recover p, extrapolate the
 * cycle means and the per-phase loads to the limit, bound the remaining
 * error by its error bar, and fall back to the finest grid when the
 * sequence is not convergent. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <cmocka.h>

#include "cfd/levels_impl.h"
#include "fixtures.h"
#include "flaptrim/cfd_domain.h"
#include "flaptrim/qs.h"

typedef struct {
    double p, A, B, E;  /* the manufactured error                      */
    int oscillate;      /* alternate the sign of A by level            */
    int made;           /* levels made so far                          */
    double dx0, c_eta0; /* the coarsest level's                        */
    double leak;        /* cfd.leak of the run (0: c_eta as given)     */
    int n[FT_CFD_LEVELS_MAX + 1][3];
    double c_eta[FT_CFD_LEVELS_MAX + 1];
    char checkpoint[FT_CFD_LEVELS_MAX + 1][FT_CFD_PATH_MAX];
    int fields[FT_CFD_LEVELS_MAX + 1];
    const ft_qs_options *qs;
} manufactured;

typedef struct {
    ft_aero_model *qs;
    double factor; /* 1 + the level's error */
} level_model;

static ft_status level_evaluate(void *state, const ft_aero_input *in, ft_cycle_loads *L,
                                ft_error *err)
{
    level_model *m = state;
    ft_status st = ft_aero_evaluate(m->qs, in->vehicle, in->flight, in->kinematics, L, err);
    for (int i = 0; st == FT_OK && i < L->n; i++) {
        for (int s = 0; s < FT_NWINGS; s++)
            for (int c = 0; c < 3; c++) {
                L->wing[s][i].F_w[c] *= m->factor;
                L->wing[s][i].M_w[c] *= m->factor;
            }
        for (int c = 0; c < 3; c++) {
            L->body[i].F_b[c] *= m->factor;
            L->body[i].M_cg[c] *= m->factor;
        }
    }
    return st;
}

static void level_destroy(void *state)
{
    level_model *m = state;
    ft_aero_destroy(&m->qs);
    test_free(m);
}

static const ft_aero_model_type level_type = {"manufactured", level_evaluate, level_destroy, 0};

static double spacing(const ft_cfd_options *o)
{
    return fmax(o->box[0] / o->n[0], fmax(o->box[1] / o->n[1], o->box[2] / o->n[2]));
}

/* The factory: called once with the unplanned options (the probe at create,
 * grid 0 0 0), then once per level with that level's planned options. */
static ft_status make_level(void *ctx, const ft_cfd_options *o, ft_aero_model **out,
                            ft_error *err)
{
    manufactured *mf = ctx;
    double factor = 1.0;
    if (o->n[0] > 0) {
        int l = mf->made++;
        memcpy(mf->n[l], o->n, sizeof o->n);
        mf->c_eta[l] = o->c_eta;
        snprintf(mf->checkpoint[l], sizeof mf->checkpoint[l], "%s", o->checkpoint_path);
        mf->fields[l] = o->fields_dir[0] != '\0';
        double h = spacing(o);
        if (l == 0) {
            mf->dx0 = h;
            mf->c_eta0 = o->c_eta;
        }
        double x = h / mf->dx0, A = mf->oscillate && l % 2 ? -mf->A : mf->A;
        factor = 1.0 + A * pow(x, mf->p) + mf->B * pow(x, mf->p + 1.0) +
                 mf->E * sqrt(o->c_eta / mf->c_eta0);
    }
    level_model *m = test_calloc(1, sizeof *m);
    m->factor = factor;
    ft_status st = ft_qs_create(mf->qs, &m->qs, err);
    if (st != FT_OK) {
        test_free(m);
        return st;
    }
    return ft_aero_create(&level_type, m, out, err);
}

typedef struct {
    fixture fx;
    ft_cycle_loads *exact, *got;
    const ft_cfd_levels_result *res;
    ft_aero_model *model;
} run_state;

/* Evaluate the levels model of `mf` on the baseline hover kinematics, and
 * the exact (QS) loads beside it. */
static void run_levels(manufactured *mf, int levels, double ratio, ft_eta_rule rule,
                       run_state *rs)
{
    memset(rs, 0, sizeof *rs);
    assert_int_equal(fixture_baseline(&rs->fx), 0);
    mf->qs = &rs->fx.c.qs;
    ft_error err;
    ft_cfd_options o;
    ft_cfd_options_default(&o);
    o.points_per_chord = 2.0; /* only the planned grid is used: keep it small */
    snprintf(o.checkpoint_path, sizeof o.checkpoint_path, "/tmp/levels_ck.h5");
    snprintf(o.fields_dir, sizeof o.fields_dir, "/tmp/levels_fields");
    o.n_field_phases = 4;
    o.leak = mf->leak;
    ft_cfd_levels_options lo;
    ft_cfd_levels_options_default(&lo);
    lo.levels = levels;
    lo.ratio = ratio;
    lo.eta_rule = rule;
    assert_int_equal(ft_cfd_levels_create_with(&o, &lo, make_level, mf, &rs->model, &err), FT_OK);
    const int n = 64;
    assert_int_equal(ft_cycle_loads_create(n, &rs->got, &err), FT_OK);
    assert_int_equal(ft_cycle_loads_create(n, &rs->exact, &err), FT_OK);
    for (int i = 0; i < n; i++)
        rs->got->phase[i] = rs->exact->phase[i] = (double)i / n;
    const ft_case *c = &rs->fx.c;
    assert_int_equal(ft_aero_evaluate(rs->model, &rs->fx.vehicle, &c->flight, &c->kinematics,
                                      rs->got, &err),
                     FT_OK);
    ft_aero_model *qs = NULL;
    assert_int_equal(ft_qs_create(&c->qs, &qs, &err), FT_OK);
    assert_int_equal(ft_aero_evaluate(qs, &rs->fx.vehicle, &c->flight, &c->kinematics,
                                      rs->exact, &err),
                     FT_OK);
    ft_aero_destroy(&qs);
    rs->res = ft_cfd_levels_last(rs->model);
    assert_non_null(rs->res);
}

static void run_free(run_state *rs)
{
    ft_aero_destroy(&rs->model);
    ft_cycle_loads_destroy(&rs->got);
    ft_cycle_loads_destroy(&rs->exact);
}

/* Body-frame force of both wings and the body at phase i, component c. */
static double total_force(const ft_cycle_loads *L, int i, int c)
{
    return L->wing[0][i].F_b[c] + L->wing[1][i].F_b[c] + L->body[i].F_b[c];
}

/* Largest per-phase difference of the total force from the exact loads,
 * relative to the largest exact force component. */
static double phase_error(const run_state *rs)
{
    double worst = 0.0, scale = 0.0;
    for (int i = 0; i < rs->exact->n; i++)
        for (int c = 0; c < 3; c++) {
            double e = total_force(rs->exact, i, c);
            worst = fmax(worst, fabs(total_force(rs->got, i, c) - e));
            scale = fmax(scale, fabs(e));
        }
    return worst / scale;
}

enum { Q_LIFT = 7 };

/* A pure first-order error: the levels' grids are n0 r^l, the observed
 * order is 1 and the extrapolated lift, and every phase's loads, are the
 * exact ones to round-off (the three-grid algebra is exact for a single
 * power; 1e-9 allows the fixed-point iteration's tolerance). */
static void test_first_order_three_levels(void **state)
{
    (void)state;
    manufactured mf = {.p = 1.0, .A = 0.3};
    run_state rs;
    run_levels(&mf, 3, 1.5, FT_ETA_FIXED, &rs);
    assert_int_equal(mf.made, 3);
    for (int l = 1; l < 3; l++)
        for (int a = 0; a < 3; a++)
            assert_int_equal(mf.n[l][a] * 4, mf.n[0][a] * (l == 1 ? 6 : 9));
    const ft_rich_result *lift = &rs.res->q[Q_LIFT];
    assert_int_equal(lift->status, FT_RICH_THREE_GRID);
    assert_true(fabs(lift->order - 1.0) < 1e-6);
    double L_exact = rs.res->mean[2][Q_LIFT] / (1.0 + 0.3 * pow(1.0 / 2.25, 1.0));
    assert_true(rel_diff(lift->value, L_exact, 0.0) < 1e-9);
    assert_true(rs.res->extrapolated);
    assert_true(phase_error(&rs) < 1e-9);
    run_free(&rs);
}

/* A second-order term beside the first: the observed order drifts from 1
 * and the extrapolation leaves an error of order B h^2; it must be well
 * below the finest grid's error, and the error bar (Celik's GCI, F_s 1.25)
 * must cover it. */
static void test_higher_order_term_covered(void **state)
{
    (void)state;
    manufactured mf = {.p = 1.0, .A = 0.3, .B = 0.1};
    run_state rs;
    run_levels(&mf, 3, 1.5, FT_ETA_FIXED, &rs);
    const ft_rich_result *lift = &rs.res->q[Q_LIFT];
    assert_int_equal(lift->status, FT_RICH_THREE_GRID);
    double x = 1.0 / 2.25;
    double L_exact = rs.res->mean[2][Q_LIFT] / (1.0 + 0.3 * x + 0.1 * x * x);
    double fine_err = fabs(rs.res->mean[2][Q_LIFT] - L_exact);
    double ext_err = fabs(lift->value - L_exact);
    assert_true(ext_err < 0.25 * fine_err);
    assert_true(ext_err <= lift->error_bar);
    assert_true(phase_error(&rs) < 0.25 * 0.3 * x);
    run_free(&rs);
}

/* The penalization rules: C_η,l = C_η (Δx_l/Δx_0)^k, k = 0 (fixed), 2
 * (k_eta), 1 (linear), to round-off. With an error E √C_η beside the grid
 * error, k_eta makes the whole error first order and the extrapolation
 * exact; the fixed rule converges to the limit at the coarsest C_η, off by
 * E (the property that docs/validation.md measures on the hover). */
static void test_penalization_rules(void **state)
{
    (void)state;
    const ft_eta_rule rules[3] = {FT_ETA_FIXED, FT_ETA_K_ETA, FT_ETA_LINEAR};
    const double k[3] = {0.0, 2.0, 1.0};
    for (int r = 0; r < 3; r++) {
        manufactured mf = {.p = 1.0, .A = 0.2, .E = 0.05};
        run_state rs;
        run_levels(&mf, 3, 2.0, rules[r], &rs);
        for (int l = 0; l < 3; l++) {
            double want = mf.c_eta[0] * pow(rs.res->dx[l] / rs.res->dx[0], k[r]);
            assert_true(rel_diff(mf.c_eta[l], want, 0.0) < 1e-12);
            assert_true(rel_diff(rs.res->c_eta[l], want, 0.0) < 1e-12);
        }
        const ft_rich_result *lift = &rs.res->q[Q_LIFT];
        double x = 0.25;
        double err_fine = 0.2 * x + 0.05 * pow(x, k[r] / 2.0);
        double L_exact = rs.res->mean[2][Q_LIFT] / (1.0 + err_fine);
        if (rules[r] == FT_ETA_K_ETA) {
            assert_true(rel_diff(lift->value, L_exact, 0.0) < 1e-9);
        } else if (rules[r] == FT_ETA_FIXED) {
            /* limit = exact (1 + E): the grid error goes, the penalization stays */
            assert_true(rel_diff(lift->value, L_exact * 1.05, 0.0) < 1e-9);
        } else {
            /* errors of order 1 (grid) and 1/2 (√C_η ∝ √Δx) of one sign:
             * with r = 2 the ratio of successive differences is a weighted
             * mean of 2^1 and 2^(1/2), so the observed order lies strictly
             * between 1/2 and 1, inside the band: an extrapolation */
            assert_int_equal(lift->status, FT_RICH_THREE_GRID);
            assert_true(lift->order > 0.5 && lift->order < 1.0);
        }
        run_free(&rs);
    }
}

/* Levels that oscillate are not a convergent sequence: the finest grid's
 * loads are returned (not an extrapolation) and the error bar is the
 * coarse-to-fine spread. */
static void test_oscillating_falls_back(void **state)
{
    (void)state;
    manufactured mf = {.p = 1.0, .A = 0.3, .oscillate = 1};
    run_state rs;
    run_levels(&mf, 3, 1.5, FT_ETA_FIXED, &rs);
    const ft_rich_result *lift = &rs.res->q[Q_LIFT];
    assert_false(rs.res->extrapolated);
    assert_true(isnan(rs.res->history_order));
    assert_true(rel_diff(lift->value, rs.res->mean[2][Q_LIFT], 0.0) < 1e-15);
    assert_true(lift->error_bar > 0.0);
    /* the returned loads are the finest level's */
    double x = 1.0 / 2.25;
    for (int i = 0; i < rs.got->n; i++)
        assert_true(rel_diff(total_force(rs.got, i, 2), total_force(rs.exact, i, 2) * (1.0 + 0.3 * x),
                             1e-12) < 1e-12);
    run_free(&rs);
}

/* Two levels: the formal order (1) with Roache's safety factor 3; each
 * level its own checkpoint PATH.L<l>, fields from the finest only. */
static void test_two_levels_paths(void **state)
{
    (void)state;
    manufactured mf = {.p = 1.0, .A = 0.3};
    run_state rs;
    run_levels(&mf, 2, 2.0, FT_ETA_FIXED, &rs);
    assert_int_equal(mf.made, 2);
    assert_string_equal(mf.checkpoint[0], "/tmp/levels_ck.h5.L0");
    assert_string_equal(mf.checkpoint[1], "/tmp/levels_ck.h5.L1");
    assert_false(mf.fields[0]);
    assert_true(mf.fields[1]);
    const ft_rich_result *lift = &rs.res->q[Q_LIFT];
    assert_int_equal(lift->status, FT_RICH_TWO_GRID);
    assert_true(fabs(lift->order - 1.0) < 1e-12);
    assert_true(phase_error(&rs) < 1e-9);
    /* U = F_s |φ1 − φ2| / (r^p − 1), F_s = 3 */
    double d = fabs(rs.res->mean[1][Q_LIFT] - rs.res->mean[0][Q_LIFT]);
    assert_true(rel_diff(lift->error_bar, 3.0 * d / (2.0 - 1.0), 0.0) < 1e-9);
    run_free(&rs);
}

/* cfd.leak: the coarsest level's C_η is the one whose leak estimate is
 * cfd.leak (flaptrim/cfd_domain.h), the finer ones follow the rule from
 * it, to round-off; the reported C_η are those the levels ran with. */
static void test_leak_sets_c_eta(void **state)
{
    (void)state;
    const ft_eta_rule rules[2] = {FT_ETA_K_ETA, FT_ETA_FIXED};
    const double k[2] = {2.0, 0.0};
    for (int r = 0; r < 2; r++) {
        manufactured mf = {.p = 1.0, .A = 0.2, .leak = 0.01};
        run_state rs;
        run_levels(&mf, 2, 1.5, rules[r], &rs);
        ft_cfd_options o;
        ft_cfd_options_default(&o);
        memcpy(o.box, rs.res->box, sizeof o.box);
        memcpy(o.n, rs.res->n[0], sizeof o.n);
        o.c_eta = mf.c_eta[0];
        const ft_case *c = &rs.fx.c;
        double w = ft_cfd_leak_estimate(&o, &rs.fx.vehicle, &c->kinematics, c->flight.speed, NULL);
        assert_true(rel_diff(w, 0.01, 0.0) < 1e-12);
        assert_true(mf.c_eta[0] < 0.002); /* not the default c_eta */
        double want = mf.c_eta[0] * pow(rs.res->dx[1] / rs.res->dx[0], k[r]);
        assert_true(rel_diff(mf.c_eta[1], want, 0.0) < 1e-12);
        for (int l = 0; l < 2; l++)
            assert_true(rs.res->c_eta[l] == mf.c_eta[l]);
        run_free(&rs);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_first_order_three_levels),
        cmocka_unit_test(test_higher_order_term_covered),
        cmocka_unit_test(test_penalization_rules),
        cmocka_unit_test(test_leak_sets_c_eta),
        cmocka_unit_test(test_oscillating_falls_back),
        cmocka_unit_test(test_two_levels_paths),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
