/* Private to the levels model (src/cfd/levels.c) and its unit test: the
 * model of one level is made by a factory, ft_cfd_create for the CLI and
 * the library, a model with a manufactured grid error in
 * tests/cfd/test_cfd_levels.c (which checks the machinery on a known order). */
#ifndef FT_CFD_LEVELS_IMPL_H
#define FT_CFD_LEVELS_IMPL_H

#include "flaptrim/cfd_levels.h"

/* Make the model of one level from that level's options (grid n, box,
 * c_eta, checkpoint path PATH.L<l>, fields on the finest level only). */
typedef ft_status (*ft_cfd_level_factory)(void *ctx, const ft_cfd_options *o,
                                          ft_aero_model **out, ft_error *err);

/* ft_cfd_levels_create with another factory; `ctx` is passed through and
 * must outlive the model. */
ft_status ft_cfd_levels_create_with(const ft_cfd_options *cfd, const ft_cfd_levels_options *o,
                                    ft_cfd_level_factory make, void *make_ctx,
                                    ft_aero_model **out, ft_error *err);

#endif
