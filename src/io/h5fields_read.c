/* Reading field files back (io/h5fields.h): their attributes, then scalar
 * or vector slabs; also what the writer adopts on resume. */
#define _POSIX_C_SOURCE 200809L

#include "io/h5fields_private.h"

#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* ---- reading back ------------------------------------------------------- */

typedef struct {
    const char *path;
    ft_fields_info *info;
    int precision; /* of the first field; 0 before */
    ft_status st;
    ft_error *err;
} list_ctx;

/* Check one dataset of a field file and add it to the list. */
static herr_t list_cb(hid_t g, const char *name, const ft_h5_link_info *li, void *data)
{
    (void)li;
    list_ctx *c = data;
    if (strcmp(name, "mesh") == 0)
        return 0;
    hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
    if (d < 0)
        return 0; /* not a dataset: nothing of ours */
    char kind[16];
    hid_t t = H5Dget_type(d), s = H5Dget_space(d);
    hsize_t got[8] = {0}, want[4];
    int rank = s >= 0 ? H5Sget_simple_extent_ndims(s) : -1;
    if (rank >= 0 && rank <= 8)
        H5Sget_simple_extent_dims(s, got, NULL);
    bool vector = false;
    ft_status st = FT_OK;
    if (ft_h5_get_attr_string(d, "kind", kind, sizeof kind) < 0 ||
        (strcmp(kind, "scalar") != 0 && strcmp(kind, "vector") != 0))
        st = ft_error_set_at(c->err, FT_EPARSE, c->path, 0, name,
                             "dataset has no valid 'kind' attribute (scalar or vector)");
    else
        vector = strcmp(kind, "vector") == 0;
    int wrank = ft_fields_dims(c->info->kind, &c->info->grid, &c->info->plane, vector, want);
    if (st == FT_OK) {
        bool ok = rank == wrank;
        for (int k = 0; ok && k < wrank; k++)
            ok = got[k] == want[k];
        if (!ok)
            st = ft_error_set_at(c->err, FT_EPARSE, c->path, 0, name,
                                 "dataset shape does not match the grid in the file attributes");
    }
    size_t size = t >= 0 ? H5Tget_size(t) : 0;
    if (st == FT_OK && (t < 0 || H5Tget_class(t) != H5T_FLOAT || (size != 4 && size != 8)))
        st = ft_error_set_at(c->err, FT_EPARSE, c->path, 0, name,
                             "dataset is not 4- or 8-byte floating point");
    if (st == FT_OK && c->info->nfields == FT_FIELDS_MAX)
        st = ft_error_set_at(c->err, FT_EPARSE, c->path, 0, name, "more than %d fields",
                             FT_FIELDS_MAX);
    if (st == FT_OK && strlen(name) > FT_FIELDS_NAME_MAX)
        st = ft_error_set_at(c->err, FT_EPARSE, c->path, 0, NULL, "field name too long");
    if (st == FT_OK) {
        size_t k = c->info->nfields++;
        snprintf(c->info->names[k], sizeof c->info->names[k], "%s", name);
        c->info->is_vector[k] = vector;
        if (c->precision == 0)
            c->precision = (int)size;
    }
    if (t >= 0)
        H5Tclose(t);
    if (s >= 0)
        H5Sclose(s);
    H5Dclose(d);
    c->st = st;
    return st == FT_OK ? 0 : 1;
}

static ft_status parse_fail(ft_error *err, const char *path, const char *key, const char *what)
{
    return ft_error_set_at(err, FT_EPARSE, path, 0, key, "%s", what);
}

/* Open `path` and read its attributes into `info`; `*file` stays open on
 * success (the caller closes it). Runs inside a quiet section. */
