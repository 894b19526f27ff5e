/* Shared set-up of Navier–Stokes runs for the CLI (cli/cfd_run.h). */
#include "cli/cfd_run.h"

#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifdef FT_CLI_MPI
#include "flaptrim/cfd_mpi.h"
#endif

#include "flaptrim/cfd_domain.h"
#include "flaptrim/cfd_levels.h"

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

/* Physical memory, for refusing runs that cannot fit (0 if unknown). */
static double physical_bytes(void)
{
    long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGESIZE);
    return pages > 0 && size > 0 ? (double)pages * (double)size : 0.0;
}

/* Box, grid, resolution and memory before the run (for an automatic box,
 * the one the case's kinematics need; each evaluation plans its own and
 * says so); refuse what cannot fit, and a box whose sponge reaches the
 * swept volume. */
static int plan_run(const ft_case *c, const ft_vehicle *v, const ft_kinematics *k,
                    ft_cfd_options *o, int quiet)
{
    ft_cfd_options r;
    ft_cfd_clearance cl;
    ft_error err;
    /* levels: the coarsest grid a multiple that refines to integers */
    const ft_cfd_levels_options *lv = &c->cfd_levels;
    if (ft_cfd_domain_resolve(o, v, k, ft_cfd_levels_grid_multiple(lv), &r, &cl, &err) != FT_OK)
        return cli_fail(&err);
    /* the memory of the finest level, which runs alone */
    double fine = lv->levels > 1 ? pow(lv->ratio, lv->levels - 1) : 1.0;
    ft_ns_options so;
    ft_ns_options_default(&so);
    for (int a = 0; a < 3; a++) {
        so.n[a] = (int)lround(r.n[a] * fine);
        so.length[a] = r.box[a];
    }
    if (lv->levels > 1 && !quiet)
        fprintf(stderr, "cfd: %d grid levels refined by %g, C_eta by the %s rule; the finest "
                        "is %d x %d x %d\n",
                lv->levels, lv->ratio, ft_eta_rule_name(lv->eta_rule), so.n[0], so.n[1],
                so.n[2]);
    size_t bytes = 0;
    if (ft_ns_memory_estimate(&so, &bytes, &err) != FT_OK)
        return cli_fail(&err);
    double ram = physical_bytes(), cbar = v->wing.mean_chord / v->wing.spec.length;
    if (!quiet) {
        char line[512];
        ft_cfd_domain_describe(&r, &cl, cbar, line, sizeof line);
        fprintf(stderr, "cfd: %s%s; %.0f MiB\n", o->box[0] == 0.0 ? "automatic " : "", line,
                (double)bytes / 1048576.0);
        if (cl.min_gap < o->clearance)
            fprintf(stderr,
                    "cfd: warning: the swept volume comes %.3g R from the sponge at the %s %c "
                    "face, less than cfd.clearance = %.3g R: the loads may depend on the box "
                    "(docs/validation.md, \"Box independence\")\n",
                    cl.min_gap, cl.min_side ? "high" : "low", "xyz"[cl.min_axis], o->clearance);
    }
    if (ram > 0.0 && (double)bytes > 0.8 * ram) {
        /* the grid keys, by where they were set; the caller removes the
         * output directory it made (cli_output_release) */
        ft_case_blame(c, FT_ERANGE,
                      "cfd.nx|cfd.ny|cfd.nz|cfd.points_per_chord|cfd.box_x|cfd.box_y|cfd.box_z",
                      &err,
                      "the %d x %d x %d grid needs %.1f GiB but this machine has %.1f GiB "
                      "(at most 80 %% of it is used); use a coarser [cfd] grid",
                      r.n[0], r.n[1], r.n[2], (double)bytes / 1073741824.0,
                      ram / 1073741824.0);
        return cli_fail(&err);
    }
    o->memory_limit = ram > 0.0 ? (size_t)(0.8 * ram) : 0;
    return EXIT_OK;
}

/* Checkpoint and field paths under the output directory: an empty
 * checkpoint_path is DIR/checkpoint.h5, a relative one is relative to
 * DIR; fields go to DIR/fields when field_phases are set. */
static int place_run_files(ft_cfd_options *o, const char *dir)
{
    char path[FT_PATH_MAX];
    const char *name = o->checkpoint_path[0] ? o->checkpoint_path : "checkpoint.h5";
    if (name[0] == '/' ? snprintf(path, sizeof path, "%s", name) >= (int)sizeof path
                       : cli_path(path, dir, name) != 0) {
        fprintf(stderr, "flaptrim: error: checkpoint path too long\n");
        return EXIT_BAD_INPUT;
    }
    snprintf(o->checkpoint_path, sizeof o->checkpoint_path, "%s", path);
    o->fields_dir[0] = '\0';
    if (o->n_field_phases > 0 && cli_path(o->fields_dir, dir, "fields") != 0) {
        fprintf(stderr, "flaptrim: error: output path too long\n");
        return EXIT_BAD_INPUT;
    }
    return EXIT_OK;
}

int cli_cfd_prepare(ft_case *c, const ft_vehicle *v, const char *dir, int resume,
                    cli_cfd_progress *p)
{
    ft_cfd_options *o = &c->cfd;
    o->progress = progress;
    o->progress_ctx = p;
    int rc = plan_run(c, v, &c->kinematics, o, p->quiet);
    if (rc != EXIT_OK)
        return rc;
    if (c->vehicle.wing.thickness > 0.0)
        o->thickness = c->vehicle.wing.thickness / c->vehicle.wing.length;
    /* the case's identity before the run paths are filled in */
    o->case_hash = ft_case_run_hash(c);
    if ((rc = place_run_files(o, dir)) != EXIT_OK)
        return rc;
    o->resume = resume;
    o->comm = cli_mpi_comm(); /* the ranks of mpiexec, or NULL: one process */
    o->stop_requested = cli_stop_requested;
    o->stop_ctx = NULL;
    if (!p->quiet) {
        fprintf(stderr, "cfd: checkpoints to %s at the end of every cycle", o->checkpoint_path);
        if (o->checkpoint_every > 0)
            fprintf(stderr, " and every %d steps", o->checkpoint_every);
        fprintf(stderr, "; Ctrl-C writes one and stops\n");
    }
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
