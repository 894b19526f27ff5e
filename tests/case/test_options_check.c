/* Private units on purpose (case/case_keys.h); otherwise the public API.
 * Tests of the modules' option checks (ft_*_options_check) and of the
 * defaults' one home, the key table (case/case_keys.c).
 *
 * Each check takes its defaults and every value on a closed limit, and
 * refuses a value on an open limit or just beyond a closed one, naming the
 * field by its case-file key in err->key and in the message. The entry
 * points (create, solve) and ft_case_check refuse through the same check.
 * Exact comparisons throughout: the limits are integers, 0, 1 or the next
 * double past them (nextafter), so no tolerance applies. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case/case_keys.h"
#include "flaptrim/case.h"
#include "flaptrim/cfd_levels.h"
#include "flaptrim/cfd_masks.h"
#include "flaptrim/cfd_model.h"
#include "flaptrim/couple.h"
#include "flaptrim/qs.h"
#include "flaptrim/trim.h"

/* `st` is a refusal (FT_ERANGE or, for enums, FT_EINVAL) of `key`, whose
 * first field the message names. */
static void refused(ft_status st, const ft_error *e, ft_status code, const char *key)
{
    if (st != code)
        fail_msg("%s: status %s, expected %s (%s)", key, ft_status_name(st),
                 ft_status_name(code), e->message);
    assert_string_equal(e->key, key);
    char first[64];
    snprintf(first, sizeof first, "%.*s", (int)strcspn(key, "|"), key);
    if (first[0] && !strstr(e->message, first))
        fail_msg("message '%s' does not name %s", e->message, first);
}

/* Just beyond the closed bound `b` on the side of `toward`. */
static double beyond(double b, double toward) { return nextafter(b, toward); }

/* ---- trim ------------------------------------------------------------------ */

#define TRIM_REFUSES(field, value, code, key)                                  \
    do {                                                                       \
        ft_trim_options t_;                                                    \
        ft_trim_options_default(&t_);                                          \
        t_.field = (value);                                                    \
        refused(ft_trim_options_check(&t_, &err), &err, (code), (key));        \
    } while (0)

static void test_trim_check(void **state)
{
    (void)state;
    ft_error err;
    ft_trim_options t;
    ft_trim_options_default(&t);
    assert_int_equal(ft_trim_options_check(&t, &err), FT_OK);
    t.samples = 1;
    t.max_iterations = FT_TRIM_MAX_HISTORY - 1;
    assert_int_equal(ft_trim_options_check(&t, &err), FT_OK);
    TRIM_REFUSES(samples, 0, FT_ERANGE, "samples");
    TRIM_REFUSES(max_iterations, 0, FT_ERANGE, "max_iterations");
    TRIM_REFUSES(max_iterations, FT_TRIM_MAX_HISTORY, FT_ERANGE, "max_iterations");
    TRIM_REFUSES(tolerance, 0.0, FT_ERANGE, "tolerance");
    TRIM_REFUSES(tolerance, NAN, FT_ERANGE, "tolerance");
    TRIM_REFUSES(fd_step, 0.0, FT_ERANGE, "fd_step");
    TRIM_REFUSES(max_step, 0.0, FT_ERANGE, "max_step");
    TRIM_REFUSES(phi_sum_limit, 0.0, FT_ERANGE, "phi_sum_limit");
    TRIM_REFUSES(beta_limit, -1.0, FT_ERANGE, "beta_limit");
    TRIM_REFUSES(body_pitch_limit, 0.0, FT_ERANGE, "body_pitch_limit");
    TRIM_REFUSES(equations, FT_TRIM_EQ_COUNT, FT_EINVAL, "equations");
}

/* ft_trim_solve and ft_trim_jacobian refuse through the check. */
static void test_trim_entry_points(void **state)
{
    (void)state;
    ft_case c;
    ft_case_default(&c);
    ft_error err;
    ft_vehicle veh;
    assert_int_equal(ft_vehicle_init(&c.vehicle, &veh, &err), FT_OK);
    ft_aero_model *m = NULL;
    assert_int_equal(ft_qs_create(&c.qs, &m, &err), FT_OK);
    ft_trim_result *res = calloc(1, sizeof *res);
    assert_non_null(res);
    c.trim.fd_step = 0.0;
    refused(ft_trim_solve(m, &veh, &c.flight, &c.kinematics, &c.trim, res, &err), &err,
            FT_ERANGE, "fd_step");
    assert_int_equal(res->status, FT_ERANGE);
    refused(ft_trim_jacobian(m, &veh, &c.flight, &c.kinematics, &c.trim, res, &err), &err,
            FT_ERANGE, "fd_step");
    free(res);
    ft_aero_destroy(&m);
}