static ft_status open_field_file(const char *path, hid_t *file, ft_fields_info *info,
                                 int *precision, ft_error *err)
{
    *file = -1;
    memset(info, 0, sizeof *info);
    if (!path || !path[0])
        return ft_error_set(err, FT_EINVAL, "field file: empty path");
    if (access(path, R_OK) != 0)
        return ft_error_set_at(err, FT_EIO, path, 0, NULL, "cannot open field file: %s",
                               ft_describe_errno(errno).text);
    hid_t fapl = ft_h5_fapl();
    hid_t f = fapl >= 0 ? H5Fopen(path, H5F_ACC_RDONLY, fapl) : -1;
    if (fapl >= 0)
        H5Pclose(fapl);
    if (f < 0)
        return ft_h5_error(err, FT_EPARSE, path, NULL,
                           "not a readable HDF5 file (truncated or corrupt?)");
    ft_status st = FT_OK;
    char text[64];
    long long v = 0;
    if (ft_h5_get_attr_string(f, "format", text, sizeof text) < 0 ||
        strcmp(text, FT_FIELDS_FORMAT) != 0)
        st = parse_fail(err, path, "format", "not a flaptrim field file");
    else if (ft_h5_get_attr_int64(f, "format_version", &v) < 0 || v < 1 ||
             v > FT_FIELDS_FORMAT_VERSION)
        st = ft_error_set_at(err, FT_EPARSE, path, 0, "format_version",
                             "field file format version %lld is not supported (this build "
                             "reads 1 to %d)",
                             v, FT_FIELDS_FORMAT_VERSION);
    if (st == FT_OK) {
        if (ft_h5_get_attr_string(f, "kind", text, sizeof text) < 0)
            st = parse_fail(err, path, "kind", "missing 'kind' attribute");
        else if (strcmp(text, "volume") == 0)
            info->kind = FT_FIELDS_VOLUME;
        else if (strcmp(text, "plane") == 0)
            info->kind = FT_FIELDS_PLANE;
        else
            st = parse_fail(err, path, "kind", "'kind' is neither volume nor plane");
    }
    if (st == FT_OK &&
        (ft_h5_get_attr_doubles(f, "time", &info->time, 1) < 0 ||
         ft_h5_get_attr_int64(f, "index", &v) < 0 || v < 0 || v > (long long)UINT_MAX))
        st = parse_fail(err, path, "time", "missing or bad 'time'/'index' attributes");
    if (st == FT_OK)
        info->index = (unsigned)v;
    long long n[3] = {0, 0, 0};
    int nd = info->kind == FT_FIELDS_VOLUME ? 3 : 2;
    if (st == FT_OK && ft_h5_get_attr_int64s(f, "n", n, (size_t)nd) < 0)
        st = parse_fail(err, path, "n", "missing or bad 'n' attribute");
    for (int d = 0; st == FT_OK && d < nd; d++)
        if (n[d] < 1)
            st = parse_fail(err, path, "n", "'n' must be >= 1");
    ft_error sub;
    if (st == FT_OK && info->kind == FT_FIELDS_VOLUME) {
        ft_grid3 *g = &info->grid;
        for (int d = 0; d < 3; d++)
            g->n[d] = (size_t)n[d];
        if (ft_h5_get_attr_doubles(f, "origin", g->origin, 3) < 0 ||
            ft_h5_get_attr_doubles(f, "spacing", g->spacing, 3) < 0)
            st = parse_fail(err, path, "origin", "missing or bad 'origin'/'spacing' attributes");
        else if (ft_fields_check_grid(g, &sub) != FT_OK)
            st = ft_error_set_at(err, FT_EPARSE, path, 0, NULL, "%s", sub.message);
    } else if (st == FT_OK) {
        ft_plane_grid *p = &info->plane;
        p->n[0] = (size_t)n[0];
        p->n[1] = (size_t)n[1];
        if (ft_h5_get_attr_doubles(f, "origin", p->origin, 3) < 0 ||
            ft_h5_get_attr_doubles(f, "axis_u", p->axis_u, 3) < 0 ||
            ft_h5_get_attr_doubles(f, "axis_v", p->axis_v, 3) < 0 ||
            ft_h5_get_attr_doubles(f, "spacing", p->spacing, 2) < 0)
            st = parse_fail(err, path, "origin", "missing or bad plane attributes");
        else if (ft_fields_check_plane(p, &sub) != FT_OK)
            st = ft_error_set_at(err, FT_EPARSE, path, 0, NULL, "%s", sub.message);
    }
    if (st == FT_OK) {
        list_ctx c = {path, info, 0, FT_OK, err};
        hsize_t idx = 0;
        /* in the order they were written where the file keeps it (untimed()):
         * a resumed run lists an earlier frame's fields as the run that
         * wrote it did; by name in a file that does not */
        herr_t rc = FT_H5_LITERATE(f, H5_INDEX_CRT_ORDER, H5_ITER_INC, &idx, list_cb, &c);
        if (rc < 0 && c.st == FT_OK && info->nfields == 0) {
            idx = 0;
            rc = FT_H5_LITERATE(f, H5_INDEX_NAME, H5_ITER_INC, &idx, list_cb, &c);
        }
        if (c.st != FT_OK)
            st = c.st;
        else if (rc < 0)
            st = ft_h5_error(err, FT_EPARSE, path, NULL, "cannot list the datasets");
        *precision = c.precision ? c.precision : 8;
    }
    if (st != FT_OK) {
        H5Fclose(f);
        return st;
    }
    *file = f;
    return FT_OK;
}

ft_status ft_fields_read_info_precision(const char *path, ft_fields_info *info, int *precision,
                                        ft_error *err)
{
    hid_t f = -1;
    ft_status st = open_field_file(path, &f, info, precision, err);
    if (f >= 0)
        H5Fclose(f);
    return st;
}

ft_status ft_fields_read_info(const char *path, ft_fields_info *info, ft_error *err)
{
    if (!info)
        return ft_error_set(err, FT_EINVAL, "ft_fields_read_info: NULL info");
    ft_h5_quiet q;
    ft_h5_quiet_begin(&q);
    int precision = 8;
    ft_status st = ft_fields_read_info_precision(path, info, &precision, err);
    ft_h5_quiet_end(&q);
    return st;
}

