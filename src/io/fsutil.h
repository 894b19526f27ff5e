/* io/fsutil.h — private: whole-file reads and the helpers behind them; the
 * output side (directories, lock, atomic files, output sets) is public in
 * flaptrim/output.h, included here.
 *
 * Threads: everything here works on caller-owned objects; no global state.
 */
#ifndef FT_IO_FSUTIL_H
#define FT_IO_FSUTIL_H

#include "flaptrim/output.h"
#include "flaptrim/status.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

/* errno as text without strerror()'s shared buffer (XSI strerror_r). */
typedef struct {
    char text[128];
} ft_errno_text;

ft_errno_text ft_describe_errno(int e);

/* A copy of `s` in a new allocation (free() it); NULL when out of memory. */
char *ft_strdup(const char *s);

/* printf into a newly allocated string (free() it); NULL on failure. */
char *ft_strdup_printf(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;

/* Largest input file flaptrim reads (case file, --kinematics trim.json, an
 * external solver's airloads file): 64 MiB, far above any real one, so that
 * a runaway writer cannot make a read grow without bound (docs/cli.md). */
#define FT_INPUT_MAX_BYTES ((long long)64 << 20)

/* Open `path` for reading if it is a regular file (after symbolic links) of
 * at most FT_INPUT_MAX_BYTES. A FIFO, device, socket or directory is refused
 * without blocking (the open is non-blocking; a FIFO with no writer would
 * otherwise wait forever, /dev/zero never end). `what` names the file in
 * messages ("case file"). Errors: FT_EIO naming the file (cannot open, not
 * a regular file, too large). */
ft_status ft_open_input(const char *path, const char *what, FILE **fp, ft_error *err);

/* Read a whole input file (ft_open_input, at most FT_INPUT_MAX_BYTES even if
 * it grows while read) into a newly allocated, NUL-terminated buffer. On
 * success `*data` (free() it) holds `*len` bytes plus the terminator.
 * Errors: FT_EIO (cannot open/read, not a regular file, too large, naming
 * the file), FT_ENOMEM. */
ft_status ft_read_file(const char *path, char **data, size_t *len, ft_error *err);

/* dir + "/" + name + suffix into buf[size]; FT_EINVAL "output path too
 * long" when it does not fit. */
ft_status ft_path_join(char *buf, size_t size, const char *dir, const char *name,
                       const char *suffix, ft_error *err);

#endif
