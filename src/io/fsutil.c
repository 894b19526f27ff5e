/* Directories, whole-file reads, atomic files and output sets (io/fsutil.h, flaptrim/output.h). */
#define _POSIX_C_SOURCE 200809L
#define _DEFAULT_SOURCE /* flock(2) */

#include "io/fsutil.h"

#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

ft_errno_text ft_describe_errno(int e)
{
    ft_errno_text m;
    if (strerror_r(e, m.text, sizeof m.text) != 0)
        snprintf(m.text, sizeof m.text, "error %d", e);
    return m;
}

char *ft_strdup_printf(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (n < 0)
        return NULL;
    char *s = malloc((size_t)n + 1);
    if (!s)
        return NULL;
    va_start(ap, fmt);
    vsnprintf(s, (size_t)n + 1, fmt, ap);
    va_end(ap);
    return s;
}

char *ft_strdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

/* ---- directories -------------------------------------------------------- */

/* mkdir one component; an existing directory is fine, anything else there
 * is an error. */
static ft_status mkdir_one(const char *dir, ft_error *err)
{
    if (mkdir(dir, 0777) == 0)
        return FT_OK;
    int e = errno;
    struct stat st;
    if (e == EEXIST && stat(dir, &st) == 0) {
        if (S_ISDIR(st.st_mode))
            return FT_OK;
        return ft_error_set_at(err, FT_EIO, dir, 0, NULL,
                               "cannot create directory: a non-directory file is in the way");
    }
    return ft_error_set_at(err, FT_EIO, dir, 0, NULL, "cannot create directory: %s",
                           ft_describe_errno(e).text);
}

ft_status ft_mkdir_p(const char *path, ft_error *err)
{
    if (!path || !path[0])
        return ft_error_set(err, FT_EINVAL, "ft_mkdir_p: empty directory path");
    char *buf = ft_strdup(path);
    if (!buf)
        return ft_error_set(err, FT_ENOMEM, "out of memory creating directory '%s'", path);
    ft_status st = FT_OK;
    /* Create each prefix ending before a '/', then the whole path. Skipping
     * position 0 keeps "/" itself out of it. */
    for (char *p = buf + 1; *p && st == FT_OK; p++) {
        if (*p != '/' || p[-1] == '/')
            continue;
        *p = '\0';
        st = mkdir_one(buf, err);
        *p = '/';
    }
    if (st == FT_OK)
        st = mkdir_one(buf, err);
    free(buf);
    return st;
}

bool ft_file_exists(const char *path)
{
    struct stat st;
    return path && stat(path, &st) == 0;
}

/* ---- whole-file read ---------------------------------------------------- */

static const char *file_kind(mode_t m)
{
    if (S_ISDIR(m))
        return "a directory";
    if (S_ISFIFO(m))
        return "a FIFO (named pipe)";
    if (S_ISCHR(m))
        return "a character device";
    if (S_ISBLK(m))
        return "a block device";
    if (S_ISSOCK(m))
        return "a socket";
    return "not a regular file";
}

ft_status ft_open_input(const char *path, const char *what, FILE **fp, ft_error *err)
{
    if (!path || !fp)
        return ft_error_set(err, FT_EINVAL, "ft_open_input: NULL argument");
    *fp = NULL;
    what = what ? what : "file";
    /* O_NONBLOCK: opening a FIFO without a writer returns at once */
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd < 0)
        return ft_error_set_at(err, FT_EIO, path, 0, NULL, "cannot open %s: %s", what,
                               ft_describe_errno(errno).text);
    struct stat sb;
    if (fstat(fd, &sb) != 0) {
        int e = errno;
        close(fd);
        return ft_error_set_at(err, FT_EIO, path, 0, NULL, "cannot inspect %s: %s", what,
                               ft_describe_errno(e).text);
    }
    if (!S_ISREG(sb.st_mode)) {
        close(fd);
        return ft_error_set_at(err, FT_EIO, path, 0, NULL,
                               "the %s is %s; flaptrim reads only regular files", what,
                               file_kind(sb.st_mode));
    }
    if ((long long)sb.st_size > FT_INPUT_MAX_BYTES) {
        close(fd);
        return ft_error_set_at(err, FT_EIO, path, 0, NULL,
                               "the %s has %lld bytes, more than the %lld MiB flaptrim reads",
                               what, (long long)sb.st_size, FT_INPUT_MAX_BYTES >> 20);
    }
    int flags = fcntl(fd, F_GETFL);
    if (flags >= 0)
        flags = fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
    FILE *f = flags >= 0 ? fdopen(fd, "rb") : NULL;
    if (!f) {
        int e = errno;
        close(fd);
        return ft_error_set_at(err, FT_EIO, path, 0, NULL, "cannot read %s: %s", what,
                               ft_describe_errno(e).text);
    }
    *fp = f;
    return FT_OK;
}

