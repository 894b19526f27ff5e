/* Private units on purpose (case/case_keys.h, case/suggest.h, core/units.h); otherwise the public API.
 * Tests of case files (flaptrim/case.h, case/case_keys.h, case/suggest.h).
 *
 * The key table is checked against the code (defaults, ranges, choices,
 * units, examples); good files and the examples load with the expected
 * values; every class of bad input fails with its status, line, key and a
 * message naming the file, and leaves the output untouched. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case/case_keys.h"
#include "case/suggest.h"
#include "core/units.h"
#include "flaptrim/case.h"

#ifndef FT_TEST_DATA
#define FT_TEST_DATA "tests/data"
#endif
#ifndef FT_SOURCE_DIR
#define FT_SOURCE_DIR "."
#endif
#ifndef FT_BINARY_DIR
#define FT_BINARY_DIR "."
#endif

#define DEG FT_UNITS_DEG
#define CASE_DIR FT_TEST_DATA "/case/"

static int close_rel(double a, double b, double rtol)
{
    if (isnan(a) || isnan(b))
        return isnan(a) && isnan(b);
    return fabs(a - b) <= rtol * fmax(fabs(a), fabs(b));
}

#define assert_close(a, b) assert_true(close_rel((a), (b), 1e-12))

/* A recognisable case that a failed load must leave exactly as it was. */
static void sentinel(ft_case *c)
{
    ft_case_default(c);
    c->vehicle.mass = 42.0;
    snprintf(c->source, sizeof c->source, "sentinel");
}

static ft_status load(const char *path, const char *const *sets, int n, ft_case *c,
                      ft_error *err)
{
    ft_error_clear(err);
    return ft_case_load(path, sets, n, c, err);
}

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

/* ---- the table agrees with the code ---------------------------------------- */

static const void *base_of(const ft_case_key *k, const ft_case *c, int w)
{
    return k->scope == FT_SCOPE_WING ? (const void *)&c->kinematics.wing[w] : (const void *)c;
}

/* Same stored value of key k in a and b (both wings for per-wing keys). */
static int same_field(const ft_case_key *k, const ft_case *a, const ft_case *b)
{
    int n = k->scope == FT_SCOPE_WING ? FT_NWINGS : 1;
    for (int w = 0; w < n; w++) {
        const char *fa = (const char *)base_of(k, a, w) + k->offset;
        const char *fb = (const char *)base_of(k, b, w) + k->offset;
        switch (k->type) {
        case FT_KEY_NUMBER:
            if (!close_rel(*(const double *)fa, *(const double *)fb, 4 * DBL_EPSILON))
                return 0;
            break;
        case FT_KEY_INTEGER:
        case FT_KEY_BOOL:
            if (*(const int *)fa != *(const int *)fb)
                return 0;
            break;
        case FT_KEY_ENUM:
            if (k->get_enum(fa) != k->get_enum(fb))
                return 0;
            break;
        case FT_KEY_STRING:
            if (strcmp(fa, fb) != 0)
                return 0;
            break;
        case FT_KEY_LIST:
            for (int i = 0; i < k->capacity; i++)
                if (!close_rel(((const double *)fa)[i], ((const double *)fb)[i], 4 * DBL_EPSILON))
                    return 0;
            break;
        case FT_KEY_NAMES:
            if (a->trim.n_vars != b->trim.n_vars ||
                memcmp(a->trim.vars, b->trim.vars, sizeof a->trim.vars) != 0)
                return 0;
            break;
        }
    }
    if (k->scope == FT_SCOPE_WING)
        for (int w = 0; w < FT_NWINGS; w++)
            if (a->kinematics.wing[w].n_harmonics != b->kinematics.wing[w].n_harmonics)
                return 0;
    return 1;
}

/* Every default_text parses through the table (ft_case_keys_defaults, the
 * defaults' home, would leave a key that does not at zero) and gives
 * ft_case_default's value. */
static void test_defaults_match_table(void **state)
{
    (void)state;
    ft_case def, c;
    ft_case_default(&def);
    int checked = 0;
    for (int i = 0; i < ft_case_keys_size(); i++) {
        const ft_case_key *k = ft_case_keys_at(i);
        if (!k->info.default_text[0])
            continue; /* no default (chord table) */
        c = def;
        char why[512] = "";
        ft_status st = ft_case_key_apply(k, k->info.default_text, FT_WINGS_BOTH, &c, why,
                                         sizeof why);
        if (st != FT_OK)
            fail_msg("%s.%s: default '%s' does not parse: %s", k->info.section, k->info.key,
                     k->info.default_text, why);
        if (!same_field(k, &def, &c))
            fail_msg("%s.%s: default text '%s' differs from ft_case_default()", k->info.section,
                     k->info.key, k->info.default_text);
        checked++;
    }
    assert_true(checked >= 60);
    /* no chord table by default, one Fourier harmonic per wing */
    assert_int_equal(def.vehicle.wing.table_n, 0);
    assert_int_equal(def.kinematics.wing[0].n_harmonics, 1);
    assert_int_equal(def.kinematics.wing[1].n_harmonics, 1);
    assert_string_equal(def.source, "");
    ft_error err;
    ft_error_clear(&err);
    assert_int_equal(ft_case_check(&def, &err), FT_OK);
}

