/* The C entry layer (flaptrim/capi.h): case handles, errors that say where,
 * and JSON results that carry the library's numbers exactly. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <cJSON.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "flaptrim/capi.h"
#include "flaptrim/case.h"
#include "flaptrim/qs.h"
#include "flaptrim/stability.h"
#include "flaptrim/trim.h"

#define DROSOPHILA FT_SOURCE_DIR "/examples/drosophila.ini"
#define DEG (180.0 / M_PI)

static ft_trim_result direct; /* large: off the stack */
static ft_stability_result stab;

static cJSON *parse(char *json)
{
    assert_non_null(json);
    cJSON *o = cJSON_Parse(json);
    ft_capi_free(json);
    assert_non_null(o);
    return o;
}

static double number(const cJSON *o, const char *name)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, name);
    assert_true(cJSON_IsNumber(v));
    return v->valuedouble;
}

static const cJSON *member(const cJSON *o, const char *name)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, name);
    assert_non_null(v);
    return v;
}

/* A bad --set names "--set" and the key and leaves no handle; a bad line
 * in a file names the file, the line and the key. */
static void test_errors_say_where(void **state)
{
    (void)state;
    ft_capi_case *c = (ft_capi_case *)&c; /* must be overwritten with NULL */
    ft_error err;
    const char *set[] = {"flight.speed=0.5"};
    assert_int_equal(ft_capi_case_load(DROSOPHILA, set, 1, &c, &err), FT_EUNIT);
    assert_null(c);
    assert_string_equal(err.key, "flight.speed");
    assert_non_null(strstr(err.message, "--set"));

    char path[FT_PATH_MAX];
    snprintf(path, sizeof path, "%s/test_capi_bad.ini", FT_BINARY_DIR);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs("[flight]\nspeed = 0.5 m/s\nspeeed = 1 m/s\n", f);
    fclose(f);
    assert_int_equal(ft_capi_case_load(path, NULL, 0, &c, &err), FT_EKEY);
    assert_null(c);
    assert_int_equal(err.line, 3);
    assert_non_null(strstr(err.message, path));
    assert_non_null(strstr(err.message, "speeed"));
    remove(path);

    char *json = (char *)path;
    assert_int_equal(ft_capi_qs(NULL, &json, &err), FT_EINVAL);
    assert_null(json);
    ft_capi_case_destroy(NULL);
    ft_capi_case_destroy(&c);
    ft_capi_free(NULL);
    assert_int_equal(ft_capi_error_size(), sizeof(ft_error));
}

/* The trim through the entry layer is the library's trim of the same case:
 * variables and power equal to the last bit (JSON numbers are printed so
 * they read back to the same double), the residual below the tolerance,
 * and the history table consistent with the summary: the mean of the Fz_N
 * column is the cycle mean "mean".Fz_N (the same sum of equispaced
 * samples, so within a few ulps: 1e-12 relative). */
