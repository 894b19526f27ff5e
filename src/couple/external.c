/* An external high-fidelity solver behind the aerodynamic contract
 * (flaptrim/external.h, docs/coupling.md). */
#include "flaptrim/external.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "io/airloads_file.h"
#include "io/fsutil.h"
#include "couple/kinematics_file.h"
#include "aero/aero_private.h"

extern char **environ;

/* Longest command shown in a message. */
enum { SHOWN_MAX = 300 };

static const char *const placeholders[] = {"kinematics", "airloads", "dir", "iteration"};
enum { N_PLACEHOLDERS = 4 };

void ft_external_options_default(ft_external_options *o)
{
    memset(o, 0, sizeof *o);
    o->timeout = 86400.0;
    o->samples = 0;
    o->first_index = 0;
}

static int ident_char(char c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

/* At s[0] == '{' (not after '$'): the length of "{name}" when it is one
 * (name of identifier characters), else 0; *which its placeholder or -1. */
static size_t placeholder_at(const char *s, int *which)
{
    size_t n = 1;
    while (ident_char(s[n]))
        n++;
    *which = -1;
    if (n == 1 || s[n] != '}')
        return 0;
    for (int i = 0; i < N_PLACEHOLDERS; i++)
        if (strlen(placeholders[i]) == n - 1 && strncmp(s + 1, placeholders[i], n - 1) == 0)
            *which = i;
    return n + 1;
}

ft_status ft_external_check_command(const char *command, ft_error *err)
{
    if (!command || !command[0])
        return ft_error_set(err, FT_EINVAL, "the external solver command is empty");
    size_t len = strnlen(command, FT_EXTERNAL_COMMAND_MAX);
    if (len >= FT_EXTERNAL_COMMAND_MAX)
        return ft_error_set(err, FT_EINVAL, "the external solver command is longer than %d "
                            "characters", FT_EXTERNAL_COMMAND_MAX - 1);
    for (size_t i = 0; i < len; i++) {
        if (command[i] != '{' || (i > 0 && command[i - 1] == '$'))
            continue;
        int which;
        size_t n = placeholder_at(command + i, &which);
        if (n > 0 && which < 0)
            return ft_error_set(err, FT_EKEY,
                                "unknown placeholder '%.*s' in the command (placeholders: "
                                "{kinematics}, {airloads}, {dir}, {iteration}; write ${NAME} "
                                "for a shell variable)",
                                (int)(n < 64 ? n : 64), command + i);
    }
    return FT_OK;
}

/* ---- the model's state ---------------------------------------------------- */

typedef struct {
    ft_external_options opt;
    int next;          /* K of the next evaluation */
} external_state;

static void external_destroy(void *state) { free(state); }

/* ---- command line ------------------------------------------------------------ */

/* A growing string. */
typedef struct {
    char *s;
    size_t n, cap;
    int oom;
} text;

static void text_add(text *t, const char *s, size_t n)
{
    if (t->oom)
        return;
    if (t->n + n + 1 > t->cap) {
        size_t cap = t->cap ? t->cap : 256;
        while (cap < t->n + n + 1)
            cap *= 2;
        char *p = realloc(t->s, cap);
        if (!p) {
            t->oom = 1;
            return;
        }
        t->s = p;
        t->cap = cap;
    }
    memcpy(t->s + t->n, s, n);
    t->n += n;
    t->s[t->n] = '\0';
}

/* 'value' for /bin/sh: single quotes, each ' written as '\''. */
static void text_add_quoted(text *t, const char *v)
{
    text_add(t, "'", 1);
    for (const char *q; (q = strchr(v, '\'')) != NULL; v = q + 1) {
        text_add(t, v, (size_t)(q - v));
        text_add(t, "'\\''", 4);
    }
    text_add(t, v, strlen(v));
    text_add(t, "'", 1);
}

/* The command with its placeholders replaced; NULL when out of memory. */
static char *substitute(const char *tmpl, const char *const values[N_PLACEHOLDERS])
{
    text t = {NULL, 0, 0, 0};
    text_add(&t, "", 0);
    for (size_t i = 0; tmpl[i];) {
        int which = -1;
        size_t n = (tmpl[i] == '{' && !(i > 0 && tmpl[i - 1] == '$'))
                       ? placeholder_at(tmpl + i, &which)
                       : 0;
        if (n > 0 && which >= 0) {
            text_add_quoted(&t, values[which]);
            i += n;
        } else {
            text_add(&t, tmpl + i, 1);
            i++;
        }
    }
    if (t.oom) {
        free(t.s);
        return NULL;
    }
    return t.s;
}

/* ---- running it ------------------------------------------------------------- */

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void nap(double seconds)
{
    struct timespec t = {(time_t)seconds, (long)((seconds - floor(seconds)) * 1e9)};
    while (nanosleep(&t, &t) != 0 && errno == EINTR)
        ;
}

/* Stop the command's process group: SIGTERM, then SIGKILL after the grace
 * time; reap the shell. */
static void stop_group(pid_t pid, int *status)
{
    kill(-pid, SIGTERM);
    double t0 = now();
    while (now() - t0 < FT_EXTERNAL_KILL_GRACE) {
        pid_t r = waitpid(pid, status, WNOHANG);
        if (r == pid || (r < 0 && errno != EINTR)) {
            kill(-pid, SIGKILL); /* anything the shell left behind */
            return;
        }
        nap(0.01);
    }
    kill(-pid, SIGKILL);
    while (waitpid(pid, status, 0) < 0 && errno == EINTR)
        ;
}

/* The last non-empty line of the log (for messages), at most `cap` - 1 bytes. */
static void last_log_line(const char *log, char *buf, size_t cap)
{
    buf[0] = '\0';
    char *data = NULL;
    size_t len = 0;
    if (ft_read_file(log, &data, &len, NULL) != FT_OK)
        return;
    while (len > 0 && (data[len - 1] == '\n' || data[len - 1] == '\r' || data[len - 1] == ' '))
        len--;
    size_t start = len;
    while (start > 0 && data[start - 1] != '\n')
        start--;
    if (len > start && strncmp(data + start, "flaptrim: running", 17) != 0)
        snprintf(buf, cap, "%.*s", (int)(len - start), data + start);
    free(data);
}

typedef enum { RUN_DONE, RUN_TIMEOUT, RUN_STOPPED } run_end;

/* Spawn /bin/sh -c `cmd` in its own process group with stdin /dev/null
 * and stdout + stderr appended to `log`; wait for it, at most `timeout`. */
static ft_status spawn_and_wait(const external_state *x, const char *cmd, const char *log,
                                int *status, run_end *end, ft_error *err)
{
    int logfd = open(log, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (logfd < 0) {
        int e = errno;
        return ft_error_set(err, FT_EIO, "cannot create the log %s: %s", log,
                            ft_describe_errno(e).text);
    }
    dprintf(logfd, "flaptrim: running /bin/sh -c %s\n", cmd);
    int nullfd = open("/dev/null", O_RDONLY | O_CLOEXEC);
    posix_spawn_file_actions_t fa;
    posix_spawnattr_t attr;
    int rc = posix_spawn_file_actions_init(&fa);
    int fa_ok = rc == 0;
    if (rc == 0)
        rc = posix_spawnattr_init(&attr);
    int attr_ok = fa_ok && rc == 0;
    if (rc == 0 && nullfd >= 0)
        rc = posix_spawn_file_actions_adddup2(&fa, nullfd, STDIN_FILENO);
    if (rc == 0)
        rc = posix_spawn_file_actions_adddup2(&fa, logfd, STDOUT_FILENO);
    if (rc == 0)
        rc = posix_spawn_file_actions_adddup2(&fa, logfd, STDERR_FILENO);
    /* own process group (a timeout stops everything the command started);
     * default dispositions and an empty mask whatever the caller set */
    sigset_t none, defaults;
    sigemptyset(&none);
    sigemptyset(&defaults);
    sigaddset(&defaults, SIGINT);
    sigaddset(&defaults, SIGTERM);
    sigaddset(&defaults, SIGPIPE);
    sigaddset(&defaults, SIGHUP);
    if (rc == 0)
        rc = posix_spawnattr_setpgroup(&attr, 0);
    if (rc == 0)
        rc = posix_spawnattr_setsigmask(&attr, &none);
    if (rc == 0)
        rc = posix_spawnattr_setsigdefault(&attr, &defaults);
    if (rc == 0)
        rc = posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK |
                                                 POSIX_SPAWN_SETSIGDEF);
    pid_t pid = -1;
    char sh[] = "sh", dash_c[] = "-c";
    char *argv[] = {sh, dash_c, (char *)cmd, NULL};
    if (rc == 0)
        rc = posix_spawn(&pid, "/bin/sh", &fa, &attr, argv, environ);
    if (attr_ok)
        posix_spawnattr_destroy(&attr);
    if (fa_ok)
        posix_spawn_file_actions_destroy(&fa);
    if (nullfd >= 0)
        close(nullfd);
    close(logfd);
    if (rc != 0)
        return ft_error_set(err, FT_EMODEL, "cannot start /bin/sh for the command: %s",
                            ft_describe_errno(rc).text);
    double t0 = now(), pause = 0.001;
    *end = RUN_DONE;
    for (;;) {
        pid_t r = waitpid(pid, status, WNOHANG);
        if (r == pid) {
            /* the iteration ends with the shell: whatever it left running in
             * the background (still in its process group) goes too, so that
             * it cannot write into the next iteration or outlive flaptrim */
            kill(-pid, SIGKILL);
            break;
        }
        if (r < 0 && errno != EINTR) {
            int e = errno;
            kill(-pid, SIGKILL);
            return ft_error_set(err, FT_EMODEL, "waiting for the command: %s",
                                ft_describe_errno(e).text);
        }
        if (x->opt.stop_requested && x->opt.stop_requested(x->opt.stop_ctx)) {
            stop_group(pid, status);
            *end = RUN_STOPPED;
            break;
        }
        if (now() - t0 > x->opt.timeout) {
            stop_group(pid, status);
            *end = RUN_TIMEOUT;
            break;
        }
        nap(pause);
        pause = fmin(2.0 * pause, 0.05);
    }
    return FT_OK;
}

/* Run the command; FT_OK only when it exited with status 0. */
static ft_status run_command(const external_state *x, const char *cmd, const char *log,
                             ft_error *err)
{
    int status = 0;
    run_end end;
    ft_status st = spawn_and_wait(x, cmd, log, &status, &end, err);
    if (st != FT_OK)
        return st;
    char tail[240];
    last_log_line(log, tail, sizeof tail);
    char shown[SHOWN_MAX + 8];
    snprintf(shown, sizeof shown, "%.*s%s", SHOWN_MAX, cmd, strlen(cmd) > SHOWN_MAX ? "..." : "");
    char said[sizeof tail + 32] = "";
    if (tail[0])
        snprintf(said, sizeof said, "; it last said: %s", tail);
    if (end == RUN_STOPPED)
        return ft_error_set(err, FT_EINTERRUPT,
                            "the external solver command [%s] was stopped on request (output "
                            "in %s)",
                            shown, log);
    if (end == RUN_TIMEOUT)
        return ft_error_set(err, FT_EMODEL,
                            "the external solver command [%s] did not finish within %g s "
                            "(coupling.command_timeout) and was stopped (output in %s%s)",
                            shown, x->opt.timeout, log, said);
    if (WIFSIGNALED(status))
        return ft_error_set(err, FT_EMODEL,
                            "the external solver command [%s] was killed by signal %d (output "
                            "in %s%s)",
                            shown, WTERMSIG(status), log, said);
    if (WIFEXITED(status) && WEXITSTATUS(status) != 0)
        return ft_error_set(err, FT_EMODEL,
                            "the external solver command [%s] exited with status %d (output "
                            "in %s%s)",
                            shown, WEXITSTATUS(status), log, said);
    return FT_OK;
}

/* ---- one evaluation ------------------------------------------------------ */

static ft_status join_path(char *buf, size_t cap, const char *dir, const char *name,
                           ft_error *err)
{
    int n = snprintf(buf, cap, "%s/%s", dir, name);
    if (n < 0 || (size_t)n >= cap)
        return ft_error_set(err, FT_EINVAL, "path too long: %s/%s", dir, name);
    return FT_OK;
}

/* Phases the kinematics file lists: the caller's, or i / samples. */
static double *file_phases(const external_state *x, const ft_cycle_loads *L, int *n)
{
    *n = x->opt.samples > 0 ? x->opt.samples : L->n;
    double *p = malloc((size_t)*n * sizeof *p);
    for (int i = 0; p && i < *n; i++)
        p[i] = x->opt.samples > 0 ? (double)i / x->opt.samples : L->phase[i];
    return p;
}

static ft_status external_evaluate(void *state, const ft_aero_input *in, ft_cycle_loads *L,
                                   ft_error *err)
{
    external_state *x = state;
    int k = x->next++;
    char dir[FT_EXTERNAL_PATH_MAX + 32], kin_path[sizeof dir + 32], loads_path[sizeof dir + 32],
        log_path[sizeof dir + 32], iter[24];
    snprintf(iter, sizeof iter, "%d", k);
    int m = snprintf(dir, sizeof dir, "%s/iter_%d", x->opt.work_dir, k);
    ft_status st = (m < 0 || (size_t)m >= sizeof dir)
                       ? ft_error_set(err, FT_EINVAL, "work directory path too long")
                       : FT_OK;
    if (st == FT_OK)
        st = join_path(kin_path, sizeof kin_path, dir, "kinematics.csv", err);
    if (st == FT_OK)
        st = join_path(loads_path, sizeof loads_path, dir, "airloads.csv", err);
    if (st == FT_OK)
        st = join_path(log_path, sizeof log_path, dir, "external.log", err);
    if (st == FT_OK)
        st = ft_mkdir_p(dir, err);
    int n = 0;
    double *phase = st == FT_OK ? file_phases(x, L, &n) : NULL;
    if (st == FT_OK && !phase)
        st = ft_error_set(err, FT_ENOMEM, "out of memory");
    if (st == FT_OK)
        st = ft_kinematics_file_write(kin_path, in, k, n, phase, err);
    free(phase);
    /* an airloads file from an earlier run must not pass for this one's */
    if (st == FT_OK && remove(loads_path) != 0 && errno != ENOENT) {
        int e = errno;
        st = ft_error_set(err, FT_EIO, "cannot remove the old %s: %s", loads_path,
                          ft_describe_errno(e).text);
    }
    char *cmd = NULL;
    if (st == FT_OK) {
        const char *values[N_PLACEHOLDERS] = {kin_path, loads_path, dir, iter};
        cmd = substitute(x->opt.command, values);
        if (!cmd)
            st = ft_error_set(err, FT_ENOMEM, "out of memory");
    }
    double started = now();
    if (st == FT_OK)
        st = run_command(x, cmd, log_path, err);
    if (st == FT_OK && !ft_file_exists(loads_path)) {
        char shown[SHOWN_MAX + 8];
        snprintf(shown, sizeof shown, "%.*s%s", SHOWN_MAX, cmd,
                 strlen(cmd) > SHOWN_MAX ? "..." : "");
        st = ft_error_set(err, FT_EMODEL,
                          "the external solver command [%s] exited with status 0 but did not "
                          "write the airloads file %s (output in %s)",
                          shown, loads_path, log_path);
    }
    free(cmd);
    ft_airloads a;
    memset(&a, 0, sizeof a);
    if (st == FT_OK) {
        double S = in->vehicle->wing.area, R = in->vehicle->wing.spec.length;
        double q = ft_reference_pressure(in->vehicle, in->flight, in->kinematics);
        ft_airloads_limits lim = {FT_EXTERNAL_MIN_SAMPLES, FT_EXTERNAL_MAX_GAP,
                                  FT_EXTERNAL_MAX_COEFFICIENT * q * S,
                                  FT_EXTERNAL_MAX_COEFFICIENT * q * S * R};
        st = ft_airloads_file_read(loads_path, &lim, &a, err);
        /* coupling.command_timeout covers the command and reading its file
         * (which ft_read_file bounds: a regular file of at most 64 MiB) */
        if (st == FT_OK && now() - started > x->opt.timeout)
            st = ft_error_set(err, FT_EMODEL,
                              "the external solver's airloads file %s was not read within %g s "
                              "of starting the command (coupling.command_timeout)",
                              loads_path, x->opt.timeout);
    }
    /* periodic linear interpolation onto the caller's phases */
    for (int i = 0; st == FT_OK && i < L->n; i++) {
        double v[FT_AIRLOADS_NQ];
        ft_airloads_at(&a, L->phase[i], v);
        for (int c = 0; c < 3; c++) {
            L->wing[FT_WING_RIGHT][i].F_w[c] = v[FT_AIRLOADS_RIGHT + c];
            L->wing[FT_WING_RIGHT][i].M_w[c] = v[FT_AIRLOADS_RIGHT + 3 + c];
            L->wing[FT_WING_LEFT][i].F_w[c] = v[FT_AIRLOADS_LEFT + c];
            L->wing[FT_WING_LEFT][i].M_w[c] = v[FT_AIRLOADS_LEFT + 3 + c];
            L->body[i].F_b[c] = v[FT_AIRLOADS_BODY + c];
            L->body[i].M_cg[c] = v[FT_AIRLOADS_BODY + 3 + c];
        }
    }
    ft_airloads_free(&a);
    return st;
}

/* body_motion 0: the solver is sent the steady flight condition, not the state */
static const ft_aero_model_type external_type = {"external", external_evaluate,
                                                 external_destroy, 0};

ft_status ft_external_create(const ft_external_options *opt, ft_aero_model **out, ft_error *err)
{
    if (!opt || !out)
        return ft_error_set(err, FT_EINVAL, "ft_external_create: NULL argument");
    *out = NULL;
    ft_status st = ft_external_check_command(opt->command, err);
    if (st != FT_OK)
        return st;
    if (!opt->work_dir[0] || strnlen(opt->work_dir, FT_EXTERNAL_PATH_MAX) >= FT_EXTERNAL_PATH_MAX)
        return ft_error_set(err, FT_EINVAL, "external solver: need a work directory");
    if (!(opt->timeout > 0.0))
        return ft_error_set(err, FT_EINVAL, "external solver: the timeout must be > 0 s");
    if (opt->samples < 0 || (opt->samples > 0 && opt->samples < FT_EXTERNAL_MIN_SAMPLES))
        return ft_error_set(err, FT_EINVAL,
                            "external solver: samples must be 0 (the caller's phases) or at "
                            "least %d",
                            FT_EXTERNAL_MIN_SAMPLES);
    if (opt->first_index < 0)
        return ft_error_set(err, FT_EINVAL, "external solver: first_index must be >= 0");
    external_state *x = calloc(1, sizeof *x);
    if (!x)
        return ft_error_set(err, FT_ENOMEM, "out of memory");
    x->opt = *opt;
    x->next = opt->first_index;
    return ft_aero_create(&external_type, x, out, err);
}

ft_status ft_external_set_index(ft_aero_model *m, int k, ft_error *err)
{
    if (!m || ft_aero_type_of(m) != &external_type)
        return ft_error_set(err, FT_EINVAL, "ft_external_set_index: not an external model");
    if (k < 0)
        return ft_error_set(err, FT_EINVAL, "ft_external_set_index: index must be >= 0");
    ((external_state *)ft_aero_state_of(m))->next = k;
    return FT_OK;
}

ft_status ft_external_set_work_dir(ft_aero_model *m, const char *work_dir, ft_error *err)
{
    if (!m || ft_aero_type_of(m) != &external_type)
        return ft_error_set(err, FT_EINVAL, "ft_external_set_work_dir: not an external model");
    if (!work_dir || !work_dir[0] || strlen(work_dir) >= FT_EXTERNAL_PATH_MAX)
        return ft_error_set(err, FT_EINVAL, "ft_external_set_work_dir: empty or too long path");
    external_state *x = ft_aero_state_of(m);
    snprintf(x->opt.work_dir, sizeof x->opt.work_dir, "%s", work_dir);
    return FT_OK;
}

int ft_external_next_index(const ft_aero_model *m)
{
    if (!m || ft_aero_type_of(m) != &external_type)
        return -1;
    return ((const external_state *)ft_aero_state_of(m))->next;
}
