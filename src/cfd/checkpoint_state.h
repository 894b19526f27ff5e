/* The Navier–Stokes solver's state as checkpoint items (private; the
 * public wrappers are in flaptrim/ns_io.h).
 *
 * The state is everything the next step reads that the caller's set-up
 * (options, parts, moment points) does not rebuild:
 *   û                 ns_u_hat_x/y/z     complex (nz, ny, nx/2+1)
 *   Ñ = E N̂^{n−1}     ns_rhs_prev_x/y/z  complex (nz, ny, nx/2+1)
 *   t, step count, have_prev, Δt_{n−1}, last Δt and CFL, max|u|, the
 *   right-hand-side counter, the time scheme (ns_scheme; a checkpoint
 *   without it is AB2's, and one of another scheme is refused) and the
 *   split scheme's CFL basis max|u| (ns_umax_step)          scalars ns_*
 *   each part's load history (times, ∫χu_s, ∫x×χu_s of the last three mask
 *   evaluations) and its last loads     ns_part_history, ns_part_loads
 * plus what a restore checks first: the grid, box, ν, C_η, the number of
 * parts and their provider names (ns_nx ... ns_part_names_hash).
 *
 * Fourier arrays are stored in one canonical order, [kz][ky][kx] with
 * kx = 0 .. nx/2, whatever the FFT layout (serial FFTW: z outer; FFTW-MPI
 * transposed: y outer, distributed), so a checkpoint does not depend on
 * the decomposition: each kz-plane is assembled with a sum over the ranks
 * (every rank adds its rows, the others add zeros; exact, since x + 0 = x)
 * and written by rank 0, and read back the same way. Only rank 0 holds a
 * writer or reader; the other ranks pass NULL. Both calls are collective
 * and agree on failure (ft_fft_agree), so no rank is left in a sum alone.
 *
 * Not stored, because rebuilding them gives the same bits: the work arrays
 * (the next step recomputes û, ω̂ from the state; the values are those the
 * last AB2 pass left, up to the sign of some zeros, which no later
 * operation can tell apart), the integrating-factor tables (a function of
 * Δt), the masks (refilled at the first step; static parts are
 * time-independent by contract) and the FFT plans (FT_NS_FFT_ESTIMATE
 * plans are deterministic; MEASURE/PATIENT plans may differ from run to
 * run, and then so may the last bits).
 */
#ifndef FT_CFD_CHECKPOINT_STATE_H
#define FT_CFD_CHECKPOINT_STATE_H

#include "flaptrim/ns.h"
#include "io/checkpoint.h"

/* Put the state into w (rank 0; NULL elsewhere). Collective. Errors: those
 * of the checkpoint layer (FT_ERANGE for a non-finite value, FT_EIO). */
ft_status ft_ns_state_write(ft_ns_solver *s, ft_ckpt_writer *w, ft_error *err);

/* Restore the state from r (rank 0; NULL elsewhere) into a solver created
 * with the same options and parts (added in the same order). FT_EINVAL
 * naming the difference when the grid, box, ν, C_η, the part count or the
 * parts' names differ; FT_EKEY when an item is missing; FT_EPARSE on a
 * damaged array. On failure the solver is unusable for continuing the run
 * (its state may be partly overwritten): destroy it. Collective. */
ft_status ft_ns_state_read(ft_ns_solver *s, const ft_ckpt_reader *r, ft_error *err);

/* Warm start (docs/theory.md §9): when the checkpoint r (rank 0; NULL
 * elsewhere) holds a solver state of the same grid and box as s, set s's
 * velocity to its û, with the box mean replaced by s's imposed free
 * stream (when s imposes one) and the time-stepping history reset (the
 * next step is a start step); time, step count and part histories of s
 * are left as they are. *used = 1 then, and *source_t is the
 * checkpoint's solver time. Otherwise *used = 0, `why` (may be NULL) says
 * what differs, and s is untouched. Everything else of the checkpoint
 * (viscosity, parts, the previous right-hand side) is ignored. FT_EKEY /
 * FT_EPARSE for a missing or damaged item, after which s's velocity is
 * unusable. Collective. */
ft_status ft_ns_state_read_velocity(ft_ns_solver *s, const ft_ckpt_reader *r, int *used,
                                    double *source_t, char *why, size_t why_len, ft_error *err);

#endif
