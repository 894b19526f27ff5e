/* flaptrim: the command-line front end. One file per subcommand; this one
 * only dispatches. */
#include <stdio.h>
#include <string.h>

#include "commands.h"
#include "cfd_run.h"
#include "common.h"
#include "wait_policy.h"

static const struct {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
} commands[] = {
    {"info", cmd_info, "derived geometry, mass, Reynolds and Mach numbers of a case"},
    {"qs", cmd_qs, "quasi-steady airloads over one cycle for the case's kinematics"},
    {"trim", cmd_trim, "trim: kinematics for steady flight (hover, forward, climb, turn)"},
    {"sweep", cmd_sweep, "trims over a range of one key, with continuation, table and plots"},
    {"envelope", cmd_envelope, "largest speed (or turn rate) that trims within the kinematic limits"},
    {"cfd", cmd_cfd, "Navier-Stokes solver on the kinematics: loads, power, periodic cycle"},
    {"couple", cmd_couple, "CFD/QS delta-airloads coupled trim"},
    {"optimize", cmd_optimize, "least-power (or greatest L/P) trim over free kinematic keys"},
    {"validate", cmd_validate, "validation cases against published references: report.md and plots"},
    {"stability", cmd_stability, "flight stability of the trim: derivatives, modes, Floquet multipliers"},
    {"keys", cmd_keys, "list every case-file key with unit, default and range"},
};

static void usage(FILE *out)
{
    fprintf(out, "usage: flaptrim COMMAND [options] CASE.ini\n\ncommands:\n");
    for (size_t i = 0; i < sizeof commands / sizeof *commands; i++)
        fprintf(out, "  %-10s %s\n", commands[i].name, commands[i].summary);
    fprintf(out, "\n'flaptrim COMMAND --help' describes a command. Exit status: 0 success,\n"
                 "2 bad input or usage, 3 did not converge, 4 stopped by a signal (resumable),\n"
                 "1 other failure.\n");
}

static int dispatch(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return EXIT_BAD_INPUT;
    }
    if (!strcmp(argv[1], "-h") || !strcmp(argv[1], "--help") || !strcmp(argv[1], "help")) {
        usage(stdout);
        return EXIT_OK;
    }
    if (!strcmp(argv[1], "--version")) {
        printf("flaptrim %s\n", FLAPTRIM_VERSION);
        return EXIT_OK;
    }
    for (size_t i = 0; i < sizeof commands / sizeof *commands; i++)
        if (!strcmp(argv[1], commands[i].name))
            return commands[i].run(argc - 1, argv + 1);
    fprintf(stderr, "flaptrim: unknown command '%s'\n\n", argv[1]);
    usage(stderr);
    return EXIT_BAD_INPUT;
}

/* Under mpiexec (a build with MPI) the ranks run `flaptrim cfd` together,
 * rank 0 printing and writing (cli/cfd_run.h); otherwise one process. */
int main(int argc, char **argv)
{
    cli_wait_policy(argv); /* may re-execute this program; before MPI_Init */
    int rc = cli_mpi_init(&argc, &argv);
    if (rc == EXIT_OK)
        rc = cli_mpi_check_command(argc > 1 ? argv[1] : NULL);
    if (rc == EXIT_OK)
        rc = dispatch(argc, argv);
    cli_output_release(rc); /* unlock DIR; a failed run leaves no empty DIR */
    cli_mpi_finalize();
    return rc;
}
