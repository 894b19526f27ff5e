/* The writer of a series of field frames (io/h5fields.h): options, create
 * (adopting on resume the frames an earlier run wrote), the list of frames,
 * destroy. */
#define _POSIX_C_SOURCE 200809L

#include "io/h5fields_private.h"

#include <stdio.h>
#include <stdlib.h>

/* ---- writer life cycle -------------------------------------------------- */

void ft_fields_options_default(ft_fields_options *o)
{
    if (!o)
        return;
    o->length_unit = "m";
    o->time_unit = "s";
    o->precision = FT_FIELDS_DOUBLE;
    o->first_index = 0;
}

void ft_fields_entry_free(ft_fields_entry *e)
{
    free(e->fields);
    e->fields = NULL;
}

void ft_fields_writer_destroy(ft_fields_writer **wp)
{
    if (!wp || !*wp)
        return;
    ft_fields_writer *w = *wp;
    ft_fields_frame_abort(&w->open_frame);
    for (size_t i = 0; i < w->nframes; i++)
        ft_fields_entry_free(&w->frames[i]);
    free(w->frames);
    free(w->dir);
    free(w->prefix);
    free(w->collection_path);
    free(w);
    *wp = NULL;
}

unsigned ft_fields_writer_next_index(const ft_fields_writer *w)
{
    return w ? w->next_index : 0;
}

size_t ft_fields_writer_frame_count(const ft_fields_writer *w)
{
    return w ? w->nframes : 0;
}

const char *ft_fields_writer_collection_path(const ft_fields_writer *w)
{
    return w ? w->collection_path : NULL;
}

ft_status ft_fields_push_entry(ft_fields_writer *w, ft_fields_entry *e, ft_error *err)
{
    if (w->nframes == w->cap) {
        size_t cap = w->cap ? 2 * w->cap : 16;
        ft_fields_entry *bigger = realloc(w->frames, cap * sizeof *bigger);
        if (!bigger)
            return ft_error_set(err, FT_ENOMEM, "out of memory listing field frames");
        w->frames = bigger;
        w->cap = cap;
    }
    w->frames[w->nframes++] = *e;
    e->fields = NULL;
    return FT_OK;
}

static bool same_doubles(const double *a, const double *b, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (a[i] != b[i])
            return false;
    return true;
}

static bool info_matches_writer(const ft_fields_info *info, const ft_fields_writer *w)
{
    if (info->kind != w->kind)
        return false;
    if (w->kind == FT_FIELDS_VOLUME) {
        const ft_grid3 *a = &info->grid, *b = &w->grid;
        return a->n[0] == b->n[0] && a->n[1] == b->n[1] && a->n[2] == b->n[2] &&
               same_doubles(a->origin, b->origin, 3) && same_doubles(a->spacing, b->spacing, 3);
    }
    const ft_plane_grid *a = &info->plane, *b = &w->plane;
    return a->n[0] == b->n[0] && a->n[1] == b->n[1] && same_doubles(a->origin, b->origin, 3) &&
           same_doubles(a->axis_u, b->axis_u, 3) && same_doubles(a->axis_v, b->axis_v, 3) &&
           same_doubles(a->spacing, b->spacing, 2);
}

/* Resume: list the frames an earlier run wrote below first_index. */
static ft_status adopt_frames(ft_fields_writer *w, unsigned first_index, ft_error *err)
{
    ft_fields_info *info = malloc(sizeof *info);
    if (!info)
        return ft_error_set(err, FT_ENOMEM, "out of memory reading earlier field frames");
    ft_status st = FT_OK;
    for (unsigned i = 0; i < first_index && st == FT_OK; i++) {
        char *path = ft_strdup_printf("%s/%s_%04u.h5", w->dir, w->prefix, i);
        if (!path) {
            st = ft_error_set(err, FT_ENOMEM, "out of memory reading earlier field frames");
            break;
        }
        int precision = 8;
        if (!ft_file_exists(path)) {
            free(path);
            continue;
        }
        st = ft_fields_read_info_precision(path, info, &precision, err);
        if (st == FT_OK && !info_matches_writer(info, w))
            st = ft_error_set_at(err, FT_EINVAL, path, 0, NULL,
                                 "earlier field frame has a different grid than this run");
        if (st == FT_OK && info->index != i)
            st = ft_error_set_at(err, FT_EPARSE, path, 0, "index",
                                 "frame index attribute is %u, the file name says %u",
                                 info->index, i);
        ft_fields_entry e = {i, info->time, precision, info->nfields, NULL};
        if (st == FT_OK && info->nfields > 0) {
            e.fields = calloc(info->nfields, sizeof *e.fields);
            if (!e.fields)
                st = ft_error_set(err, FT_ENOMEM, "out of memory reading earlier field frames");
        }
        for (size_t k = 0; st == FT_OK && k < info->nfields; k++) {
            snprintf(e.fields[k].name, sizeof e.fields[k].name, "%s", info->names[k]);
            e.fields[k].vector = info->is_vector[k];
        }
        if (st == FT_OK)
            st = ft_fields_push_entry(w, &e, err);
        ft_fields_entry_free(&e);
        free(path);
    }
    free(info);
    return st;
}