static void test_trim_is_the_library_trim(void **state)
{
    (void)state;
    const char *set[] = {"flight.speed=0.5 m/s"};
    ft_capi_case *h = NULL;
    ft_error err;
    char *json = NULL;
    assert_int_equal(ft_capi_case_load(DROSOPHILA, set, 1, &h, &err), FT_OK);
    assert_int_equal(ft_capi_trim(h, &json, &err), FT_OK);
    cJSON *o = parse(json);

    ft_case c;
    ft_vehicle v;
    ft_aero_model *m = NULL;
    assert_int_equal(ft_case_load(DROSOPHILA, set, 1, &c, &err), FT_OK);
    assert_int_equal(ft_vehicle_init(&c.vehicle, &v, &err), FT_OK);
    assert_int_equal(ft_qs_create(&c.qs, &m, &err), FT_OK);
    assert_int_equal(ft_trim_solve(m, &v, &c.flight, &c.kinematics, &c.trim, &direct, &err), FT_OK);
    ft_aero_destroy(&m);

    assert_true(cJSON_IsTrue(member(o, "converged")));
    const cJSON *vars = member(o, "variables");
    for (int i = 0; i < direct.n; i++) {
        char name[64];
        snprintf(name, sizeof name, "%s_deg", ft_trim_var_name(direct.var[i]));
        assert_true(number(vars, name) == direct.x[i] * DEG);
    }
    assert_true(number(o, "P_W") == direct.mean.power);
    assert_true(number(o, "residual_norm") < c.trim.tolerance);
    const cJSON *jac = member(member(o, "jacobian"), "SI_per_deg");
    assert_int_equal(cJSON_GetArraySize(jac), direct.n);
    for (int i = 0; i < direct.n; i++)
        for (int j = 0; j < direct.n; j++)
            assert_true(cJSON_GetArrayItem(cJSON_GetArrayItem(jac, i), j)->valuedouble ==
                        direct.jacobian[i][j]);

    const cJSON *fz = member(member(o, "trim_history"), "Fz_N");
    assert_int_equal(cJSON_GetArraySize(fz), c.trim.samples);
    double sum = 0.0;
    const cJSON *x;
    cJSON_ArrayForEach(x, fz) sum += x->valuedouble;
    double mean = number(member(o, "mean"), "Fz_N");
    assert_true(fabs(sum / c.trim.samples - mean) <= 1e-12 * fabs(mean));
    cJSON_Delete(o);
    ft_capi_case_destroy(&h);
    assert_null(h);
}

/* The defaults (no file) through qs: the history's phases are i/n and
 * every CSV column has n values. */
static void test_qs_defaults(void **state)
{
    (void)state;
    ft_capi_case *h = NULL;
    ft_error err;
    char *json = NULL;
    assert_int_equal(ft_capi_case_load(NULL, NULL, 0, &h, &err), FT_OK);
    assert_int_equal(ft_capi_qs(h, &json, &err), FT_OK);
    cJSON *o = parse(json);
    int n = (int)number(o, "samples");
    const cJSON *hist = member(o, "qs_history");
    const cJSON *col;
    cJSON_ArrayForEach(col, hist) assert_int_equal(cJSON_GetArraySize(col), n);
    for (int i = 0; i < n; i++)
        assert_true(cJSON_GetArrayItem(member(hist, "phase"), i)->valuedouble == (double)i / n);
    assert_string_equal(member(o, "command")->valuestring, "qs");
    cJSON_Delete(o);
    ft_capi_case_destroy(&h);
}

/* A trim that cannot converge (50 m/s, far beyond the envelope) returns its
 * status with the partial result; a sweep with failing points runs (FT_OK)
 * and marks them: null trim values, converged 0, one "failures" entry each;
 * a malformed range is FT_EPARSE. */
static void test_failures_are_reported(void **state)
{
    (void)state;
    const char *fast[] = {"flight.speed=50 m/s"};
    ft_capi_case *h = NULL;
    ft_error err;
    char *json = NULL;
    assert_int_equal(ft_capi_case_load(DROSOPHILA, fast, 1, &h, &err), FT_OK);
    ft_status st = ft_capi_trim(h, &json, &err);
    assert_int_not_equal(st, FT_OK);
    assert_int_equal(err.code, st);
    cJSON *o = parse(json);
    assert_true(cJSON_IsFalse(member(o, "converged")));
    assert_true(cJSON_GetArraySize(member(o, "residual_history")) > 0);
    cJSON_Delete(o);
    ft_capi_case_destroy(&h);

    assert_int_equal(ft_capi_case_load(DROSOPHILA, NULL, 0, &h, &err), FT_OK);
    json = NULL;
    assert_int_equal(ft_capi_sweep(h, "flight.speed=0:1", &json, &err), FT_EPARSE);
    assert_null(json);
    assert_int_equal(ft_capi_sweep(h, "flight.speed=0:25:50 m/s", &json, &err), FT_OK);
    o = parse(json);
    const cJSON *t = member(o, "sweep");
    const cJSON *conv = member(t, "converged"), *phi = member(t, "phi_max_deg");
    int failed = 0;
    for (int i = 0; i < 3; i++) {
        int ok = cJSON_GetArrayItem(conv, i)->valuedouble == 1.0;
        failed += !ok;
        assert_true(ok ? cJSON_IsNumber(cJSON_GetArrayItem(phi, i))
                       : cJSON_IsNull(cJSON_GetArrayItem(phi, i)));
    }
    assert_true(cJSON_GetArrayItem(conv, 0)->valuedouble == 1.0); /* hover trims */
    assert_true(failed >= 1);                                      /* 50 m/s does not */
    assert_int_equal(cJSON_GetArraySize(member(o, "failures")), failed);
    assert_int_equal((int)number(o, "converged"), 3 - failed);
    assert_non_null(member(t, "flight.speed_m/s"));
    cJSON_Delete(o);
    ft_capi_case_destroy(&h);
}