/* range_text "(lo, hi unit]" says what min/max/open enforce. */
static void check_range_text(const ft_case_key *k)
{
    const char *t = k->info.range_text;
    size_t n = strlen(t);
    char inner[128];
    assert_true(n >= 5 && n < sizeof inner);
    assert_true(t[0] == '(' || t[0] == '[');
    assert_true(t[n - 1] == ')' || t[n - 1] == ']');
    assert_int_equal(!!(k->open & FT_LO_OPEN), t[0] == '(');
    assert_int_equal(!!(k->open & FT_HI_OPEN), t[n - 1] == ')');
    memcpy(inner, t + 1, n - 2);
    inner[n - 2] = '\0';
    double v[2];
    int nv = 0;
    char *inf = strstr(inner, ", inf");
    if (inf) {
        *inf = '\0';
        assert_int_equal(ft_unit_parse_list(inner, k->dim, v, 1, &nv, NULL, 0), FT_OK);
        assert_true(k->max == HUGE_VAL);
        assert_true(close_rel(v[0], k->min, 4 * DBL_EPSILON));
        return;
    }
    char why[256] = "";
    if (ft_unit_parse_list(inner, k->dim, v, 2, &nv, why, sizeof why) != FT_OK || nv != 2)
        fail_msg("%s.%s: range '%s': %s", k->info.section, k->info.key, t, why);
    if (!close_rel(v[0], k->min, 4 * DBL_EPSILON) || !close_rel(v[1], k->max, 4 * DBL_EPSILON))
        fail_msg("%s.%s: range '%s' is [%.17g, %.17g] in SI, the table has [%.17g, %.17g]",
                 k->info.section, k->info.key, t, v[0], v[1], k->min, k->max);
}

static void join_choices(const ft_case_key *k, char *buf, size_t cap)
{
    buf[0] = '\0';
    for (int i = 0; i < k->n_choices; i++) {
        const char *name = k->choice(i);
        assert_non_null(name);
        size_t used = strlen(buf);
        snprintf(buf + used, cap - used, "%s%s", i ? "|" : "", name);
    }
}

/* Ranges, choices, units and examples of every entry agree with the code. */
static void test_table_consistent(void **state)
{
    (void)state;
    ft_case def;
    ft_case_default(&def);
    assert_int_equal(ft_case_key_count(), ft_case_keys_size());
    assert_null(ft_case_key_at(-1));
    assert_null(ft_case_key_at(ft_case_key_count()));
    for (int i = 0; i < ft_case_keys_size(); i++) {
        const ft_case_key *k = ft_case_keys_at(i);
        const ft_case_key_info *info = ft_case_key_at(i);
        assert_ptr_equal(info, &k->info);
        assert_true(ft_case_section_known(info->section));
        assert_ptr_equal(ft_case_key_find(info->section, info->key), k);
        assert_true(info->doc[0] && info->example[0]);
        char want[256];
        switch (k->type) {
        case FT_KEY_NUMBER:
        case FT_KEY_LIST:
            assert_string_equal(info->unit, ft_dimension_si_unit(k->dim));
            check_range_text(k);
            break;
        case FT_KEY_INTEGER:
            assert_string_equal(info->unit, "-");
            check_range_text(k);
            break;
        case FT_KEY_BOOL:
            assert_string_equal(info->range_text, "true|false");
            break;
        case FT_KEY_ENUM:
            join_choices(k, want, sizeof want);
            assert_string_equal(info->range_text, want);
            break;
        case FT_KEY_NAMES: {
            char list[200];
            join_choices(k, list, sizeof list);
            snprintf(want, sizeof want, "%d of %s", k->capacity, list);
            assert_string_equal(info->range_text, want);
            break;
        }
        case FT_KEY_STRING:
            break;
        }
        /* the example is a valid value */
        ft_case c = def;
        char why[512] = "";
        if (ft_case_key_apply(k, info->example, FT_WINGS_BOTH, &c, why, sizeof why) != FT_OK)
            fail_msg("%s.%s: example '%s': %s", info->section, info->key, info->example, why);
        /* and the key is unique in its section */
        for (int j = 0; j < i; j++) {
            const ft_case_key *o = ft_case_keys_at(j);
            assert_false(strcmp(o->info.section, info->section) == 0 &&
                         strcmp(o->info.key, info->key) == 0);
        }
    }
    /* per-wing keys are found in the one-wing sections, frequency is not */
    assert_non_null(ft_case_key_find("kinematics.left", "phi_max"));
    assert_null(ft_case_key_find("kinematics.left", "frequency"));
    assert_null(ft_case_key_find("wing", "phi_max"));
}

/* ---- good files ------------------------------------------------------------ */