/* ---- qs ---------------------------------------------------------------------- */

static void test_qs_check(void **state)
{
    (void)state;
    ft_error err;
    ft_qs_options q;
    ft_qs_options_default(&q);
    assert_int_equal(ft_qs_options_check(&q, &err), FT_OK);
    q.strips = 1000;
    assert_int_equal(ft_qs_options_check(&q, &err), FT_OK);
    q.strips = 1001;
    refused(ft_qs_options_check(&q, &err), &err, FT_ERANGE, "strips");
    q.strips = 0;
    refused(ft_qs_options_check(&q, &err), &err, FT_ERANGE, "strips");
    ft_aero_model *m = NULL;
    refused(ft_qs_create(&q, &m, &err), &err, FT_ERANGE, "strips");
    assert_null(m);
    ft_qs_options_default(&q);
    q.induced_factor = 0.0;
    refused(ft_qs_options_check(&q, &err), &err, FT_ERANGE, "induced_factor");
    q.induced_factor = HUGE_VAL;
    refused(ft_qs_options_check(&q, &err), &err, FT_ERANGE, "induced_factor");
    ft_qs_options_default(&q);
    q.variant = FT_QS_VARIANT_COUNT;
    refused(ft_qs_options_check(&q, &err), &err, FT_EINVAL, "model");
    ft_qs_options_default(&q);
    q.inflow = (ft_inflow_model)-1;
    refused(ft_qs_options_check(&q, &err), &err, FT_EINVAL, "inflow");
}

/* ---- coupling ------------------------------------------------------------------ */

static void test_couple_check(void **state)
{
    (void)state;
    ft_error err;
    ft_coupling_options o;
    ft_coupling_options_default(&o);
    assert_int_equal(ft_coupling_options_check(&o, &err), FT_OK);
    o.opt.max_iterations = FT_COUPLE_MAX_ITERATIONS;
    o.opt.relaxation = 1.0;
    o.opt.var_tol = o.opt.force_tol = o.opt.moment_tol = o.opt.delta_tol = 0.0;
    o.external_samples = 0;
    assert_int_equal(ft_coupling_options_check(&o, &err), FT_OK);
    o.opt.max_iterations = FT_COUPLE_MAX_ITERATIONS + 1;
    refused(ft_couple_options_check(&o.opt, &err), &err, FT_ERANGE, "max_iterations");
    refused(ft_coupling_options_check(&o, &err), &err, FT_ERANGE, "max_iterations");
    o.opt.max_iterations = 0;
    refused(ft_couple_options_check(&o.opt, &err), &err, FT_ERANGE, "max_iterations");
    ft_coupling_options_default(&o);
    o.opt.relaxation = beyond(1.0, 2.0);
    refused(ft_couple_options_check(&o.opt, &err), &err, FT_ERANGE, "relaxation");
    o.opt.relaxation = 0.0;
    refused(ft_couple_options_check(&o.opt, &err), &err, FT_ERANGE, "relaxation");
    ft_coupling_options_default(&o);
    o.opt.delta_tol = beyond(0.0, -1.0);
    refused(ft_couple_options_check(&o.opt, &err), &err, FT_ERANGE, "delta_tol");
    ft_coupling_options_default(&o);
    o.opt.q_floor = 0.0;
    refused(ft_couple_options_check(&o.opt, &err), &err, FT_ERANGE, "q_floor");
    ft_coupling_options_default(&o);
    o.opt.qref = FT_QREF_COUNT;
    refused(ft_couple_options_check(&o.opt, &err), &err, FT_EINVAL, "q_ref");
    ft_coupling_options_default(&o);
    o.command_timeout = 0.0;
    refused(ft_coupling_options_check(&o, &err), &err, FT_ERANGE, "command_timeout");
    ft_coupling_options_default(&o);
    o.external_samples = -1;
    refused(ft_coupling_options_check(&o, &err), &err, FT_ERANGE, "external_samples");
    ft_coupling_options_default(&o);
    o.hf_jacobian_step = 0.0;
    refused(ft_coupling_options_check(&o, &err), &err, FT_ERANGE, "hf_jacobian_step");
    ft_coupling_options_default(&o);
    o.solver = FT_HF_COUNT;
    refused(ft_coupling_options_check(&o, &err), &err, FT_EINVAL, "solver");
}

