/* Reading a solver checkpoint (io/checkpoint.h): open and verify (seal,
 * attributes, every item), or fall back on PATH.prev; then scalars, whole
 * arrays and slabs, each checked against the caller's kind and shape. */
#define _POSIX_C_SOURCE 200809L

#include "io/h5_plumbing.h"

#include "io/checkpoint_private.h"
#include "io/fsutil.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* "33 x 64 x 64" */
static void format_shape(char *buf, size_t cap, size_t rank, const hsize_t *dims)
{
    size_t n = 0;
    buf[0] = '\0';
    for (size_t i = 0; i < rank && n < cap; i++) {
        int k = snprintf(buf + n, cap - n, "%s%llu", i ? " x " : "", (unsigned long long)dims[i]);
        if (k < 0)
            break;
        n += (size_t)k;
    }
    if (rank == 0)
        snprintf(buf, cap, "scalar");
}

/* ======================================================================== */
/* Reader                                                                    */
/* ======================================================================== */

struct ft_ckpt_reader {
    char *path;
    hid_t file;
    uint64_t case_hash;
};

/* An open item and what it claims to be. */
typedef struct {
    hid_t dset;
    ft_ckpt_item_kind kind;
    int h5rank;
    hsize_t dims[FT_CKPT_MAX_RANK + 1];
    unsigned long long crc;
} item;

static void item_close(item *it)
{
    if (it->dset >= 0)
        H5Dclose(it->dset);
    it->dset = -1;
}

/* Open item `name` and check that its kind, type and shape are coherent:
 * FT_EKEY if missing, FT_EPARSE if not a well-formed item. */
static ft_status item_open(hid_t file, const char *path, const char *name, item *it,
                           ft_error *err)
{
    memset(it, 0, sizeof *it);
    it->dset = -1;
    if (!ft_ckpt_valid_name(name))
        return ft_error_set_at(err, FT_EINVAL, path, 0, NULL, "bad checkpoint item name '%s'",
                               name ? name : "(null)");
    htri_t exists = H5Lexists(file, name, H5P_DEFAULT);
    if (exists == 0)
        return ft_error_set_at(err, FT_EKEY, path, 0, name, "no such item in the checkpoint");
    it->dset = exists > 0 ? H5Dopen2(file, name, H5P_DEFAULT) : -1;
    if (it->dset < 0)
        return ft_h5_error(err, FT_EPARSE, path, name, "cannot open checkpoint dataset (corrupt?)");
    ft_status st = FT_OK;
    char kind[32];
    hid_t t = H5Dget_type(it->dset), s = H5Dget_space(it->dset);
    if (ft_h5_get_attr_string(it->dset, "kind", kind, sizeof kind) < 0 ||
        (it->kind = ft_ckpt_kind_from_name(kind)) == FT_CKPT_ITEM_BAD)
        st = ft_error_set_at(err, FT_EPARSE, path, 0, name, "dataset has no valid 'kind'");
    else if (ft_h5_get_attr_uint64(it->dset, "crc32", &it->crc) < 0)
        st = ft_error_set_at(err, FT_EPARSE, path, 0, name, "dataset has no 'crc32' checksum");
    if (st == FT_OK) {
        H5T_class_t want = it->kind == FT_CKPT_ITEM_INT64 ? H5T_INTEGER : H5T_FLOAT;
        if (t < 0 || H5Tget_class(t) != want || H5Tget_size(t) != 8)
            st = ft_error_set_at(err, FT_EPARSE, path, 0, name,
                                 "dataset type does not match its kind '%s'", kind);
    }
    if (st == FT_OK) {
        int rank = s >= 0 ? H5Sget_simple_extent_ndims(s) : -1;
        bool scalar = it->kind == FT_CKPT_ITEM_DOUBLE || it->kind == FT_CKPT_ITEM_INT64;
        bool ok = rank >= 0 && (scalar ? rank == 0 : rank >= 1 && rank <= FT_CKPT_MAX_RANK + 1);
        if (ok && rank > 0) {
            H5Sget_simple_extent_dims(s, it->dims, NULL);
            it->h5rank = rank;
            if (it->kind == FT_CKPT_ITEM_COMPLEX)
                ok = rank >= 2 && it->dims[rank - 1] == 2;
            else
                ok = rank <= FT_CKPT_MAX_RANK;
        }
        if (!ok)
            st = ft_error_set_at(err, FT_EPARSE, path, 0, name,
                                 "dataset shape does not match its kind '%s'", kind);
    }
    if (t >= 0)
        H5Tclose(t);
    if (s >= 0)
        H5Sclose(s);
    if (st != FT_OK)
        item_close(it);
    return st;
}

