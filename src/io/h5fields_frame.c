/* A frame of field output (io/h5fields.h): begin, put scalar and vector
 * slabs, commit (publishing the .h5, its .xmf and the collection) or abort. */
#define _POSIX_C_SOURCE 200809L

#include "io/h5fields_private.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef struct {
    ft_fields_desc desc;
    char units[FT_FIELDS_UNIT_MAX + 1];
    hid_t dset;
    bool *done; /* per slow index: written */
    size_t ndone;
} frame_field;

struct ft_fields_frame {
    ft_fields_writer *w;
    unsigned index;
    double time;
    char *h5_path;  /* DIR/PREFIX_NNNN.h5 */
    char *xmf_path; /* DIR/PREFIX_NNNN.xmf */
    ft_atomic_file *h5;
    hid_t file;
    frame_field fields[FT_FIELDS_MAX];
    size_t nfields;
    double *row_buf; /* one interleaved row of a vector field */
};

static size_t writer_slow(const ft_fields_writer *w)
{
    return ft_fields_kind_slow(w->kind, &w->grid, &w->plane);
}

static size_t writer_row(const ft_fields_writer *w)
{
    return ft_fields_kind_row(w->kind, &w->grid, &w->plane);
}

/* Open an atomic file, first removing a temporary of this very process
 * left by an earlier, interrupted run that had the same process id (common
 * in containers, where the program is often pid 1). The temporary's name,
 * "PATH.tmp.<pid>", is the one io/fsutil.h documents. One writer per path
 * per process is assumed. */
static ft_status atomic_open_fresh(const char *path, ft_atomic_file **out, ft_error *err)
{
    char *stale = ft_strdup_printf("%s.tmp.%ld", path, (long)getpid());
    if (!stale)
        return ft_error_set_at(err, FT_ENOMEM, path, 0, NULL, "out of memory");
    unlink(stale);
    free(stale);
    return ft_atomic_open(path, out, err);
}

/* ---- frames ------------------------------------------------------------- */

static void frame_free(void *p)
{
    ft_fields_frame *f = p;
    for (size_t i = 0; i < f->nfields; i++) {
        free(f->fields[i].done);
        f->fields[i].dset = -1; /* closed with the file */
    }
    ft_h5_discard(f->file); /* an aborted frame's file is removed */
    f->file = -1;
    ft_atomic_abort(&f->h5);
    free(f->row_buf);
    free(f->h5_path);
    free(f->xmf_path);
    if (f->w && f->w->open_frame == f)
        f->w->open_frame = NULL;
    free(f);
}

void ft_fields_frame_abort(ft_fields_frame **fp)
{
    if (!fp || !*fp)
        return;
    ft_h5_quiet_release(frame_free, *fp);
    *fp = NULL;
}