static void test_examples_load(void **state)
{
    (void)state;
    static const char *const names[] = {"drosophila", "robofly", "blowfly"};
    for (size_t i = 0; i < sizeof names / sizeof *names; i++) {
        char path[512];
        snprintf(path, sizeof path, "%s/examples/%s.ini", FT_SOURCE_DIR, names[i]);
        ft_case c;
        ft_error err;
        if (load(path, NULL, 0, &c, &err) != FT_OK)
            fail_msg("%s: %s", path, err.message);
        assert_string_equal(c.source, path);
    }
    /* the baseline example is the defaults */
    char path[512];
    snprintf(path, sizeof path, "%s/examples/drosophila.ini", FT_SOURCE_DIR);
    ft_case c, def;
    ft_error err;
    assert_int_equal(load(path, NULL, 0, &c, &err), FT_OK);
    ft_case_default(&def);
    for (int i = 0; i < ft_case_keys_size(); i++)
        if (!same_field(ft_case_keys_at(i), &c, &def))
            fail_msg("examples/drosophila.ini: %s.%s is not the default",
                     ft_case_keys_at(i)->info.section, ft_case_keys_at(i)->info.key);
    /* the blowfly example has the dissertation's kinematics */
    snprintf(path, sizeof path, "%s/examples/blowfly.ini", FT_SOURCE_DIR);
    assert_int_equal(load(path, NULL, 0, &c, &err), FT_OK);
    assert_int_equal(c.vehicle.wing.kind, FT_PLANFORM_BLOWFLY);
    assert_close(c.vehicle.wing.length, 3e-3);
    assert_close(c.vehicle.wing.root_offset, 0.75e-3);
    assert_close(c.kinematics.frequency, 150.0);
    assert_close(c.kinematics.wing[FT_WING_LEFT].phi_max, 60 * DEG);
    assert_close(c.kinematics.wing[FT_WING_RIGHT].alpha_mid, 45 * DEG);
}

static void test_good_file(void **state)
{
    (void)state;
    const char *path = CASE_DIR "good.ini";
    ft_case c;
    ft_error err;
    if (load(path, NULL, 0, &c, &err) != FT_OK)
        fail_msg("%s", err.message);
    assert_string_equal(c.source, path);
    const ft_vehicle_spec *v = &c.vehicle;
    assert_close(v->mass, 1.2e-6);
    assert_close(v->gravity, 9.80665);
    assert_close(v->inertia[0], 2.5e-12);
    assert_close(v->inertia[1], 4.5e-12);
    assert_close(v->inertia[2], 4.5e-12);
    assert_int_equal(v->wing.kind, FT_PLANFORM_BLOWFLY);
    assert_close(v->wing.length, 3e-3);
    assert_close(v->wing.aspect_ratio, 3.1);
    assert_close(v->wing.root_offset, 7.5e-4);
    assert_close(v->wing.pitch_axis, 0.3);
    assert_close(v->hinge[0], 0.25e-3);
    assert_close(v->hinge[1], 1.1e-3);
    assert_close(v->hinge[2], -0.35e-3);
    assert_close(v->body.center[0], -1e-4);
    assert_int_equal(v->body.aerodynamics, 1);
    assert_close(c.kinematics.frequency, 150.0);

    /* [kinematics] for both, [kinematics.right]/[kinematics.left] for one */
    const ft_wing_motion *r = &c.kinematics.wing[FT_WING_RIGHT];
    const ft_wing_motion *l = &c.kinematics.wing[FT_WING_LEFT];
    assert_close(r->phi_max, 60 * DEG);
    assert_close(l->phi_max, 50 * DEG);
    assert_close(r->phi_off, -2 * DEG);
    assert_true(l->phi_off == 0.0);
    assert_true(r->beta == 0.0);
    assert_close(l->beta, 5 * DEG);
    assert_close(r->alpha_mid, 45 * DEG);
    assert_close(l->alpha_mid, 45 * DEG);
    assert_close(r->pitch_sharpness, 3.5);
    assert_close(l->pitch_sharpness, 3.5);

    assert_close(c.flight.speed, 1.0);
    assert_close(c.flight.path_angle, 5 * DEG);
    assert_close(c.flight.body_pitch, 10 * DEG);
    assert_close(c.flight.air.density, 1.225);
    assert_close(c.flight.air.kinematic_viscosity, 1.46e-5);
    assert_int_equal(c.qs.variant, FT_QS_DISSERTATION);
    assert_int_equal(c.qs.fit, FT_COEF_DICKINSON1999);
    assert_int_equal(c.qs.rotational, 0);
    assert_int_equal(c.qs.translational, 1);
    assert_int_equal(c.qs.inflow, FT_INFLOW_MOMENTUM);
    assert_close(c.qs.induced_factor, 1.15);
    assert_int_equal(c.qs.strips, 40);
    assert_int_equal(c.trim.equations, FT_TRIM_EQ_LONGITUDINAL);
    assert_int_equal(c.trim.n_vars, 3);
    assert_int_equal(c.trim.vars[0], FT_TRIM_PHI_MAX);
    assert_int_equal(c.trim.vars[1], FT_TRIM_ALPHA_MID);
    assert_int_equal(c.trim.vars[2], FT_TRIM_BODY_PITCH);
    assert_int_equal(c.trim.samples, 64);
    assert_close(c.trim.tolerance, 1e-9);
    assert_close(c.trim.fd_step, 0.001 * DEG);
    assert_close(c.trim.max_step, 5 * DEG);
    assert_string_equal(c.output.directory, "results/hover");
    assert_int_equal(c.output.plots, 0);
}

/* One-wing sections override [kinematics] wherever they stand in the file. */
static void test_one_wing_override_order(void **state)
{
    (void)state;
    ft_case c;
    ft_error err;
    assert_int_equal(load(CASE_DIR "order_left_first.ini", NULL, 0, &c, &err), FT_OK);
    assert_close(c.kinematics.wing[FT_WING_LEFT].alpha_mid, 30 * DEG);
    assert_close(c.kinematics.wing[FT_WING_RIGHT].alpha_mid, 50 * DEG);
    assert_close(c.kinematics.wing[FT_WING_LEFT].phi_max, 55 * DEG);
    assert_close(c.kinematics.wing[FT_WING_RIGHT].phi_max, 55 * DEG);
}

