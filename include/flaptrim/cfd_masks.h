/* flaptrim/cfd_masks.h — the insect's solid parts for the Navier–Stokes
 * solver: flapping wings as thin plates of the planform, the body as an
 * ellipsoid (docs/theory.md §9).
 *
 * Solver frame: the box axes are the body axes (x forward, y right, z
 * down), fixed to the body; lengths in units of the wing length R, times
 * in units of the period 1/f, velocities in R f. The CG sits at `origin`
 * in the box. The air moves past the body (the imposed mean flow), the
 * wings move relative to the body with the kinematics.
 */
#ifndef FLAPTRIM_CFD_MASKS_H
#define FLAPTRIM_CFD_MASKS_H

#include "flaptrim/ns.h"
#include "flaptrim/ns_io.h"
#include "flaptrim/kinematics.h"
#include "flaptrim/vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A wing part. The mask of a point with wing-frame coordinates
 * (xi, eta, zeta) relative to the hinge (eta along the span: r = +-eta) is
 *   chi = S(|zeta| - t/2) S(max(d_chord, d_span)),
 *   d_chord = max(xi - x0 c(r), -(1 - x0) c(r) - xi),
 *   d_span  = max(r0 - r, r - R),
 * S the smoothed step of flaptrim/ns.h (half-width h), and the solid
 * velocity u_s = omega x (x - hinge), omega the wing's rate relative to the
 * body. */
typedef struct {
    ft_planform planform;    /* copied                                      */
    ft_wing_motion motion;   /* copied                                      */
    double frequency;        /* [Hz]                                         */
    ft_wing_side side;
    double hinge_right[3];   /* right-wing hinge, body frame [m]             */
    double origin[3];        /* CG position in the box [R]                   */
    double thickness;        /* plate thickness t [R] (> 0)                  */
    double smoothing;        /* edge half-width h [R] (> 0)                  */
    double t0;               /* solver time of phase 0 [1/f]                 */
} ft_cfd_wing;

/* Default plate of a grid with spacing dx [R] (the largest of the three):
 * thickness t and edge half-width h, in R. Every wing mask flaptrim builds
 * without an explicit thickness uses these (docs/theory.md §9). */
void ft_cfd_wing_default_mask(double dx, double *thickness, double *smoothing);

/* Register a wing; its moment point is its hinge. */
ft_status ft_cfd_add_wing(ft_ns_solver *s, const ft_cfd_wing *w, int *part_id, ft_error *err);

/* Spanwise distribution of the force of the fluid on wing `part` at the
 * solver's current time, from the velocity u (as ft_ns_get_velocity
 * returns it): nbins strips of equal width on [r0, R]; force[3 j + c]
 * (solver units, body axes) and power[j] (power of the wing on the fluid,
 * solver units) of strip j. Penalization part only (docs/theory.md §9).
 * Collective (with MPI, u is this rank's planes and the strips are summed
 * over the ranks). */
ft_status ft_cfd_wing_span_loads(ft_ns_solver *s, int part, const double *const u[3], int nbins,
                                 double *force, double *power, ft_error *err);

/* The pressure/viscous split (flaptrim/ns_io.h, ft_ns_part_split) of wing
 * `part` by spanwise strip: strips[j] for the nbins strips of
 * ft_cfd_wing_span_loads, from the densities of ft_ns_split_density at the
 * solver's current time. Solver units (force and power of each strip, not
 * per unit span). Collective. */
ft_status ft_cfd_wing_span_split(ft_ns_solver *s, int part, const double *const pressure[3],
                                 const double *const viscous[3], int nbins,
                                 ft_ns_split_loads *strips, ft_error *err);

/* Box coordinates [R] of body-frame point p [m]: x = origin + p / R. */
void ft_cfd_body_to_box(const double origin[3], double R, const double p[3], double x[3]);

#ifdef __cplusplus
}
#endif
#endif