/* Root attributes: everything needed to interpret the file without XDMF. */
static herr_t write_root_attrs(const ft_fields_frame *f)
{
    const ft_fields_writer *w = f->w;
    hid_t r = f->file;
    bool ok = ft_h5_attr_string(r, "format", FT_FIELDS_FORMAT) >= 0 &&
              ft_h5_attr_int64(r, "format_version", FT_FIELDS_FORMAT_VERSION) >= 0 &&
              ft_h5_attr_string(r, "kind", w->kind == FT_FIELDS_VOLUME ? "volume" : "plane") >= 0 &&
              ft_h5_attr_double(r, "time", f->time) >= 0 &&
              ft_h5_attr_int64(r, "index", (long long)f->index) >= 0 &&
              ft_h5_attr_string(r, "time_unit", w->time_unit) >= 0 &&
              ft_h5_attr_string(r, "length_unit", w->length_unit) >= 0 &&
              ft_h5_attr_string(r, "center", "node") >= 0;
    if (!ok)
        return -1;
    if (w->kind == FT_FIELDS_VOLUME) {
        const ft_grid3 *g = &w->grid;
        long long n[3] = {(long long)g->n[0], (long long)g->n[1], (long long)g->n[2]};
        double box[3];
        for (int d = 0; d < 3; d++)
            box[d] = (double)g->n[d] * g->spacing[d];
        ok = ft_h5_attr_int64s(r, "n", n, 3) >= 0 &&
             ft_h5_attr_doubles(r, "origin", g->origin, 3) >= 0 &&
             ft_h5_attr_doubles(r, "spacing", g->spacing, 3) >= 0 &&
             ft_h5_attr_doubles(r, "box_length", box, 3) >= 0 &&
             ft_h5_attr_string(r, "axis_order", "datasets are (z, y, x[, component]), x fastest; "
                                                 "n, origin, spacing, box_length are x, y, z") >= 0;
    } else {
        const ft_plane_grid *p = &w->plane;
        long long n[2] = {(long long)p->n[0], (long long)p->n[1]};
        ok = ft_h5_attr_int64s(r, "n", n, 2) >= 0 &&
             ft_h5_attr_doubles(r, "origin", p->origin, 3) >= 0 &&
             ft_h5_attr_doubles(r, "axis_u", p->axis_u, 3) >= 0 &&
             ft_h5_attr_doubles(r, "axis_v", p->axis_v, 3) >= 0 &&
             ft_h5_attr_doubles(r, "spacing", p->spacing, 2) >= 0 &&
             ft_h5_attr_string(r, "axis_order", "datasets are (v, u[, component]), u fastest; "
                                                 "n and spacing are u, v") >= 0;
    }
    return ok ? 0 : -1;
}

/* The positions of a plane's points, /mesh/xyz of shape (nv, nu, 3). */
/* A creation property list of `cls` without object times (HDF5 records
 * them by default), so that the same fields give the same file, bit for
 * bit, and for a file with its datasets' creation order, in which they
 * are read back; negative on failure. */
static hid_t untimed(hid_t cls)
{
    hid_t p = H5Pcreate(cls);
    if (p >= 0 && (H5Pset_obj_track_times(p, 0) < 0 ||
                   (cls == H5P_FILE_CREATE &&
                    H5Pset_link_creation_order(p, H5P_CRT_ORDER_TRACKED |
                                                      H5P_CRT_ORDER_INDEXED) < 0))) {
        H5Pclose(p);
        return -1;
    }
    return p;
}

static herr_t write_plane_mesh(hid_t file, const ft_plane_grid *p)
{
    size_t nu = p->n[0], nv = p->n[1];
    double *xyz = malloc(nu * nv * 3 * sizeof *xyz);
    if (!xyz)
        return -1;
    for (size_t j = 0; j < nv; j++)
        for (size_t i = 0; i < nu; i++)
            for (int c = 0; c < 3; c++)
                xyz[(j * nu + i) * 3 + (size_t)c] = p->origin[c] +
                                                    (double)i * p->spacing[0] * p->axis_u[c] +
                                                    (double)j * p->spacing[1] * p->axis_v[c];
    herr_t rc = -1;
    hsize_t dims[4] = {1, nv, nu, 3};
    hid_t gcpl = untimed(H5P_GROUP_CREATE), dcpl = untimed(H5P_DATASET_CREATE);
    hid_t g = H5Gcreate2(file, "mesh", H5P_DEFAULT, gcpl, H5P_DEFAULT);
    hid_t s = H5Screate_simple(4, dims, NULL);
    hid_t d = -1;
    if (g >= 0 && s >= 0)
        d = H5Dcreate2(g, "xyz", H5T_IEEE_F64LE, s, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    if (gcpl >= 0)
        H5Pclose(gcpl);
    if (dcpl >= 0)
        H5Pclose(dcpl);
    if (d >= 0)
        rc = H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, xyz);
    if (d >= 0 && H5Dclose(d) < 0)
        rc = -1;
    if (s >= 0)
        H5Sclose(s);
    if (g >= 0 && H5Gclose(g) < 0)
        rc = -1;
    free(xyz);
    return rc;
}

