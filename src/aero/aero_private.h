/* Private accessors for model modules that must recognise their own type. */
#ifndef FT_AERO_AERO_PRIVATE_H
#define FT_AERO_AERO_PRIVATE_H

#include "flaptrim/aero.h"

const ft_aero_model_type *ft_aero_type_of(const ft_aero_model *m);
void *ft_aero_state_of(const ft_aero_model *m);

#endif
