/* Shared command-line handling (cli/common.h). */
#include "common.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cfd_run.h"
#include "flaptrim/output.h"

static void print_usage(const cli_command *cmd, FILE *out)
{
    fprintf(out, "usage: %s\n\n%s\n\noptions:\n", cmd->usage, cmd->summary);
    fprintf(out, "  -o, --output DIR     write outputs to DIR (default: [output] directory)\n");
    fprintf(out, "  --set SECTION.KEY=VALUE\n"
                 "                       override a case-file entry (repeatable, same checks)\n");
    fprintf(out, "  --json               print the summary as JSON on stdout\n");
    fprintf(out, "  -q, --quiet          no progress messages on stderr\n");
    for (int i = 0; i < CLI_MAX_EXTRA && cmd->extra[i].name; i++)
        fprintf(out, "  --%-18s %s\n", cmd->extra[i].name, cmd->extra[i].help);
    fprintf(out, "  -h, --help           this help\n");
}

/* "flaptrim CMD: WHAT DETAIL" on stderr; usage errors exit with 2. */
static int usage_error(const cli_command *cmd, const char *what, const char *detail)
{
    fprintf(stderr, "flaptrim %s: %s%s\n(see 'flaptrim %s --help')\n", cmd->name, what, detail,
            cmd->name);
    return EXIT_BAD_INPUT;
}

/* "--name=value" or "--name value": returns the value or NULL. */
static const char *option_value(const char *arg, const char *name, int argc, char **argv, int *i)
{
    size_t n = strlen(name);
    if (strncmp(arg, name, n) != 0)
        return NULL;
    if (arg[n] == '=')
        return arg + n + 1;
    if (arg[n] != '\0')
        return NULL;
    if (*i + 1 >= argc)
        return "";
    return argv[++*i];
}

static int is(const char *a, const char *b) { return strcmp(a, b) == 0; }

static int parse_extra(const cli_command *cmd, const char *arg, int argc, char **argv, int *i,
                       int *rc)
{
    for (int k = 0; k < CLI_MAX_EXTRA && cmd->extra[k].name; k++) {
        const cli_option *o = &cmd->extra[k];
        char full[64];
        snprintf(full, sizeof full, "--%s", o->name);
        if (o->flag) {
            if (is(arg, full)) {
                *o->flag = 1;
                return 1;
            }
            continue;
        }
        const char *v = option_value(arg, full, argc, argv, i);
        if (v) {
            if (!v[0])
                *rc = usage_error(cmd, "missing value for option ", full);
            *o->value = v;
            return 1;
        }
    }
    return 0;
}

int cli_parse(const cli_command *cmd, int argc, char **argv, cli_args *a)
{
    memset(a, 0, sizeof *a);
    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i], *v;
        int rc = -1;
        if (is(arg, "-h") || is(arg, "--help")) {
            print_usage(cmd, stdout);
            return EXIT_OK;
        } else if (is(arg, "--json")) {
            a->json = 1;
        } else if (is(arg, "-q") || is(arg, "--quiet")) {
            a->quiet = 1;
        } else if ((v = option_value(arg, "-o", argc, argv, &i)) ||
                   (v = option_value(arg, "--output", argc, argv, &i))) {
            if (!v[0])
                return usage_error(cmd, "missing directory after ", "-o");
            a->out_dir = v;
        } else if ((v = option_value(arg, "--set", argc, argv, &i))) {
            if (!v[0])
                return usage_error(cmd, "missing SECTION.KEY=VALUE after ", "--set");
            if (a->n_sets >= CLI_MAX_SETS)
                return usage_error(cmd, "too many --set options", "");
            a->sets[a->n_sets++] = v;
        } else if (parse_extra(cmd, arg, argc, argv, &i, &rc)) {
            if (rc >= 0)
                return rc;
        } else if (arg[0] == '-' && arg[1] != '\0') {
            return usage_error(cmd, "unknown option ", arg);
        } else if (!a->case_path) {
            a->case_path = arg;
        } else {
            return usage_error(cmd, "unexpected argument ", arg);
        }
    }
    if (cmd->needs_case && !a->case_path)
        return usage_error(cmd, "missing CASE file", "");
    return -1;
}

int cli_exit_code(ft_status st)
{
    switch (st) {
    case FT_OK:
        return EXIT_OK;
    case FT_EINVAL:
    case FT_EPARSE:
    case FT_EUNIT:
    case FT_ERANGE:
    case FT_EKEY:
        return EXIT_BAD_INPUT;
    case FT_EMAXITER:
    case FT_ENOCONV:
    case FT_EBOUND:
    case FT_ESING:
    case FT_EDIVERGE:
        return EXIT_NO_CONVERGENCE;
    case FT_EINTERRUPT:
        return EXIT_INTERRUPTED;
    default:
        return EXIT_FAILURE_OTHER;
    }
}