ft_status ft_fields_frame_begin(ft_fields_writer *w, double time, ft_fields_frame **out,
                                ft_error *err)
{
    if (!out)
        return ft_error_set(err, FT_EINVAL, "ft_fields_frame_begin: NULL output handle");
    *out = NULL;
    if (!w)
        return ft_error_set(err, FT_EINVAL, "ft_fields_frame_begin: NULL writer");
    if (w->open_frame)
        return ft_error_set(err, FT_EINVAL, "field output '%s': frame %u is still open",
                            w->prefix, w->open_frame->index);
    if (!isfinite(time))
        return ft_error_set(err, FT_EINVAL, "field output '%s': time is not finite", w->prefix);
    if (w->nframes > 0 && !(time > w->frames[w->nframes - 1].time))
        return ft_error_set(err, FT_EINVAL,
                            "field output '%s': time %.17g is not later than the last frame's "
                            "(%.17g, frame %u)",
                            w->prefix, time, w->frames[w->nframes - 1].time,
                            w->frames[w->nframes - 1].index);
    ft_fields_frame *f = calloc(1, sizeof *f);
    if (!f)
        return ft_error_set(err, FT_ENOMEM, "out of memory opening field frame");
    f->w = w;
    f->file = -1;
    f->index = w->next_index;
    f->time = time;
    f->h5_path = ft_strdup_printf("%s/%s_%04u.h5", w->dir, w->prefix, f->index);
    f->xmf_path = ft_strdup_printf("%s/%s_%04u.xmf", w->dir, w->prefix, f->index);
    f->row_buf = malloc(writer_row(w) * 3 * sizeof *f->row_buf);
    if (!f->h5_path || !f->xmf_path || !f->row_buf) {
        frame_free(f);
        return ft_error_set(err, FT_ENOMEM, "out of memory opening field frame");
    }

    ft_h5_quiet q;
    ft_h5_quiet_begin(&q);
    hid_t fapl = -1;
    ft_status st = atomic_open_fresh(f->h5_path, &f->h5, err);
    if (st == FT_OK)
        st = ft_atomic_release_stream(f->h5, err);
    if (st == FT_OK) {
        fapl = ft_h5_fapl();
        hid_t fcpl = untimed(H5P_FILE_CREATE); /* the root group's times */
        if (fapl >= 0 && fcpl >= 0)
            f->file = H5Fcreate(ft_atomic_temp_path(f->h5), H5F_ACC_TRUNC, fcpl, fapl);
        if (fcpl >= 0)
            H5Pclose(fcpl);
        if (f->file < 0)
            st = ft_h5_error(err, FT_EIO, f->h5_path, NULL, "cannot create HDF5 file");
    }
    if (st == FT_OK && write_root_attrs(f) < 0)
        st = ft_h5_error(err, FT_EIO, f->h5_path, NULL, "cannot write file attributes");
    if (st == FT_OK && w->kind == FT_FIELDS_PLANE && write_plane_mesh(f->file, &w->plane) < 0)
        st = ft_h5_error(err, FT_EIO, f->h5_path, "mesh/xyz", "cannot write plane point positions");
    if (fapl >= 0)
        H5Pclose(fapl);
    if (st != FT_OK)
        frame_free(f);
    ft_h5_quiet_end(&q);
    if (st != FT_OK)
        return st;
    w->open_frame = f;
    *out = f;
    return FT_OK;
}

static frame_field *find_field(ft_fields_frame *f, const char *name)
{
    for (size_t i = 0; i < f->nfields; i++)
        if (strcmp(f->fields[i].desc.name, name) == 0)
            return &f->fields[i];
    return NULL;
}