/* ---- cfd ----------------------------------------------------------------------- */

#define CFD_REFUSES(field, value, key)                                         \
    do {                                                                       \
        ft_cfd_options o_;                                                     \
        ft_cfd_options_default(&o_);                                           \
        o_.field = (value);                                                    \
        refused(ft_cfd_options_check(&o_, &err), &err, FT_ERANGE, (key));      \
    } while (0)

static void test_cfd_check(void **state)
{
    (void)state;
    ft_error err;
    ft_cfd_options o;
    ft_cfd_options_default(&o);
    assert_int_equal(ft_cfd_options_check(&o, &err), FT_OK);
    /* the plate the validation cases draw (ft_cfd_wing_default_mask) is
     * the table's default plate */
    double t, h;
    ft_cfd_wing_default_mask(0.25, &t, &h);
    assert_true(t == o.mask_thickness * 0.25);
    assert_true(h == o.mask_smoothing * 0.25);
    o.n[1] = 8;
    o.clearance = 0.0;
    o.min_cycles = o.max_cycles = 1;
    o.warm_start = 0;
    o.warm_min_cycles = 0; /* not used, not checked */
    o.n_field_phases = FT_CFD_FIELD_PHASES_MAX;
    for (int i = 0; i < o.n_field_phases; i++)
        o.field_phases[i] = beyond(1.0, 0.0) - i * 0.01;
    assert_int_equal(ft_cfd_options_check(&o, &err), FT_OK);
    CFD_REFUSES(points_per_chord, 0.0, "points_per_chord");
    CFD_REFUSES(clearance, beyond(0.0, -1.0), "clearance");
    CFD_REFUSES(c_eta, 0.0, "c_eta");
    CFD_REFUSES(cfl, 0.0, "cfl");
    CFD_REFUSES(mask_thickness, 0.0, "mask_thickness");
    CFD_REFUSES(mask_smoothing, beyond(0.0, -1.0), "mask_smoothing");
    CFD_REFUSES(periodic_tol, 0.0, "periodic_tol");
    CFD_REFUSES(min_cycles, 0, "min_cycles");
    CFD_REFUSES(max_cycles, 1, "max_cycles|min_cycles"); /* below the default min 2 */
    CFD_REFUSES(warm_min_cycles, 0, "warm_min_cycles");
    CFD_REFUSES(n[1], 7, "ny");
    CFD_REFUSES(box[2], beyond(0.0, -1.0), "box_z");
    CFD_REFUSES(checkpoint_every, -1, "checkpoint_every");
    CFD_REFUSES(stop_after_steps, -1, "stop_after_steps");
    CFD_REFUSES(n_field_phases, FT_CFD_FIELD_PHASES_MAX + 1, "field_phases");
    CFD_REFUSES(n_inflow_planes, -1, "inflow_planes");
    ft_cfd_options_default(&o);
    o.n_field_phases = 2;
    o.field_phases[0] = 0.5;
    o.field_phases[1] = 1.0;
    refused(ft_cfd_options_check(&o, &err), &err, FT_ERANGE, "field_phases");
    o.field_phases[1] = 0.5;
    refused(ft_cfd_options_check(&o, &err), &err, FT_ERANGE, "field_phases");
    assert_non_null(strstr(err.message, "lists 0.5 twice"));
    ft_aero_model *m = NULL;
    refused(ft_cfd_create(&o, &m, &err), &err, FT_ERANGE, "field_phases");
    assert_null(m);
    ft_cfd_options_default(&o);
    o.inflow_planes[0] = NAN;
    refused(ft_cfd_options_check(&o, &err), &err, FT_ERANGE, "inflow_planes");
}