/* Grow-as-you-go instead of trusting st_size (a file may change while we
 * read it), but never past FT_INPUT_MAX_BYTES. */
static ft_status read_stream(FILE *fp, const char *path, char **data, size_t *len,
                             ft_error *err)
{
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap);
    if (!buf)
        return ft_error_set_at(err, FT_ENOMEM, path, 0, NULL, "out of memory reading file");
    for (;;) {
        if ((long long)n > FT_INPUT_MAX_BYTES) {
            free(buf);
            return ft_error_set_at(err, FT_EIO, path, 0, NULL,
                                   "the file grew past the %lld MiB flaptrim reads",
                                   FT_INPUT_MAX_BYTES >> 20);
        }
        if (cap - n < 2) {
            char *bigger = cap > SIZE_MAX / 2 ? NULL : realloc(buf, cap * 2);
            if (!bigger) {
                free(buf);
                return ft_error_set_at(err, FT_ENOMEM, path, 0, NULL,
                                       "out of memory reading file");
            }
            buf = bigger;
            cap *= 2;
        }
        size_t got = fread(buf + n, 1, cap - n - 1, fp);
        n += got;
        if (got == 0)
            break;
    }
    if (ferror(fp)) {
        free(buf);
        return ft_error_set_at(err, FT_EIO, path, 0, NULL, "read error");
    }
    buf[n] = '\0';
    *data = buf;
    *len = n;
    return FT_OK;
}

ft_status ft_read_file(const char *path, char **data, size_t *len, ft_error *err)
{
    if (!path || !data || !len)
        return ft_error_set(err, FT_EINVAL, "ft_read_file: NULL argument");
    *data = NULL;
    *len = 0;
    FILE *fp = NULL;
    ft_status st = ft_open_input(path, "file", &fp, err);
    if (st != FT_OK)
        return st;
    st = read_stream(fp, path, data, len, err);
    fclose(fp);
    return st;
}

/* ---- output-directory lock ---------------------------------------------- */

struct ft_dir_lock {
    int fd;
    char *path;
};

/* The pid written in a lock file, 0 if none can be read. */
static long lock_owner(int fd)
{
    char buf[32] = "";
    ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
    if (n <= 0)
        return 0;
    buf[n] = '\0';
    return strtol(buf, NULL, 10);
}

ft_status ft_dir_lock_acquire(const char *dir, ft_dir_lock **lock, int *busy, ft_error *err)
{
    if (!dir || !lock)
        return ft_error_set(err, FT_EINVAL, "ft_dir_lock_acquire: NULL argument");
    *lock = NULL;
    if (busy)
        *busy = 0;
    char *path = ft_strdup_printf("%s/%s", dir, FT_DIR_LOCK_NAME);
    if (!path)
        return ft_error_set(err, FT_ENOMEM, "out of memory");
    /* A holder removes the file before it unlocks; if we locked a file that
     * was removed meanwhile, the lock is worthless: open it again. */
    for (int attempt = 0; attempt < 100; attempt++) {
        int fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
        if (fd < 0) {
            int e = errno;
            free(path);
            return ft_error_set_at(err, FT_EIO, dir, 0, NULL,
                                   "cannot create the output-directory lock %s: %s",
                                   FT_DIR_LOCK_NAME, ft_describe_errno(e).text);
        }
        if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
            int e = errno;
            long pid = lock_owner(fd);
            close(fd);
            if (e == ENOLCK || e == EINVAL || e == EOPNOTSUPP) {
                /* a file system without locks: run unlocked rather than not at all */
                unlink(path);
                free(path);
                return FT_OK;
            }
            free(path);
            if (e != EWOULDBLOCK)
                return ft_error_set_at(err, FT_EIO, dir, 0, NULL, "cannot lock %s: %s",
                                       FT_DIR_LOCK_NAME, ft_describe_errno(e).text);
            if (busy)
                *busy = 1;
            char who[48] = "";
            if (pid > 0)
                snprintf(who, sizeof who, "pid %ld, ", pid);
            return ft_error_set_at(err, FT_EIO, dir, 0, NULL,
                                   "the output directory is in use by another flaptrim run "
                                   "(%slock file %s); wait for it to end or choose another "
                                   "directory with -o",
                                   who, FT_DIR_LOCK_NAME);
        }
        struct stat by_fd, by_name;
        if (fstat(fd, &by_fd) == 0 && stat(path, &by_name) == 0 &&
            by_fd.st_ino == by_name.st_ino && by_fd.st_dev == by_name.st_dev) {
            char pid[32];
            int n = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());
            if (ftruncate(fd, 0) != 0 || pwrite(fd, pid, (size_t)n, 0) != n) {
                int e = errno;
                unlink(path);
                close(fd);
                free(path);
                return ft_error_set_at(err, FT_EIO, dir, 0, NULL, "cannot write %s: %s",
                                       FT_DIR_LOCK_NAME, ft_describe_errno(e).text);
            }
            ft_dir_lock *l = malloc(sizeof *l);
            if (!l) {
                unlink(path);
                close(fd);
                free(path);
                return ft_error_set(err, FT_ENOMEM, "out of memory");
            }
            l->fd = fd;
            l->path = path;
            *lock = l;
            return FT_OK;
        }
        close(fd);
    }
    free(path);
    return ft_error_set_at(err, FT_EIO, dir, 0, NULL, "cannot lock %s: it keeps changing",
                           FT_DIR_LOCK_NAME);
}

