/* Vorticity sponge (FLUSI's "vorticity sponge", Engels et al. 2016).
 *
 * In layers of thickness δ_a at the faces normal to axis a the vorticity
 * is damped toward zero,  ∂ω/∂t = … − P[(χ_sp/C_sp) ω],  which lets the
 * wake leave a periodic box without coming back in the inflow. In
 * velocity form the term is the divergence-free field whose curl is that
 * source, from the Biot–Savart inverse curl (projection.h):
 *   ĝ = FFT(−(χ_sp/C_sp) ω),   f̂_sponge = i k × ĝ / |k|².
 * Being a function of ω alone, it is Galilean invariant: a uniform flow
 * through the layer is left alone.
 *
 * Mask: χ_sp(x) = max_a s_a(x_a), with the per-axis profile
 *   s_a = ½ (1 + cos(π d/δ_a)) for d < δ_a, 0 beyond,
 * d = min(x_a, L_a − x_a) the distance to the nearest face (the faces
 * x_a = 0 and x_a = L_a are one plane of the periodic box). The profile is
 * 1 on the face and joins 0 with zero slope, so the mask adds no Gibbs
 * ringing of its own.
 */
#ifndef FT_CFD_SPONGE_H
#define FT_CFD_SPONGE_H

#include "cfd/grid.h"

/* Fill g->sponge[a][m] for thickness[a] (0: axis off, profile 0); on a
 * half box (g->mirror_y) the y profile is that of the planes y = 0 ..
 * Ly/2 measured from the mirror plane, the faces at ±Ly/2.
 * Returns 1 when any axis has a layer. */
int ft_ns_sponge_init(ft_ns_grid *g, const double thickness[3]);

#endif
