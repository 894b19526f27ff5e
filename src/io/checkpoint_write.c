/* Writing a solver checkpoint (io/checkpoint.h): open the temporary, put
 * scalars and arrays (whole or in slabs), commit (seal, keep PATH.prev,
 * rename into place) or abort. */
#define _POSIX_C_SOURCE 200809L

#include "io/h5_plumbing.h"

#include "io/checkpoint_private.h"
#include "io/fsutil.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Pick chunk dimensions of at most about 1 MiB: halve the slowest
 * dimensions first, so that a chunk is a block of whole rows when rows are
 * small. All dims > 0. */
static void choose_chunk(int rank, const hsize_t *dims, hsize_t *chunk)
{
    const hsize_t target = (hsize_t)1 << 17; /* values: 1 MiB of doubles */
    hsize_t n = 1;
    for (int i = 0; i < rank; i++) {
        chunk[i] = dims[i];
        n *= dims[i];
    }
    for (int i = 0; i < rank && n > target; i++) {
        while (chunk[i] > 1 && n > target) {
            hsize_t half = (chunk[i] + 1) / 2;
            n = n / chunk[i] * half;
            chunk[i] = half;
        }
    }
}

/* ======================================================================== */
/* Writer                                                                    */
/* ======================================================================== */

struct ft_ckpt_writer {
    char *path;
    ft_atomic_file *af;
    hid_t file;
    uint64_t case_hash;
    long long nitems;
    ft_status failed; /* FT_OK while usable */
    char failure[FT_ERROR_MSG_LEN];
    /* the array being written in slabs, if dset >= 0 */
    hid_t dset;
    char name[FT_CKPT_NAME_MAX + 1];
    int h5rank;
    hsize_t dims[FT_CKPT_MAX_RANK + 1];
    size_t rows, rows_done, row_values;
    ft_crc32 crc;
    /* where each finished array's chunks are, for the seal */
    ft_seal_region regions[FT_SEAL_MAX_ITEMS];
    size_t nregions;
};

/* Only on the way out of a writer that is not committed (or whose commit
 * failed): its file is discarded, every object of it closed (ft_h5_discard),
 * and the temporary removed. */
static void writer_free(void *p)
{
    ft_ckpt_writer *w = p;
    ft_h5_discard(w->file); /* closes w->dset too, if still open */
    w->file = w->dset = -1;
    ft_atomic_abort(&w->af);
    free(w->path);
    free(w);
}

void ft_ckpt_writer_abort(ft_ckpt_writer **wp)
{
    if (!wp || !*wp)
        return;
    ft_h5_quiet_release(writer_free, *wp);
    *wp = NULL;
}

/* Record the first failure (so commit can refuse) and pass `e` on. */
static ft_status record(ft_ckpt_writer *w, ft_status st, const ft_error *e, ft_error *err)
{
    if (st == FT_OK)
        return st;
    if (w->failed == FT_OK) {
        w->failed = st;
        snprintf(w->failure, sizeof w->failure, "%s", e->message);
    }
    if (err)
        *err = *e;
    return st;
}

