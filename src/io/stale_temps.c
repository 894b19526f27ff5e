/* Temporaries of killed runs (flaptrim/output.h). */
#include "flaptrim/output.h"

#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "flaptrim/output.h" /* FT_PATH_MAX */

/* The PID of a name ending in `tag` + digits ("x.tmp.123" with ".tmp."),
 * or 0. */
static long tagged_pid(const char *name, const char *tag)
{
    const char *p = strstr(name, tag);
    if (!p)
        return 0;
    /* the last occurrence: "a.tmp.b.tmp.12" */
    for (const char *q; (q = strstr(p + 1, tag)) != NULL;)
        p = q;
    p += strlen(tag);
    if (!*p)
        return 0;
    char *end = NULL;
    long pid = strtol(p, &end, 10);
    return *end == '\0' && pid > 0 ? pid : 0;
}

/* A process that is gone: kill(pid, 0) says "no such process" (EPERM
 * means it runs under another user), or Linux's /proc says it has died and
 * waits to be reaped (a zombie, state Z or X). */
static int gone(long pid)
{
    if (pid == (long)getpid())
        return 0;
    if (kill((pid_t)pid, 0) != 0)
        return errno == ESRCH;
    char path[64], line[512];
    snprintf(path, sizeof path, "/proc/%ld/stat", pid);
    FILE *fp = fopen(path, "r");
    if (!fp)
        return 0;
    size_t n = fread(line, 1, sizeof line - 1, fp);
    fclose(fp);
    line[n] = '\0';
    const char *p = strrchr(line, ')'); /* "pid (comm) S ...", comm may hold ')' */
    return p && p[1] == ' ' && (p[2] == 'Z' || p[2] == 'X');
}

static int remove_flat(const char *path)
{
    DIR *d = opendir(path);
    if (!d)
        return 0;
    struct dirent *e;
    char file[FT_PATH_MAX];
    while ((e = readdir(d)) != NULL)
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..") &&
            snprintf(file, sizeof file, "%s/%s", path, e->d_name) < (int)sizeof file)
            unlink(file);
    closedir(d);
    return rmdir(path) == 0;
}

int ft_remove_stale_temps(const char *dir, int depth)
{
    DIR *d = opendir(dir);
    if (!d)
        return 0;
    int removed = 0;
    struct dirent *e;
    char path[FT_PATH_MAX];
    while ((e = readdir(d)) != NULL) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
            continue;
        if (snprintf(path, sizeof path, "%s/%s", dir, e->d_name) >= (int)sizeof path)
            continue;
        struct stat sb;
        if (lstat(path, &sb) != 0)
            continue;
        long pid;
        if (S_ISREG(sb.st_mode) && (pid = tagged_pid(e->d_name, ".tmp.")) && gone(pid))
            removed += unlink(path) == 0;
        else if (S_ISDIR(sb.st_mode) && (pid = tagged_pid(e->d_name, ".old.")) && gone(pid))
            removed += remove_flat(path);
        else if (S_ISDIR(sb.st_mode) && depth > 0)
            removed += ft_remove_stale_temps(path, depth - 1);
    }
    closedir(d);
    return removed;
}