/* Overrides are applied after the file, in order, and win over it. */
static void test_overrides_win(void **state)
{
    (void)state;
    const char *sets[] = {"vehicle.mass=1.3 mg", "kinematics.left.beta = -3deg",
                          "output.directory=elsewhere", "kinematics.phi_max=55 deg",
                          "kinematics.right.phi_max=58 deg"};
    ft_case c;
    ft_error err;
    if (load(CASE_DIR "good.ini", sets, 5, &c, &err) != FT_OK)
        fail_msg("%s", err.message);
    assert_close(c.vehicle.mass, 1.3e-6);
    assert_close(c.kinematics.wing[FT_WING_LEFT].beta, -3 * DEG);
    assert_true(c.kinematics.wing[FT_WING_RIGHT].beta == 0.0);
    assert_string_equal(c.output.directory, "elsewhere");
    assert_close(c.kinematics.wing[FT_WING_LEFT].phi_max, 55 * DEG);
    assert_close(c.kinematics.wing[FT_WING_RIGHT].phi_max, 58 * DEG);
    assert_close(c.vehicle.wing.length, 3e-3); /* untouched keys keep the file's value */
}

/* Lines longer than inih's 200 bytes, CRLF, a BOM and odd spacing. */
static void test_long_lines_and_formats(void **state)
{
    (void)state;
    ft_case c;
    ft_error err;
    if (load(CASE_DIR "table_long.ini", NULL, 0, &c, &err) != FT_OK)
        fail_msg("%s", err.message);
    const ft_wing_spec *w = &c.vehicle.wing;
    assert_int_equal(w->kind, FT_PLANFORM_TABLE);
    assert_int_equal(w->table_n, 33);
    for (int i = 0; i < 33; i++)
        assert_close(w->table_eta[i], i / 32.0);
    assert_close(w->table_chord[0], 0.8785);
    assert_close(w->table_chord[32], 0.8185);
    assert_true(isnan(w->table_eta[33]));
    /* Fourier lists: n_harmonics is the longest list, the rest padded with 0 */
    const ft_wing_motion *m = &c.kinematics.wing[FT_WING_LEFT];
    assert_int_equal(m->law, FT_LAW_FOURIER);
    assert_int_equal(m->n_harmonics, 3);
    assert_close(m->flap_cos[2], -0.05);
    assert_close(m->pitch_sin[2], -5 * DEG);
    assert_true(m->flap_sin[1] == 0.0 && m->pitch_cos[2] == 0.0);

    /* CRLF, BOM, a 360-byte value without spaces containing ';' and '#' */
    char path[512], text[1024], dir[400] = "";
    snprintf(path, sizeof path, "%s/test_case_formats.ini", FT_BINARY_DIR);
    for (int i = 0; i < 120; i++)
        strcat(dir, i % 2 ? "a;b" : "c#d");
    snprintf(text, sizeof text,
             "\xEF\xBB\xBF[vehicle]\r\nmass = 2 mg\r\n[output]\r\ndirectory = %s\r\n"
             "[wing]\r\n   length = 4 mm   ; comment\r\nlength2 = 1 mm\r\n",
             dir);
    write_file(path, text);
    /* the error after the long line still has the right line number */
    assert_int_equal(load(path, NULL, 0, &c, &err), FT_EKEY);
    assert_int_equal(err.line, 7);
    assert_string_equal(err.key, "wing.length2");
    snprintf(text, sizeof text,
             "\xEF\xBB\xBF[vehicle]\r\nmass = 2 mg\r\n[output]\r\ndirectory = %s\r\n"
             "[wing]\r\n   length = 4 mm   ; comment\r\n",
             dir);
    write_file(path, text);
    if (load(path, NULL, 0, &c, &err) != FT_OK)
        fail_msg("%s", err.message);
    assert_close(c.vehicle.mass, 2e-6);
    assert_close(c.vehicle.wing.length, 4e-3);
    assert_string_equal(c.output.directory, dir);

    /* a long value with spaces is split at whitespace or after a comma and
     * joined again exactly; the padding moves the split through the pattern */
    for (int pad = 0; pad < 30; pad++) {
        char spaced[400] = "";
        for (int i = 0; i < pad; i++)
            strcat(spaced, "x");
        for (int i = 0; i < 30; i++)
            strcat(spaced, i % 3 ? "my runs/" : "a,  b\t/");
        snprintf(text, sizeof text, "[output]\ndirectory = \"%s\"\n", spaced);
        write_file(path, text);
        if (load(path, NULL, 0, &c, &err) != FT_OK)
            fail_msg("%s", err.message);
        assert_string_equal(c.output.directory, spaced);
    }

    /* an empty file is the defaults */
    write_file(path, "");
    ft_case def;
    ft_case_default(&def);
    assert_int_equal(load(path, NULL, 0, &c, &err), FT_OK);
    assert_close(c.vehicle.mass, def.vehicle.mass);
    remove(path);
}

/* ---- bad files --------------------------------------------------------------- */