static size_t item_values(const item *it)
{
    size_t n = 1;
    for (int i = 0; i < it->h5rank; i++)
        n *= (size_t)it->dims[i];
    return n;
}

/* Read rows [first, first + count) of array item `it` into `buf`. */
static herr_t read_rows(const item *it, size_t first, size_t count, double *buf)
{
    hsize_t start[FT_CKPT_MAX_RANK + 1] = {0}, cnt[FT_CKPT_MAX_RANK + 1];
    for (int i = 0; i < it->h5rank; i++)
        cnt[i] = it->dims[i];
    start[0] = first;
    cnt[0] = count;
    hsize_t nmem = count;
    for (int i = 1; i < it->h5rank; i++)
        nmem *= it->dims[i];
    hid_t fspace = H5Dget_space(it->dset);
    hid_t mspace = H5Screate_simple(1, &nmem, NULL);
    herr_t rc = -1;
    if (fspace >= 0 && mspace >= 0 &&
        H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, NULL, cnt, NULL) >= 0)
        rc = H5Dread(it->dset, H5T_NATIVE_DOUBLE, mspace, fspace, H5P_DEFAULT, buf);
    if (mspace >= 0)
        H5Sclose(mspace);
    if (fspace >= 0)
        H5Sclose(fspace);
    return rc;
}

static ft_status crc_mismatch(ft_error *err, const char *path, const char *name,
                              unsigned long long stored, uint32_t got)
{
    return ft_error_set_at(err, FT_EPARSE, path, 0, name,
                           "checksum mismatch (stored crc32 %08llx, data gives %08lx): the "
                           "checkpoint is corrupt",
                           stored, (unsigned long)got);
}

typedef struct {
    const char *path;
    long long count;
    ft_status st;
    ft_error *err;
} verify_ctx;

static herr_t verify_cb(hid_t g, const char *name, const ft_h5_link_info *li, void *data)
{
    (void)li;
    verify_ctx *c = data;
    item it;
    c->st = item_open(g, c->path, name, &it, c->err);
    if (c->st == FT_EKEY || c->st == FT_EINVAL) /* a link we cannot use: corrupt */
        c->st = ft_error_set_at(c->err, FT_EPARSE, c->path, 0, NULL,
                                "unexpected object '%s' in the checkpoint", name);
    item_close(&it);
    c->count++;
    return c->st == FT_OK ? 0 : 1;
}

/* Close the file and free the reader (quietly: ft_ckpt_reader_close). */
static void reader_free(void *p)
{
    ft_ckpt_reader *r = p;
    if (r->file >= 0)
        H5Fclose(r->file);
    free(r->path);
    free(r);
}

void ft_ckpt_reader_close(ft_ckpt_reader **rp)
{
    if (!rp || !*rp)
        return;
    ft_h5_quiet_release(reader_free, *rp);
    *rp = NULL;
}

