/* flaptrim/cfd_domain.h — the computational box of an insect run, from
 * its geometry (docs/theory.md §9, "The box from the geometry").
 *
 * The loads a periodic box reports depend on how close the wings come to
 * the vorticity sponge at its faces and to their own periodic images
 * (docs/validation.md, "Box independence"). The swept volume of a cycle
 * (both wings over every phase, plus the body when it is a part) is
 * measured from the kinematics; the box then leaves `clearance` between
 * that volume and the inner edge of each sponge layer, and the grid holds
 * c̄/Δx points per mean chord. Lengths in wing lengths R, box coordinates
 * as flaptrim/cfd_masks.h (CG at `origin`).
 */
#ifndef FLAPTRIM_CFD_DOMAIN_H
#define FLAPTRIM_CFD_DOMAIN_H

#include "flaptrim/cfd_model.h"
#include "flaptrim/kinematics.h"
#include "flaptrim/status.h"
#include "flaptrim/vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Axis-aligned bounds [R] of the volume swept in one cycle, relative to
 * the CG (body axes): every point of both plates (outline at 65 span
 * stations, both faces at ±pad, the outline grown by `pad` [R]: half the
 * plate thickness plus the mask's edge half-width) at 256 phases, and the
 * body ellipsoid (grown by pad) when `body` is nonzero. */
ft_status ft_cfd_swept_bounds(const ft_vehicle *v, const ft_kinematics *k, int body, double pad,
                              double lo[3], double hi[3], ft_error *err);

/* What the box leaves around the swept volume, per axis k and face
 * (0: the low face, 1: the high face): gap[k][s] from the swept volume to
 * the inner edge of the sponge layer [R] (negative: the sponge reaches
 * into the swept volume), and image[k], the distance between the swept
 * volume and its periodic image along k [R]. */
typedef struct {
    double lo[3], hi[3];   /* swept bounds, box coordinates [R] */
    double gap[3][2];
    double image[3];
    double min_gap;        /* the smallest gap[k][s]            */
    int min_axis, min_side;
} ft_cfd_clearance;

void ft_cfd_clearance_of(const double lo[3], const double hi[3], const double box[3],
                         const double origin[3], double sponge, ft_cfd_clearance *c);

/* The automatic box (docs/theory.md §9):
 *   L_k = n_k Δx ≥ (hi_k − lo_k) + 2 (sponge + clearance),
 * with Δx = c̄ / points_per_chord unless the grid is given (n_k > 0 on
 * input: then Δx = max_k of the minimum L_k / n_k, so that Δx stays the
 * same on every axis, raised to the next power of 1.01 (in R), so that
 * nearby kinematics get the same box), n_k the smallest size ≥ L_min,k / Δx whose prime
 * factors are 2, 3, 5, 7 (sizes FFTW transforms fast) and a multiple of
 * `multiple` (so that grids refined by a fixed ratio stay integers), and
 * the CG placed so that the swept volume sits in the middle of the box.
 * n[k] in/out; box[k], origin[k] out. */
ft_status ft_cfd_domain_plan(const double lo[3], const double hi[3], double mean_chord_R,
                             double points_per_chord, double sponge, double clearance,
                             int multiple, int n[3], double box[3], double origin[3],
                             ft_error *err);

/* The box of one evaluation: `o` with every automatic entry filled in
 * (box[k] == 0 on all axes: the automatic box with o->clearance; n[k] == 0
 * on all axes: Δx = c̄ / o->points_per_chord; origin < 0 with an
 * automatic box: the swept volume centred, with a given box: the box
 * centre at the CG, as before), and the clearance it leaves (from the
 * swept volume padded by the mask's half thickness and edge). `multiple`
 * as ft_cfd_domain_plan (1: none). FT_ERANGE, naming the keys, when the
 * sponge reaches into the volume the plates themselves sweep (without the
 * pad, which grows on coarse grids), or box and grid are half automatic
 * (some axes 0, others not). */
ft_status ft_cfd_domain_resolve(const ft_cfd_options *o, const ft_vehicle *v,
                                const ft_kinematics *k, int multiple, ft_cfd_options *out,
                                ft_cfd_clearance *c, ft_error *err);

/* One line for the user: "box A x B x C R, grid ..., dx = ..., clearance
 * to the sponge x -a/+b, y ..., z ... R". */
void ft_cfd_domain_describe(const ft_cfd_options *o, const ft_cfd_clearance *c,
                            double mean_chord_R, char *buf, size_t size);

/* The grid spacing of resolved options o: the largest box[a]/n[a]. */
double ft_cfd_grid_dx(const ft_cfd_options *o);

/* The coarsest c̄/Δx at which where the vehicle sits between grid nodes
 * moved the tight-plate hover lift by no more than 1 % (docs/validation.md,
 * "Where the grid sits": 37 % at 3.5, 2.4 % at 5.25, 1.0 % at 6.5 over
 * sub-cell shifts of the CG). No error bar of the levels contains that
 * spread: it does not fall as a power of Δx. */
#define FT_CFD_PLACEMENT_PPC 6.5

/* Nonzero when a grid of spacing dx [R] resolves the mean chord c̄ [R]
 * more coarsely than FT_CFD_PLACEMENT_PPC (to 1e-9: the grid the default
 * points_per_chord gives is not flagged). */
int ft_cfd_placement_sensitive(double mean_chord_R, double dx);

/* The wing plate's thickness at grid spacing dx: o->thickness, or with
 * o->thickness 0, mask_thickness dx. */
double ft_cfd_plate_thickness(const ft_cfd_options *o, double dx);

/* The penalized plate's leak (docs/theory.md §9): where a plate of
 * thickness t carries a pressure jump ΔC_p ½ρU², the penalization lets the
 * fluid through at
 *   w/U ≈ C_η U ΔC_p / (2 t),
 * estimated here with U the largest speed over the cycle of the wing's
 * point at the radius of gyration r̂₂ R plus the flight speed, and
 * ΔC_p = 2 (the normal-force coefficient √(C_L² + C_D²) of a wing at α
 * 35–50° in the translational fit of Dickinson et al. 1999: 2.0–2.5).
 * o resolved (grid and plate known; o->thickness 0: mask_thickness Δx).
 * Returns w/U; *c_eta_1pc (may be NULL) gets the C_η [1/f] of a 1 % leak. */
double ft_cfd_leak_estimate(const ft_cfd_options *o, const ft_vehicle *v, const ft_kinematics *k,
                            double flight_speed, double *c_eta_1pc);

/* With o->leak > 0, o->c_eta = the C_η at which the estimate above is
 * o->leak (at most 1 period); o resolved. Otherwise nothing. */
void ft_cfd_apply_leak(ft_cfd_options *o, const ft_vehicle *v, const ft_kinematics *k,
                       double flight_speed);

/* Smallest m >= n with prime factors in {2, 3, 5, 7} that is a multiple of
 * `multiple` (>= 1). */
int ft_cfd_fft_size(int n, int multiple);

#ifdef __cplusplus
}
#endif
#endif