typedef struct {
    const char *file;
    ft_status code;
    int line;         /* 0: reported without a line (cross-key checks) */
    const char *key;  /* err.key                                        */
    const char *text; /* part of the message                            */
} bad_case;

static const bad_case bad_cases[] = {
    {"bad_unknown_key.ini", FT_EKEY, 3, "vehicle.mas", "did you mean 'mass'?"},
    {"bad_wrong_section.ini", FT_EKEY, 4, "wing.phi_max", "'phi_max' belongs in [kinematics]"},
    {"bad_unknown_section.ini", FT_EKEY, 4, "[kinematic]", "did you mean [kinematics]?"},
    {"bad_duplicate.ini", FT_EKEY, 5, "vehicle.mass", "first set on line 3"},
    {"bad_missing_unit.ini", FT_EUNIT, 3, "wing.length",
     "missing unit: expected a length such as '3 mm' (accepted: m, cm, mm, um)"},
    {"bad_wrong_unit.ini", FT_EUNIT, 4, "kinematics.phi_max",
     "'Hz' is a unit of frequency, but an angle is expected"},
    {"bad_nan.ini", FT_EPARSE, 3, "air.density", "not a finite number"},
    {"bad_inf.ini", FT_EPARSE, 4, "flight.path_angle", "not a finite number"},
    {"bad_range.ini", FT_ERANGE, 4, "kinematics.phi_max",
     "95 deg is outside the allowed range (0, 90 deg]"},
    {"bad_enum.ini", FT_EPARSE, 3, "wing.planform",
     "did you mean 'drosophila'? (choices: drosophila, blowfly, ellipse, rectangle, table)"},
    {"bad_bool.ini", FT_EPARSE, 4, "output.plots", "expected a boolean"},
    {"bad_syntax.ini", FT_EPARSE, 3, "", "syntax error: expected 'key = value'"},
    {"bad_section_syntax.ini", FT_EPARSE, 2, "", "lacks the closing ']'"},
    {"bad_before_section.ini", FT_EKEY, 2, "mass", "before any [section] header"},
    {"bad_left_frequency.ini", FT_EKEY, 5, "kinematics.left.frequency",
     "belongs in [kinematics]"},
    {"bad_list_unit.ini", FT_EUNIT, 4, "kinematics.pitch_sin", "element 2: missing unit"},
    {"bad_trim_vars.ini", FT_EPARSE, 3, "trim.variables", "'phi_max' is listed twice"},
    {"bad_integer.ini", FT_EPARSE, 3, "qs.strips", "expected an integer"},
    /* checks across keys name the line of the key they blame */
    {"bad_chord_table.ini", FT_ERANGE, 4, "wing.chord_eta", "must increase strictly"},
    {"bad_chord_lengths.ini", FT_ERANGE, 5, "wing.chord_values",
     "chord_eta has 3 points but chord_values has 2"},
    {"bad_chord_missing.ini", FT_EKEY, 3, "wing.planform", "needs both wing.chord_eta"},
    {"bad_root_offset.ini", FT_ERANGE, 4, "wing.root_offset", "less than the wing length"},
    {"bad_trim_bound.ini", FT_ERANGE, 3, "kinematics.right.phi_max", "trim.phi_sum_limit"},
    {"bad_vehicle.ini", FT_ERANGE, 4, "body.diameter", "exceeds its length"},
};

static void test_bad_files(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof bad_cases / sizeof *bad_cases; i++) {
        const bad_case *b = &bad_cases[i];
        char path[512], prefix[600];
        snprintf(path, sizeof path, "%s%s", CASE_DIR, b->file);
        ft_case out, before;
        sentinel(&out);
        before = out;
        ft_error err;
        ft_status st = load(path, NULL, 0, &out, &err);
        if (st != b->code)
            fail_msg("%s: status %s, expected %s: %s", b->file, ft_status_name(st),
                     ft_status_name(b->code), err.message);
        assert_int_equal(err.code, b->code);
        if (err.line != b->line)
            fail_msg("%s: line %d, expected %d: %s", b->file, err.line, b->line, err.message);
        if (b->key && strcmp(err.key, b->key) != 0)
            fail_msg("%s: key '%s', expected '%s': %s", b->file, err.key, b->key, err.message);
        if (!strstr(err.message, b->text))
            fail_msg("%s: message '%s' lacks '%s'", b->file, err.message, b->text);
        assert_string_equal(err.file, path);
        if (b->line > 0)
            snprintf(prefix, sizeof prefix, "%s:%d: ", path, b->line);
        else
            snprintf(prefix, sizeof prefix, "%s: ", path);
        if (strncmp(err.message, prefix, strlen(prefix)) != 0)
            fail_msg("%s: message '%s' does not start with '%s'", b->file, err.message, prefix);
        if (memcmp(&out, &before, sizeof out) != 0)
            fail_msg("%s: the output case was changed by a failed load", b->file);
    }
}

static void test_missing_file(void **state)
{
    (void)state;
    const char *path = CASE_DIR "no_such_file.ini";
    ft_case out, before;
    sentinel(&out);
    before = out;
    ft_error err;
    assert_int_equal(load(path, NULL, 0, &out, &err), FT_EIO);
    assert_non_null(strstr(err.message, path));
    assert_string_equal(err.file, path);
    assert_memory_equal(&out, &before, sizeof out);
}

/* ---- --set ------------------------------------------------------------------- */

