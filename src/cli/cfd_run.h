/* cli/cfd_run.h — what every command that runs the Navier–Stokes solver
 * shares: the study hooks (flaptrim/study.h) that print the plan of a run
 * (grid, resolution, memory) and its progress lines and make Ctrl-C mean
 * "checkpoint and stop", the signal handling behind that, and MPI. */
#ifndef FT_CLI_CFD_RUN_H
#define FT_CLI_CFD_RUN_H

#include "common.h"
#include "flaptrim/cfd_model.h"
#include "flaptrim/study.h"
#include "flaptrim/vehicle.h"

typedef struct {
    int quiet;
    double last_print; /* wall time of the last progress line [s] */
} cli_cfd_progress;

/* The study hooks (flaptrim/study.h) of the CLI: lines on stderr unless
 * p->quiet (warnings as "flaptrim: warning: ..."), the CFD progress lines
 * (one every 5 s), Ctrl-C (cli_stop_requested) as the stop request, and
 * under mpiexec the ranks. `p` must outlive what the hooks are given to. */
void cli_study_hooks(cli_cfd_progress *p, ft_study_hooks *h);

/* ft_study_cfd_prepare with the CLI's hooks (`p` must outlive the runs):
 * the plan on stderr, the refusal of a grid needing more than 80 % of the
 * physical memory, run files under dir, progress and Ctrl-C. Prints the
 * error and returns EXIT_* on failure. */
int cli_cfd_prepare(ft_case *c, const ft_vehicle *v, const char *dir, int resume,
                    cli_cfd_progress *p);

/* Nonzero once SIGINT/SIGTERM arrived between catch and release (the
 * stop_requested callback of the CFD and external models). */
int cli_stop_requested(void *ctx);

/* SIGINT/SIGTERM between catch and release ask a running solver to write
 * a checkpoint and stop (FT_EINTERRUPT); a second signal kills at once. */
typedef struct cli_signal_guard cli_signal_guard;
cli_signal_guard *cli_catch_stop_signals(void);
void cli_release_stop_signals(cli_signal_guard **g);

/* MPI for the program (CMake FLAPTRIM_MPI; docs/cli.md, "MPI"). When the
 * process was started by an MPI launcher (mpiexec/mpirun: its environment
 * says so), cli_mpi_init calls MPI_Init_thread(MPI_THREAD_FUNNELED) and
 * sends stdout and stderr of every rank but 0 to /dev/null, so that rank 0
 * alone prints; without a launcher, or in a build without MPI, it does
 * nothing and the program is one process. EXIT_OK, or EXIT_FAILURE when
 * MPI does not start. cli_mpi_finalize ends MPI (after every solver is
 * destroyed); both are called by main once. */
int cli_mpi_init(int *argc, char ***argv);
void cli_mpi_finalize(void);

/* The world communicator for ft_cfd_options.comm (NULL without MPI), this
 * process's rank (0 without MPI) and the number of ranks (1). */
const ft_ns_comm *cli_mpi_comm(void);
int cli_mpi_rank(void);
/* Under mpiexec: the worst status of all ranks (an Allreduce, so every rank
 * must call it at the same point), with a message on the ranks that did
 * not fail themselves; otherwise st. What lets the ranks of `couple` and
 * `sweep --coupled` stop together when rank 0 cannot write. */
ft_status cli_mpi_agree(ft_status st, ft_error *err);
int cli_mpi_size(void);

/* EXIT_OK when `command` may run on this many ranks: any on one, only
 * `cfd`, `couple`, `sweep` (and --help, --version) on several; otherwise a message (rank 0)
 * and EXIT_BAD_INPUT on every rank. */
int cli_mpi_check_command(const char *command);

#endif
