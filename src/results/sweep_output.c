/* Sweep tables, JSON and plots (flaptrim/sweep_output.h). */
#include "flaptrim/sweep_output.h"

#include <stdio.h>
#include <stdlib.h>

#include <cJSON.h>

#include "flaptrim/csv.h"
#include "flaptrim/json_file.h"
#include "flaptrim/plot.h"
#include "flaptrim/results_json.h"
#include "io/fsutil.h"

/* The table's columns and rows, the JSON and the trim variables' values
 * are those of flaptrim/results_json.h (ft_sweep_*), so the C entry layer
 * returns what this writes. */

/* Converged points only: a failed point is not a trim and is not drawn. */
static ft_status plot(ft_output_set *set, const char *path, const ft_case *c,
                      const ft_sweep_range *r, const ft_sweep_point *pts, ft_error *err)
{
    int n = 0;
    double *buf = calloc((size_t)r->n * 8, sizeof *buf);
    if (!buf)
        return ft_error_set(err, FT_ENOMEM, "out of memory plotting");
    double *x = buf, *var[3], *P = buf + 4 * r->n, *LP = buf + 5 * r->n;
    for (int v = 0; v < 3; v++)
        var[v] = buf + (size_t)(1 + v) * r->n;
    int nv = c->trim.n_vars < 3 ? c->trim.n_vars : 3;
    for (int i = 0; i < r->n; i++) {
        if (!pts[i].converged)
            continue;
        x[n] = pts[i].value;
        for (int v = 0; v < nv; v++)
            var[v][n] = ft_sweep_var_value(&pts[i], c->trim.vars[v], FT_WING_RIGHT);
        P[n] = pts[i].mean.power * 1e6;
        LP[n] = pts[i].mean.lift_to_power;
        n++;
    }
    ft_status st = FT_OK;
    if (n > 0) {
        ft_plot_series sv[3], sp = {x, P, (size_t)n, NULL, FT_MARKER_CIRCLE, FT_LINE_SOLID},
                              sl = {x, LP, (size_t)n, NULL, FT_MARKER_CIRCLE, FT_LINE_SOLID};
        static const ft_plot_marker marks[3] = {FT_MARKER_CIRCLE, FT_MARKER_SQUARE,
                                                FT_MARKER_TRIANGLE};
        for (int v = 0; v < nv; v++)
            sv[v] = (ft_plot_series){
                x, var[v], (size_t)n, ft_trim_var_name(c->trim.vars[v]), marks[v], FT_LINE_SOLID};
        ft_plot_panel panels[3] = {{"trim variables [deg]", sv, (size_t)nv, true, false, 0.0},
                                   {"power [uW]", &sp, 1, false, false, 0.0},
                                   {"L/P [N/W]", &sl, 1, false, false, 0.0}};
        char xlabel[300], title[300];
        snprintf(xlabel, sizeof xlabel, "%.128s%s%.32s%s", r->key, r->unit[0] ? " [" : "", r->unit,
                 r->unit[0] ? "]" : "");
        snprintf(title, sizeof title, "trim sweep: %.200s", c->source);
        ft_plot_panels_spec spec = {path, title, xlabel, panels, 3, 1000, 1000, set};
        st = ft_plot_panels(&spec, err);
    }
    free(buf);
    return st;
}

static ft_status write_table(ft_output_set *set, const char *path, const ft_case *c,
                             const ft_sweep_range *r, const ft_sweep_point *pts, ft_error *err)
{
    ft_sweep_header *h = calloc(1, sizeof *h);
    if (!h)
        return ft_error_set(err, FT_ENOMEM, "out of memory");
    ft_sweep_header_make(c, r, h);
    ft_csv_writer *w = NULL;
    ft_status st = ft_csv_writer_open(path, h->n, h->ptr, FT_CSV_ALLOW_NONFINITE, &w, err);
    for (int i = 0; st == FT_OK && i < r->n; i++) {
        double row[FT_SWEEP_MAX_COLUMNS];
        ft_sweep_row(c, &pts[i], row);
        st = ft_csv_writer_row(w, row, err);
    }
    st = ft_csv_writer_end_into(&w, set, st, err);
    free(h);
    return st;
}

ft_status ft_sweep_write_outputs(ft_output_set *set, const char *dir, const char *stem,
                                 const ft_case *c, const ft_sweep_range *r,
                                 const ft_sweep_point *pts, char **json_text, ft_error *err)
{
    if (json_text)
        *json_text = NULL;
    cJSON *js = ft_sweep_result_json(c, r, pts);
    ft_output_set *own = NULL;
    char path[FT_PATH_MAX];
    ft_status st = js ? FT_OK : ft_error_set(err, FT_ENOMEM, "out of memory");
    if (st == FT_OK && !set) {
        st = ft_output_set_create(&own, err);
        set = own;
    }
    if (st == FT_OK)
        st = ft_path_join(path, sizeof path, dir, stem, ".csv", err);
    if (st == FT_OK)
        st = write_table(set, path, c, r, pts, err);
    if (st == FT_OK)
        st = ft_path_join(path, sizeof path, dir, stem, ".json", err);
    if (st == FT_OK)
        st = ft_json_write_into(set, path, js, err);
    if (st == FT_OK && c->output.plots) {
        st = ft_path_join(path, sizeof path, dir, stem, ".png", err);
        if (st == FT_OK)
            st = plot(set, path, c, r, pts, err);
    }
    if (own) {
        if (st == FT_OK)
            st = ft_output_set_commit(&own, err);
        else
            ft_output_set_abort(&own);
    }
    if (st == FT_OK && json_text) {
        *json_text = cJSON_Print(js);
        if (!*json_text)
            st = ft_error_set(err, FT_ENOMEM, "out of memory");
    }
    cJSON_Delete(js);
    return st;
}