typedef struct {
    const char *assignment;
    ft_status code;
    const char *key;
    const char *text;
    int cross_key; /* found by ft_case_check: "--set KEY: " names the key blamed */
} bad_set;

static const bad_set bad_sets[] = {
    {"vehicle.mass", FT_EPARSE, "", "--set vehicle.mass: expected section.key=value", 0},
    {"mass=1 mg", FT_EPARSE, "", "expected section.key=value", 0},
    {".mass=1 mg", FT_EPARSE, "", "expected section.key=value", 0},
    {"vehicle.=1 mg", FT_EPARSE, "", "expected section.key=value", 0},
    {"vehicle.mas=1 mg", FT_EKEY, "vehicle.mas",
     "--set vehicle.mas=1 mg: unknown key 'mas' in [vehicle]; did you mean 'mass'?", 0},
    {"vehicel.mass=1 mg", FT_EKEY, "vehicel.mass", "did you mean [vehicle]?", 0},
    {"vehicle.mass=1 mm", FT_EUNIT, "vehicle.mass", "'mm' is a unit of length", 0},
    {"vehicle.mass=", FT_EPARSE, "vehicle.mass", "empty value", 0},
    {"kinematics.right.frequency=100 Hz", FT_EKEY, "kinematics.right.frequency",
     "shared by both wings", 0},
    {"kinematics.left.phi_max=100 deg", FT_ERANGE, "kinematics.left.phi_max", "(0, 90 deg]", 0},
    {"wing.root_offset=5 mm", FT_ERANGE, "wing.root_offset", "less than the wing length", 1},
};

static void test_set_errors(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof bad_sets / sizeof *bad_sets; i++) {
        const bad_set *b = &bad_sets[i];
        ft_case c, before;
        sentinel(&c);
        c.vehicle.mass = 1e-6; /* a valid case, so only the assignment can fail */
        before = c;
        ft_error err;
        ft_error_clear(&err);
        ft_status st = ft_case_set(&c, b->assignment, &err);
        if (st != b->code)
            fail_msg("'%s': status %s, expected %s: %s", b->assignment, ft_status_name(st),
                     ft_status_name(b->code), err.message);
        if (strcmp(err.key, b->key) != 0)
            fail_msg("'%s': key '%s', expected '%s'", b->assignment, err.key, b->key);
        if (!strstr(err.message, b->text))
            fail_msg("'%s': message '%s' lacks '%s'", b->assignment, err.message, b->text);
        assert_memory_equal(&c, &before, sizeof c);
        /* messages start with "--set ASSIGNMENT: ", cross-key ones with
         * "--set KEY: " (the override is what the check blames) */
        if (b->cross_key) {
            char prefix[256];
            snprintf(prefix, sizeof prefix, "--set %s: ", b->key);
            assert_true(strncmp(err.message, prefix, strlen(prefix)) == 0);
            assert_string_equal(err.file, "--set");
        } else {
            char prefix[256];
            snprintf(prefix, sizeof prefix, "--set %s: ", b->assignment);
            assert_true(strncmp(err.message, prefix, strlen(prefix)) == 0);
            assert_string_equal(err.file, "--set");
            assert_int_equal(err.line, 0);
        }
    }
    /* a bad override fails the whole load and leaves `out` alone */
    const char *sets[] = {"flight.speed=2 m/s", "flight.sped=2 m/s"};
    ft_case out, before;
    sentinel(&out);
    before = out;
    ft_error err;
    assert_int_equal(load(CASE_DIR "good.ini", sets, 2, &out, &err), FT_EKEY);
    assert_non_null(strstr(err.message, "--set flight.sped=2 m/s: "));
    assert_non_null(strstr(err.message, "did you mean 'speed'?"));
    assert_memory_equal(&out, &before, sizeof out);
}

