/* Shared set-up of Navier–Stokes runs for the CLI (cli/cfd_run.h). */
#include "cfd_run.h"

#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef FT_CLI_MPI
#include "flaptrim/cfd_mpi.h"
#endif


/* One line every 5 s of wall time (and at each cycle's start); notices
 * (where a resumed run started) as they come. */
static void progress(void *vctx, const ft_cfd_progress_info *p)
{
    cli_cfd_progress *c = vctx;
    if (p->notice) {
        if (!c->quiet)
            fprintf(stderr, "cfd: %s\n", p->notice);
        return;
    }
    if (p->setup && !c->quiet)
        fprintf(stderr, "cfd: %s\n", p->setup);
    if (c->quiet || (p->seconds - c->last_print < 5.0 && p->phase > 1e-9))
        return;
    c->last_print = p->seconds;
    fprintf(stderr,
            "cfd: cycle %d phase %.3f  step %ld  dt %.2e  CFL %.2f  lift %.3f uN  "
            "elapsed %.0f s  ETA %.0f s\n",
            p->cycle + 1, p->phase, p->steps, p->dt, p->cfl, p->lift_N * 1e6, p->seconds,
            p->eta_seconds);
}

/* The flag the signal handler sets; process-wide by nature (a signal
 * reaches the process), read only through stop_requested. */
static volatile sig_atomic_t stop_signal;

static void on_stop_signal(int sig) { stop_signal = sig; }

int cli_stop_requested(void *ctx)
{
    (void)ctx;
    return stop_signal != 0;
}

struct cli_signal_guard {
    struct sigaction old_int, old_term;
};

/* SA_RESETHAND: a second signal kills at once (the checkpoint on disk is
 * then the previous one, whole); SA_RESTART: file writes in progress are
 * not cut short by the first. */
cli_signal_guard *cli_catch_stop_signals(void)
{
    cli_signal_guard *g = calloc(1, sizeof *g);
    if (!g)
        return NULL;
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND | SA_RESTART;
    stop_signal = 0;
    sigaction(SIGINT, &sa, &g->old_int);
    sigaction(SIGTERM, &sa, &g->old_term);
    return g;
}

void cli_release_stop_signals(cli_signal_guard **g)
{
    if (!g || !*g)
        return;
    sigaction(SIGINT, &(*g)->old_int, NULL);
    sigaction(SIGTERM, &(*g)->old_term, NULL);
    free(*g);
    *g = NULL;
}

/* Study lines on stderr: progress as it is, warnings as the CLI's. */
static void message(void *vctx, ft_study_message kind, const char *line)
{
    const cli_cfd_progress *c = vctx;
    if (c->quiet)
        return;
    if (kind == FT_STUDY_WARNING)
        fprintf(stderr, "flaptrim: warning: %s\n", line);
    else
        fprintf(stderr, "%s\n", line);
}

static ft_status agree(void *ctx, ft_status st, ft_error *err)
{
    (void)ctx;
    return cli_mpi_agree(st, err);
}

void cli_study_hooks(cli_cfd_progress *p, ft_study_hooks *h)
{
    *h = (ft_study_hooks){.ctx = p, .message = message, .stop_requested = cli_stop_requested,
                          .stop_hint = "Ctrl-C", .cfd_progress = progress,
                          .comm = cli_mpi_comm(), .rank = cli_mpi_rank(),
                          .ranks = cli_mpi_size(), .agree = agree};
}

int cli_cfd_prepare(ft_case *c, const ft_vehicle *v, const char *dir, int resume,
                    cli_cfd_progress *p)
{
    ft_study_hooks h;
    cli_study_hooks(p, &h);
    ft_error err;
    if (ft_study_cfd_prepare(c, v, dir, resume, &h, &err) != FT_OK)
        return cli_fail(&err);
    return EXIT_OK;
}

/* ---- MPI ------------------------------------------------------------------ */

/* The program's MPI state: set once by cli_mpi_init before any command
 * runs, read-only afterwards (the CLI's one process-wide record, like the
 * signal flag above). */
static struct {
    int on, rank, size;
#ifdef FT_CLI_MPI
    ft_ns_comm world;
#endif
} mpi_state = {.size = 1};

#ifdef FT_CLI_MPI
/* Started by a launcher: Open MPI, MPICH/Hydra (PMI) or PMIx set these. */
static int launched_by_mpiexec(void)
{
    static const char *const vars[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK",
                                       "PMI_RANK", "MPI_LOCALNRANKS"};
    for (size_t i = 0; i < sizeof vars / sizeof *vars; i++)
        if (getenv(vars[i]))
            return 1;
    return 0;
}
#endif

int cli_mpi_init(int *argc, char ***argv)
{
#ifdef FT_CLI_MPI
    if (!launched_by_mpiexec())
        return EXIT_OK;
    int provided = 0;
    if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
        fprintf(stderr, "flaptrim: error: MPI_Init_thread failed\n");
        return EXIT_FAILURE_OTHER;
    }
    mpi_state.on = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &mpi_state.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &mpi_state.size);
    mpi_state.world = ft_ns_comm_of(MPI_COMM_WORLD);
    if (provided < MPI_THREAD_FUNNELED && mpi_state.rank == 0)
        fprintf(stderr, "flaptrim: warning: MPI gives no MPI_THREAD_FUNNELED: use cfd.threads = 1\n");
    if (mpi_state.rank != 0) { /* rank 0 alone prints */
        if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr))
            return EXIT_FAILURE_OTHER;
    }
#else
    (void)argc;
    (void)argv;
#endif
    return EXIT_OK;
}

void cli_mpi_finalize(void)
{
#ifdef FT_CLI_MPI
    if (mpi_state.on)
        MPI_Finalize();
    mpi_state.on = 0;
#endif
}

const ft_ns_comm *cli_mpi_comm(void)
{
#ifdef FT_CLI_MPI
    return mpi_state.on ? &mpi_state.world : NULL;
#else
    return NULL;
#endif
}

int cli_mpi_rank(void) { return mpi_state.rank; }

ft_status cli_mpi_agree(ft_status st, ft_error *err)
{
#ifdef FT_CLI_MPI
    if (!mpi_state.on || mpi_state.size <= 1)
        return st;
    int mine = (int)st, all = 0;
    MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    if (all != FT_OK && st == FT_OK)
        return ft_error_set(err, (ft_status)all, "rank 0 failed (%s); its message is on its stderr",
                            ft_status_name((ft_status)all));
    return (ft_status)all;
#else
    (void)err;
    return st;
#endif
}

int cli_mpi_size(void) { return mpi_state.size; }

int cli_mpi_check_command(const char *command)
{
    if (mpi_state.size <= 1 || !command || !strcmp(command, "cfd") ||
        !strcmp(command, "couple") || !strcmp(command, "sweep") ||
        !strcmp(command, "--help") || !strcmp(command, "-h") || !strcmp(command, "help") ||
        !strcmp(command, "--version"))
        return EXIT_OK;
    fprintf(stderr,
            "flaptrim: error: '%s' runs in one process; under mpiexec with %d ranks only "
            "'flaptrim cfd', 'couple' and 'sweep --coupled' use them\n",
            command, mpi_state.size);
    return EXIT_BAD_INPUT;
}