static void test_cfd_levels_check(void **state)
{
    (void)state;
    ft_error err;
    ft_cfd_levels_options o;
    ft_cfd_levels_options_default(&o);
    assert_int_equal(ft_cfd_levels_options_check(&o, &err), FT_OK);
    o.levels = FT_CFD_LEVELS_MAX;
    o.ratio = 2.0;
    assert_int_equal(ft_cfd_levels_options_check(&o, &err), FT_OK);
    o.levels = FT_CFD_LEVELS_MAX + 1;
    refused(ft_cfd_levels_options_check(&o, &err), &err, FT_ERANGE, "levels");
    o.levels = 0;
    refused(ft_cfd_levels_options_check(&o, &err), &err, FT_ERANGE, "levels");
    ft_cfd_levels_options_default(&o);
    o.ratio = beyond(1.5, 2.0);
    refused(ft_cfd_levels_options_check(&o, &err), &err, FT_ERANGE, "level_ratio");
    ft_cfd_options cfd;
    ft_cfd_options_default(&cfd);
    ft_aero_model *m = NULL;
    refused(ft_cfd_levels_create(&cfd, &o, &m, &err), &err, FT_ERANGE, "level_ratio");
    ft_cfd_levels_options_default(&o);
    o.eta_rule = FT_ETA_RULE_COUNT;
    refused(ft_cfd_levels_options_check(&o, &err), &err, FT_EINVAL, "eta_rule");
    ft_cfd_levels_options_default(&o);
    o.rich.p_formal = 0.0;
    refused(ft_cfd_levels_options_check(&o, &err), &err, FT_ERANGE, "formal_order");
    ft_cfd_levels_options_default(&o);
    o.rich.p_hi = o.rich.p_lo;
    refused(ft_cfd_levels_options_check(&o, &err), &err, FT_ERANGE, "");
    assert_non_null(strstr(err.message, "p_lo < p_hi"));
}

/* ---- the case ------------------------------------------------------------------ */

/* ft_case_check runs every module's check and blames the key it names:
 * a value the key table cannot refuse alone (a phase listed twice) and
 * values set in code, around the table. */
static void test_case_runs_module_checks(void **state)
{
    (void)state;
    ft_error err;
    ft_case c;
    ft_case_default(&c);
    assert_int_equal(ft_case_check(&c, &err), FT_OK);
    assert_int_equal(ft_case_set(&c, "cfd.field_phases=0.25, 0.5, 0.25", &err), FT_ERANGE);
    assert_string_equal(err.key, "cfd.field_phases");
    assert_string_equal(err.file, "--set");
    assert_non_null(strstr(err.message, "--set cfd.field_phases: field_phases lists 0.25 twice"));
    ft_case_default(&c);
    c.trim.samples = 0;
    refused(ft_case_check(&c, &err), &err, FT_ERANGE, "trim.samples");
    ft_case_default(&c);
    c.qs.strips = 0;
    refused(ft_case_check(&c, &err), &err, FT_ERANGE, "qs.strips");
    ft_case_default(&c);
    c.coupling.opt.q_floor = 0.0;
    refused(ft_case_check(&c, &err), &err, FT_ERANGE, "coupling.q_floor");
    ft_case_default(&c);
    c.cfd_levels.ratio = 1.75;
    refused(ft_case_check(&c, &err), &err, FT_ERANGE, "cfd.level_ratio");
    assert_non_null(strstr(err.message, "level_ratio = 1.75: the levels refine by 1.5 or 2"));
    ft_case_default(&c);
    assert_int_equal(ft_case_set(&c, "cfd.min_cycles=6", &err), FT_ERANGE);
    assert_string_equal(err.key, "cfd.min_cycles"); /* the key that was set */
    assert_non_null(strstr(err.message, "max_cycles (4) must be at least min_cycles (6)"));
}

/* The key table's ranges lie inside the modules' checks: both ends of every
 * number and integer key of a module's options pass every check (rules
 * across two fields, named "a|b", aside), so a case the table accepts is
 * one its modules run. */
static ft_status module_checks(const ft_case *c, ft_error *err)
{
    ft_status st = ft_qs_options_check(&c->qs, err);
    if (st == FT_OK)
        st = ft_trim_options_check(&c->trim, err);
    if (st == FT_OK)
        st = ft_cfd_options_check(&c->cfd, err);
    if (st == FT_OK)
        st = ft_cfd_levels_options_check(&c->cfd_levels, err);
    if (st == FT_OK)
        st = ft_coupling_options_check(&c->coupling, err);
    return st;
}