/* The JSON text escapes what a path may hold (quote, backslash, a tab, a
 * non-ASCII letter) so that it parses back to the same string. */
static void test_text_escapes(void **state)
{
    (void)state;
    char path[FT_PATH_MAX];
    snprintf(path, sizeof path, "%s/test_capi \"q\" \\ \t \xc3\xa9.ini", FT_BINARY_DIR);
    FILE *in = fopen(DROSOPHILA, "rb"), *out = fopen(path, "wb");
    assert_non_null(in);
    assert_non_null(out);
    int ch;
    while ((ch = fgetc(in)) != EOF)
        fputc(ch, out);
    fclose(in);
    fclose(out);
    ft_capi_case *h = NULL;
    ft_error err;
    char *json = NULL;
    assert_int_equal(ft_capi_case_load(path, NULL, 0, &h, &err), FT_OK);
    assert_int_equal(ft_capi_info(h, &json, &err), FT_OK);
    cJSON *o = parse(json);
    assert_string_equal(member(o, "case")->valuestring, path);
    cJSON_Delete(o);
    ft_capi_case_destroy(&h);
    remove(path);
}

/* stability: the library's analysis of the library's trim, to the bit
 * (every derivative and every eigenvalue of the averaged system). */
static void test_stability_is_the_library_analysis(void **state)
{
    (void)state;
    ft_capi_case *h = NULL;
    ft_error err;
    char *json = NULL;
    assert_int_equal(ft_capi_case_load(DROSOPHILA, NULL, 0, &h, &err), FT_OK);
    assert_int_equal(ft_capi_stability(h, &json, &err), FT_OK);
    cJSON *o = parse(json);

    ft_case c;
    ft_vehicle v;
    ft_aero_model *m = NULL;
    ft_stability_options opt;
    ft_stability_options_default(&opt);
    assert_int_equal(ft_case_load(DROSOPHILA, NULL, 0, &c, &err), FT_OK);
    opt.samples = c.trim.samples + c.trim.samples % 2; /* as the entry layer does */
    assert_int_equal(ft_vehicle_init(&c.vehicle, &v, &err), FT_OK);
    assert_int_equal(ft_qs_create(&c.qs, &m, &err), FT_OK);
    assert_int_equal(ft_trim_solve(m, &v, &c.flight, &c.kinematics, &c.trim, &direct, &err), FT_OK);
    assert_int_equal(ft_stability_analyse(m, &v, &direct.flight, &direct.kinematics, &opt, &stab,
                                          &err),
                     FT_OK);
    ft_aero_destroy(&m);

    static const char *const load[6] = {"X", "Y", "Z", "L", "M", "N"};
    static const char *const motion[6] = {"u", "v", "w", "p", "q", "r"};
    const cJSON *der = member(o, "derivatives");
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < FT_SM_N; j++) {
            char name[8];
            snprintf(name, sizeof name, "%s_%s", load[i], motion[j]);
            assert_true(number(member(der, name), "SI") == stab.D[i][j]);
        }
    const cJSON *ev = member(o, "eigenvalues");
    assert_int_equal(cJSON_GetArraySize(ev), FT_SX_N);
    for (int i = 0; i < FT_SX_N; i++) {
        const cJSON *e = cJSON_GetArrayItem(ev, i);
        assert_true(number(e, "re_per_s") == stab.eig_re[i]);
        assert_true(number(e, "im_per_s") == stab.eig_im[i]);
    }
    assert_string_equal(member(o, "model")->valuestring, "qs");
    cJSON_Delete(o);
    ft_capi_case_destroy(&h);
}

