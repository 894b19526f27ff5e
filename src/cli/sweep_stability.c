/* sweep --stability (cli/sweep_stability.h). */
#include "sweep_stability.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flaptrim/stability.h"
#include "flaptrim/csv.h"
#include "flaptrim/output.h"
#include "flaptrim/plot.h"

enum { NCOL = 11, MAX_ROOTS = 2 * FT_SX_N };

/* Root-locus points of one system: both members of each pair. */
typedef struct {
    double *re, *im;
    size_t n;
} locus;

static void locus_add(locus *l, const ft_mode *md)
{
    l->re[l->n] = md->re;
    l->im[l->n++] = md->im;
    if (md->oscillatory) {
        l->re[l->n] = md->re;
        l->im[l->n++] = -md->im;
    }
}

static ft_status write_rows(ft_csv_writer *w, double value, int point,
                            const ft_stability_result *r, locus l[2], ft_error *err)
{
    ft_status st = FT_OK;
    for (int sys = 0; sys < 2 && st == FT_OK; sys++) {
        const ft_mode *m = sys ? r->lat : r->lon;
        for (int i = 0; i < (sys ? r->n_lat : r->n_lon) && st == FT_OK; i++) {
            double row[NCOL] = {value,      point,          sys,         i,
                                m[i].re,    m[i].im,        m[i].re_nd,  m[i].im_nd,
                                m[i].stable, m[i].oscillatory, r->floquet_difference};
            st = ft_csv_writer_row(w, row, err);
            locus_add(&l[sys], &m[i]);
        }
    }
    return st;
}

void cli_stability_options(const ft_case *c, ft_stability_options *opt)
{
    ft_stability_options_default(opt);
    opt->samples = c->trim.samples + c->trim.samples % 2;
    if (opt->samples < 8)
        opt->samples = 8;
}

int sweep_stability(const cli_args *a, const ft_case *c, const ft_sweep_range *range,
                    const ft_sweep_point *pts, ft_aero_model *m)
{
    char key[96];
    snprintf(key, sizeof key, "%.60s%s%.30s", range->key, range->unit[0] ? "_" : "", range->unit);
    const char *names[NCOL] = {key,      "point",  "system", "mode",   "re_per_s",
                               "im_per_s", "re_nd", "im_nd",  "stable", "oscillatory",
                               "floquet_difference"};
    ft_error err;
    const char *dir;
    int rc = cli_output_dir(a, c, &dir);
    if (rc != EXIT_OK)
        return rc;
    ft_case *ci = malloc(sizeof *ci);
    ft_stability_result *r = malloc(sizeof *r);
    size_t cap = (size_t)range->n * MAX_ROOTS;
    double *buf = malloc(sizeof(double) * 4 * cap);
    locus l[2] = {{buf, buf + cap, 0}, {buf + 2 * cap, buf + 3 * cap, 0}};
    ft_output_set *set = NULL;
    ft_csv_writer *w = NULL;
    char path[FT_PATH_MAX];
    ft_status st = ci && r && buf ? ft_output_set_create(&set, &err)
                                  : ft_error_set(&err, FT_ENOMEM, "out of memory");
    if (st == FT_OK && !cli_path(path, dir, "stability_sweep.csv"))
        st = ft_csv_writer_open(path, NCOL, names, 0, &w, &err);
    ft_stability_options opt;
    cli_stability_options(c, &opt);
    for (int i = 0; st == FT_OK && i < range->n; i++) {
        if (!pts[i].converged)
            continue;
        ft_vehicle v;
        st = ft_sweep_case_at(c, range, i, NULL, ci, NULL, &err);
        if (st == FT_OK)
            st = ft_vehicle_init(&ci->vehicle, &v, &err);
        if (st == FT_OK)
            st = ft_stability_analyse(m, &v, &pts[i].flight, &pts[i].kinematics, &opt, r, &err);
        if (st == FT_OK)
            st = write_rows(w, pts[i].value, i, r, l, &err);
        if (st == FT_OK && !a->quiet)
            fprintf(stderr, "sweep: stability at %s = %g %s: %d longitudinal, %d lateral modes\n",
                    range->key, pts[i].value, range->unit, r->n_lon, r->n_lat);
    }
    st = ft_csv_writer_end_into(&w, set, st, &err);
    if (st == FT_OK && c->output.plots && l[0].n + l[1].n > 0 &&
        !cli_path(path, dir, "root_locus.png")) {
        ft_plot_series s[2];
        size_t ns = 0;
        static const char *const label[2] = {"longitudinal", "lateral"};
        for (int k = 0; k < 2; k++)
            if (l[k].n)
                s[ns++] = (ft_plot_series){l[k].re, l[k].im, l[k].n, label[k],
                                           k ? FT_MARKER_CROSS : FT_MARKER_CIRCLE, FT_LINE_NONE};
        char title[160];
        snprintf(title, sizeof title, "root locus over %.60s = %g..%g %.20s", range->key,
                 ft_sweep_value(range, 0), ft_sweep_value(range, range->n - 1), range->unit);
        ft_plot_spec spec = {path, title, "Re #gl [1/s]", "Im #gl [1/s]", s, ns, true, true,
                             0.0, 0, 0, set};
        st = ft_plot_lines(&spec, &err);
    }
    if (st == FT_OK)
        st = ft_output_set_commit(&set, &err);
    ft_output_set_abort(&set);
    free(ci);
    free(r);
    free(buf);
    return st == FT_OK ? EXIT_OK : cli_fail(&err);
}