/* Find or create field `name`; check kind and units against earlier puts. */
static ft_status get_field(ft_fields_frame *f, const char *name, const char *units, bool vector,
                           frame_field **out, ft_error *err)
{
    const ft_fields_writer *w = f->w;
    if (!units)
        units = "";
    frame_field *ff = find_field(f, name);
    if (ff) {
        if (ff->desc.vector != vector)
            return ft_error_set_at(err, FT_EINVAL, f->h5_path, 0, name,
                                   "field was put as a %s, now as a %s",
                                   ff->desc.vector ? "vector" : "scalar",
                                   vector ? "vector" : "scalar");
        if (strcmp(ff->units, units) != 0)
            return ft_error_set_at(err, FT_EINVAL, f->h5_path, 0, name,
                                   "units '%s' differ from the earlier put's '%s'", units,
                                   ff->units);
        *out = ff;
        return FT_OK;
    }
    if (f->nfields == FT_FIELDS_MAX)
        return ft_error_set_at(err, FT_EINVAL, f->h5_path, 0, name,
                               "more than %d fields in one frame", FT_FIELDS_MAX);
    size_t nslow = writer_slow(w);
    bool *done = calloc(nslow, sizeof *done);
    if (!done)
        return ft_error_set(err, FT_ENOMEM, "out of memory adding field '%s'", name);
    hsize_t dims[4];
    int rank = ft_fields_dims(w->kind, &w->grid, &w->plane, vector, dims);
    hid_t ftype = w->precision == FT_FIELDS_FLOAT ? H5T_IEEE_F32LE : H5T_IEEE_F64LE;
    hid_t space = H5Screate_simple(rank, dims, NULL);
    hid_t dcpl = untimed(H5P_DATASET_CREATE);
    hid_t d = -1;
    if (space >= 0 && dcpl >= 0 && H5Pset_fill_time(dcpl, H5D_FILL_TIME_NEVER) >= 0)
        d = H5Dcreate2(f->file, name, ftype, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    bool ok = d >= 0 && ft_h5_attr_string(d, "kind", vector ? "vector" : "scalar") >= 0 &&
              ft_h5_attr_string(d, "units", units) >= 0 &&
              ft_h5_attr_string(d, "center", "node") >= 0;
    ft_status st = FT_OK;
    if (!ok)
        st = ft_h5_error(err, FT_EIO, f->h5_path, name, "cannot create dataset");
    if (dcpl >= 0)
        H5Pclose(dcpl);
    if (space >= 0)
        H5Sclose(space);
    if (st != FT_OK) {
        if (d >= 0) {
            H5Dclose(d);
            H5Ldelete(f->file, name, H5P_DEFAULT);
        }
        free(done);
        return st;
    }
    ff = &f->fields[f->nfields++];
    memset(ff, 0, sizeof *ff);
    snprintf(ff->desc.name, sizeof ff->desc.name, "%s", name);
    snprintf(ff->units, sizeof ff->units, "%s", units);
    ff->desc.vector = vector;
    ff->dset = d;
    ff->done = done;
    *out = ff;
    return FT_OK;
}

/* Write rows [first, first + count) of a field. `rowbuf` interleaves vector
 * rows; scalars go straight from the caller's array. */
static herr_t write_slab(ft_fields_frame *f, frame_field *ff, size_t first, size_t count,
                         const double *scalar, const double *const comp[3])
{
    const ft_fields_writer *w = f->w;
    hsize_t dims[4];
    int rank = ft_fields_dims(w->kind, &w->grid, &w->plane, ff->desc.vector, dims);
    hsize_t start[4] = {0, 0, 0, 0};
    hsize_t cnt[4];
    for (int d = 0; d < rank; d++)
        cnt[d] = dims[d];
    size_t row = writer_row(w);
    herr_t rc = -1;
    hid_t fspace = H5Dget_space(ff->dset);
    hid_t mspace = -1;
    if (fspace < 0)
        return -1;
    const int ax = ft_fields_slab_axis(w->kind);
    if (!ff->desc.vector) {
        start[ax] = first;
        cnt[ax] = count;
        hsize_t nmem = (hsize_t)(count * row);
        mspace = H5Screate_simple(1, &nmem, NULL);
        if (mspace >= 0 && H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, NULL, cnt, NULL) >= 0)
            rc = H5Dwrite(ff->dset, H5T_NATIVE_DOUBLE, mspace, fspace, H5P_DEFAULT, scalar);
    } else {
        hsize_t nmem = (hsize_t)(row * 3);
        mspace = H5Screate_simple(1, &nmem, NULL);
        cnt[ax] = 1;
        rc = mspace >= 0 ? 0 : -1;
        for (size_t s = 0; s < count && rc >= 0; s++) {
            for (size_t i = 0; i < row; i++)
                for (int c = 0; c < 3; c++)
                    f->row_buf[i * 3 + (size_t)c] = comp[c][s * row + i];
            start[ax] = first + s;
            rc = H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, NULL, cnt, NULL);
            if (rc >= 0)
                rc = H5Dwrite(ff->dset, H5T_NATIVE_DOUBLE, mspace, fspace, H5P_DEFAULT, f->row_buf);
        }
    }
    if (mspace >= 0)
        H5Sclose(mspace);
    H5Sclose(fspace);
    return rc;
}

