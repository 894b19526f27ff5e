/* io/checkpoint.h — private: solver checkpoints as versioned, checksummed
 * HDF5 files, written atomically, the previous one kept as PATH.prev.
 *
 * A checkpoint holds named items: double and int64 scalars (time, step,
 * cycle counter, ...) and double arrays of any shape up to
 * FT_CKPT_MAX_RANK (fields, dt history, previous right-hand sides), complex
 * arrays being stored as real pairs (re, im) in a trailing dimension of 2,
 * which is FFTW's fftw_complex layout. The layer knows nothing of the
 * solver: the caller chooses the names and checks the values it reads back.
 *
 * File format (docs/fields-and-checkpoints.md): an HDF5 file whose first
 * 4096 bytes (an HDF5 "user block", which HDF5 and its tools skip) hold a
 * text header, the seal: magic "flaptrim-checkpoint" and format version,
 * the file's length, the CRC-32 of everything after the header, and for
 * each array the file range of its chunks with their CRC-32; the header has
 * its own CRC. Inside the HDF5 part: root attributes "format" =
 * FT_CKPT_FORMAT, "format_version", "case_hash", "n_items"; one dataset per
 * item at the root, with attributes "kind" and "crc32" (CRC-32, zlib's, of
 * the values as little-endian IEEE-754 / two's complement bytes, row-major).
 * Arrays are chunked with HDF5's fletcher32 filter as well.
 *
 * Integrity rules. ft_ckpt_open() checks the seal before HDF5 reads
 * anything (one sequential read of the file), then the attributes, and
 * refuses, with a message naming the file:
 *   - a file that cannot be opened: FT_EIO;
 *   - an empty file, a file without the magic header (not a checkpoint), a
 *     newer format version, a truncated file, extra bytes, any changed byte
 *     (checksum mismatch; the message names the damaged arrays, or says the
 *     damage is in the file structure), an item count that differs from
 *     "n_items": FT_EPARSE;
 *   - a checkpoint of another case (case_hash differs): FT_EINVAL.
 * Reading an item checks its kind and shape against the caller's (FT_EINVAL
 * naming the item and both shapes: the grid changed) and its own CRC again
 * (FT_EPARSE naming the item). Checking the seal first also keeps HDF5's
 * own error paths on corrupt metadata, which leak memory in HDF5 1.10, from
 * ever running on a damaged checkpoint.
 *
 * Writing. ft_ckpt_writer_open() writes to "PATH.tmp.<pid>" (a leftover of
 * this same pid from a crash is removed first: one writer per PATH per
 * process); nothing under PATH changes until ft_ckpt_writer_commit(), which
 * closes the HDF5 file, seals it, keeps the current PATH as PATH.prev (a
 * hard link, so PATH itself stays in place; where the file system has no
 * hard links PATH is renamed, and PATH.prev is the good checkpoint until
 * the rename below), fsyncs the temporary, renames it over PATH and fsyncs
 * the directory. At every instant PATH or PATH.prev is a complete
 * checkpoint. Non-finite values are refused (FT_ERANGE naming the item and
 * the index): a diverged state never replaces the last good checkpoint. Any
 * failed put makes the writer unusable, so that an incomplete checkpoint
 * can never be committed.
 *
 * Slabs. Arrays can be written in slabs of their first (slowest) dimension,
 * in order, so that one process can write a distributed array as it
 * receives the pieces (ft_ckpt_array_begin / ft_ckpt_array_slab), and read
 * back slab by slab (ft_ckpt_get_slab).
 *
 * HDF5 errors: automatic printing is off during each call and restored
 * after (see io/h5_plumbing.h). Threads: caller-owned objects, no shared
 * state; one object per thread at a time.
 */
#ifndef FT_IO_CHECKPOINT_H
#define FT_IO_CHECKPOINT_H

#include "flaptrim/status.h"
#include "io/hash.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define FT_CKPT_FORMAT "flaptrim-checkpoint"

enum {
    FT_CKPT_FORMAT_VERSION = 1,
    /* Largest rank of an item (a complex array adds one internally). */
    FT_CKPT_MAX_RANK = 7,
    /* Item names: [A-Za-z_][A-Za-z0-9_]*, at most this long. */
    FT_CKPT_NAME_MAX = 63
};

/* ---- writing ------------------------------------------------------------ */

typedef struct ft_ckpt_writer ft_ckpt_writer;

/* Start a checkpoint for the case identified by `case_hash`. Errors:
 * FT_EINVAL, FT_EIO (cannot create the temporary), FT_ENOMEM. */
ft_status ft_ckpt_writer_open(const char *path, uint64_t case_hash, ft_ckpt_writer **out,
                              ft_error *err);

/* Scalars. FT_EINVAL for a bad or repeated name, FT_ERANGE for a
 * non-finite value, FT_EIO. */
ft_status ft_ckpt_put_double(ft_ckpt_writer *w, const char *name, double value, ft_error *err);
ft_status ft_ckpt_put_int64(ft_ckpt_writer *w, const char *name, int64_t value, ft_error *err);

/* A whole real array of shape dims[0..rank) (row-major, last index
 * fastest), rank 1..FT_CKPT_MAX_RANK; dimensions may be 0 (empty array). */