/* Open and verify; runs inside a quiet section. */
static ft_status open_verified(const char *path, uint64_t case_hash, unsigned flags,
                               ft_ckpt_reader *r, ft_error *err)
{
    ft_status st = ft_ckpt_check_seal(path, err);
    if (st != FT_OK)
        return st;
    hid_t fapl = ft_h5_fapl();
    r->file = fapl >= 0 ? H5Fopen(path, H5F_ACC_RDONLY, fapl) : -1;
    if (fapl >= 0)
        H5Pclose(fapl);
    if (r->file < 0)
        return ft_h5_error(err, FT_EPARSE, path, NULL,
                           "not a readable HDF5 file: the checkpoint is truncated or corrupt");
    char format[64];
    long long version = 0, n_items = -1;
    unsigned long long hash = 0;
    if (ft_h5_get_attr_string(r->file, "format", format, sizeof format) < 0 ||
        strcmp(format, FT_CKPT_FORMAT) != 0)
        return ft_error_set_at(err, FT_EPARSE, path, 0, "format",
                               "not a flaptrim checkpoint (no format attribute \"%s\")",
                               FT_CKPT_FORMAT);
    if (ft_h5_get_attr_int64(r->file, "format_version", &version) < 0 || version < 1)
        return ft_error_set_at(err, FT_EPARSE, path, 0, "format_version",
                               "missing or bad checkpoint format version");
    if (version > FT_CKPT_FORMAT_VERSION)
        return ft_error_set_at(err, FT_EPARSE, path, 0, "format_version",
                               "checkpoint format version %lld is newer than this program "
                               "reads (%d)",
                               version, FT_CKPT_FORMAT_VERSION);
    if (ft_h5_get_attr_uint64(r->file, "case_hash", &hash) < 0 ||
        ft_h5_get_attr_int64(r->file, "n_items", &n_items) < 0 || n_items < 0)
        return ft_error_set_at(err, FT_EPARSE, path, 0, NULL,
                               "missing case_hash or n_items attribute: the checkpoint is "
                               "incomplete or corrupt");
    r->case_hash = hash;
    if (!(flags & FT_CKPT_ANY_CASE) && hash != case_hash)
        return ft_error_set_at(err, FT_EINVAL, path, 0, "case_hash",
                               "checkpoint belongs to another case (case hash %016llx, this "
                               "case %016llx): resume only with the case file that wrote it",
                               hash, (unsigned long long)case_hash);
    verify_ctx c = {path, 0, FT_OK, err};
    hsize_t idx = 0;
    herr_t rc = FT_H5_LITERATE(r->file, H5_INDEX_NAME, H5_ITER_INC, &idx, verify_cb, &c);
    if (c.st != FT_OK)
        return c.st;
    if (rc < 0)
        return ft_h5_error(err, FT_EPARSE, path, NULL, "cannot list the checkpoint's items");
    if (c.count != n_items)
        return ft_error_set_at(err, FT_EPARSE, path, 0, "n_items",
                               "checkpoint has %lld items, its header says %lld", c.count, n_items);
    return FT_OK;
}

ft_status ft_ckpt_open(const char *path, uint64_t case_hash, unsigned flags, ft_ckpt_reader **out,
                       ft_error *err)
{
    if (!out)
        return ft_error_set(err, FT_EINVAL, "ft_ckpt_open: NULL output handle");
    *out = NULL;
    if (!path || !path[0])
        return ft_error_set(err, FT_EINVAL, "ft_ckpt_open: empty path");
    ft_ckpt_reader *r = calloc(1, sizeof *r);
    if (r)
        r->path = ft_strdup_printf("%s", path);
    if (!r || !r->path) {
        free(r);
        return ft_error_set_at(err, FT_ENOMEM, path, 0, NULL, "out of memory");
    }
    r->file = -1;
    ft_h5_quiet q;
    ft_h5_quiet_begin(&q);
    ft_status st = open_verified(path, case_hash, flags, r, err);
    ft_h5_quiet_end(&q);
    if (st != FT_OK) {
        ft_ckpt_reader_close(&r);
        return st;
    }
    *out = r;
    return FT_OK;
}

ft_status ft_ckpt_open_latest(const char *path, uint64_t case_hash, unsigned flags,
                              ft_ckpt_reader **out, ft_error *why_not_path, ft_error *err)
{
    ft_error first, second;
    ft_error_clear(&first);
    ft_error_clear(&second);
    if (why_not_path)
        ft_error_clear(why_not_path);
    ft_status st = ft_ckpt_open(path, case_hash, flags, out, &first);
    if (st == FT_OK)
        return st;
    if (st != FT_EIO && st != FT_EPARSE) {
        if (err)
            *err = first;
        return st;
    }
    char *prev = path ? ft_strdup_printf("%s.prev", path) : NULL;
    if (!prev)
        return ft_error_set(err, FT_ENOMEM, "out of memory opening checkpoint");
    ft_status st2 = ft_ckpt_open(prev, case_hash, flags, out, &second);
    free(prev);
    if (st2 == FT_OK) {
        if (why_not_path)
            *why_not_path = first;
        return FT_OK;
    }
    if (err) {
        *err = first;
        char both[2 * FT_ERROR_MSG_LEN + 64];
        snprintf(both, sizeof both, "%s; the previous checkpoint cannot be used either: %s",
                 first.message, second.message);
        both[sizeof err->message - 1] = '\0';
        memcpy(err->message, both, sizeof err->message);
    }
    return st;
}