static ft_status frame_put(ft_fields_frame *f, const char *name, const char *units, size_t first,
                           size_t count, const double *scalar, const double *const comp[3],
                           ft_error *err)
{
    bool vector = comp != NULL;
    if (!f)
        return ft_error_set(err, FT_EINVAL, "field put: NULL frame");
    if (!ft_fields_valid_name(name))
        return ft_error_set_at(err, FT_EINVAL, f->h5_path, 0, NULL,
                               "field name '%s' must be 1-%d characters of A-Z a-z 0-9 _, not "
                               "starting with a digit",
                               name ? name : "(null)", FT_FIELDS_NAME_MAX);
    if (!ft_fields_valid_units(units))
        return ft_error_set_at(err, FT_EINVAL, f->h5_path, 0, name,
                               "units must be at most %d printable characters", FT_FIELDS_UNIT_MAX);
    if ((vector && (!comp[0] || !comp[1] || !comp[2])) || (!vector && !scalar))
        return ft_error_set_at(err, FT_EINVAL, f->h5_path, 0, name, "NULL data");
    size_t nslow = writer_slow(f->w);
    const char *axis = f->w->kind == FT_FIELDS_VOLUME ? "z" : "v";
    if (count == 0 || first >= nslow || count > nslow - first)
        return ft_error_set_at(err, FT_EINVAL, f->h5_path, 0, name,
                               "slab %s = [%zu, %zu) is empty or outside [0, %zu)", axis, first,
                               first + count, nslow);
    ft_h5_quiet q;
    ft_h5_quiet_begin(&q);
    frame_field *ff = NULL;
    ft_status st = get_field(f, name, units, vector, &ff, err);
    for (size_t s = first; st == FT_OK && s < first + count; s++)
        if (ff->done[s])
            st = ft_error_set_at(err, FT_EINVAL, f->h5_path, 0, name,
                                 "slab %s = [%zu, %zu) overlaps planes already written (%s = %zu)",
                                 axis, first, first + count, axis, s);
    if (st == FT_OK && write_slab(f, ff, first, count, scalar, comp) < 0)
        st = ft_h5_error(err, FT_EIO, f->h5_path, name, "cannot write slab");
    if (st == FT_OK) {
        for (size_t s = first; s < first + count; s++)
            ff->done[s] = true;
        ff->ndone += count;
    }
    ft_h5_quiet_end(&q);
    return st;
}

ft_status ft_fields_frame_scalar(ft_fields_frame *f, const char *name, const char *units,
                                 size_t first, size_t count, const double *data, ft_error *err)
{
    return frame_put(f, name, units, first, count, data, NULL, err);
}

ft_status ft_fields_frame_vector(ft_fields_frame *f, const char *name, const char *units,
                                 size_t first, size_t count, const double *const comp[3],
                                 ft_error *err)
{
    if (!comp)
        return ft_error_set(err, FT_EINVAL, "field put '%s': NULL components",
                            name ? name : "(null)");
    return frame_put(f, name, units, first, count, NULL, comp, err);
}

/* ---- commit ------------------------------------------------------------- */

/* Close every HDF5 object of the frame and the file itself; the data is
 * in the temporary after this. */