ft_status ft_ckpt_put_array(ft_ckpt_writer *w, const char *name, size_t rank, const size_t *dims,
                            const double *data, ft_error *err);

/* A whole complex array of shape dims[0..rank): `data` holds
 * 2 * prod(dims) doubles, (re, im) pairs (fftw_complex). */
ft_status ft_ckpt_put_complex(ft_ckpt_writer *w, const char *name, size_t rank,
                              const size_t *dims, const double *data, ft_error *err);

/* The same in slabs: begin declares the array, then slabs of rows
 * [first, first + count) of dims[0] follow in order (first must be the
 * number of rows written so far), each holding count * prod(dims[1..])
 * values (times 2 if complex). The array is complete, and another item may
 * be put, once dims[0] rows are written. */
ft_status ft_ckpt_array_begin(ft_ckpt_writer *w, const char *name, size_t rank,
                              const size_t *dims, bool is_complex, ft_error *err);
ft_status ft_ckpt_array_slab(ft_ckpt_writer *w, size_t first, size_t count, const double *data,
                             ft_error *err);

/* Publish the checkpoint as described above. Always frees `*w` and sets it
 * to NULL. On failure PATH is as it was (where it had to be renamed, it is
 * put back) and PATH.prev is either as it was or, when the failure came
 * after the previous checkpoint was kept, a second name of PATH. FT_EINVAL
 * if a put failed earlier or an array is incomplete (nothing is touched
 * then); FT_EIO. */
ft_status ft_ckpt_writer_commit(ft_ckpt_writer **w, ft_error *err);

/* Drop the temporary; nothing else changes. NULL or *NULL is accepted. */
void ft_ckpt_writer_abort(ft_ckpt_writer **w);

/* The end of a write: commit `*w` when `st` is FT_OK, else abort it; returns
 * the commit's status, or `st`. NULL *w (a rank that writes nothing) is
 * accepted and `st` returned. */
ft_status ft_ckpt_writer_finish(ft_ckpt_writer **w, ft_status st, ft_error *err);

/* ---- reading ------------------------------------------------------------ */

typedef struct ft_ckpt_reader ft_ckpt_reader;

enum {
    /* Accept any case_hash (inspection tools); resuming never should. */
    FT_CKPT_ANY_CASE = 1u << 0
};

/* Open and verify checkpoint `path` for the case `case_hash` (one read of
 * the whole file for the seal). Errors as in the header comment. */
ft_status ft_ckpt_open(const char *path, uint64_t case_hash, unsigned flags, ft_ckpt_reader **out,
                       ft_error *err);

/* Open `path`, or PATH.prev where `path` is missing or corrupt (FT_EIO,
 * FT_EPARSE); any other failure (another case) is returned as it is. When
 * PATH.prev was used, `*why_not_path` (may be NULL) says what was wrong with
 * `path`; otherwise its code is FT_OK. ft_ckpt_reader_path() tells which
 * file is open. When both fail, the error names both. */
ft_status ft_ckpt_open_latest(const char *path, uint64_t case_hash, unsigned flags,
                              ft_ckpt_reader **out, ft_error *why_not_path, ft_error *err);

/* File the reader has open (owned by the reader). */
const char *ft_ckpt_reader_path(const ft_ckpt_reader *r);
uint64_t ft_ckpt_reader_case_hash(const ft_ckpt_reader *r);

/* True when the checkpoint has an item `name`. */
bool ft_ckpt_has(const ft_ckpt_reader *r, const char *name);

/* Shape of array `name` (for a complex array, without the pair dimension).
 * `dims` has room for FT_CKPT_MAX_RANK values. FT_EKEY if missing,
 * FT_EINVAL if it is a scalar. */
ft_status ft_ckpt_shape(const ft_ckpt_reader *r, const char *name, size_t *rank, size_t *dims,
                        bool *is_complex, ft_error *err);

/* Scalars: FT_EKEY if missing, FT_EINVAL if of another kind. */
ft_status ft_ckpt_get_double(const ft_ckpt_reader *r, const char *name, double *value,
                             ft_error *err);
ft_status ft_ckpt_get_int64(const ft_ckpt_reader *r, const char *name, int64_t *value,
                            ft_error *err);

/* Whole arrays into caller buffers of the expected shape: FT_EKEY if
 * missing, FT_EINVAL (naming both shapes) if the shape or kind differs,
 * FT_EPARSE on a checksum mismatch (the buffer then holds garbage). */
ft_status ft_ckpt_get_array(const ft_ckpt_reader *r, const char *name, size_t rank,
                            const size_t *dims, double *data, ft_error *err);
ft_status ft_ckpt_get_complex(const ft_ckpt_reader *r, const char *name, size_t rank,
                              const size_t *dims, double *data, ft_error *err);

/* Rows [first, first + count) of dims[0] of an array of the expected shape
 * and kind (the whole file was checked at open; HDF5's fletcher32 checks
 * each chunk read here, but the item's own CRC needs the whole array). */
ft_status ft_ckpt_get_slab(const ft_ckpt_reader *r, const char *name, size_t rank,
                           const size_t *dims, bool is_complex, size_t first, size_t count,
                           double *data, ft_error *err);

/* Close; NULL or *NULL is accepted; sets *r to NULL. */
void ft_ckpt_reader_close(ft_ckpt_reader **r);

#endif