static ft_status read_field(const char *path, const char *name, size_t first, size_t count,
                            double *scalar, double *const comp[3], ft_error *err)
{
    bool vector = comp != NULL;
    if (!name || (!vector && !scalar) || (vector && (!comp[0] || !comp[1] || !comp[2])))
        return ft_error_set(err, FT_EINVAL, "field read: NULL argument");
    ft_fields_info *info = malloc(sizeof *info);
    if (!info)
        return ft_error_set(err, FT_ENOMEM, "out of memory reading field file");
    ft_h5_quiet q;
    ft_h5_quiet_begin(&q);
    hid_t f = -1, d = -1, fspace = -1, mspace = -1;
    double *row_buf = NULL;
    int precision = 8;
    ft_status st = open_field_file(path, &f, info, &precision, err);
    size_t k = 0;
    while (st == FT_OK && k < info->nfields && strcmp(info->names[k], name) != 0)
        k++;
    if (st == FT_OK && k == info->nfields)
        st = ft_error_set_at(err, FT_EKEY, path, 0, name, "no such field in the file");
    if (st == FT_OK && info->is_vector[k] != vector)
        st = ft_error_set_at(err, FT_EINVAL, path, 0, name, "field is a %s, read as a %s",
                             info->is_vector[k] ? "vector" : "scalar",
                             vector ? "vector" : "scalar");
    size_t nslow = st == FT_OK ? ft_fields_kind_slow(info->kind, &info->grid, &info->plane) : 0;
    size_t row = st == FT_OK ? ft_fields_kind_row(info->kind, &info->grid, &info->plane) : 0;
    if (st == FT_OK && (count == 0 || first >= nslow || count > nslow - first))
        st = ft_error_set_at(err, FT_EINVAL, path, 0, name,
                             "slab [%zu, %zu) is empty or outside [0, %zu)", first, first + count,
                             nslow);
    hsize_t dims[4];
    int rank =
        st == FT_OK ? ft_fields_dims(info->kind, &info->grid, &info->plane, vector, dims) : 0;
    if (st == FT_OK) {
        d = H5Dopen2(f, name, H5P_DEFAULT);
        fspace = d >= 0 ? H5Dget_space(d) : -1;
        if (fspace < 0)
            st = ft_h5_error(err, FT_EPARSE, path, name, "cannot open dataset");
    }
    if (st == FT_OK && vector) {
        row_buf = malloc(row * 3 * sizeof *row_buf);
        if (!row_buf)
            st = ft_error_set(err, FT_ENOMEM, "out of memory reading field '%s'", name);
    }
    if (st == FT_OK) {
        hsize_t start[4] = {0, 0, 0, 0}, cnt[4];
        for (int i = 0; i < rank; i++)
            cnt[i] = dims[i];
        hsize_t nmem = vector ? (hsize_t)(row * 3) : (hsize_t)(count * row);
        mspace = H5Screate_simple(1, &nmem, NULL);
        herr_t rc = mspace >= 0 ? 0 : -1;
        const int ax = ft_fields_slab_axis(info->kind);
        if (!vector) {
            start[ax] = first;
            cnt[ax] = count;
            if (rc >= 0)
                rc = H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, NULL, cnt, NULL);
            if (rc >= 0)
                rc = H5Dread(d, H5T_NATIVE_DOUBLE, mspace, fspace, H5P_DEFAULT, scalar);
        }
        cnt[ax] = 1;
        for (size_t s = 0; vector && s < count && rc >= 0; s++) {
            start[ax] = first + s;
            rc = H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, NULL, cnt, NULL);
            if (rc >= 0)
                rc = H5Dread(d, H5T_NATIVE_DOUBLE, mspace, fspace, H5P_DEFAULT, row_buf);
            for (size_t i = 0; rc >= 0 && i < row; i++)
                for (int c = 0; c < 3; c++)
                    comp[c][s * row + i] = row_buf[i * 3 + (size_t)c];
        }
        if (rc < 0)
            st = ft_h5_error(err, FT_EPARSE, path, name, "cannot read dataset");
    }
    free(row_buf);
    if (mspace >= 0)
        H5Sclose(mspace);
    if (fspace >= 0)
        H5Sclose(fspace);
    if (d >= 0)
        H5Dclose(d);
    if (f >= 0)
        H5Fclose(f);
    ft_h5_quiet_end(&q);
    free(info);
    return st;
}

ft_status ft_fields_read_scalar(const char *path, const char *name, size_t first, size_t count,
                                double *data, ft_error *err)
{
    return read_field(path, name, first, count, data, NULL, err);
}

ft_status ft_fields_read_vector(const char *path, const char *name, size_t first, size_t count,
                                double *const comp[3], ft_error *err)
{
    if (!comp)
        return ft_error_set(err, FT_EINVAL, "field read: NULL components");
    return read_field(path, name, first, count, NULL, comp, err);
}
