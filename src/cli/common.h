/* cli/common.h — what every flaptrim subcommand shares: argument parsing,
 * case loading with --set, exit codes and error reporting. */
#ifndef FT_CLI_COMMON_H
#define FT_CLI_COMMON_H

#include <stdio.h>

#include "flaptrim/case.h"
#include "flaptrim/status.h"

/* Exit status (docs/cli.md). */
enum { EXIT_OK = 0, EXIT_FAILURE_OTHER = 1, EXIT_BAD_INPUT = 2, EXIT_NO_CONVERGENCE = 3,
       EXIT_INTERRUPTED = 4 /* stopped with a checkpoint to resume from */ };

enum { CLI_MAX_SETS = 256, CLI_MAX_EXTRA = 12 };

/* A command-specific option: "--name VALUE" (or "--name=VALUE"), or a flag
 * when `flag` is non-NULL. */
typedef struct {
    const char *name;  /* without the dashes */
    const char **value;
    int *flag;
    const char *help;
} cli_option;

typedef struct {
    const char *name;    /* "qs" */
    const char *summary; /* one line */
    const char *usage;   /* "flaptrim qs CASE [-o DIR] [--set S.K=V]... [--json]" */
    cli_option extra[CLI_MAX_EXTRA];
    int needs_case;      /* a CASE argument is required */
} cli_command;

typedef struct {
    const char *case_path;
    const char *out_dir; /* -o; NULL: the case's [output] directory */
    const char *sets[CLI_MAX_SETS];
    int n_sets;
    int json;            /* --json: summary as JSON on stdout */
    int quiet;           /* -q: no progress on stderr */
} cli_args;

/* Parse argv (argv[0] is the command name). Returns -1 to go on, else the
 * exit status (help printed: 0; usage error: 2). */
int cli_parse(const cli_command *cmd, int argc, char **argv, cli_args *args);

/* Load the case with the --set overrides; on failure print the error and
 * return EXIT_BAD_INPUT. */
int cli_load_case(const cli_args *args, ft_case *c);

/* cli_parse, then cli_load_case: -1 to go on, else the exit status
 * (help printed, or the usage or case error reported). */
int cli_begin(const cli_command *cmd, int argc, char **argv, cli_args *a, ft_case *c);

/* The output directory to use: create it and lock it for this run
 * (flaptrim/output.h, ft_dir_lock); EXIT_* on failure, EXIT_BAD_INPUT with a
 * message when another run holds it. */
int cli_output_dir(const cli_args *args, const ft_case *c, const char **dir);

/* At the end of the program, with its exit status: unlock the output
 * directory and, when `rc` is not EXIT_OK, remove the directories
 * cli_output_dir made if they are still empty (a failed run leaves no empty
 * output directory). */
void cli_output_release(int rc);

/* Print "flaptrim: error: MESSAGE" and map the status to an exit code. */
int cli_fail(const ft_error *err);

/* cli_fail for an input file the user named (CASE, --kinematics): a file
 * that cannot be read (FT_EIO) is bad input too, exit status 2. */
int cli_fail_input(const ft_error *err);

/* Exit code for a status. */
int cli_exit_code(ft_status st);

/* dir + "/" + name into buf (size FT_PATH_MAX); 0 on success. */
int cli_path(char *buf, const char *dir, const char *name);

#endif