ft_status ft_ckpt_writer_open(const char *path, uint64_t case_hash, ft_ckpt_writer **out,
                              ft_error *err)
{
    if (!out)
        return ft_error_set(err, FT_EINVAL, "ft_ckpt_writer_open: NULL output handle");
    *out = NULL;
    if (!path || !path[0])
        return ft_error_set(err, FT_EINVAL, "ft_ckpt_writer_open: empty path");
    ft_ckpt_writer *w = calloc(1, sizeof *w);
    if (!w)
        return ft_error_set_at(err, FT_ENOMEM, path, 0, NULL, "out of memory");
    w->file = -1;
    w->dset = -1;
    w->case_hash = case_hash;
    w->path = ft_strdup_printf("%s", path);
    char *stale = ft_strdup_printf("%s.tmp.%ld", path, (long)getpid());
    if (!w->path || !stale) {
        free(stale);
        writer_free(w);
        return ft_error_set_at(err, FT_ENOMEM, path, 0, NULL, "out of memory");
    }
    /* A crashed run with our pid (pid 1 in a container) left this. */
    unlink(stale);
    free(stale);

    ft_h5_quiet q;
    ft_h5_quiet_begin(&q);
    ft_status st = ft_atomic_open(path, &w->af, err);
    if (st == FT_OK)
        st = ft_atomic_release_stream(w->af, err);
    hid_t fapl = -1;
    if (st == FT_OK) {
        fapl = ft_h5_fapl();
        hid_t fcpl = H5Pcreate(H5P_FILE_CREATE);
        if (fapl >= 0 && fcpl >= 0 && H5Pset_userblock(fcpl, FT_SEAL_BYTES) >= 0)
            w->file = H5Fcreate(ft_atomic_temp_path(w->af), H5F_ACC_TRUNC, fcpl, fapl);
        if (fcpl >= 0)
            H5Pclose(fcpl);
        if (w->file < 0)
            st = ft_h5_error(err, FT_EIO, path, NULL, "cannot create checkpoint file");
    }
    if (st == FT_OK && (ft_h5_attr_string(w->file, "format", FT_CKPT_FORMAT) < 0 ||
                        ft_h5_attr_int64(w->file, "format_version", FT_CKPT_FORMAT_VERSION) < 0 ||
                        ft_h5_attr_uint64(w->file, "case_hash", case_hash) < 0))
        st = ft_h5_error(err, FT_EIO, path, NULL, "cannot write checkpoint attributes");
    if (fapl >= 0)
        H5Pclose(fapl);
    if (st != FT_OK)
        writer_free(w);
    ft_h5_quiet_end(&q);
    if (st != FT_OK)
        return st;
    *out = w;
    return FT_OK;
}

/* Common checks before a new item; fills `e`. */
static ft_status check_new_item(ft_ckpt_writer *w, const char *name, ft_error *e)
{
    if (w->failed != FT_OK) /* the first failure's status: a full disk stays FT_EIO */
        return ft_error_set_at(e, w->failed, w->path, 0, name,
                               "checkpoint writer already failed: %s", w->failure);
    if (w->dset >= 0)
        return ft_error_set_at(e, FT_EINVAL, w->path, 0, name,
                               "array '%s' is not complete (%zu of %zu rows written)", w->name,
                               w->rows_done, w->rows);
    if (!ft_ckpt_valid_name(name))
        return ft_error_set_at(e, FT_EINVAL, w->path, 0, NULL,
                               "checkpoint item name '%s' must be 1-%d characters of A-Z a-z "
                               "0-9 _, not starting with a digit",
                               name ? name : "(null)", FT_CKPT_NAME_MAX);
    if (H5Lexists(w->file, name, H5P_DEFAULT) > 0)
        return ft_error_set_at(e, FT_EINVAL, w->path, 0, name, "item written twice");
    return FT_OK;
}

/* A scalar item: compact dataset (the value lives in the checksummed object
 * header) plus its CRC. */
