/* flaptrim/ns_io.h — the Navier–Stokes solver's state on disk, and the
 * flow fields derived from it (docs/theory.md §10.10,
 * docs/fields-and-checkpoints.md).
 *
 * State. A checkpoint holds exactly what the next step reads and the set-up
 * does not rebuild: û, the carried right-hand side Ñ = E(Δt_{n−1}) N̂^{n−1},
 * Δt_{n−1}, t, the step count, whether Ñ is valid, and each part's load
 * history (the backward-difference history of ft_ns_loads). Restoring it
 * into a solver created with the same options and the same parts (same
 * providers, same order, same moment points) and stepping on performs the
 * same floating-point operations in the same order as the run that wrote
 * it, so the velocity and the loads agree bit for bit — at the same thread
 * count and with deterministic FFT plans (FT_NS_FFT_ESTIMATE; MEASURE or
 * PATIENT may plan differently in the new process and then only agree to
 * round-off). With 3 or more threads the loads of any two runs, restored
 * or not, differ in the last bits (docs/theory.md §9, "Restart"). Fourier
 * arrays are stored in one canonical order, so a checkpoint also restores
 * into another MPI decomposition (agreeing there to round-off).
 *
 * Fields. Velocity, vorticity, pressure, Q-criterion and the sum of the
 * parts' masks on this rank's physical grid points, in solver units:
 *   ω = ∇ × u                                      (spectral)
 *   Π̂ = −i k·N̂ / |k|²,  N = D[u × (ω + 2Ω) − Σ_p (χ_p/C_η)(u − u_s,p)]
 *                         (the unprojected right-hand side of the solver,
 *                          without the solenoidal sponge and viscous terms)
 *   p = Π − |u|²/2 + ⟨|u|²⟩/2                      (box mean of p is zero)
 *   Q = ½ (|Ω_ij|² − |S_ij|²) = −½ ∂_j u_i ∂_i u_j  (spectral gradients)
 *   mask = Σ_p χ_p
 * with ρ = 1. In a rotating frame (turns) p is the reduced pressure: the
 * centrifugal potential −½|Ω × x|² is in Π too.
 */
#ifndef FLAPTRIM_NS_IO_H
#define FLAPTRIM_NS_IO_H

#include <stddef.h>
#include <stdint.h>

#include "flaptrim/ns.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Write the solver state to checkpoint `path` (atomically; the previous
 * file is kept as PATH.prev), tagged with `case_hash` (any 64-bit value
 * identifying the run's set-up; 0 if the caller has none). Refuses a
 * non-finite state (FT_ERANGE): a diverged state never replaces a good
 * checkpoint. FT_EIO on file errors. Collective; rank 0 writes. */
ft_status ft_ns_save_state(ft_ns_solver *s, const char *path, uint64_t case_hash,
                           ft_error *err);

/* Restore the state saved in `path` into `s`, which must have been created
 * with the same options and parts as the solver that saved it. Refused
 * with a message naming the file: FT_EINVAL for another case_hash, another
 * grid, box, viscosity, C_η, number or kind of parts; FT_EPARSE for a
 * damaged or truncated file, FT_EIO for a missing one. After a failure `s`
 * must not be stepped on (destroy it). Collective. */
ft_status ft_ns_load_state(ft_ns_solver *s, const char *path, uint64_t case_hash,
                           ft_error *err);

/* Output arrays for ft_ns_compute_fields: each NULL (not wanted) or n[0]
 * n[1] nz_local doubles in the layout of ft_ns_get_velocity
 * ([(k n[1] + j) n[0] + i], this rank's z-planes). Solver units. */
typedef struct ft_ns_fields {
    double *u[3];         /* velocity                                    */
    double *vorticity[3]; /* ω = ∇ × u                                   */
    double *pressure;     /* p (header comment), zero box mean           */
    double *q;            /* Q-criterion                                 */
    double *mask;         /* Σ_p χ_p at the current time                 */
} ft_ns_fields;

/* Compute the fields of the current state (header comment). It refills the
 * masks at the current time and evaluates one right-hand side, so the cost
 * is about two steps' worth of transforms (6 + 2 for p, 6 for u and ω,
 * 9 for Q), but the run's future is not changed: the next step recomputes
 * everything it reads, and the load history entry recorded at the current
 * time is the one the next step records anyway. Collective. FT_EDIVERGE for
 * a non-finite state, or a provider's failure; FT_EINVAL on a half box
 * (mirror_y: field output is the full box's only). */
ft_status ft_ns_compute_fields(ft_ns_solver *s, const ft_ns_fields *out, ft_error *err);

/* Pressure and viscous loads (docs/theory.md §9, "Pressure and viscous
 * loads"; the derivation is in src/cfd/surface_split.c). With n the
 * outward normal of a solid part, S = (∇u + ∇uᵀ)/2 and ρ = 1, the surface
 * force splits as
 *   F_p = −∮ p n dS,   F_v = ∮ 2ν S·n dS,
 * and the power the part spends on the fluid likewise. The surface is the
 * outer edge of the smoothed mask (the level χ → 0⁺, which encloses the
 * whole penalization force): with w = 1 on the mask's support (χ > 0) and
 * 0 elsewhere, n dS → −∇w dV, and integrating by parts (∇·u = 0)
 *   F_p = ∫ w f_p dV,  f_p = −∇p,      F_v = ∫ w f_v dV,  f_v = ν ∇²u,
 *   P_p = −∫ w f_p·u_s dV,             P_v = −∫ w f_v·u_s dV
 * (exact for a rigidly moving part: ∇·u_s = 0 and S:∇u_s = 0). F_p + F_v
 * is the penalization force plus the inertia of the fluid inside the
 * support (for a rigidly moving part close to the unsteady correction of
 * ft_ns_loads). ft_ns_split_density fills the densities f_p, f_v (arrays
 * of the layout of ft_ns_fields, this rank's z-planes) at the current
 * state; it refills the masks and evaluates one right-hand side (for p)
 * without changing the run's future, as ft_ns_compute_fields does: about
 * 25 transforms. Collective. */
ft_status ft_ns_split_density(ft_ns_solver *s, double *const pressure[3],
                              double *const viscous[3], ft_error *err);

typedef struct ft_ns_split_loads {
    double force_pressure[3]; /* F_p = ∫ w f_p dV                           */
    double force_viscous[3];  /* F_v = ∫ w f_v dV                           */
    double power_pressure;    /* P_p = −∫ w f_p·u_s dV                      */
    double power_viscous;     /* P_v = −∫ w f_v·u_s dV                      */
} ft_ns_split_loads;

/* The split of part `part` from densities of ft_ns_split_density (with
 * the masks of the same time, which that call leaves). Solver units.
 * Collective (a sum over the ranks). */
ft_status ft_ns_part_split(ft_ns_solver *s, int part, const double *const pressure[3],
                           const double *const viscous[3], ft_ns_split_loads *out,
                           ft_error *err);

/* Trilinear interpolation of a field held as this rank's z-planes (layout
 * of ft_ns_fields) at n points x[3 i .. 3 i + 2] (solver coordinates,
 * periodic), into out[0 .. n). Every rank adds the corners in its own
 * planes and the sum over the ranks completes each value, so every rank
 * gets all n values. Second order in the grid spacing. Collective. */
void ft_ns_interpolate(ft_ns_solver *s, const double *field, size_t n, const double *x,
                       double *out);

#ifdef __cplusplus
}
#endif
#endif