static ft_status close_frame_file(ft_fields_frame *f, ft_error *err)
{
    ft_status st = FT_OK;
    for (size_t i = 0; i < f->nfields; i++) {
        if (f->fields[i].dset >= 0 && H5Dclose(f->fields[i].dset) < 0 && st == FT_OK)
            st = ft_h5_error(err, FT_EIO, f->h5_path, f->fields[i].desc.name,
                             "cannot close dataset");
        f->fields[i].dset = -1;
    }
    if (st == FT_OK && f->file >= 0 && H5Fclose(f->file) < 0)
        st = ft_h5_error(err, FT_EIO, f->h5_path, NULL, "cannot finish HDF5 file");
    if (st != FT_OK)
        ft_h5_discard(f->file); /* whatever a failed close left open */
    f->file = -1;
    return st;
}

static ft_status check_complete(const ft_fields_frame *f, ft_error *err)
{
    size_t nslow = writer_slow(f->w);
    const char *axis = f->w->kind == FT_FIELDS_VOLUME ? "z" : "v";
    if (f->nfields == 0)
        return ft_error_set_at(err, FT_EINVAL, f->h5_path, 0, NULL, "frame has no fields");
    for (size_t i = 0; i < f->nfields; i++) {
        const frame_field *ff = &f->fields[i];
        if (ff->ndone == nslow)
            continue;
        size_t a = 0;
        while (ff->done[a])
            a++;
        size_t b = a;
        while (b < nslow && !ff->done[b])
            b++;
        return ft_error_set_at(err, FT_EINVAL, f->h5_path, 0, ff->desc.name,
                               "field is incomplete: %s = [%zu, %zu) not written (%zu of %zu "
                               "planes missing)",
                               axis, a, b, nslow - ff->ndone, nslow);
    }
    return FT_OK;
}

ft_status ft_fields_frame_commit(ft_fields_frame **fp, ft_error *err)
{
    if (!fp || !*fp)
        return ft_error_set(err, FT_EINVAL, "ft_fields_frame_commit: NULL frame");
    ft_fields_frame *f = *fp;
    ft_fields_writer *w = f->w;
    ft_h5_quiet q;
    ft_h5_quiet_begin(&q);
    ft_fields_entry e = {f->index, f->time, w->precision == FT_FIELDS_FLOAT ? 4 : 8, f->nfields,
                         NULL};
    ft_output_set *set = NULL;
    ft_atomic_file *xmf = NULL, *coll = NULL;
    ft_status st = check_complete(f, err);
    if (st == FT_OK)
        st = close_frame_file(f, err);
    if (st == FT_OK) {
        e.fields = malloc(f->nfields * sizeof *e.fields);
        if (!e.fields)
            st = ft_error_set(err, FT_ENOMEM, "out of memory committing field frame");
    }
    for (size_t i = 0; st == FT_OK && i < f->nfields; i++)
        e.fields[i] = f->fields[i].desc;
    if (st == FT_OK)
        st = atomic_open_fresh(f->xmf_path, &xmf, err);
    if (st == FT_OK)
        st = ft_fields_write_frame_xmf(xmf, w, &e, err);
    if (st == FT_OK)
        st = atomic_open_fresh(w->collection_path, &coll, err);
    if (st == FT_OK)
        st = ft_fields_write_collection(coll, w, &e, err);
    /* Publication order: the data, its description, then the collection,
     * so nothing ever names a file that is not there yet. */
    if (st == FT_OK)
        st = ft_output_set_create(&set, err);
    if (st == FT_OK)
        st = ft_output_set_adopt(set, &f->h5, err);
    if (st == FT_OK)
        st = ft_output_set_adopt(set, &xmf, err);
    if (st == FT_OK)
        st = ft_output_set_adopt(set, &coll, err);
    if (st == FT_OK)
        st = ft_output_set_commit(&set, err);
    ft_output_set_abort(&set);
    ft_atomic_abort(&xmf);
    ft_atomic_abort(&coll);
    if (st == FT_OK) {
        st = ft_fields_push_entry(w, &e, err);
        if (st == FT_OK)
            w->next_index++;
    }
    ft_fields_entry_free(&e);
    frame_free(f);
    ft_h5_quiet_end(&q);
    *fp = NULL;
    return st;
}
