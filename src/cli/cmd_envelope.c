/* flaptrim envelope: the largest forward speed (or, in a turn, turn rate)
 * at which the vehicle trims within the kinematic limits. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cJSON.h>

#include "commands.h"
#include "common.h"
#include "flaptrim/qs.h"
#include "flaptrim/sweep.h"
#include "flaptrim/json_file.h"

#define DEG (180.0 / M_PI)

static void progress(void *ctx, int i, int n, const ft_sweep_point *p)
{
    (void)n;
    if (*(const int *)ctx)
        return;
    fprintf(stderr, "envelope: trim %d at %.6g (SI): %s\n", i, p->value_si,
            p->converged ? "trimmed" : (p->bound[0] ? p->bound : "no trim"));
}

static int parse_positive(const char *text, const char *what, double *v)
{
    char *end;
    *v = text ? strtod(text, &end) : 0.0;
    if (!text || end == text || *end || !(*v > 0.0) || !isfinite(*v)) {
        fprintf(stderr, "flaptrim envelope: %s must be a positive number in SI units (got '%s')\n",
                what, text ? text : "");
        return EXIT_BAD_INPUT;
    }
    return EXIT_OK;
}

int cmd_envelope(int argc, char **argv)
{
    static const char *key_opt, *step_opt, *max_opt;
    static const cli_command cmd = {
        "envelope", "Largest value of a flight key (default: flight.speed, or flight.turn_rate\n"
                    "when the case turns) at which trim exists within the kinematic limits\n"
                    "phi_max + |phi_off| <= trim.phi_sum_limit and |beta| <= trim.beta_limit;\n"
                    "marches up with continuation, then bisects. Writes DIR/envelope.json.",
        "flaptrim envelope CASE [-o DIR] [--key SECTION.KEY] [--step S] [--max M] [--set S.K=V]...",
        {{"key", &key_opt, NULL, "key to push to its limit (flight.speed, flight.turn_rate, ...)"},
         {"step", &step_opt, NULL, "marching step in SI units (0.1 m/s; 30 deg/s as rad/s)"},
         {"max", &max_opt, NULL, "stop searching at this value (SI)"}},
        1};
    key_opt = step_opt = max_opt = NULL;
    cli_args a;
    ft_case c;
    int rc = cli_begin(&cmd, argc, argv, &a, &c);
    if (rc >= 0)
        return rc;
    int turning = c.flight.turn_rate != 0.0;
    const char *key = key_opt ? key_opt : (turning ? "flight.turn_rate" : "flight.speed");
    double step = turning && !key_opt ? 30.0 / DEG : 0.1, max = turning && !key_opt ? 1e4 / DEG : 50.0;
    if (step_opt && (rc = parse_positive(step_opt, "--step", &step)) != EXIT_OK)
        return rc;
    if (max_opt && (rc = parse_positive(max_opt, "--max", &max)) != EXIT_OK)
        return rc;

    ft_error err;
    ft_aero_model *m = NULL;
    ft_envelope_result *res = calloc(1, sizeof *res);
    ft_trim_result *scratch = malloc(sizeof *scratch);
    ft_status st = (res && scratch) ? ft_qs_create(&c.qs, &m, &err)
                                    : ft_error_set(&err, FT_ENOMEM, "out of memory");
    if (st == FT_OK)
        st = ft_envelope_search(&c, m, key, step, max, step * 1e-3, res, scratch, progress,
                                &a.quiet, &err);
    if (st != FT_OK) {
        rc = cli_fail(&err);
        goto cleanup;
    }
    const char *dir;
    if ((rc = cli_output_dir(&a, &c, &dir)) != EXIT_OK)
        goto cleanup;
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "case", c.source);
    cJSON_AddStringToObject(o, "key", key);
    cJSON_AddNumberToObject(o, "max_value_SI", res->value_si);
    cJSON_AddBoolToObject(o, "limit_found", res->found_failure);
    if (res->found_failure) {
        cJSON_AddNumberToObject(o, "first_failing_value_SI", res->failed_si);
        cJSON_AddStringToObject(o, "binding", res->why);
    }
    cJSON_AddNumberToObject(o, "trims", res->trims);
    const ft_wing_motion *w = &res->last.kinematics.wing[0];
    cJSON *vars = cJSON_AddObjectToObject(o, "variables");
    cJSON_AddNumberToObject(vars, "phi_max_deg", w->phi_max * DEG);
    cJSON_AddNumberToObject(vars, "phi_off_deg", w->phi_off * DEG);
    cJSON_AddNumberToObject(vars, "beta_deg", w->beta * DEG);
    cJSON_AddNumberToObject(o, "P_W", res->last.mean.power);
    cJSON_AddNumberToObject(o, "lift_to_power_N_per_W", res->last.mean.lift_to_power);
    char path[FT_PATH_MAX];
    cli_path(path, dir, "envelope.json");
    st = ft_json_write_file(path, o, &err);
    if (st == FT_OK) {
        if (a.json) {
            char *t = cJSON_Print(o);
            if (t)
                printf("%s\n", t);
            cJSON_free(t);
        } else {
            /* angles and rates are SI radians inside; show degrees as well */
            const ft_case_key_info *info = ft_case_key_lookup(key);
            const char *unit = info ? info->unit : "";
            printf("largest %s that trims: %.6g %s", key, res->value_si, unit);
            if (!strncmp(unit, "rad", 3))
                printf(" (%.5g deg%s)", res->value_si * DEG, unit + 3);
            printf("%s%s\n", res->found_failure ? "; beyond it: " : " (search limit reached)",
                   res->found_failure ? res->why : "");
            printf("  at the limit: phi_max %.3f deg, phi_off %.3f deg, beta %.3f deg, P %.4g uW\n",
                   w->phi_max * DEG, w->phi_off * DEG, w->beta * DEG, res->last.mean.power * 1e6);
            printf("wrote %s\n", path);
        }
    } else {
        rc = cli_fail(&err);
    }
    cJSON_Delete(o);
cleanup:
    ft_aero_destroy(&m);
    free(res);
    free(scratch);
    return rc;
}