static ft_status put_scalar(ft_ckpt_writer *w, const char *name, ft_ckpt_item_kind kind,
                            const void *value, ft_error *err)
{
    ft_error e;
    ft_error_clear(&e);
    if (!w)
        return ft_error_set(err, FT_EINVAL, "checkpoint put: NULL writer");
    ft_h5_quiet q;
    ft_h5_quiet_begin(&q);
    ft_status st = check_new_item(w, name, &e);
    if (st == FT_OK && kind == FT_CKPT_ITEM_DOUBLE && !isfinite(*(const double *)value))
        st = ft_error_set_at(&e, FT_ERANGE, w->path, 0, name,
                             "value is not finite (refusing to checkpoint a diverged state)");
    hid_t space = -1, dcpl = -1, d = -1;
    if (st == FT_OK) {
        hid_t ftype = kind == FT_CKPT_ITEM_DOUBLE ? H5T_IEEE_F64LE : H5T_STD_I64LE;
        hid_t mtype = kind == FT_CKPT_ITEM_DOUBLE ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64;
        ft_crc32 crc;
        ft_crc32_init(&crc);
        ft_crc32_update_le64(&crc, value, 1);
        space = H5Screate(H5S_SCALAR);
        dcpl = H5Pcreate(H5P_DATASET_CREATE);
        if (space >= 0 && dcpl >= 0 && H5Pset_layout(dcpl, H5D_COMPACT) >= 0)
            d = H5Dcreate2(w->file, name, ftype, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
        bool ok = d >= 0 && H5Dwrite(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, value) >= 0 &&
                  ft_h5_attr_string(d, "kind", ft_ckpt_kind_name(kind)) >= 0 &&
                  ft_h5_attr_uint64(d, "crc32", ft_crc32_value(&crc)) >= 0;
        if (d >= 0 && H5Dclose(d) < 0)
            ok = false;
        if (!ok)
            st = ft_h5_error(&e, FT_EIO, w->path, name, "cannot write checkpoint item");
        else
            w->nitems++;
    }
    if (dcpl >= 0)
        H5Pclose(dcpl);
    if (space >= 0)
        H5Sclose(space);
    ft_h5_quiet_end(&q);
    return record(w, st, &e, err);
}

ft_status ft_ckpt_put_double(ft_ckpt_writer *w, const char *name, double value, ft_error *err)
{
    return put_scalar(w, name, FT_CKPT_ITEM_DOUBLE, &value, err);
}

ft_status ft_ckpt_put_int64(ft_ckpt_writer *w, const char *name, int64_t value, ft_error *err)
{
    return put_scalar(w, name, FT_CKPT_ITEM_INT64, &value, err);
}

/* Finish the array being written: its checksum, then close it. */
/* Record the file range of the chunks of the finished array `w->dset`
 * (best effort: an array not recorded is only not localised when damaged). */
static void note_region(ft_ckpt_writer *w)
{
#if H5_VERSION_GE(1, 10, 5)
    if (w->nregions == FT_SEAL_MAX_ITEMS || H5Dflush(w->dset) < 0)
        return;
    hid_t space = H5Dget_space(w->dset);
    hsize_t nchunks = 0;
    if (space < 0 || H5Dget_num_chunks(w->dset, space, &nchunks) < 0 || nchunks == 0) {
        if (space >= 0)
            H5Sclose(space);
        return;
    }
    unsigned long long lo = ULLONG_MAX, hi = 0;
    bool ok = true;
    for (hsize_t i = 0; i < nchunks && ok; i++) {
        hsize_t offset[FT_CKPT_MAX_RANK + 1];
        unsigned mask = 0;
        haddr_t addr = HADDR_UNDEF;
        hsize_t size = 0;
        ok = H5Dget_chunk_info(w->dset, space, i, offset, &mask, &addr, &size) >= 0 &&
             addr != HADDR_UNDEF;
        if (ok) {
            /* HDF5 addresses count from the end of the user block. */
            unsigned long long a = (unsigned long long)addr + FT_SEAL_BYTES;
            lo = a < lo ? a : lo;
            hi = a + size > hi ? a + size : hi;
        }
    }
    H5Sclose(space);
    if (!ok)
        return;
    ft_seal_region *r = &w->regions[w->nregions++];
    snprintf(r->name, sizeof r->name, "%s", w->name);
    r->lo = lo;
    r->hi = hi;
#else
    (void)w;
#endif
}

static ft_status finish_array(ft_ckpt_writer *w, ft_error *e)
{
    if (w->rows > 0)
        note_region(w);
    bool ok = ft_h5_attr_uint64(w->dset, "crc32", ft_crc32_value(&w->crc)) >= 0;
    if (H5Dclose(w->dset) < 0)
        ok = false;
    w->dset = -1;
    if (!ok)
        return ft_h5_error(e, FT_EIO, w->path, w->name, "cannot finish checkpoint array");
    w->nitems++;
    return FT_OK;
}

ft_status ft_ckpt_array_begin(ft_ckpt_writer *w, const char *name, size_t rank,
                              const size_t *dims, bool is_complex, ft_error *err)
{
    ft_error e;
    ft_error_clear(&e);
    if (!w)
        return ft_error_set(err, FT_EINVAL, "checkpoint put: NULL writer");
    ft_h5_quiet q;
    ft_h5_quiet_begin(&q);
    ft_status st = check_new_item(w, name, &e);
    if (st == FT_OK && (rank < 1 || rank > FT_CKPT_MAX_RANK || !dims))
        st = ft_error_set_at(&e, FT_EINVAL, w->path, 0, name, "rank %zu is not 1 to %d", rank,
                             FT_CKPT_MAX_RANK);
    size_t total = 1;
    bool empty = false;
    if (st == FT_OK) {
        w->h5rank = (int)rank + (is_complex ? 1 : 0);
        for (size_t i = 0; i < rank; i++) {
            w->dims[i] = dims[i];
            empty = empty || dims[i] == 0;
        }
        if (is_complex)
            w->dims[rank] = 2;
        for (int i = 0; i < w->h5rank && !empty; i++) {
            if (w->dims[i] > SIZE_MAX / sizeof(double) / total)
                st = ft_error_set_at(&e, FT_EINVAL, w->path, 0, name, "array is too large");
            else
                total *= (size_t)w->dims[i];
        }
    }
    hid_t space = -1, dcpl = -1, dapl = -1;
    if (st == FT_OK) {
        space = H5Screate_simple(w->h5rank, w->dims, NULL);
        dcpl = H5Pcreate(H5P_DATASET_CREATE);
        dapl = H5Pcreate(H5P_DATASET_ACCESS);
        bool ok = space >= 0 && dcpl >= 0 && dapl >= 0 &&
                  H5Pset_fill_time(dcpl, H5D_FILL_TIME_NEVER) >= 0;
        if (ok && !empty) {
            hsize_t chunk[FT_CKPT_MAX_RANK + 1];
            choose_chunk(w->h5rank, w->dims, chunk);
            ok = H5Pset_chunk(dcpl, w->h5rank, chunk) >= 0 && H5Pset_fletcher32(dcpl) >= 0 &&
                 H5Pset_chunk_cache(dapl, 521, (size_t)8 << 20, 1.0) >= 0;
        }
        if (ok)
            w->dset = H5Dcreate2(w->file, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, dapl);
        const char *kind = ft_ckpt_kind_name(is_complex ? FT_CKPT_ITEM_COMPLEX : FT_CKPT_ITEM_REAL);
        ok = w->dset >= 0 && ft_h5_attr_string(w->dset, "kind", kind) >= 0;
        if (!ok)
            st = ft_h5_error(&e, FT_EIO, w->path, name, "cannot create checkpoint array");
    }
    if (dapl >= 0)
        H5Pclose(dapl);
    if (dcpl >= 0)
        H5Pclose(dcpl);
    if (space >= 0)
        H5Sclose(space);
    if (st == FT_OK) {
        snprintf(w->name, sizeof w->name, "%s", name);
        w->rows = empty ? 0 : (size_t)w->dims[0];
        w->rows_done = 0;
        w->row_values = empty ? 0 : total / w->rows;
        ft_crc32_init(&w->crc);
        if (empty)
            st = finish_array(w, &e);
    }
    ft_h5_quiet_end(&q);
    return record(w, st, &e, err);
}

/* Flat index -> "[i, j, k]" of the item's shape, for messages. */
static void format_index(char *buf, size_t cap, int rank, const hsize_t *dims, size_t flat)
{
    size_t idx[FT_CKPT_MAX_RANK + 1];
    for (int i = rank - 1; i >= 0; i--) {
        idx[i] = flat % dims[i];
        flat /= dims[i];
    }
    size_t n = 0;
    buf[0] = '\0';
    for (int i = 0; i < rank && n < cap; i++) {
        int k = snprintf(buf + n, cap - n, "%s%zu%s", i ? ", " : "[", idx[i],
                         i == rank - 1 ? "]" : "");
        if (k < 0)
            break;
        n += (size_t)k;
    }
}

ft_status ft_ckpt_array_slab(ft_ckpt_writer *w, size_t first, size_t count, const double *data,
                             ft_error *err)
{
    ft_error e;
    ft_error_clear(&e);
    if (!w)
        return ft_error_set(err, FT_EINVAL, "checkpoint slab: NULL writer");
    ft_status st = FT_OK;
    if (w->failed != FT_OK)
        st = ft_error_set_at(&e, FT_EINVAL, w->path, 0, NULL,
                             "checkpoint writer already failed: %s", w->failure);
    else if (w->dset < 0)
        st = ft_error_set_at(&e, FT_EINVAL, w->path, 0, NULL,
                             "checkpoint slab without ft_ckpt_array_begin");
    else if (first != w->rows_done || count == 0 || count > w->rows - w->rows_done || !data)
        st = ft_error_set_at(&e, FT_EINVAL, w->path, 0, w->name,
                             "slab rows [%zu, %zu): the next rows must start at %zu and end by %zu",
                             first, first + count, w->rows_done, w->rows);
    size_t n = count * w->row_values;
    for (size_t i = 0; st == FT_OK && i < n; i++) {
        if (!isfinite(data[i])) {
            char where[160];
            format_index(where, sizeof where, w->h5rank, w->dims, first * w->row_values + i);
            st = ft_error_set_at(&e, FT_ERANGE, w->path, 0, w->name,
                                 "value at %s is not finite (refusing to checkpoint a diverged "
                                 "state)",
                                 where);
        }
    }
    ft_h5_quiet q;
    ft_h5_quiet_begin(&q);
    if (st == FT_OK) {
        hsize_t start[FT_CKPT_MAX_RANK + 1] = {0}, cnt[FT_CKPT_MAX_RANK + 1];
        for (int i = 0; i < w->h5rank; i++)
            cnt[i] = w->dims[i];
        start[0] = first;
        cnt[0] = count;
        hsize_t nmem = (hsize_t)n;
        hid_t fspace = H5Dget_space(w->dset);
        hid_t mspace = H5Screate_simple(1, &nmem, NULL);
        bool ok = fspace >= 0 && mspace >= 0 &&
                  H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, NULL, cnt, NULL) >= 0 &&
                  H5Dwrite(w->dset, H5T_NATIVE_DOUBLE, mspace, fspace, H5P_DEFAULT, data) >= 0;
        if (mspace >= 0)
            H5Sclose(mspace);
        if (fspace >= 0)
            H5Sclose(fspace);
        if (!ok)
            st = ft_h5_error(&e, FT_EIO, w->path, w->name, "cannot write checkpoint array");
    }
    if (st == FT_OK) {
        ft_crc32_update_le64(&w->crc, data, n);
        w->rows_done += count;
        if (w->rows_done == w->rows)
            st = finish_array(w, &e);
    }
    ft_h5_quiet_end(&q);
    return record(w, st, &e, err);
}