/* optimize over alpha_mid: the optimum is trimmed (its trim residual below
 * the case's tolerance) and needs no more power than the plain trim (the
 * plain trim is a feasible point, theory.md §12); bounds that admit no
 * trim return FT_EBOUND with optimize.json and the history but no "trim";
 * an unknown free key is FT_EKEY naming it. */
static void test_optimize(void **state)
{
    (void)state;
    ft_capi_case *h = NULL;
    ft_error err;
    char *json = NULL;
    assert_int_equal(ft_capi_case_load(DROSOPHILA, NULL, 0, &h, &err), FT_OK);
    assert_int_equal(ft_capi_optimize(h, "kinematics.alpha_mid", NULL, 0, NULL, NULL, &json, &err),
                     FT_OK);
    cJSON *o = parse(json);
    const cJSON *t = member(o, "trim");
    assert_true(cJSON_IsTrue(member(t, "converged")));
    ft_case c;
    assert_int_equal(ft_case_load(DROSOPHILA, NULL, 0, &c, &err), FT_OK);
    assert_true(number(t, "residual_norm") < c.trim.tolerance);
    double plain = number(member(o, "plain_trim"), "P_W");
    assert_true(number(o, "P_W") <= plain);
    assert_true(number(t, "P_W") == number(o, "P_W"));
    assert_non_null(member(member(t, "trim_history"), "P_W"));
    assert_true(cJSON_GetArraySize(member(member(o, "optimize_history"), "P_W")) ==
                (int)number(o, "evaluations"));
    cJSON_Delete(o);

    ft_capi_case_destroy(&h);
    const char *heavy[] = {"vehicle.mass=3 mg"};
    const char *bound[] = {"kinematics.alpha_mid=10:12 deg"};
    assert_int_equal(ft_capi_case_load(DROSOPHILA, heavy, 1, &h, &err), FT_OK);
    assert_int_equal(ft_capi_optimize(h, "kinematics.alpha_mid", bound, 1, "power", NULL, &json,
                                      &err),
                     FT_EBOUND);
    o = parse(json);
    assert_null(cJSON_GetObjectItemCaseSensitive(o, "trim"));
    assert_string_equal(member(o, "status")->valuestring, "FT_EBOUND");
    assert_non_null(member(o, "optimize_history"));
    cJSON_Delete(o);
    assert_int_equal(ft_capi_optimize(h, "kinematics.alpha_mdi", NULL, 0, NULL, NULL, &json, &err),
                     FT_EKEY);
    assert_null(json);
    assert_int_equal(ft_capi_optimize(h, "kinematics.alpha_mid", NULL, 0, "speed", NULL, &json,
                                      &err),
                     FT_EINVAL);
    assert_string_equal(err.key, "speed");
    ft_capi_case_destroy(&h);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_errors_say_where),
        cmocka_unit_test(test_trim_is_the_library_trim),
        cmocka_unit_test(test_qs_defaults),
        cmocka_unit_test(test_failures_are_reported),
        cmocka_unit_test(test_text_escapes),
        cmocka_unit_test(test_stability_is_the_library_analysis),
        cmocka_unit_test(test_optimize),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
