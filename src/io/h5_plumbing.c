/* HDF5 plumbing shared by the field files and the checkpoints
 * (io/h5_plumbing.h): quiet error stack, last error, file access property
 * list, discarding a failed file, typed attributes. */
#define _POSIX_C_SOURCE 200809L

#include "io/h5_plumbing.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

void ft_h5_quiet_begin(ft_h5_quiet *q)
{
    q->func = NULL;
    q->data = NULL;
    q->saved = H5Eget_auto2(H5E_DEFAULT, &q->func, &q->data) >= 0;
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
}

void ft_h5_quiet_end(ft_h5_quiet *q)
{
    if (q->saved)
        H5Eset_auto2(H5E_DEFAULT, q->func, q->data);
    q->saved = false;
}


void ft_h5_quiet_release(void (*release)(void *), void *obj)
{
    ft_h5_quiet q;
    ft_h5_quiet_begin(&q);
    release(obj);
    ft_h5_quiet_end(&q);
}

typedef struct {
    char *buf;
    size_t cap;
} last_error_ctx;

/* Walking downward ends at the most specific entry: keep the last one. */
static herr_t last_error_cb(unsigned n, const H5E_error2_t *e, void *data)
{
    (void)n;
    last_error_ctx *ctx = data;
    if (e && e->desc && e->desc[0])
        snprintf(ctx->buf, ctx->cap, "%s", e->desc);
    return 0;
}

void ft_h5_last_error(char *buf, size_t cap)
{
    if (!buf || cap == 0)
        return;
    buf[0] = '\0';
    last_error_ctx ctx = {buf, cap};
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, last_error_cb, &ctx);
}


/* An error after a failed HDF5 call: our message, then HDF5's innermost. */
ft_status ft_h5_error(ft_error *err, ft_status code, const char *file, const char *key,
                      const char *what)
{
    char h5msg[256];
    ft_h5_last_error(h5msg, sizeof h5msg);
    if (h5msg[0])
        return ft_error_set_at(err, code, file, 0, key, "%s (HDF5: %s)", what, h5msg);
    return ft_error_set_at(err, code, file, 0, key, "%s", what);
}

hid_t ft_h5_fapl(void)
{
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    if (fapl < 0)
        return fapl;
    bool ok = H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_LATEST) >= 0;
#if H5_VERSION_GE(1, 10, 7)
    ok = ok && H5Pset_file_locking(fapl, 1, 1) >= 0;
#endif
    if (!ok) {
        H5Pclose(fapl);
        return -1;
    }
    return fapl;
}

/* Discard a file being written that failed (full disk): first truncate it
 * to 0 bytes, which gives its blocks back to the file system, so that the
 * few KB of metadata HDF5 writes while closing it fit; then close every
 * object of it still open, and the file. Left open, a file whose close
 * failed stays registered, and HDF5's atexit handler crashes closing it
 * (SIGSEGV at exit). The caller removes the temporary file afterwards. */
void ft_h5_discard(hid_t file)
{
    if (file < 0 || H5Iis_valid(file) <= 0)
        return;
    void *handle = NULL;
    if (H5Fget_vfd_handle(file, H5P_DEFAULT, &handle) >= 0 && handle) {
        int fd = *(int *)handle; /* the sec2 driver's descriptor */
        if (fd >= 0)
            (void)ftruncate(fd, 0);
    }
    unsigned types = (H5F_OBJ_DATASET | H5F_OBJ_GROUP | H5F_OBJ_DATATYPE | H5F_OBJ_ATTR) |
                     H5F_OBJ_LOCAL;
    ssize_t n = H5Fget_obj_count(file, types);
    hid_t *ids = n > 0 ? malloc((size_t)n * sizeof *ids) : NULL;
    ssize_t got = ids ? H5Fget_obj_ids(file, types, (size_t)n, ids) : 0;
    for (ssize_t i = 0; i < got; i++) {
        switch (H5Iget_type(ids[i])) {
        case H5I_DATASET:
            H5Dclose(ids[i]);
            break;
        case H5I_GROUP:
            H5Gclose(ids[i]);
            break;
        case H5I_DATATYPE:
            H5Tclose(ids[i]);
            break;
        case H5I_ATTR:
            H5Aclose(ids[i]);
            break;
        default:
            break;
        }
    }
    free(ids);
    H5Fclose(file);
}

/* Create attribute `name` of `ftype` over `space` on `obj` and write `buf`
 * (memory type `mtype`). Closes `space`. */
static herr_t attr_write(hid_t obj, const char *name, hid_t ftype, hid_t mtype, hid_t space,
                         const void *buf)
{
    if (space < 0)
        return -1;
    herr_t rc = -1;
    hid_t a = H5Acreate2(obj, name, ftype, space, H5P_DEFAULT, H5P_DEFAULT);
    if (a >= 0) {
        rc = H5Awrite(a, mtype, buf);
        if (H5Aclose(a) < 0)
            rc = -1;
    }
    H5Sclose(space);
    return rc;
}