void ft_dir_lock_release(ft_dir_lock **lock)
{
    if (!lock || !*lock)
        return;
    unlink((*lock)->path); /* while still locked: see ft_dir_lock_acquire */
    close((*lock)->fd);
    free((*lock)->path);
    free(*lock);
    *lock = NULL;
}

/* ---- atomic file -------------------------------------------------------- */

struct ft_atomic_file {
    char *path;   /* final name */
    char *tmp;    /* "path.tmp.<pid>" */
    FILE *fp;     /* NULL once released or closed */
    bool closed;  /* temporary flushed, fsynced and closed */
};

static void atomic_free(ft_atomic_file *f)
{
    free(f->path);
    free(f->tmp);
    free(f);
}

static ft_atomic_file *atomic_alloc(const char *path)
{
    ft_atomic_file *f = calloc(1, sizeof *f);
    if (!f)
        return NULL;
    size_t n = strlen(path) + 32;
    f->path = ft_strdup(path);
    f->tmp = malloc(n);
    if (!f->path || !f->tmp) {
        atomic_free(f);
        return NULL;
    }
    snprintf(f->tmp, n, "%s.tmp.%ld", path, (long)getpid());
    return f;
}

ft_status ft_atomic_open(const char *path, ft_atomic_file **out, ft_error *err)
{
    if (!out)
        return ft_error_set(err, FT_EINVAL, "ft_atomic_open: NULL output handle");
    *out = NULL;
    if (!path || !path[0])
        return ft_error_set(err, FT_EINVAL, "ft_atomic_open: empty output path");
    ft_atomic_file *f = atomic_alloc(path);
    if (!f)
        return ft_error_set_at(err, FT_ENOMEM, path, 0, NULL, "out of memory opening output");
    int fd = open(f->tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) {
        int e = errno;
        ft_status st = ft_error_set_at(
            err, FT_EIO, path, 0, NULL, "cannot create temporary output '%s': %s%s", f->tmp,
            ft_describe_errno(e).text,
            e == EEXIST ? " (the same output is already being written, or a crashed run "
                          "left it behind: remove it)"
                        : "");
        atomic_free(f);
        return st;
    }
    f->fp = fdopen(fd, "wb");
    if (!f->fp) {
        int e = errno;
        close(fd);
        unlink(f->tmp);
        atomic_free(f);
        return ft_error_set_at(err, FT_EIO, path, 0, NULL, "cannot open output stream: %s",
                               ft_describe_errno(e).text);
    }
    *out = f;
    return FT_OK;
}

FILE *ft_atomic_stream(ft_atomic_file *f)
{
    return f ? f->fp : NULL;
}

const char *ft_atomic_path(const ft_atomic_file *f)
{
    return f ? f->path : NULL;
}

const char *ft_atomic_temp_path(const ft_atomic_file *f)
{
    return f ? f->tmp : NULL;
}

