/* Checkpoints of the CFD model (private): the solver state
 * (cfd/checkpoint_state.h) and, in the same file, the model's own run —
 * every step's loads, the cycle means, the span loads of the cycle in
 * progress, the wall time so far, and where the field output of the cycle
 * in progress stands — so that a resumed run continues where the
 * interrupted one stopped and ends with the same arrays, hence the same
 * output files.
 *
 * Items (besides the solver's ns_*): run_version, run_steps, run_cycles,
 * run_periodic, run_wall_seconds, run_t (steps), run_F, run_M (3 parts, steps, 3), run_P (2 wings, steps), run_cycle_mean (cycles, 7),
 * run_span (0/1) with run_span_r (bins), run_span_F (phases, 2, bins, 3),
 * run_span_P (phases, 2, bins), run_split_F (phases, 2, bins, 6), run_split_P
 * (phases, 2, bins, 2) (both absent before the split: read as zeros),
 * run_warm (absent before warm starts: 0), run_max_cycles (absent before
 * it was kept: 0), fields_cycle, fields_next.
 *
 * Identity: the case_hash of the file is ft_cfd_model_hash, the caller's
 * case hash mixed with everything of the model's inputs that shapes the
 * run's trajectory, so another case, grid or kinematics is refused.
 */
#ifndef FT_CFD_MODEL_CHECKPOINT_H
#define FT_CFD_MODEL_CHECKPOINT_H

#include "flaptrim/aero.h"
#include "flaptrim/cfd_model.h"

/* What the checkpoint keeps of the run besides ft_cfd_run: where the
 * field output stands, and the cycle limit the run ran under. */
typedef struct {
    int fields_cycle;     /* cycle whose frames are in the staging directory
                             (−1: none yet)                                */
    unsigned fields_next; /* frames of that cycle written                 */
    int max_cycles;       /* the run's max_cycles (0: not recorded, a
                             checkpoint written before run_max_cycles)   */
} ft_cfd_fields_state;

/* The checkpoint identity of a run: o->case_hash mixed with the solver
 * options that shape the trajectory (grid, box, ν, C_η, CFL, Δt limits,
 * sponge, free stream, frame rotation, the precision when single), the
 * model options (origin,
 * thickness, smoothing, body, field phases: they set time steps), the
 * kinematics, wing length, hinges, body, and the part count. Threads,
 * output paths, cycle limits and tolerances are left out. */
uint64_t ft_cfd_model_hash(const ft_cfd_options *o, const ft_ns_options *so,
                           const ft_aero_input *in, int nparts);

/* Write solver and run to o->checkpoint_path (atomically, PATH.prev kept).
 * wall_seconds: the run's wall time so far. Collective; rank 0 writes. */
ft_status ft_cfd_checkpoint_write(const char *path, uint64_t hash, ft_ns_solver *s,
                                  const ft_cfd_run *r, double wall_seconds,
                                  const ft_cfd_fields_state *fs, ft_error *err);

/* Grow the run's per-step arrays to `steps` (the model's run_reserve). */
typedef ft_status (*ft_cfd_reserve_fn)(void *ctx, long steps, ft_error *err);

/* Open `path` (or PATH.prev when PATH is missing or damaged) for `hash`,
 * restore the solver (created with the same set-up) and the run: the
 * per-step arrays through reserve(ctx, steps), the others allocated here
 * (cycle_mean must hold max_cycles + 1 cycles: a checkpoint with more
 * completed cycles than max_cycles is refused). `notice` gets which file
 * was used and, when PATH.prev, why PATH was not. Collective. */
ft_status ft_cfd_checkpoint_read(const char *path, uint64_t hash, int max_cycles,
                                 ft_ns_solver *s, ft_cfd_run *r, ft_cfd_reserve_fn reserve,
                                 void *ctx, ft_cfd_fields_state *fs, char *notice,
                                 size_t notice_len, ft_error *err);

/* Where an evaluation with warm starts begins (flaptrim/cfd_model.h,
 * warm_start). *kind: FT_CFD_START_RESUMED when `path` (or PATH.prev) is a
 * checkpoint of `hash` with at most max_cycles completed cycles (nothing
 * is read: the caller resumes it with ft_cfd_checkpoint_read; one with
 * more is used as case b); FT_CFD_START_WARM when it is a checkpoint of
 * another run on the same grid and box: s (created, parts added, not yet
 * stepped) then has that run's velocity (ft_ns_state_read_velocity);
 * FT_CFD_START_COLD when there is no checkpoint or it does not fit.
 * `notice` (rank 0) says which field was used, or why none was when a
 * file was there. Only reading a fitting checkpoint's arrays can fail.
 * Collective. */
ft_status ft_cfd_checkpoint_warm(const char *path, uint64_t hash, int max_cycles,
                                 ft_ns_solver *s, ft_cfd_start *kind, char *notice,
                                 size_t notice_len, ft_error *err);

/* The collective agreements the model needs without the FFT layer:
 * ft_cfd_agree as ft_fft_agree (every rank gets the lowest failing rank's
 * status), ft_cfd_agree_flag the largest flag over the ranks. */
ft_status ft_cfd_agree(ft_ns_solver *s, ft_status st, ft_error *err);
int ft_cfd_agree_flag(ft_ns_solver *s, int flag);

#endif
