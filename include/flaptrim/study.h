/* flaptrim/study.h — studies above one trim: the high-fidelity model a
 * case's [coupling] names, and coupled trims that write their iterations
 * to a directory and resume from it (docs/coupling.md, "Interrupting and
 * resuming"); sweeps and the envelope are flaptrim/sweep.h, the same layer.
 *
 * Resumable coupling. The loop of flaptrim/couple.h,
 *   K_0 = trim(QS [+ delta0]);  L_HF = HF(K_k);  delta_k = (L_HF - L_QS(K_k)) / (q S);
 *   K_{k+1} = K_k + w (trim(QS + q S delta_k) - K_k),
 * is run with a store in DIR: before the HF run of iteration k
 *   DIR/iter_k/start.json  K_k and the QS trim residual, bit for bit,
 * and after it, committed together (done.json last marks it finished),
 *   DIR/iter_k/hf_history.csv, qs_history.csv, delta.csv,
 *   DIR/iter_k/done.json   K_k, L_HF(K_k) bit for bit, HF wall time, cycles.
 * Both carry the HF identity
 *   I = hash(ft_case_run_hash(c), [coupling] solver, qs_coefficients,
 *            external_samples, command),
 * what the HF loads depend on besides K. Resumed, iteration k starts from
 * start.json's K_k when that is of identity I and agrees with the loop's
 * own K_k to 1e-9 deg (the round-off of a re-trim; any change of the case
 * moves K by far more), and takes L_HF from done.json instead of running
 * the model when done.json records exactly (bit for bit) that K_k. A run
 * stopped anywhere and resumed therefore ends with the same numbers and
 * files as one that was never stopped.
 *
 * The library never prints and keeps no global state: what the CLI prints
 * arrives as lines through ft_study_hooks.message, and a stop request
 * (Ctrl-C in the CLI) is polled through ft_study_hooks.stop_requested.
 */
#ifndef FLAPTRIM_STUDY_H
#define FLAPTRIM_STUDY_H

#include "flaptrim/case.h"
#include "flaptrim/cfd_model.h"
#include "flaptrim/couple.h"
#include "flaptrim/sweep.h"
#include "flaptrim/vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What a message line is: FT_STUDY_PROGRESS a line of progress, complete
 * with its source ("cfd: ...", "couple: ..."; a caveat of the CFD plan is
 * one, "cfd: warning: ..."); FT_STUDY_WARNING the message of an error the
 * study went on past (a file only an exact resume needs, not written). */
typedef enum { FT_STUDY_PROGRESS = 0, FT_STUDY_WARNING } ft_study_message;

/* How a study reports and is stopped. Every member may be zero: no
 * messages, never stopped, one process. */
typedef struct {
    void *ctx; /* passed to every callback (and to cfd_progress) */
    /* One line, without its newline (may be NULL). */
    void (*message)(void *ctx, ft_study_message kind, const char *line);
    /* Polled while a high-fidelity model runs: nonzero makes a CFD run
     * write a checkpoint and an external command be stopped, the run
     * failing with FT_EINTERRUPT (ft_cfd_options / ft_external_options). */
    int (*stop_requested)(void *ctx);
    /* What makes stop_requested true, for the checkpoint line ("Ctrl-C";
     * NULL: not mentioned). */
    const char *stop_hint;
    /* The CFD solver's progress (ft_cfd_options.progress, with ctx). */
    ft_cfd_progress_fn cfd_progress;
    /* Several processes (MPI): the CFD's ranks (ft_cfd_options.comm,
     * borrowed; NULL: one process), this process's rank and their number
     * (0 is taken as 1). Rank 0 alone writes files; `agree` returns the
     * worst status of all ranks, a collective called at the same points on
     * every rank (NULL: st itself). */
    const ft_ns_comm *comm;
    int rank, ranks;
    ft_status (*agree)(void *ctx, ft_status st, ft_error *err);
} ft_study_hooks;

