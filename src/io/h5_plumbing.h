/* io/h5_plumbing.h — private: the HDF5 plumbing shared by the io/ modules
 * that write HDF5 files, the field files (io/h5fields_*.c) and the
 * checkpoints (io/checkpoint_*.c): a quiet error stack, error messages, the
 * file access property list, discarding a failed file, attributes.
 * It includes <hdf5.h>: include it only where HDF5 is used; callers of the
 * field and checkpoint APIs need no HDF5 headers. */
#ifndef FT_IO_H5_PLUMBING_H
#define FT_IO_H5_PLUMBING_H

#include <hdf5.h>

#include "flaptrim/status.h"

#include <stdbool.h>
#include <stddef.h>

/* Automatic HDF5 error printing, switched off between begin and end and
 * then restored to whatever the host had. */
typedef struct ft_h5_quiet {
    H5E_auto2_t func;
    void *data;
    bool saved;
} ft_h5_quiet;
void ft_h5_quiet_begin(ft_h5_quiet *q);
void ft_h5_quiet_end(ft_h5_quiet *q);

/* The innermost message on this thread's HDF5 error stack, or "" (at most
 * cap - 1 characters). Call right after the failing HDF5 call. */
void ft_h5_last_error(char *buf, size_t cap);

/* Close a file being written that failed (and every object of it still
 * open) without touching the disk again: its writes go to /dev/null. For
 * error paths only; the caller removes the temporary file. */
void ft_h5_discard(hid_t file);

/* File access property list used for every file we open or create: HDF5
 * 1.8+ object headers (checksummed metadata) and file locking that is
 * skipped, not fatal, on file systems without it. H5Pclose() it. Negative
 * on failure. */
hid_t ft_h5_fapl(void);

/* Write a scalar string / int64 / double attribute, or a 1-D double or
 * int64 attribute of n values, on object `obj`. Negative on failure. */
herr_t ft_h5_attr_string(hid_t obj, const char *name, const char *value);
herr_t ft_h5_attr_int64(hid_t obj, const char *name, long long value);
herr_t ft_h5_attr_uint64(hid_t obj, const char *name, unsigned long long value);
herr_t ft_h5_attr_double(hid_t obj, const char *name, double value);
herr_t ft_h5_attr_doubles(hid_t obj, const char *name, const double *v, size_t n);
herr_t ft_h5_attr_int64s(hid_t obj, const char *name, const long long *v, size_t n);

/* Read them back; each checks the attribute's class and size and returns
 * negative on any mismatch or if the attribute is missing. A string longer
 * than cap - 1 is a mismatch. */
herr_t ft_h5_get_attr_string(hid_t obj, const char *name, char *buf, size_t cap);
herr_t ft_h5_get_attr_int64(hid_t obj, const char *name, long long *value);
herr_t ft_h5_get_attr_uint64(hid_t obj, const char *name, unsigned long long *value);
herr_t ft_h5_get_attr_doubles(hid_t obj, const char *name, double *v, size_t n);
herr_t ft_h5_get_attr_int64s(hid_t obj, const char *name, long long *v, size_t n);

/* Run release(obj) with automatic printing off and restored after: the way
 * out of an object (a frame, a writer, a reader) whose HDF5 closes may fail
 * on an error path. */
void ft_h5_quiet_release(void (*release)(void *), void *obj);

/* An error after a failed HDF5 call: our message, then HDF5's innermost. */
ft_status ft_h5_error(ft_error *err, ft_status code, const char *file, const char *key,
                      const char *what);

/* The link info an H5Literate callback gets, in HDF5 1.10 and 1.12+. */
#if H5_VERSION_GE(1, 12, 0)
typedef H5L_info2_t ft_h5_link_info;
#define FT_H5_LITERATE H5Literate2
#else
typedef H5L_info_t ft_h5_link_info;
#define FT_H5_LITERATE H5Literate
#endif

#endif