static void test_set_and_get(void **state)
{
    (void)state;
    ft_case c;
    ft_case_default(&c);
    ft_error err;
    ft_error_clear(&err);
    double v = 0.0;
    assert_int_equal(ft_case_set(&c, "flight.speed=1.5 m/s", &err), FT_OK);
    assert_int_equal(ft_case_get_number(&c, "flight.speed", &v, &err), FT_OK);
    assert_true(v == 1.5);
    assert_int_equal(ft_case_set(&c, " kinematics.left.phi_max = 50deg ", &err), FT_OK);
    assert_int_equal(ft_case_get_number(&c, "kinematics.phi_max", &v, &err), FT_OK);
    assert_close(v, 45 * DEG); /* [kinematics] reports the right wing */
    assert_int_equal(ft_case_get_number(&c, "kinematics.left.phi_max", &v, &err), FT_OK);
    assert_close(v, 50 * DEG);
    assert_int_equal(ft_case_get_number(&c, "qs.strips", &v, &err), FT_OK);
    assert_true(v == 20.0);
    assert_int_equal(ft_case_get_number(&c, "body.aerodynamics", &v, &err), FT_OK);
    assert_true(v == 0.0);
    assert_int_equal(ft_case_get_number(&c, "kinematics.frequency", &v, &err), FT_OK);
    assert_true(v == 200.0);
    assert_int_equal(ft_case_get_number(&c, "qs.model", &v, &err), FT_EINVAL);
    assert_int_equal(ft_case_get_number(&c, "flight.sped", &v, &err), FT_EKEY);
    assert_non_null(strstr(err.message, "did you mean 'speed'?"));
    assert_int_equal(ft_case_get_number(&c, "speed", &v, &err), FT_EKEY);

    /* keys are case-sensitive but the suggestion says so */
    assert_int_equal(ft_case_set(&c, "flight.Speed=1 m/s", &err), FT_EKEY);
    assert_non_null(strstr(err.message, "case-sensitive"));
    /* a key that exists elsewhere: every section that has it */
    assert_int_equal(ft_case_set(&c, "vehicle.length=1 mm", &err), FT_EKEY);
    assert_non_null(strstr(err.message, "belongs in [wing] or [body]"));
    /* a directory is not a case file */
    ft_case out;
    assert_int_equal(load(FT_TEST_DATA, NULL, 0, &out, &err), FT_EIO);
    assert_non_null(strstr(err.message, FT_TEST_DATA));
    /* a key of another section, found anywhere */
    assert_int_equal(ft_case_set(&c, "vehicle.lenght=1 mm", &err), FT_EKEY);
    assert_non_null(strstr(err.message, "did you mean 'length' in ["));

    /* enums and bools are case-insensitive, bools take several spellings */
    assert_int_equal(ft_case_set(&c, "qs.model=Dissertation", &err), FT_OK);
    assert_int_equal(c.qs.variant, FT_QS_DISSERTATION);
    static const char *const yes[] = {"true", "YES", "on", "1"};
    static const char *const no[] = {"False", "no", "OFF", "0"};
    for (int i = 0; i < 4; i++) {
        char a[64];
        snprintf(a, sizeof a, "output.plots=%s", no[i]);
        assert_int_equal(ft_case_set(&c, a, &err), FT_OK);
        assert_int_equal(c.output.plots, 0);
        snprintf(a, sizeof a, "output.plots=%s", yes[i]);
        assert_int_equal(ft_case_set(&c, a, &err), FT_OK);
        assert_int_equal(c.output.plots, 1);
    }
    /* closed bounds take the bound itself, also through another unit */
    assert_int_equal(ft_case_set(&c, "wing.thickness=100 mm", &err), FT_OK);
    assert_true(c.vehicle.wing.thickness == 0.1);
    assert_int_equal(ft_case_set(&c, "wing.thickness=100.001 mm", &err), FT_ERANGE);
    assert_int_equal(ft_case_set(&c, "trim.tolerance=1", &err), FT_ERANGE); /* open bound */
    assert_int_equal(ft_case_set(&c, "vehicle.mass=0 kg", &err), FT_ERANGE);
    assert_non_null(strstr(err.message, "(0, 10 kg]"));
}

/* cfd.leak (default 0.01) sets C_eta unless C_eta is given: a c_eta from
 * the file or --set turns the default leak off; both given is refused at
 * the place that gave c_eta (or a --set of either); leak = 0 with c_eta is
 * fine. */
static void test_c_eta_turns_off_leak(void **state)
{
    (void)state;
    ft_case c;
    ft_error err;
    ft_case_default(&c);
    assert_true(c.cfd.leak == 0.01 && c.cfd.scheme == FT_NS_SCHEME_RK3_SPLIT);
    char path[512];
    snprintf(path, sizeof path, "%s/test_case_c_eta.ini", FT_BINARY_DIR);
    write_file(path, "[cfd]\nc_eta = 0.003\n");
    if (load(path, NULL, 0, &c, &err) != FT_OK)
        fail_msg("%s", err.message);
    assert_true(c.cfd.leak == 0.0 && c.cfd.c_eta == 0.003);
    const char *leak[] = {"cfd.leak=0.02"};
    assert_int_equal(load(path, leak, 1, &c, &err), FT_ERANGE);
    assert_string_equal(err.file, "--set");
    assert_non_null(strstr(err.message, "cfd.c_eta and cfd.leak"));
    const char *off[] = {"cfd.leak=0"};
    if (load(path, off, 1, &c, &err) != FT_OK)
        fail_msg("%s", err.message);
    write_file(path, "[cfd]\nleak = 0.02\n");
    if (load(path, NULL, 0, &c, &err) != FT_OK)
        fail_msg("%s", err.message);
    assert_true(c.cfd.leak == 0.02);
    const char *ce[] = {"cfd.c_eta=0.001"};
    assert_int_equal(load(path, ce, 1, &c, &err), FT_ERANGE);
    write_file(path, "[cfd]\nleak = 0.02\nc_eta = 0.001\n");
    assert_int_equal(load(path, NULL, 0, &c, &err), FT_ERANGE);
    assert_int_equal(err.line, 3);
    /* ft_case_set (sweeps, optimisation) follows the same rule */
    ft_case_default(&c);
    assert_int_equal(ft_case_set(&c, "cfd.c_eta=0.004", &err), FT_OK);
    assert_true(c.cfd.leak == 0.0 && c.cfd.c_eta == 0.004);
    assert_int_equal(ft_case_set(&c, "cfd.leak=0.01", &err), FT_ERANGE);
    assert_true(c.cfd.leak == 0.0); /* a refused set leaves the case alone */
    remove(path);
}