static void test_table_ranges_pass_checks(void **state)
{
    (void)state;
    const size_t from = offsetof(ft_case, qs), to = offsetof(ft_case, output);
    assert_true(offsetof(ft_case, trim) > from && offsetof(ft_case, coupling) < to);
    int tried = 0;
    for (int i = 0; i < ft_case_keys_size(); i++) {
        const ft_case_key *k = ft_case_keys_at(i);
        if (k->scope != FT_SCOPE_CASE || k->offset < from || k->offset >= to ||
            (k->type != FT_KEY_NUMBER && k->type != FT_KEY_INTEGER))
            continue;
        for (int end = 0; end < 2; end++) {
            double v = end ? k->max : k->min;
            if (k->open & (end ? FT_HI_OPEN : FT_LO_OPEN))
                v = nextafter(v, end ? -HUGE_VAL : HUGE_VAL);
            if (k->type == FT_KEY_INTEGER)
                v = end ? floor(v) : ceil(v);
            ft_case c;
            ft_case_default(&c);
            void *field = (char *)&c + k->offset;
            if (k->type == FT_KEY_NUMBER)
                *(double *)field = v;
            else
                *(int *)field = (int)v;
            ft_error err;
            ft_error_clear(&err);
            ft_status st = module_checks(&c, &err);
            if (st != FT_OK && !strchr(err.key, '|'))
                fail_msg("%s.%s = %.17g (table range %s) is refused: %s", k->info.section,
                         k->info.key, v, k->info.range_text, err.message);
            tried++;
        }
    }
    assert_true(tried >= 2 * 40);
}

/* The modules' defaults are the key table's: each struct equals that part
 * of ft_case_keys_defaults, field for field, and ft_case_default adds only
 * what no key sets. */
static void test_defaults_from_table(void **state)
{
    (void)state;
    ft_case t, c;
    ft_case_keys_defaults(&t);
    ft_case_default(&c);
    ft_trim_options trim;
    ft_qs_options qs;
    ft_coupling_options cp;
    ft_couple_options co;
    ft_cfd_options cfd;
    ft_cfd_levels_options lv;
    ft_trim_options_default(&trim);
    ft_qs_options_default(&qs);
    ft_coupling_options_default(&cp);
    ft_couple_options_default(&co);
    ft_cfd_options_default(&cfd);
    ft_cfd_levels_options_default(&lv);
    assert_memory_equal(&trim, &t.trim, sizeof trim);
    assert_memory_equal(&qs, &t.qs, sizeof qs);
    assert_memory_equal(&cp, &t.coupling, sizeof cp);
    assert_memory_equal(&co, &t.coupling.opt, sizeof co);
    assert_memory_equal(&trim, &c.trim, sizeof trim);
    assert_memory_equal(&cfd, &c.cfd, sizeof cfd);
    assert_memory_equal(&lv, &c.cfd_levels, sizeof lv);
    /* what no key sets: the CG placed by the box, the order band */
    assert_true(cfd.origin[0] < 0.0 && cfd.origin[1] < 0.0 && cfd.origin[2] < 0.0);
    assert_true(lv.rich.p_lo > 0.0 && lv.rich.p_hi > lv.rich.p_lo);
    /* the rest of the case is the table's */
    c.cfd = t.cfd;
    c.cfd_levels = t.cfd_levels;
    assert_memory_equal(&c, &t, sizeof c);
    /* a few values as the docs state them (docs/case-file.md) */
    assert_int_equal(trim.samples, 100);
    assert_int_equal(qs.strips, 20);
    assert_int_equal(cfd.n_inflow_planes, 1);
    assert_true(cfd.inflow_planes[0] == 0.5);
    assert_true(cp.command_timeout == 86400.0);
    assert_int_equal(c.kinematics.wing[1].n_harmonics, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_trim_check),
        cmocka_unit_test(test_trim_entry_points),
        cmocka_unit_test(test_qs_check),
        cmocka_unit_test(test_couple_check),
        cmocka_unit_test(test_cfd_check),
        cmocka_unit_test(test_cfd_levels_check),
        cmocka_unit_test(test_case_runs_module_checks),
        cmocka_unit_test(test_table_ranges_pass_checks),
        cmocka_unit_test(test_defaults_from_table),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
