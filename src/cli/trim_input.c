/* Trimmed kinematics from trim.json (cli/trim_input.h).
 *
 * The file is checked as strictly as a case file: every member of
 * "variables" must be a known trim variable or a "right" / "left" object of
 * them, every value a finite number, and each goes through the case file's
 * own key (ft_case_set_from), so its range check and unit handling are the
 * case file's. A message names the file and the JSON key. */
#include "trim_input.h"

#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flaptrim/json_file.h"

enum { MAX_APPLIED = 32 };

/* Which JSON key set which case key, to name the JSON key when a check
 * across keys blames one of them. */
typedef struct {
    const char *path;
    char case_key[MAX_APPLIED][80];
    char json_key[MAX_APPLIED][80];
    int n;
} applied;

/* "phi_max_deg" -> case key "phi_max" in [kinematics] or flight.body_pitch. */
static const struct {
    const char *json, *section, *key;
} vars[] = {
    {"phi_max_deg", "kinematics", "phi_max"},
    {"phi_off_deg", "kinematics", "phi_off"},
    {"beta_deg", "kinematics", "beta"},
    {"alpha_mid_deg", "kinematics", "alpha_mid"},
    {"body_pitch_deg", "flight", "body_pitch"},
};
enum { N_VARS = sizeof vars / sizeof *vars };

static ft_status json_error(const applied *ap, ft_status code, const char *key, const char *what,
                            ft_error *err)
{
    return ft_error_set_at(err, code, ap->path, 0, key, "%s", what);
}

/* One "NAME_deg": number member `v` at JSON key `where`, for `side`
 * ("right", "left" or NULL for both wings). */
static ft_status apply_one(applied *ap, const cJSON *v, const char *where, const char *side,
                           ft_case *c, ft_error *err)
{
    int i = 0;
    while (i < N_VARS && strcmp(v->string, vars[i].json) != 0)
        i++;
    char known[160] = "";
    for (int j = 0; j < N_VARS; j++)
        snprintf(known + strlen(known), sizeof known - strlen(known), "%s%s", j ? ", " : "",
                 vars[j].json);
    if (i == N_VARS)
        return ft_error_set_at(err, FT_EKEY, ap->path, 0, where,
                               "unknown trim variable (known: %s%s)", known,
                               side ? "" : "; or an object \"right\" / \"left\" of them");
    if (cJSON_IsString(v))
        return json_error(ap, FT_EPARSE, where,
                          "expected a number in degrees, found a string (write 45.2, not "
                          "\"45.2\")",
                          err);
    if (!cJSON_IsNumber(v))
        return json_error(ap, FT_EPARSE, where, "expected a number in degrees", err);
    if (side && strcmp(vars[i].section, "kinematics") != 0)
        return json_error(ap, FT_EKEY, where, "not a per-wing variable", err);
    char key[80], assignment[160];
    if (side)
        snprintf(key, sizeof key, "%s.%s.%s", vars[i].section, side, vars[i].key);
    else
        snprintf(key, sizeof key, "%s.%s", vars[i].section, vars[i].key);
    /* %.17g deg: the same double the trim wrote, through the case file's key */
    snprintf(assignment, sizeof assignment, "%s=%.17g deg", key, v->valuedouble);
    ft_status st = ft_case_set_from(c, assignment, ap->path, where, err);
    if (st == FT_OK && ap->n < MAX_APPLIED) {
        snprintf(ap->case_key[ap->n], sizeof ap->case_key[0], "%s", key);
        snprintf(ap->json_key[ap->n], sizeof ap->json_key[0], "%s", where);
        ap->n++;
    }
    return st;
}

