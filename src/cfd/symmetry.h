/* Mirror symmetry of a CFD evaluation about the body x–z plane: whether
 * the half box may be used (flaptrim/cfd_model.h, ft_cfd_symmetry;
 * docs/theory.md §9, "The half box"). */
#ifndef FT_CFD_SYMMETRY_H
#define FT_CFD_SYMMETRY_H

#include <stddef.h>

#include "flaptrim/aero.h"
#include "flaptrim/cfd_masks.h"
#include "flaptrim/cfd_model.h"

/* The least distance [R] of the right wing's mask support (the plate
 * grown by the edge half-width h, where χ > 0) from the body plane y = 0
 * over one cycle, sampled at `phases` phases and 64 span stations: the
 * support is {r0 − h < r < 1 + h, −(1 − x0) c(r) − h < ξ < x0 c(r) + h,
 * |ζ| < t/2 + h} in wing coordinates, so its least y at a station is
 * linear in (ξ, ζ) and taken at a corner. Negative: it crosses. */
double ft_cfd_wing_mirror_gap(const ft_cfd_wing *right, int phases);

/* 1 when the evaluation of `in` with the resolved options o (box, grid,
 * origin filled in) and the right wing `right` (as registered, any origin)
 * may run on the half box: symmetry AUTO, one process, no field output,
 * no turn rate about x or z, no sideslip, identical kinematics of the two
 * wings, the body on the plane, the CG on the box's centre plane, an even
 * ny >= 4, and the wing's support at least a tenth of a grid spacing
 * clear of the plane. 0 otherwise, with the first reason that failed in why. */
int ft_cfd_symmetry_half_box(const ft_cfd_options *o, const ft_aero_input *in,
                             const ft_cfd_wing *right, char *why, size_t why_len);

#endif
