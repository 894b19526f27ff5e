/* flaptrim/status.h — status codes and the error object every fallible call fills.
 *
 * Every library function that can fail returns an ft_status and, when given a
 * non-NULL ft_error, writes a message saying where (file, line, key) and why.
 * The library never prints, exits or aborts on its own.
 */
#ifndef FLAPTRIM_STATUS_H
#define FLAPTRIM_STATUS_H

#include <stdarg.h>

#ifdef __cplusplus
extern "C" {
#endif

/* X-macro: name, value, short description. Defined once, used for the enum
 * and for ft_status_name()/ft_status_describe(). */
#define FT_STATUS_LIST(X)                                                     \
    X(FT_OK, 0, "success")                                                    \
    X(FT_EINVAL, 1, "invalid argument")                                       \
    X(FT_ENOMEM, 2, "out of memory")                                          \
    X(FT_EIO, 3, "input/output error")                                        \
    X(FT_EPARSE, 4, "malformed input")                                        \
    X(FT_EUNIT, 5, "missing or wrong unit")                                   \
    X(FT_ERANGE, 6, "value out of range")                                     \
    X(FT_EKEY, 7, "unknown or missing key")                                   \
    X(FT_EMAXITER, 8, "iteration limit reached without convergence")          \
    X(FT_ENOCONV, 9, "did not converge")                                      \
    X(FT_EBOUND, 10, "solution ended on a bound")                             \
    X(FT_ESING, 11, "singular matrix")                                        \
    X(FT_EDIVERGE, 12, "diverged")                                            \
    X(FT_EMODEL, 13, "aerodynamic model failed")                              \
    X(FT_EINTERRUPT, 14, "interrupted")

typedef enum {
#define FT_STATUS_ENUM(name, value, text) name = value,
    FT_STATUS_LIST(FT_STATUS_ENUM)
#undef FT_STATUS_ENUM
} ft_status;

enum { FT_ERROR_MSG_LEN = 1024, FT_ERROR_WHERE_LEN = 512, FT_ERROR_KEY_LEN = 128 };

/* What went wrong and where. `file`/`line`/`key` are empty/0 when they do
 * not apply. `message` is a complete human-readable sentence that already
 * names file, line and key when known. */
typedef struct ft_error {
    ft_status code;
    char file[FT_ERROR_WHERE_LEN];
    int line;
    char key[FT_ERROR_KEY_LEN];
    char message[FT_ERROR_MSG_LEN];
} ft_error;

/* Symbolic name of a status ("FT_EUNIT"); never NULL. */
const char *ft_status_name(ft_status s);
/* Short description of a status ("missing or wrong unit"); never NULL. */
const char *ft_status_describe(ft_status s);

/* Clear an error object (code FT_OK, empty strings). NULL is accepted. */
void ft_error_clear(ft_error *err);

/* Record an error and return `code`, so callers can write
 *   return ft_error_set(err, FT_ERANGE, "...", ...);
 * `err` may be NULL (the message is dropped). printf-style format. */
ft_status ft_error_set(ft_error *err, ft_status code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Like ft_error_set, and also records the location (file, line >= 0, key);
 * the message is prefixed "FILE:LINE: key: " when those are known. */
ft_status ft_error_set_at(ft_error *err, ft_status code, const char *file, int line,
                          const char *key, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 6, 7)))
#endif
    ;

/* ft_error_set_at with the arguments as a va_list, for functions that take
 * their own printf-style format and pass it on. */
ft_status ft_error_vset_at(ft_error *err, ft_status code, const char *file, int line,
                           const char *key, const char *fmt, va_list ap)
#if defined(__GNUC__)
    __attribute__((format(printf, 6, 0)))
#endif
    ;

/* Prefix an existing message with context ("while trimming: ..."). */
void ft_error_prefix(ft_error *err, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

#ifdef __cplusplus
}
#endif
#endif