static ft_status put_whole(ft_ckpt_writer *w, const char *name, size_t rank, const size_t *dims,
                           bool is_complex, const double *data, ft_error *err)
{
    ft_status st = ft_ckpt_array_begin(w, name, rank, dims, is_complex, err);
    if (st != FT_OK || w->dset < 0) /* error, or empty and already complete */
        return st;
    return ft_ckpt_array_slab(w, 0, w->rows, data, err);
}

ft_status ft_ckpt_put_array(ft_ckpt_writer *w, const char *name, size_t rank, const size_t *dims,
                            const double *data, ft_error *err)
{
    return put_whole(w, name, rank, dims, false, data, err);
}

ft_status ft_ckpt_put_complex(ft_ckpt_writer *w, const char *name, size_t rank,
                              const size_t *dims, const double *data, ft_error *err)
{
    return put_whole(w, name, rank, dims, true, data, err);
}

/* Keep the current checkpoint as PATH.prev before the new one replaces it.
 * A hard link keeps PATH in place meanwhile; without hard links PATH is
 * renamed (and *moved set, so a failed commit can put it back). */
static ft_status keep_previous(const char *path, bool *moved, ft_error *err)
{
    *moved = false;
    if (!ft_file_exists(path))
        return FT_OK;
    char *prev = ft_strdup_printf("%s.prev", path);
    char *tmp = ft_strdup_printf("%s.prev.tmp.%ld", path, (long)getpid());
    ft_status st = FT_OK;
    if (!prev || !tmp) {
        st = ft_error_set_at(err, FT_ENOMEM, path, 0, NULL, "out of memory");
    } else {
        unlink(tmp);
        if (link(path, tmp) == 0) {
            if (rename(tmp, prev) != 0) {
                int e = errno;
                unlink(tmp);
                st = ft_error_set_at(err, FT_EIO, path, 0, NULL,
                                     "cannot keep the previous checkpoint as '%s': %s", prev,
                                     ft_describe_errno(e).text);
            }
        } else if (rename(path, prev) == 0) {
            *moved = true;
        } else {
            st = ft_error_set_at(err, FT_EIO, path, 0, NULL,
                                 "cannot keep the previous checkpoint as '%s': %s", prev,
                                 ft_describe_errno(errno).text);
        }
    }
    free(prev);
    free(tmp);
    return st;
}