const char *ft_ckpt_reader_path(const ft_ckpt_reader *r)
{
    return r ? r->path : NULL;
}

uint64_t ft_ckpt_reader_case_hash(const ft_ckpt_reader *r)
{
    return r ? r->case_hash : 0;
}

bool ft_ckpt_has(const ft_ckpt_reader *r, const char *name)
{
    if (!r || !ft_ckpt_valid_name(name))
        return false;
    ft_h5_quiet q;
    ft_h5_quiet_begin(&q);
    bool yes = H5Lexists(r->file, name, H5P_DEFAULT) > 0;
    ft_h5_quiet_end(&q);
    return yes;
}

ft_status ft_ckpt_shape(const ft_ckpt_reader *r, const char *name, size_t *rank, size_t *dims,
                        bool *is_complex, ft_error *err)
{
    if (!r || !rank || !dims || !is_complex)
        return ft_error_set(err, FT_EINVAL, "ft_ckpt_shape: NULL argument");
    ft_h5_quiet q;
    ft_h5_quiet_begin(&q);
    item it;
    ft_status st = item_open(r->file, r->path, name, &it, err);
    if (st == FT_OK && it.kind != FT_CKPT_ITEM_REAL && it.kind != FT_CKPT_ITEM_COMPLEX)
        st = ft_error_set_at(err, FT_EINVAL, r->path, 0, name, "item is %s, not an array",
                             ft_ckpt_kind_text(it.kind));
    if (st == FT_OK) {
        *is_complex = it.kind == FT_CKPT_ITEM_COMPLEX;
        *rank = (size_t)it.h5rank - (*is_complex ? 1 : 0);
        for (size_t i = 0; i < *rank; i++)
            dims[i] = (size_t)it.dims[i];
    }
    item_close(&it);
    ft_h5_quiet_end(&q);
    return st;
}

static ft_status get_scalar(const ft_ckpt_reader *r, const char *name, ft_ckpt_item_kind kind,
                            void *value, ft_error *err)
{
    if (!r || !value)
        return ft_error_set(err, FT_EINVAL, "checkpoint get: NULL argument");
    ft_h5_quiet q;
    ft_h5_quiet_begin(&q);
    item it;
    ft_status st = item_open(r->file, r->path, name, &it, err);
    if (st == FT_OK && it.kind != kind)
        st = ft_error_set_at(err, FT_EINVAL, r->path, 0, name, "item is %s, expected %s",
                             ft_ckpt_kind_text(it.kind), ft_ckpt_kind_text(kind));
    if (st == FT_OK) {
        hid_t mtype = kind == FT_CKPT_ITEM_DOUBLE ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64;
        ft_crc32 crc;
        ft_crc32_init(&crc);
        if (H5Dread(it.dset, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, value) < 0) {
            st = ft_h5_error(err, FT_EPARSE, r->path, name, "cannot read checkpoint item");
        } else {
            ft_crc32_update_le64(&crc, value, 1);
            if (ft_crc32_value(&crc) != it.crc)
                st = crc_mismatch(err, r->path, name, it.crc, ft_crc32_value(&crc));
        }
    }
    item_close(&it);
    ft_h5_quiet_end(&q);
    return st;
}

ft_status ft_ckpt_get_double(const ft_ckpt_reader *r, const char *name, double *value,
                             ft_error *err)
{
    return get_scalar(r, name, FT_CKPT_ITEM_DOUBLE, value, err);
}

ft_status ft_ckpt_get_int64(const ft_ckpt_reader *r, const char *name, int64_t *value,
                            ft_error *err)
{
    return get_scalar(r, name, FT_CKPT_ITEM_INT64, value, err);
}

