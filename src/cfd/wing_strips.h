/* Spanwise strips of a wing part (private; flaptrim/cfd_masks.h has the
 * public span loads built on the same assignment). */
#ifndef FT_CFD_WING_STRIPS_H
#define FT_CFD_WING_STRIPS_H

#include "cfd/solver.h"

/* Strip (0 .. nbins − 1) of every point of wing part `part`'s box (this
 * rank's share, in the box's order: x fastest) at the solver's current
 * time, into bin[] (as many entries as the box has points): the strip of
 * its span coordinate r = ±η, nbins strips of equal width on [r0, R],
 * clamped at both ends — exactly the assignment of ft_cfd_wing_span_loads.
 * The part's box must be that of the current time (ft_ns_parts_update).
 * FT_EINVAL when `part` is not a wing. Local. */
ft_status ft_cfd_wing_strips(const ft_ns_solver *s, int part, int nbins, int *bin, ft_error *err);

#endif