static ft_status writer_create(const char *dir, const char *prefix, ft_fields_kind kind,
                               const ft_grid3 *grid, const ft_plane_grid *plane,
                               const ft_fields_options *opts, ft_fields_writer **out,
                               ft_error *err)
{
    if (!out)
        return ft_error_set(err, FT_EINVAL, "ft_fields_writer_create: NULL output handle");
    *out = NULL;
    if (!dir || !dir[0])
        return ft_error_set(err, FT_EINVAL, "ft_fields_writer_create: empty directory");
    if (!ft_fields_valid_prefix(prefix))
        return ft_error_set(err, FT_EINVAL,
                            "field output prefix '%s' must be 1-%d characters of A-Z a-z 0-9 _ - "
                            ". not starting with '.' or '-'",
                            prefix ? prefix : "(null)", FT_FIELDS_NAME_MAX);
    ft_fields_options o;
    ft_fields_options_default(&o);
    if (opts)
        o = *opts;
    if (!o.length_unit)
        o.length_unit = "";
    if (!o.time_unit)
        o.time_unit = "";
    if (!ft_fields_valid_units(o.length_unit) || !ft_fields_valid_units(o.time_unit))
        return ft_error_set(err, FT_EINVAL, "field output '%s': bad length or time unit", prefix);
    if (o.precision != FT_FIELDS_DOUBLE && o.precision != FT_FIELDS_FLOAT)
        return ft_error_set(err, FT_EINVAL, "field output '%s': unknown precision %d", prefix,
                            (int)o.precision);
    ft_status st = kind == FT_FIELDS_VOLUME ? ft_fields_check_grid(grid, err)
                                            : ft_fields_check_plane(plane, err);
    if (st != FT_OK) {
        ft_error_prefix(err, "field output '%s': ", prefix);
        return st;
    }
    st = ft_mkdir_p(dir, err);
    if (st != FT_OK)
        return st;

    ft_fields_writer *w = calloc(1, sizeof *w);
    if (!w)
        return ft_error_set(err, FT_ENOMEM, "out of memory creating field writer");
    w->kind = kind;
    if (grid)
        w->grid = *grid;
    if (plane)
        w->plane = *plane;
    w->precision = o.precision;
    w->next_index = o.first_index;
    snprintf(w->length_unit, sizeof w->length_unit, "%s", o.length_unit);
    snprintf(w->time_unit, sizeof w->time_unit, "%s", o.time_unit);
    w->dir = ft_strdup_printf("%s", dir);
    w->prefix = ft_strdup_printf("%s", prefix);
    w->collection_path = ft_strdup_printf("%s/%s.xmf", dir, prefix);
    if (!w->dir || !w->prefix || !w->collection_path) {
        ft_fields_writer_destroy(&w);
        return ft_error_set(err, FT_ENOMEM, "out of memory creating field writer");
    }
    ft_h5_quiet q;
    ft_h5_quiet_begin(&q);
    st = adopt_frames(w, o.first_index, err);
    ft_h5_quiet_end(&q);
    if (st != FT_OK) {
        ft_fields_writer_destroy(&w);
        return st;
    }
    *out = w;
    return FT_OK;
}

ft_status ft_fields_writer_create(const char *dir, const char *prefix, const ft_grid3 *grid,
                                  const ft_fields_options *opts, ft_fields_writer **out,
                                  ft_error *err)
{
    if (!grid)
        return ft_error_set(err, FT_EINVAL, "ft_fields_writer_create: NULL grid");
    return writer_create(dir, prefix, FT_FIELDS_VOLUME, grid, NULL, opts, out, err);
}

ft_status ft_fields_writer_create_plane(const char *dir, const char *prefix,
                                        const ft_plane_grid *plane,
                                        const ft_fields_options *opts, ft_fields_writer **out,
                                        ft_error *err)
{
    if (!plane)
        return ft_error_set(err, FT_EINVAL, "ft_fields_writer_create_plane: NULL plane");
    return writer_create(dir, prefix, FT_FIELDS_PLANE, NULL, plane, opts, out, err);
}