ft_status ft_ckpt_writer_commit(ft_ckpt_writer **wp, ft_error *err)
{
    if (!wp || !*wp)
        return ft_error_set(err, FT_EINVAL, "ft_ckpt_writer_commit: NULL writer");
    ft_ckpt_writer *w = *wp;
    *wp = NULL;
    ft_h5_quiet q;
    ft_h5_quiet_begin(&q);
    ft_status st = FT_OK;
    if (w->failed != FT_OK)
        st = ft_error_set_at(err, w->failed, w->path, 0, NULL,
                             "checkpoint not written: an earlier put failed: %s", w->failure);
    else if (w->dset >= 0)
        st = ft_error_set_at(err, FT_EINVAL, w->path, 0, w->name,
                             "checkpoint not written: array incomplete (%zu of %zu rows)",
                             w->rows_done, w->rows);
    if (st == FT_OK && ft_h5_attr_int64(w->file, "n_items", w->nitems) < 0)
        st = ft_h5_error(err, FT_EIO, w->path, NULL, "cannot write checkpoint attributes");
    if (st == FT_OK) {
        herr_t rc = H5Fclose(w->file);
        if (rc >= 0)
            w->file = -1; /* else writer_free discards what the failed close left */
        if (rc < 0)
            st = ft_h5_error(err, FT_EIO, w->path, NULL, "cannot finish checkpoint file");
    }
    if (st == FT_OK)
        st = ft_ckpt_seal_file(ft_atomic_temp_path(w->af), w->path, w->regions, w->nregions, err);
    bool moved = false;
    if (st == FT_OK)
        st = keep_previous(w->path, &moved, err);
    if (st == FT_OK) {
        st = ft_atomic_commit(&w->af, err);
        if (st != FT_OK && moved) {
            char *prev = ft_strdup_printf("%s.prev", w->path);
            if (prev)
                (void)rename(prev, w->path); /* best effort: the old one back */
            free(prev);
        }
    }
    writer_free(w);
    ft_h5_quiet_end(&q);
    return st;
}

ft_status ft_ckpt_writer_finish(ft_ckpt_writer **w, ft_status st, ft_error *err)
{
    if (!*w)
        return st;
    if (st == FT_OK)
        return ft_ckpt_writer_commit(w, err);
    ft_ckpt_writer_abort(w);
    return st;
}