int cli_fail(const ft_error *err)
{
    fprintf(stderr, "flaptrim: error: %s\n", err->message[0] ? err->message : ft_status_describe(err->code));
    return cli_exit_code(err->code);
}

int cli_fail_input(const ft_error *err)
{
    cli_fail(err);
    return err->code == FT_EIO ? EXIT_BAD_INPUT : cli_exit_code(err->code);
}

/* No key came from the file: legal (all defaults), but likely the wrong file. */
static int case_has_keys(const ft_case *c)
{
    for (int i = 0; i < FT_CASE_KEYS_CAP; i++)
        for (int s = 0; s < 3; s++)
            if (c->origin.line[i][s] > 0)
                return 1;
    return 0;
}

int cli_load_case(const cli_args *a, ft_case *c)
{
    ft_error err;
    ft_error_clear(&err);
    ft_status st = ft_case_load(a->case_path, a->sets, a->n_sets, c, &err);
    if (st != FT_OK)
        return cli_fail_input(&err);
    if (!case_has_keys(c))
        fprintf(stderr,
                "flaptrim: note: %s sets no key (empty or only comments); running the "
                "defaults of docs/case-file.md%s\n",
                a->case_path, a->n_sets ? " with the --set overrides" : "");
    return EXIT_OK;
}

int cli_begin(const cli_command *cmd, int argc, char **argv, cli_args *a, ft_case *c)
{
    int rc = cli_parse(cmd, argc, argv, a);
    if (rc >= 0)
        return rc;
    rc = cli_load_case(a, c);
    return rc == EXIT_OK ? -1 : rc;
}

/* The output directory of this process's command: made (with the parents
 * it lacked) and locked by cli_output_dir, unlocked by cli_output_release,
 * which also removes the directories it made when the command failed and
 * left them empty. The CLI's one process-wide record of it, like the signal
 * flag and MPI state of cli/cfd_run.c; the library keeps no such state. */
static struct {
    char dir[FT_PATH_MAX];
    char made[FT_PATH_MAX]; /* topmost directory this run created, "" if none */
    ft_dir_lock *lock;
} out_state;

/* The topmost missing directory on the way to `dir` ("" if it exists). */
static void first_missing(const char *dir, char *made, size_t cap)
{
    made[0] = '\0';
    char p[FT_PATH_MAX];
    snprintf(p, sizeof p, "%s", dir);
    while (p[0] && !ft_file_exists(p)) {
        snprintf(made, cap, "%s", p);
        char *slash = strrchr(p, '/');
        if (!slash)
            break;
        while (slash > p && slash[-1] == '/')
            slash--;
        *slash = '\0';
    }
}

int cli_output_dir(const cli_args *a, const ft_case *c, const char **dir)
{
    *dir = a->out_dir ? a->out_dir : c->output.directory;
    if (out_state.lock && strcmp(out_state.dir, *dir) == 0)
        return EXIT_OK; /* already ours (a command asking twice) */
    ft_error err;
    char made[FT_PATH_MAX];
    first_missing(*dir, made, sizeof made);
    ft_status st = ft_mkdir_p(*dir, &err);
    if (st != FT_OK)
        return cli_fail(&err);
    if (!out_state.made[0])
        snprintf(out_state.made, sizeof out_state.made, "%s", made);
    if (cli_mpi_rank() != 0 || out_state.lock)
        return EXIT_OK; /* under mpiexec rank 0 writes and locks */
    int busy = 0;
    st = ft_dir_lock_acquire(*dir, &out_state.lock, &busy, &err);
    if (st != FT_OK) {
        cli_fail(&err);
        return busy ? EXIT_BAD_INPUT : EXIT_FAILURE_OTHER;
    }
    snprintf(out_state.dir, sizeof out_state.dir, "%s", *dir);
    /* the directory is ours: the temporaries killed runs left in it go */
    ft_remove_stale_temps(*dir, 3);
    return EXIT_OK;
}

void cli_output_release(int rc)
{
    char dir[FT_PATH_MAX];
    snprintf(dir, sizeof dir, "%s", out_state.dir);
    ft_dir_lock_release(&out_state.lock);
    if (rc != EXIT_OK && out_state.made[0]) {
        /* rmdir removes only empty directories: from the output directory
         * up to the topmost one this run made */
        char p[FT_PATH_MAX];
        snprintf(p, sizeof p, "%s", dir[0] ? dir : out_state.made);
        size_t top = strlen(out_state.made);
        while (strlen(p) >= top && rmdir(p) == 0) {
            char *slash = strrchr(p, '/');
            if (!slash || (size_t)(slash - p) < top)
                break;
            *slash = '\0';
        }
    }
    out_state.dir[0] = out_state.made[0] = '\0';
}

int cli_path(char *buf, const char *dir, const char *name)
{
    int n = snprintf(buf, FT_PATH_MAX, "%s/%s", dir, name);
    return (n < 0 || n >= FT_PATH_MAX) ? -1 : 0;
}