/* Open array `name` and check kind and shape against the caller's. */
static ft_status open_array_as(const ft_ckpt_reader *r, const char *name, size_t rank,
                               const size_t *dims, bool is_complex, item *it, ft_error *err)
{
    if (rank < 1 || rank > FT_CKPT_MAX_RANK || !dims)
        return ft_error_set_at(err, FT_EINVAL, r->path, 0, name, "rank %zu is not 1 to %d", rank,
                               FT_CKPT_MAX_RANK);
    ft_status st = item_open(r->file, r->path, name, it, err);
    ft_ckpt_item_kind want = is_complex ? FT_CKPT_ITEM_COMPLEX : FT_CKPT_ITEM_REAL;
    if (st == FT_OK && it->kind != want)
        st = ft_error_set_at(err, FT_EINVAL, r->path, 0, name, "item is %s, expected %s",
                             ft_ckpt_kind_text(it->kind), ft_ckpt_kind_text(want));
    if (st == FT_OK) {
        size_t have_rank = (size_t)it->h5rank - (is_complex ? 1 : 0);
        bool same = have_rank == rank;
        for (size_t i = 0; same && i < rank; i++)
            same = it->dims[i] == dims[i];
        if (!same) {
            hsize_t want_dims[FT_CKPT_MAX_RANK];
            for (size_t i = 0; i < rank; i++)
                want_dims[i] = dims[i];
            char have_s[160], want_s[160];
            format_shape(have_s, sizeof have_s, have_rank, it->dims);
            format_shape(want_s, sizeof want_s, rank, want_dims);
            st = ft_error_set_at(err, FT_EINVAL, r->path, 0, name,
                                 "array is %s in the checkpoint, %s expected (was the grid "
                                 "changed since it was written?)",
                                 have_s, want_s);
        }
    }
    if (st != FT_OK)
        item_close(it);
    return st;
}

static ft_status get_whole(const ft_ckpt_reader *r, const char *name, size_t rank,
                           const size_t *dims, bool is_complex, double *data, ft_error *err)
{
    if (!r || !data)
        return ft_error_set(err, FT_EINVAL, "checkpoint get: NULL argument");
    ft_h5_quiet q;
    ft_h5_quiet_begin(&q);
    item it;
    ft_status st = open_array_as(r, name, rank, dims, is_complex, &it, err);
    size_t n = st == FT_OK ? item_values(&it) : 0;
    if (st == FT_OK && n > 0) {
        if (H5Dread(it.dset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
            st = ft_h5_error(err, FT_EPARSE, r->path, name,
                             "cannot read checkpoint array (corrupt?)");
    }
    if (st == FT_OK) {
        ft_crc32 crc;
        ft_crc32_init(&crc);
        ft_crc32_update_le64(&crc, data, n);
        if (ft_crc32_value(&crc) != it.crc)
            st = crc_mismatch(err, r->path, name, it.crc, ft_crc32_value(&crc));
    }
    item_close(&it);
    ft_h5_quiet_end(&q);
    return st;
}

ft_status ft_ckpt_get_array(const ft_ckpt_reader *r, const char *name, size_t rank,
                            const size_t *dims, double *data, ft_error *err)
{
    return get_whole(r, name, rank, dims, false, data, err);
}

ft_status ft_ckpt_get_complex(const ft_ckpt_reader *r, const char *name, size_t rank,
                              const size_t *dims, double *data, ft_error *err)
{
    return get_whole(r, name, rank, dims, true, data, err);
}

ft_status ft_ckpt_get_slab(const ft_ckpt_reader *r, const char *name, size_t rank,
                           const size_t *dims, bool is_complex, size_t first, size_t count,
                           double *data, ft_error *err)
{
    if (!r || !data)
        return ft_error_set(err, FT_EINVAL, "checkpoint get: NULL argument");
    ft_h5_quiet q;
    ft_h5_quiet_begin(&q);
    item it;
    ft_status st = open_array_as(r, name, rank, dims, is_complex, &it, err);
    if (st == FT_OK && (count == 0 || first >= dims[0] || count > dims[0] - first))
        st = ft_error_set_at(err, FT_EINVAL, r->path, 0, name,
                             "rows [%zu, %zu) are empty or outside [0, %zu)", first, first + count,
                             dims[0]);
    if (st == FT_OK && read_rows(&it, first, count, data) < 0)
        st = ft_h5_error(err, FT_EPARSE, r->path, name, "cannot read checkpoint array (corrupt?)");
    item_close(&it);
    ft_h5_quiet_end(&q);
    return st;
}
