/* Uncertainty of a trim (flaptrim/trim_uncertainty.h): the first-order
 * propagation through the trim Jacobian against re-trims of a model whose
 * loads are offset by the error bar (a finite-difference check). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "fixtures.h"
#include "flaptrim/qs.h"
#include "flaptrim/trim.h"
#include "flaptrim/trim_uncertainty.h"

/* QS with a constant offset added to the body force and moment: the mean
 * loads move by exactly the offset. */
typedef struct {
    ft_aero_model *qs;
    double dF[3], dM[3];
} offset_model;

static ft_status offset_evaluate(void *state, const ft_aero_input *in, ft_cycle_loads *L,
                                 ft_error *err)
{
    offset_model *o = state;
    ft_status st = ft_aero_evaluate(o->qs, in->vehicle, in->flight, in->kinematics, L, err);
    for (int i = 0; st == FT_OK && i < L->n; i++)
        for (int c = 0; c < 3; c++) {
            L->body[i].F_b[c] += o->dF[c];
            L->body[i].M_cg[c] += o->dM[c];
        }
    return st;
}

static void offset_destroy(void *state)
{
    offset_model *o = state;
    ft_aero_destroy(&o->qs);
}

static const ft_aero_model_type offset_type = {"qs+offset", offset_evaluate, offset_destroy, 0};

static ft_trim_result base, moved; /* large: off the stack */

static void trim_with(fixture *fx, offset_model *o, ft_trim_result *r)
{
    ft_error err;
    ft_aero_model *m = NULL;
    offset_model *copy = test_malloc(sizeof *copy);
    *copy = *o;
    assert_int_equal(ft_qs_create(&fx->c.qs, &copy->qs, &err), FT_OK);
    static const ft_aero_model_type *type = &offset_type;
    /* the model owns `copy`: destroy frees the inner QS, we free copy */
    assert_int_equal(ft_aero_create(type, copy, &m, &err), FT_OK);
    assert_int_equal(ft_trim_solve(m, &fx->vehicle, &fx->c.flight, &fx->c.kinematics, &fx->c.trim,
                                   r, &err),
                     FT_OK);
    ft_aero_destroy(&m);
    test_free(copy);
}

/* Hover (phi_max, phi_off, beta against Fx, Fz, My): an error bar U on one
 * equation at a time, U = 1e-3 W (or W R), re-trimmed: |dx| equals the
 * propagated sigma to 2 % of the largest (the second-order term ~ U/W =
 * 1e-3 relative, the forward-difference Jacobian's truncation ~1 %), and all error bars together give
 * the root sum of squares of the single ones. */
static void test_against_retrim(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    offset_model zero = {0};
    trim_with(&fx, &zero, &base);
    double W = fx.vehicle.weight, R = fx.vehicle.wing.spec.length;
    const int eq[3] = {0, 2, 4};
    double single[3][FT_TRIM_MAX_UNKNOWNS];
    for (int e = 0; e < 3; e++) {
        double U[6] = {0};
        U[eq[e]] = eq[e] < 3 ? 1e-3 * W : 1e-3 * W * R;
        double sigma[FT_TRIM_MAX_UNKNOWNS], worst[FT_TRIM_MAX_UNKNOWNS];
        ft_error err;
        assert_int_equal(ft_trim_uncertainty(&base, U, sigma, worst, &err), FT_OK);
        offset_model o = {0};
        if (eq[e] < 3)
            o.dF[eq[e]] = U[eq[e]];
        else
            o.dM[eq[e] - 3] = U[eq[e]];
        trim_with(&fx, &o, &moved);
        /* the forward-difference Jacobian (step fd_step) is good to ~1 % of
         * its largest entries, not of the small cross terms: compare
         * against 2 % of the largest sigma of this error bar */
        double smax = 0.0;
        for (int i = 0; i < base.n; i++)
            smax = fmax(smax, sigma[i]);
        assert_true(smax > 0.0);
        for (int i = 0; i < base.n; i++) {
            double dx = fabs(moved.x[i] - base.x[i]) / DEG;
            single[e][i] = sigma[i];
            assert_true(fabs(sigma[i] - worst[i]) < 1e-15 * (1 + sigma[i])); /* one error bar */
            assert_true(fabs(dx - sigma[i]) <= 0.02 * smax);
        }
    }
    double U[6] = {1e-3 * W, 0, 1e-3 * W, 0, 1e-3 * W * R, 0}, sigma[6], worst[6];
    ft_error err;
    assert_int_equal(ft_trim_uncertainty(&base, U, sigma, worst, &err), FT_OK);
    for (int i = 0; i < base.n; i++) {
        double rss = 0.0, sum = 0.0;
        for (int e = 0; e < 3; e++) {
            rss += single[e][i] * single[e][i];
            sum += single[e][i];
        }
        assert_true(fabs(sigma[i] - sqrt(rss)) < 1e-12 * (1 + sigma[i]));
        assert_true(fabs(worst[i] - sum) < 1e-12 * (1 + worst[i]));
    }
}

static void test_singular(void **state)
{
    (void)state;
    ft_trim_result r;
    memset(&r, 0, sizeof r);
    r.n = 2;
    r.equation[0] = 0;
    r.equation[1] = 2;
    r.jacobian[0][0] = 1.0; /* second row zero */
    double U[6] = {1, 1, 1, 1, 1, 1}, s[2];
    ft_error err;
    assert_int_equal(ft_trim_uncertainty(&r, U, s, NULL, &err), FT_ESING);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_against_retrim),
        cmocka_unit_test(test_singular),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