ft_status ft_atomic_printf(ft_atomic_file *f, ft_error *err, const char *fmt, ...)
{
    if (!f || !f->fp)
        return ft_error_set(err, FT_EINVAL, "ft_atomic_printf: file has no open stream");
    va_list ap;
    va_start(ap, fmt);
    int rc = vfprintf(f->fp, fmt, ap);
    va_end(ap);
    if (rc < 0 || ferror(f->fp))
        return ft_error_set_at(err, FT_EIO, f->path, 0, NULL, "write error");
    return FT_OK;
}

/* fclose after checking every way buffered output can have been lost. */
static ft_status close_stream(ft_atomic_file *f, bool sync, ft_error *err)
{
    FILE *fp = f->fp;
    f->fp = NULL;
    bool bad = fflush(fp) != 0 || ferror(fp);
    int e = errno;
    if (!bad && sync && fsync(fileno(fp)) != 0) {
        bad = true;
        e = errno;
    }
    if (fclose(fp) != 0 && !bad) {
        bad = true;
        e = errno;
    }
    if (bad)
        return ft_error_set_at(err, FT_EIO, f->path, 0, NULL, "write error: %s",
                               ft_describe_errno(e).text);
    return FT_OK;
}

ft_status ft_atomic_release_stream(ft_atomic_file *f, ft_error *err)
{
    if (!f || !f->fp)
        return ft_error_set(err, FT_EINVAL, "ft_atomic_release_stream: no open stream");
    return close_stream(f, false, err);
}

/* The data was written by someone else through the temporary's name: open
 * it again only to fsync it. */
static ft_status sync_by_name(const ft_atomic_file *f, ft_error *err)
{
    int fd = open(f->tmp, O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return ft_error_set_at(err, FT_EIO, f->path, 0, NULL,
                               "temporary output '%s' vanished: %s", f->tmp,
                               ft_describe_errno(errno).text);
    int rc = fsync(fd);
    int e = errno;
    close(fd);
    if (rc != 0)
        return ft_error_set_at(err, FT_EIO, f->path, 0, NULL, "fsync failed: %s",
                               ft_describe_errno(e).text);
    return FT_OK;
}

/* Phase 1 of a commit: make the temporary's content durable. */
static ft_status atomic_close(ft_atomic_file *f, ft_error *err)
{
    if (f->closed)
        return FT_OK;
    ft_status st = f->fp ? close_stream(f, true, err) : sync_by_name(f, err);
    if (st == FT_OK)
        f->closed = true;
    return st;
}

/* Best effort: without it a power cut may lose the rename, never the data,
 * and some file systems refuse fsync on directories, so failure is not an
 * error. */
static void sync_parent_dir(const char *path)
{
    char *dir = ft_strdup(path);
    if (!dir)
        return;
    char *slash = strrchr(dir, '/');
    if (!slash)
        strcpy(dir, ".");
    else if (slash == dir)
        dir[1] = '\0';
    else
        *slash = '\0';
    int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd >= 0) {
        (void)fsync(fd);
        close(fd);
    }
    free(dir);
}

/* Phase 2 of a commit: publish under the final name. */
static ft_status atomic_publish(ft_atomic_file *f, ft_error *err)
{
    if (rename(f->tmp, f->path) != 0)
        return ft_error_set_at(err, FT_EIO, f->path, 0, NULL, "cannot rename '%s' into place: %s",
                               f->tmp, ft_describe_errno(errno).text);
    sync_parent_dir(f->path);
    return FT_OK;
}

ft_status ft_atomic_commit(ft_atomic_file **fp, ft_error *err)
{
    if (!fp || !*fp)
        return ft_error_set(err, FT_EINVAL, "ft_atomic_commit: NULL file");
    ft_atomic_file *f = *fp;
    ft_status st = atomic_close(f, err);
    if (st == FT_OK)
        st = atomic_publish(f, err);
    if (st != FT_OK) {
        ft_atomic_abort(fp);
        return st;
    }
    atomic_free(f);
    *fp = NULL;
    return FT_OK;
}

void ft_atomic_abort(ft_atomic_file **fp)
{
    if (!fp || !*fp)
        return;
    ft_atomic_file *f = *fp;
    if (f->fp)
        fclose(f->fp);
    unlink(f->tmp); /* may already be gone; nothing useful to report */
    atomic_free(f);
    *fp = NULL;
}

/* ---- output set --------------------------------------------------------- */

struct ft_output_set {
    ft_atomic_file **files;
    size_t n, cap;
};