static void test_trim_variables_and_lists(void **state)
{
    (void)state;
    ft_case c;
    ft_case_default(&c);
    ft_error err;
    ft_error_clear(&err);
    assert_int_equal(ft_case_set(&c, "trim.variables=alpha_mid, beta , phi_max", &err), FT_OK);
    assert_int_equal(c.trim.vars[0], FT_TRIM_ALPHA_MID);
    assert_int_equal(c.trim.vars[1], FT_TRIM_BETA);
    assert_int_equal(c.trim.vars[2], FT_TRIM_PHI_MAX);
    assert_int_equal(ft_case_set(&c, "trim.variables=beta", &err), FT_EPARSE);
    assert_non_null(strstr(err.message, "exactly 3"));
    assert_int_equal(ft_case_set(&c, "trim.variables=beta, phi_max, phi_off, alpha_mid", &err),
                     FT_EPARSE);
    assert_int_equal(ft_case_set(&c, "trim.variables=beta, phi_max, thrust", &err), FT_EPARSE);
    assert_non_null(strstr(err.message, "unknown value 'thrust'"));
    assert_int_equal(c.trim.vars[0], FT_TRIM_ALPHA_MID);

    /* Fourier lists per wing; n_harmonics follows the longest list */
    assert_int_equal(ft_case_set(&c, "kinematics.law=fourier", &err), FT_OK);
    assert_int_equal(ft_case_set(&c, "kinematics.flap_cos=1, 0, 0.1", &err), FT_OK);
    assert_int_equal(ft_case_set(&c, "kinematics.left.pitch_cos=0, 0, 0, 5 deg", &err), FT_OK);
    assert_int_equal(c.kinematics.wing[FT_WING_RIGHT].n_harmonics, 3);
    assert_int_equal(c.kinematics.wing[FT_WING_LEFT].n_harmonics, 4);
    assert_close(c.kinematics.wing[FT_WING_LEFT].pitch_cos[3], 5 * DEG);
    assert_true(c.kinematics.wing[FT_WING_RIGHT].pitch_cos[3] == 0.0);
    assert_close(c.kinematics.wing[FT_WING_LEFT].flap_cos[2], 0.1);
    assert_int_equal(ft_case_set(&c, "kinematics.flap_cos=1,2,3,4,5,6,7,8,9", &err), FT_ERANGE);
    assert_int_equal(ft_case_set(&c, "kinematics.pitch_sin=-50, 200 deg", &err), FT_ERANGE);
    assert_non_null(strstr(err.message, "element 2 ('200 deg')"));

    /* a chord table built by --set */
    assert_int_equal(ft_case_set(&c, "wing.chord_eta=0, 0.4, 1", &err), FT_OK); /* not used yet */
    assert_int_equal(ft_case_set(&c, "wing.planform=table", &err), FT_EKEY);
    assert_int_equal(ft_case_set(&c, "wing.chord_values=0.5, 1, 0.25", &err), FT_OK);
    assert_int_equal(ft_case_set(&c, "wing.planform=table", &err), FT_OK);
    assert_int_equal(c.vehicle.wing.table_n, 3);
    assert_int_equal(ft_case_set(&c, "wing.chord_values=0, 0, 0", &err), FT_ERANGE);
    assert_non_null(strstr(err.message, "all zero"));
    assert_int_equal(ft_case_set(&c, "wing.chord_eta=0.1, 0.5, 1", &err), FT_ERANGE);
    assert_non_null(strstr(err.message, "start at 0"));
    assert_int_equal(ft_case_set(&c, "wing.chord_values=-1, 0.5, 1", &err), FT_ERANGE);
}

/* ---- suggestions ----------------------------------------------------------- */

static void test_suggest(void **state)
{
    (void)state;
    assert_int_equal(ft_levenshtein("kitten", "sitting"), 3);
    assert_int_equal(ft_levenshtein("", "abc"), 3);
    assert_int_equal(ft_levenshtein("abc", ""), 3);
    assert_int_equal(ft_levenshtein("flaw", "lawn"), 2);
    assert_int_equal(ft_levenshtein("Phi_Max", "phi_max"), 0);
    assert_int_equal(ft_levenshtein("same", "same"), 0);

    ft_suggest s;
    ft_suggest_init(&s, "phi_mx");
    ft_suggest_consider(&s, "beta");
    ft_suggest_consider(&s, "phi_max");
    ft_suggest_consider(&s, "phi_off");
    assert_string_equal(ft_suggest_best(&s), "phi_max");
    ft_suggest_init(&s, "zzzzzz");
    ft_suggest_consider(&s, "mass");
    ft_suggest_consider(&s, NULL);
    assert_null(ft_suggest_best(&s));
    ft_suggest_init(&s, "ab");
    ft_suggest_consider(&s, "xy"); /* 2 edits for a 2-letter word: too far */
    assert_null(ft_suggest_best(&s));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_match_table),
        cmocka_unit_test(test_table_consistent),
        cmocka_unit_test(test_examples_load),
        cmocka_unit_test(test_good_file),
        cmocka_unit_test(test_one_wing_override_order),
        cmocka_unit_test(test_overrides_win),
        cmocka_unit_test(test_long_lines_and_formats),
        cmocka_unit_test(test_bad_files),
        cmocka_unit_test(test_missing_file),
        cmocka_unit_test(test_set_errors),
        cmocka_unit_test(test_set_and_get),
        cmocka_unit_test(test_c_eta_turns_off_leak),
        cmocka_unit_test(test_trim_variables_and_lists),
        cmocka_unit_test(test_suggest),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
