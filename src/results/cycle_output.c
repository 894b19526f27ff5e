/* The files of one evaluated cycle (flaptrim/loads_io.h). */
#include <stdio.h>

#include "flaptrim/json_file.h"
#include "flaptrim/loads_io.h"
#include "flaptrim/results_json.h"
#include "io/fsutil.h"

/* The summary with the command's own keys after the shared ones. */
static cJSON *summary_json(const ft_cycle_output *o)
{
    cJSON *s = ft_cycle_summary_json(o->command, o->c, o->vehicle, o->loads);
    const cJSON *item = NULL;
    if (s && o->extra)
        cJSON_ArrayForEach(item, o->extra)
        {
            cJSON *copy = cJSON_Duplicate(item, 1);
            if (copy)
                cJSON_AddItemToObject(s, item->string, copy);
        }
    return s;
}

ft_status ft_write_cycle_outputs(ft_output_set *set, const char *dir, const ft_cycle_output *o,
                                 cJSON **summary, ft_error *err)
{
    *summary = NULL;
    char path[FT_PATH_MAX];
    ft_status st = ft_path_join(path, sizeof path, dir, o->stem, ".csv", err);
    if (st == FT_OK)
        st = ft_write_history_csv(set, path, o->history ? o->history : o->loads, err);
    cJSON *s = NULL;
    if (st == FT_OK) {
        s = summary_json(o);
        if (!s)
            st = ft_error_set(err, FT_ENOMEM, "out of memory building summary.json");
    }
    if (st == FT_OK)
        st = ft_path_join(path, sizeof path, dir, o->summary_name, "", err);
    if (st == FT_OK)
        st = ft_json_write_into(set, path, s, err);
    if (st == FT_OK && o->c->output.plots) {
        char title[256];
        snprintf(title, sizeof title, "%s: one cycle of airloads", o->command);
        st = ft_path_join(path, sizeof path, dir, o->stem, ".png", err);
        if (st == FT_OK)
            st = ft_plot_history(set, path, title, o->loads, err);
    }
    if (st != FT_OK) {
        cJSON_Delete(s);
        return st;
    }
    *summary = s;
    return FT_OK;
}
