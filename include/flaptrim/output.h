/* flaptrim/output.h — writing a command's output files: directories, the
 * output-directory lock, atomic files and output sets (what the flaptrim
 * program writes with; a library user writes the same way).
 *
 * Output files are never written in place. An ft_atomic_file writes to
 * "PATH.tmp.<pid>" in the directory of PATH and renames it over PATH only on
 * commit, so a reader never sees a half-written file and a failed run leaves
 * no partial output (DESIGN.md, "Errors": outputs untouched on failure).
 *
 * An ft_output_set collects the atomic files of one command and commits them
 * together at the very end, so a command that fails midway leaves nothing.
 * The table, plot and JSON writers (flaptrim/csv.h, flaptrim/plot.h,
 * flaptrim/json_file.h) join such a set.
 *
 * Threads: everything here works on caller-owned objects; no global state.
 */
#ifndef FLAPTRIM_OUTPUT_H
#define FLAPTRIM_OUTPUT_H

#include "flaptrim/status.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

/* Longest path flaptrim stores in a fixed buffer (case files, output
 * directories, checkpoint and field paths), terminator included. */
enum { FT_PATH_MAX = 1024 };

/* Create directory `path` and any missing parents (like `mkdir -p`), mode
 * 0777 before umask. An existing directory is success; an existing
 * non-directory anywhere on the path is FT_EIO naming that component. */
ft_status ft_mkdir_p(const char *path, ft_error *err);

/* True when something (file, directory, ...) exists at `path`. */
bool ft_file_exists(const char *path);

/* What a killed run leaves behind: every output is written to a temporary
 * beside it and renamed into place, so "NAME.tmp.PID" files, and while the
 * flow fields of a finished CFD run replace the previous ones, the previous
 * set as a "NAME.old.PID" directory (a checkpoint temporary is as large as
 * the solver state). Remove, in `dir` and its subdirectories down to `depth`
 * levels, every such file and directory (with the files in it) whose
 * process PID no longer runs. Returns how many were removed; what cannot be
 * removed stays. */
int ft_remove_stale_temps(const char *dir, int depth);

/* ---- output-directory lock ---------------------------------------------- *
 * One run writes a directory at a time: "DIR/.flaptrim.lock" holds the pid
 * of the run that writes DIR under an exclusive flock(2). The kernel drops
 * the flock when that process ends however it ends, so a lock file left by a
 * killed run is stale and simply taken over. */

typedef struct ft_dir_lock ft_dir_lock;

#define FT_DIR_LOCK_NAME ".flaptrim.lock"

/* Lock `dir` (which must exist). FT_EIO when another process holds it (the
 * message names the directory and that run's pid; *busy is set to 1) or the
 * lock file cannot be created (*busy 0). On a file system without flock
 * support: FT_OK with *lock NULL (no lock to hold). */
ft_status ft_dir_lock_acquire(const char *dir, ft_dir_lock **lock, int *busy, ft_error *err);

/* Remove the lock file and drop the lock; NULL or *NULL is accepted. */
void ft_dir_lock_release(ft_dir_lock **lock);

/* ---- atomic file -------------------------------------------------------- */

typedef struct ft_atomic_file ft_atomic_file;

/* Start writing `path`: creates "path.tmp.<pid>" exclusively (O_EXCL, so two
 * writers of the same output in one process are caught instead of silently
 * sharing a temporary). The directory must exist. Errors: FT_EIO, FT_ENOMEM,
 * FT_EINVAL (empty path). */
ft_status ft_atomic_open(const char *path, ft_atomic_file **out, ft_error *err);

/* The stream to write to; NULL after ft_atomic_release_stream(). Write errors
 * are sticky in the stream and reported by ft_atomic_commit(). */
FILE *ft_atomic_stream(ft_atomic_file *f);

/* Final path and temporary path (owned by `f`). */
const char *ft_atomic_path(const ft_atomic_file *f);
const char *ft_atomic_temp_path(const ft_atomic_file *f);

/* printf into the file; FT_EIO if the stream reports an error. */
ft_status ft_atomic_printf(ft_atomic_file *f, ft_error *err, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Close our stream (checking for write errors) so that another library that
 * only takes a file *name* (PLplot) can write ft_atomic_temp_path() itself.
 * The temporary file stays; commit/abort still apply. */
ft_status ft_atomic_release_stream(ft_atomic_file *f, ft_error *err);

/* Flush, fsync, close, and rename the temporary over the final path, then
 * fsync the directory. Always frees `*f` and sets it to NULL; on failure the
 * temporary is removed and the final path is left as it was. NULL `*f` is
 * FT_EINVAL. */
ft_status ft_atomic_commit(ft_atomic_file **f, ft_error *err);

/* Close and remove the temporary; the final path is untouched. Frees `*f`
 * and sets it to NULL. NULL or *NULL is accepted. */
void ft_atomic_abort(ft_atomic_file **f);

/* ---- output set --------------------------------------------------------- */

typedef struct ft_output_set ft_output_set;

ft_status ft_output_set_create(ft_output_set **out, ft_error *err);

/* Open an atomic file owned by the set; `*file` is borrowed (valid until the
 * set is committed or aborted; do not commit or abort it yourself). A path
 * already in the set is FT_EINVAL. */
ft_status ft_output_set_open(ft_output_set *set, const char *path, ft_atomic_file **file,
                             ft_error *err);

/* Hand an open atomic file to the set; the set owns it from now on, even on
 * failure (it is then aborted), and `*file` is set to NULL. */
ft_status ft_output_set_adopt(ft_output_set *set, ft_atomic_file **file, ft_error *err);

/* Number of files in the set. */
size_t ft_output_set_count(const ft_output_set *set);

/* Commit every file, all or nothing: first every temporary is flushed,
 * fsynced and closed (where a full disk shows up); if any fails, all are
 * removed. Only then are they renamed; if a rename fails, the files renamed
 * so far by this call are removed too and the rest aborted, so the set is
 * never left half-published (earlier versions of those paths cannot be
 * restored: they were replaced). Frees `*set` and sets it to NULL. */
ft_status ft_output_set_commit(ft_output_set **set, ft_error *err);

/* Remove every temporary and free the set; NULL or *NULL is accepted. */
void ft_output_set_abort(ft_output_set **set);

#endif
