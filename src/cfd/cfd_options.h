/* cfd/cfd_options.h — the solver options of one CFD-model evaluation
 * (private to the CFD model, cfd/cfd_options.c). */
#ifndef FT_CFD_CFD_OPTIONS_H
#define FT_CFD_CFD_OPTIONS_H

#include "flaptrim/ns.h"
#include "flaptrim/cfd_model.h"
#include "flaptrim/aero.h"

/* ft_ns_options of the model options `o` (the box filled in) for the
 * flight, vehicle and kinematics of `in`: units R and 1/f. */
void ft_cfd_solver_options(const ft_cfd_options *o, const ft_aero_input *in, ft_ns_options *so);

#endif
