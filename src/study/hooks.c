/* The hooks of flaptrim/study.h with their defaults (study/internal.h). */
#include "study/internal.h"

#include <stdarg.h>
#include <stdio.h>

void ft_study_say(const ft_study_hooks *h, ft_study_message kind, const char *fmt, ...)
{
    if (!h || !h->message)
        return;
    /* the longest line names a path (FT_PATH_MAX) and a message */
    char line[FT_PATH_MAX + FT_ERROR_MSG_LEN + 256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    h->message(h->ctx, kind, line);
}

int ft_study_path(char *buf, const char *dir, const char *name)
{
    int n = snprintf(buf, FT_PATH_MAX, "%s/%s", dir, name);
    return (n < 0 || n >= FT_PATH_MAX) ? -1 : 0;
}

int ft_study_rank(const ft_study_hooks *h) { return h ? h->rank : 0; }

ft_status ft_study_agree(const ft_study_hooks *h, ft_status st, ft_error *err)
{
    return h && h->agree ? h->agree(h->ctx, st, err) : st;
}
