/* Loads of the solid parts (flaptrim/ns.h, ft_ns_loads).
 *
 * Force of the fluid on part p (ρ = 1), Engels et al. 2016 eq. (2.7):
 *   F_p = ∫ (χ_p/C_η)(u − u_s) dV + d/dt ∫ χ_p u_s dV.
 * Why: the penalization term −(χ/C_η)(u − u_s) is the force density the
 * solid exerts on the fluid, including the fluid inside the solid, which
 * moves with it; the fluid outside feels minus the rate of change of the
 * total momentum less that of the inside fluid, whence the second
 * ("unsteady") term. Moments about x0 use (x − x0) × the same densities;
 * the history keeps P = ∫ χ u_s and A = ∫ x × χ u_s about the origin, and
 * d/dt ∫ (x − x0) × χ u_s = dA/dt − x0 × dP/dt for the fixed x0, so the
 * moment point may change without losing the history.
 * The time derivative is the variable-step backward difference over the
 * last mask times t0 > t1 > t2 (h1 = t0 − t1, h2 = t1 − t2):
 *   P'(t0) ≈ P0 (2h1 + h2)/(h1 (h1 + h2)) − P1 (h1 + h2)/(h1 h2) + P2 h1/(h2 (h1 + h2)),
 * first order (P0 − P1)/h1 with two points, 0 with one.
 * Integrals are sums over the part's box times the cell volume (spectrally
 * accurate for the smooth, periodic integrands).
 * Half box (mirror_y): a part clear of the plane y = 0 is summed as it is
 * (its mirror image, not stored, has the mirrored loads); a part on the
 * plane (χ > 0 on y = 0, parts.c) is its own image, and its sums weight
 * the planes 0 < y < Ly/2 twice (the trapezoidal rule of the mirrored
 * integrand), which gives the whole part (forces.c, mirror_whole).
 */
#ifndef FT_CFD_FORCES_H
#define FT_CFD_FORCES_H

#include "cfd/solver.h"

/* With the masks of time t filled and the physical velocity u of time t:
 * record each part's P and A for the unsteady term and, when want_loads,
 * compute its loads at t. pen_dt = 0: the penalty force of the explicit
 * rate, ∫ (χ/C_η)(u − u_s); pen_dt = Δt > 0 (split scheme): the momentum
 * the exact penalization of the coming step removes, per Δt,
 *   F_pen = ∫ (1 − e^{−χΔt/C_η}) (u − u_s) dV / Δt
 * (→ the explicit form as Δt/C_η → 0). Collective. */
void ft_ns_forces_compute(ft_ns_solver *s, double t, ft_real *const u[3], int want_loads,
                          double pen_dt);

#endif