ft_status ft_output_set_create(ft_output_set **out, ft_error *err)
{
    if (!out)
        return ft_error_set(err, FT_EINVAL, "ft_output_set_create: NULL output handle");
    *out = calloc(1, sizeof **out);
    if (!*out)
        return ft_error_set(err, FT_ENOMEM, "out of memory creating output set");
    return FT_OK;
}

size_t ft_output_set_count(const ft_output_set *set)
{
    return set ? set->n : 0;
}

static bool set_has_path(const ft_output_set *set, const char *path)
{
    for (size_t i = 0; i < set->n; i++)
        if (strcmp(set->files[i]->path, path) == 0)
            return true;
    return false;
}

static ft_status set_reserve(ft_output_set *set, ft_error *err)
{
    if (set->n < set->cap)
        return FT_OK;
    size_t cap = set->cap ? set->cap * 2 : 8;
    ft_atomic_file **bigger = realloc(set->files, cap * sizeof *bigger);
    if (!bigger)
        return ft_error_set(err, FT_ENOMEM, "out of memory growing output set");
    set->files = bigger;
    set->cap = cap;
    return FT_OK;
}

ft_status ft_output_set_adopt(ft_output_set *set, ft_atomic_file **file, ft_error *err)
{
    if (!file || !*file) {
        return ft_error_set(err, FT_EINVAL, "ft_output_set_adopt: NULL file");
    }
    ft_status st = FT_OK;
    if (!set)
        st = ft_error_set(err, FT_EINVAL, "ft_output_set_adopt: NULL set");
    else if (set_has_path(set, (*file)->path))
        st = ft_error_set_at(err, FT_EINVAL, (*file)->path, 0, NULL,
                             "written twice by the same command");
    else
        st = set_reserve(set, err);
    if (st != FT_OK) {
        ft_atomic_abort(file);
        return st;
    }
    set->files[set->n++] = *file;
    *file = NULL;
    return FT_OK;
}

ft_status ft_output_set_open(ft_output_set *set, const char *path, ft_atomic_file **file,
                             ft_error *err)
{
    if (!set || !file)
        return ft_error_set(err, FT_EINVAL, "ft_output_set_open: NULL argument");
    *file = NULL;
    if (path && set_has_path(set, path))
        return ft_error_set_at(err, FT_EINVAL, path, 0, NULL, "written twice by the same command");
    ft_atomic_file *f = NULL;
    ft_status st = ft_atomic_open(path, &f, err);
    if (st != FT_OK)
        return st;
    ft_atomic_file *borrowed = f;
    st = ft_output_set_adopt(set, &f, err);
    if (st == FT_OK)
        *file = borrowed;
    return st;
}

/* Undo the renames of files [0, n): their new content must not stay
 * published alone. */
static void unpublish(ft_output_set *set, size_t n)
{
    for (size_t i = 0; i < n; i++)
        unlink(set->files[i]->path);
}

static void set_free(ft_output_set **setp)
{
    ft_output_set *set = *setp;
    for (size_t i = 0; i < set->n; i++)
        if (set->files[i])
            atomic_free(set->files[i]);
    free(set->files);
    free(set);
    *setp = NULL;
}

ft_status ft_output_set_commit(ft_output_set **setp, ft_error *err)
{
    if (!setp || !*setp)
        return ft_error_set(err, FT_EINVAL, "ft_output_set_commit: NULL set");
    ft_output_set *set = *setp;
    ft_status st = FT_OK;
    for (size_t i = 0; i < set->n && st == FT_OK; i++)
        st = atomic_close(set->files[i], err);
    size_t published = 0; /* counts only successful renames */
    while (st == FT_OK && published < set->n) {
        st = atomic_publish(set->files[published], err);
        if (st == FT_OK)
            published++;
    }
    if (st != FT_OK) {
        unpublish(set, published);
        ft_output_set_abort(setp);
        return st;
    }
    set_free(setp);
    return FT_OK;
}

void ft_output_set_abort(ft_output_set **setp)
{
    if (!setp || !*setp)
        return;
    ft_output_set *set = *setp;
    for (size_t i = 0; i < set->n; i++)
        ft_atomic_abort(&set->files[i]);
    set_free(setp);
}

ft_status ft_path_join(char *buf, size_t size, const char *dir, const char *name,
                       const char *suffix, ft_error *err)
{
    int n = snprintf(buf, size, "%s/%s%s", dir, name, suffix);
    if (n < 0 || (size_t)n >= size)
        return ft_error_set(err, FT_EINVAL, "output path too long");
    return FT_OK;
}