/* Make c->cfd ready for runs writing under `dir`:
 *   - the box and grid (ft_cfd_domain_resolve; with [cfd] levels the
 *     coarsest a multiple that refines to integers) and the finest
 *     level's memory, reported as progress lines ("cfd: ..."), with a
 *     warning line when the swept volume comes nearer the sponge than
 *     cfd.clearance;
 *   - FT_ERANGE, blaming the grid keys, when that memory exceeds 80 % of
 *     the physical memory, which otherwise becomes memory_limit;
 *   - the plate thickness from [wing] thickness, the case hash (before
 *     the paths: it names the case, not where it runs), an empty or
 *     relative checkpoint_path under dir (default DIR/checkpoint.h5),
 *     fields in DIR/fields, `resume`, and the hooks' progress, stop and
 *     communicator (hooks->ctx must outlive the runs; `hooks` itself is
 *     not kept), reported as the line "cfd: checkpoints to PATH at the
 *     end of every cycle[ and every N steps][; HINT writes one and stops]"
 *     (HINT: hooks->stop_hint).
 * FT_EINVAL when a path does not fit. */
ft_status ft_study_cfd_prepare(ft_case *c, const ft_vehicle *v, const char *dir, int resume,
                               const ft_study_hooks *hooks, ft_error *err);

/* The CFD model of a prepared case: ft_cfd_create, or ft_cfd_levels_create
 * when c->cfd_levels.levels > 1. */
ft_status ft_study_cfd_model_create(const ft_case *c, ft_aero_model **model, ft_error *err);

/* The run of the finest grid a CFD (or levels) model last ran; NULL before
 * a run or for another model. */
const ft_cfd_run *ft_study_cfd_run_of(const ft_aero_model *model);

/* The high-fidelity model of [coupling] solver for coupled runs writing
 * under `dir`:
 *   cfd       c->cfd prepared by ft_study_cfd_prepare (resume 0: a coupling
 *             resumes whole iterations, not the CFD run in flight), then
 *             ft_study_cfd_model_create;
 *   qs        a second QS model, c->qs with [coupling] qs_coefficients;
 *   external  the command of [coupling] with its timeout and samples, its
 *             files in DIR/iter_K/ (K counted from 0 like the iterations),
 *             stopped through hooks->stop_requested.
 * FT_EINVAL when hooks->ranks > 1 and the solver is not cfd (only the CFD
 * runs on several processes). */
ft_status ft_study_hf_model_create(ft_case *c, const ft_vehicle *v, const char *dir,
                                   const ft_study_hooks *hooks, ft_aero_model **hf,
                                   ft_error *err);

/* Iterations a coupled trim records (the size of ft_couple_result.history). */
enum { FT_STUDY_MAX_ITERATIONS = 64 };

/* What the store knows of each high-fidelity evaluation k < iterations. */
typedef struct {
    int iterations;                          /* observed                       */
    int reused;                              /* evaluations taken from DIR     */
    int from_store[FT_STUDY_MAX_ITERATIONS]; /* k's loads are an earlier run's */
    int cycles[FT_STUDY_MAX_ITERATIONS];     /* CFD cycles (0: not CFD)        */
    double seconds[FT_STUDY_MAX_ITERATIONS]; /* HF wall time as recorded: an
                                                earlier run's when reused, a
                                                resumed CFD run's whole time   */
} ft_study_couple_log;

/* One coupled trim of case `c` (QS model `qs`, high-fidelity `hf`, e.g.
 * from ft_study_hf_model_create) with the store above in `dir`: the loop
 * of ft_couple_continue (from QS + delta0 when given; the last delta into
 * delta_out when given), and with `resume` the finished iterations in dir
 * reused. After every iteration, before its files are written, a progress
 * line "couple: iteration k: ..." and `observer` (may be NULL; returning
 * non-FT_OK stops the loop) are called, reused iterations included; `log`
 * (not NULL) is filled as it goes. An external model's files go to dir/iter_K/.
 * Returns as ft_couple_continue: FT_OK when converged, the loop's status
 * otherwise (with `result` filled as far as it got), e.g. FT_EINTERRUPT
 * when stopped. */
ft_status ft_study_couple(const ft_case *c, const ft_vehicle *v, const char *dir,
                          ft_aero_model *qs, ft_aero_model *hf, int resume,
                          const ft_delta *delta0, ft_delta *delta_out,
                          const ft_study_hooks *hooks, ft_couple_observer observer,
                          void *observer_ctx, ft_study_couple_log *log,
                          ft_couple_result *result, ft_error *err);

#ifdef __cplusplus
}
#endif
#endif