static hid_t space_1d(size_t n)
{
    hsize_t d = (hsize_t)n;
    return H5Screate_simple(1, &d, NULL);
}

herr_t ft_h5_attr_string(hid_t obj, const char *name, const char *value)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    if (t < 0)
        return -1;
    herr_t rc = -1;
    if (H5Tset_size(t, strlen(value) + 1) >= 0 && H5Tset_strpad(t, H5T_STR_NULLTERM) >= 0)
        rc = attr_write(obj, name, t, t, H5Screate(H5S_SCALAR), value);
    H5Tclose(t);
    return rc;
}

herr_t ft_h5_attr_int64(hid_t obj, const char *name, long long value)
{
    return attr_write(obj, name, H5T_STD_I64LE, H5T_NATIVE_LLONG, H5Screate(H5S_SCALAR), &value);
}

herr_t ft_h5_attr_uint64(hid_t obj, const char *name, unsigned long long value)
{
    return attr_write(obj, name, H5T_STD_U64LE, H5T_NATIVE_ULLONG, H5Screate(H5S_SCALAR),
                      &value);
}

herr_t ft_h5_attr_double(hid_t obj, const char *name, double value)
{
    return attr_write(obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, H5Screate(H5S_SCALAR),
                      &value);
}

herr_t ft_h5_attr_doubles(hid_t obj, const char *name, const double *v, size_t n)
{
    return attr_write(obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, space_1d(n), v);
}

herr_t ft_h5_attr_int64s(hid_t obj, const char *name, const long long *v, size_t n)
{
    return attr_write(obj, name, H5T_STD_I64LE, H5T_NATIVE_LLONG, space_1d(n), v);
}

/* Open attribute `name` if it exists, holds `n` values and its type class
 * is `cls`; negative otherwise. */
static hid_t attr_open_checked(hid_t obj, const char *name, H5T_class_t cls, size_t n)
{
    if (H5Aexists(obj, name) <= 0)
        return -1;
    hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
    if (a < 0)
        return -1;
    hid_t t = H5Aget_type(a);
    hid_t s = H5Aget_space(a);
    bool ok = t >= 0 && s >= 0 && H5Tget_class(t) == cls && H5Sget_simple_extent_npoints(s) >= 0 &&
              (size_t)H5Sget_simple_extent_npoints(s) == n;
    if (t >= 0)
        H5Tclose(t);
    if (s >= 0)
        H5Sclose(s);
    if (!ok) {
        H5Aclose(a);
        return -1;
    }
    return a;
}

static herr_t attr_read(hid_t obj, const char *name, H5T_class_t cls, size_t n, hid_t mtype,
                        void *buf)
{
    hid_t a = attr_open_checked(obj, name, cls, n);
    if (a < 0)
        return -1;
    herr_t rc = H5Aread(a, mtype, buf);
    if (H5Aclose(a) < 0)
        rc = -1;
    return rc;
}

herr_t ft_h5_get_attr_string(hid_t obj, const char *name, char *buf, size_t cap)
{
    if (!buf || cap == 0)
        return -1;
    buf[0] = '\0';
    hid_t a = attr_open_checked(obj, name, H5T_STRING, 1);
    if (a < 0)
        return -1;
    herr_t rc = -1;
    hid_t ft = H5Aget_type(a);
    hid_t mt = -1;
    if (ft >= 0 && H5Tis_variable_str(ft) == 0) {
        size_t size = H5Tget_size(ft);
        if (size > 0 && size < cap) {
            mt = H5Tcopy(H5T_C_S1);
            if (mt >= 0 && H5Tset_size(mt, size) >= 0 && H5Aread(a, mt, buf) >= 0) {
                buf[size] = '\0';
                rc = 0;
            }
        }
    }
    if (mt >= 0)
        H5Tclose(mt);
    if (ft >= 0)
        H5Tclose(ft);
    if (H5Aclose(a) < 0)
        rc = -1;
    return rc;
}

herr_t ft_h5_get_attr_int64(hid_t obj, const char *name, long long *value)
{
    return attr_read(obj, name, H5T_INTEGER, 1, H5T_NATIVE_LLONG, value);
}

herr_t ft_h5_get_attr_uint64(hid_t obj, const char *name, unsigned long long *value)
{
    return attr_read(obj, name, H5T_INTEGER, 1, H5T_NATIVE_ULLONG, value);
}

herr_t ft_h5_get_attr_doubles(hid_t obj, const char *name, double *v, size_t n)
{
    return attr_read(obj, name, H5T_FLOAT, n, H5T_NATIVE_DOUBLE, v);
}

herr_t ft_h5_get_attr_int64s(hid_t obj, const char *name, long long *v, size_t n)
{
    return attr_read(obj, name, H5T_INTEGER, n, H5T_NATIVE_LLONG, v);
}
