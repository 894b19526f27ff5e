/* Status codes and error objects (flaptrim/status.h). */
#include "flaptrim/status.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

const char *ft_status_name(ft_status s)
{
    switch (s) {
#define FT_STATUS_NAME(name, value, text) \
    case name:                            \
        return #name;
        FT_STATUS_LIST(FT_STATUS_NAME)
#undef FT_STATUS_NAME
    }
    return "FT_UNKNOWN";
}

const char *ft_status_describe(ft_status s)
{
    switch (s) {
#define FT_STATUS_TEXT(name, value, text) \
    case name:                            \
        return text;
        FT_STATUS_LIST(FT_STATUS_TEXT)
#undef FT_STATUS_TEXT
    }
    return "unknown status";
}

void ft_error_clear(ft_error *err)
{
    if (!err)
        return;
    memset(err, 0, sizeof *err);
    err->code = FT_OK;
}

/* dst = a followed by b, truncated to cap - 1 characters. */
static void join(char *dst, size_t cap, const char *a, const char *b)
{
    size_t na = strlen(a), nb = strlen(b);
    if (na > cap - 1)
        na = cap - 1;
    memmove(dst, a, na);
    if (nb > cap - 1 - na)
        nb = cap - 1 - na;
    memmove(dst + na, b, nb);
    dst[na + nb] = '\0';
}

static void copy_string(char *dst, size_t cap, const char *src)
{
    if (!src) {
        dst[0] = '\0';
        return;
    }
    snprintf(dst, cap, "%s", src);
}

ft_status ft_error_set(ft_error *err, ft_status code, const char *fmt, ...)
{
    if (!err)
        return code;
    err->code = code;
    err->file[0] = '\0';
    err->key[0] = '\0';
    err->line = 0;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->message, sizeof err->message, fmt, ap);
    va_end(ap);
    return code;
}

ft_status ft_error_set_at(ft_error *err, ft_status code, const char *file, int line,
                          const char *key, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    ft_status st = ft_error_vset_at(err, code, file, line, key, fmt, ap);
    va_end(ap);
    return st;
}

ft_status ft_error_vset_at(ft_error *err, ft_status code, const char *file, int line,
                           const char *key, const char *fmt, va_list ap)
{
    if (!err)
        return code;
    err->code = code;
    copy_string(err->file, sizeof err->file, file);
    copy_string(err->key, sizeof err->key, key);
    err->line = line;
    char body[FT_ERROR_MSG_LEN];
    vsnprintf(body, sizeof body, fmt, ap);
    char head[FT_ERROR_WHERE_LEN + FT_ERROR_KEY_LEN + 32] = "";
    if (file && file[0] && line > 0)
        snprintf(head, sizeof head, "%s:%d: ", file, line);
    else if (file && file[0])
        snprintf(head, sizeof head, "%s: ", file);
    if (key && key[0]) {
        size_t n = strlen(head);
        snprintf(head + n, sizeof head - n, "%s: ", key);
    }
    join(err->message, sizeof err->message, head, body);
    return code;
}

void ft_error_prefix(ft_error *err, const char *fmt, ...)
{
    if (!err)
        return;
    char head[FT_ERROR_MSG_LEN];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(head, sizeof head, fmt, ap);
    va_end(ap);
    char old[FT_ERROR_MSG_LEN];
    memcpy(old, err->message, sizeof old);
    join(err->message, sizeof err->message, head, old);
}