/* Members of object `o` at JSON key `at` ("variables", "variables.right"). */
static ft_status apply_object(applied *ap, const cJSON *o, const char *at, const char *side,
                              ft_case *c, ft_error *err)
{
    if (!cJSON_IsObject(o))
        return json_error(ap, FT_EPARSE, at, "expected an object of trim variables", err);
    if (!o->child)
        return json_error(ap, FT_EKEY, at,
                          "no trim variables: an empty object would run the case's own "
                          "kinematics",
                          err);
    for (const cJSON *v = o->child; v; v = v->next) {
        char where[120];
        snprintf(where, sizeof where, "%s.%.60s", at, v->string ? v->string : "?");
        ft_status st;
        if (!side && v->string && (!strcmp(v->string, "right") || !strcmp(v->string, "left")))
            st = apply_object(ap, v, where, v->string, c, err);
        else
            st = apply_one(ap, v, where, side, c, err);
        if (st != FT_OK)
            return st;
    }
    return FT_OK;
}

/* `blamed` is `set` or, for a value given for both wings
 * ("kinematics.phi_max"), one wing's ("kinematics.right.phi_max"). */
static bool same_key(const char *blamed, const char *set)
{
    if (strcmp(blamed, set) == 0)
        return true;
    const char *k = "kinematics.";
    size_t n = strlen(k);
    if (strncmp(blamed, k, n) != 0 || strncmp(set, k, n) != 0)
        return false;
    const char *wing = blamed + n;
    const char *dot = strchr(wing, '.');
    return dot && (strncmp(wing, "right.", 6) == 0 || strncmp(wing, "left.", 5) == 0) &&
           strcmp(dot + 1, set + n) == 0;
}

ft_status cli_apply_trim_json(const char *path, int force, ft_case *c, ft_error *err)
{
    cJSON *root = NULL;
    ft_status st = ft_json_read_file(path, &root, err);
    if (st != FT_OK)
        return st;
    applied ap = {.path = path, .n = 0};
    ft_case *tmp = malloc(sizeof *tmp);
    if (!tmp) {
        cJSON_Delete(root);
        return ft_error_set(err, FT_ENOMEM, "out of memory");
    }
    *tmp = *c;
    if (!cJSON_IsObject(root))
        st = json_error(&ap, FT_EPARSE, NULL, "expected a JSON object (a trim.json)", err);
    const cJSON *conv = cJSON_GetObjectItemCaseSensitive(root, "converged");
    if (st == FT_OK && !conv)
        st = json_error(&ap, FT_EKEY, "converged",
                        "missing: a trim.json says whether the trim converged", err);
    if (st == FT_OK && !cJSON_IsBool(conv))
        st = json_error(&ap, FT_EPARSE, "converged", "expected true or false", err);
    if (st == FT_OK && cJSON_IsFalse(conv) && !force)
        st = json_error(&ap, FT_EPARSE, "converged",
                        "this trim did not converge; it is not a trim to run (--force runs "
                        "it anyway)",
                        err);
    const cJSON *vars_o = cJSON_GetObjectItemCaseSensitive(root, "variables");
    if (st == FT_OK && !vars_o)
        st = json_error(&ap, FT_EKEY, "variables", "missing object of trim variables", err);
    if (st == FT_OK)
        st = apply_object(&ap, vars_o, "variables", NULL, tmp, err);
    const cJSON *bp = cJSON_GetObjectItemCaseSensitive(root, "body_pitch_deg");
    if (st == FT_OK && bp)
        st = apply_one(&ap, bp, "body_pitch_deg", NULL, tmp, err);
    if (st == FT_OK) {
        st = ft_case_check(tmp, err);
        /* a check across keys that blames a value of this file: name its JSON key */
        for (int i = 0; st != FT_OK && err && i < ap.n; i++)
            if (strcmp(err->file, path) == 0 && same_key(err->key, ap.case_key[i])) {
                char body[FT_ERROR_MSG_LEN];
                size_t skip = strlen(path) + 2 + strlen(err->key) + 2; /* "PATH: KEY: " */
                snprintf(body, sizeof body, "%s",
                         strlen(err->message) > skip ? err->message + skip : err->message);
                ft_error_set_at(err, st, path, 0, ap.json_key[i], "%s (%s)", body,
                                ap.case_key[i]);
                break;
            }
    }
    if (st == FT_OK)
        *c = *tmp;
    free(tmp);
    cJSON_Delete(root);
    return st;
}
