/* The delta of a finished coupled trim, read back from its directory
 * (cli/couple_input.h). */
#include "couple_input.h"

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#include "common.h"
#include "flaptrim/csv.h"
#include "flaptrim/json_file.h"

static const char *const comp[6] = {"dCx", "dCy", "dCz", "dCmx", "dCmy", "dCmz"};
static const char *const part[3] = {"right", "left", "body"};

/* delta.csv (phase, right_dCx .. body_dCmz) into a new delta. */
static ft_status read_delta(const char *path, ft_delta **out, ft_error *err)
{
    ft_csv_table t = {0};
    ft_status st = ft_csv_read(path, &t, err);
    if (st != FT_OK)
        return st;
    size_t col[19];
    st = ft_csv_column(&t, "phase", &col[0], err);
    for (int p = 0; p < 3 && st == FT_OK; p++)
        for (int k = 0; k < 6 && st == FT_OK; k++) {
            char name[32];
            snprintf(name, sizeof name, "%s_%s", part[p], comp[k]);
            st = ft_csv_column(&t, name, &col[1 + 6 * p + k], err);
        }
    if (st == FT_OK)
        st = ft_delta_create((int)t.nrows, out, err);
    for (size_t i = 0; st == FT_OK && i < t.nrows; i++) {
        const double *row = t.values + i * t.ncols;
        double ph = row[col[0]];
        if (!(ph >= 0.0 && ph < 1.0) || (i > 0 && !(ph > (*out)->phase[i - 1])))
            st = ft_error_set_at(err, FT_EPARSE, path, (int)i + 2, "phase",
                                 "phases must increase within [0, 1)");
        (*out)->phase[i] = ph;
        for (int k = 0; k < 6; k++) {
            (*out)->dC[0][6 * i + k] = row[col[1 + k]];
            (*out)->dC[1][6 * i + k] = row[col[7 + k]];
            (*out)->dB[6 * i + k] = row[col[13 + k]];
        }
    }
    if (st != FT_OK)
        ft_delta_destroy(out);
    ft_csv_table_free(&t);
    return st;
}

ft_status cli_load_couple_delta(const char *dir, const ft_case *c, ft_delta **out, int *iteration,
                                ft_error *err)
{
    *out = NULL;
    char path[FT_PATH_MAX], sub[FT_PATH_MAX];
    if (cli_path(path, dir, "summary.json"))
        return ft_error_set(err, FT_EINVAL, "--from-couple: path too long");
    cJSON *root = NULL;
    ft_status st = ft_json_read_file(path, &root, err);
    if (st != FT_OK) {
        ft_error_prefix(err, "--from-couple %s: ", dir);
        return st == FT_EIO ? FT_EPARSE : st;
    }
    bool converged = false;
    double iters = 0.0;
    const char *cmd = NULL;
    st = ft_json_get_string(root, "command", &cmd, err);
    if (st == FT_OK && strcmp(cmd, "couple") != 0)
        st = ft_error_set_at(err, FT_EPARSE, path, 0, "command",
                             "not the summary of a coupled trim (command \"%s\")", cmd);
    if (st == FT_OK)
        st = ft_json_get_bool(root, "converged", &converged, err);
    if (st == FT_OK && !converged)
        st = ft_error_set_at(err, FT_EPARSE, path, 0, "converged",
                             "this coupled trim did not converge; its delta is not final");
    if (st == FT_OK)
        st = ft_json_get_number(root, "iterations", &iters, err);
    if (st == FT_OK && !(iters >= 1.0 && iters == floor(iters)))
        st = ft_error_set_at(err, FT_EPARSE, path, 0, "iterations", "expected a count >= 1");
    cJSON_Delete(root);
    if (st != FT_OK)
        return st;
    /* the last iteration's delta: computed at the final kinematics */
    *iteration = (int)iters - 1;
    int m = snprintf(sub, sizeof sub, "%s/iter_%d", dir, *iteration);
    if (m < 0 || m >= (int)sizeof sub || cli_path(path, sub, "delta.csv"))
        return ft_error_set(err, FT_EINVAL, "--from-couple: path too long");
    st = read_delta(path, out, err);
    if (st != FT_OK)
        return st == FT_EIO ? FT_EPARSE : st;
    (*out)->qref = c->coupling.opt.qref;
    (*out)->q_floor = c->coupling.opt.q_floor;
    return FT_OK;
}
