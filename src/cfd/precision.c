/* The solver's entry points, each handing the call to the build of the
 * solver core (cfd/real.h) of the solver's precision: name_d (double) or
 * name_f (single), cfd/precision_names.h. Compiled once, without the
 * renaming header.
 *
 * The precision of a solver is read from its options, the first member of
 * struct ft_ns_solver in both builds (cfd/solver.h asserts it): a pointer
 * to a structure, converted, points to its first member (C17 6.7.2.1), so
 * this file needs neither build's definition of the structure. */
#include <stddef.h>
#include <stdint.h>

#include "cfd/checkpoint_state.h"
#include "cfd/fields_output.h"
#include "cfd/model_checkpoint.h"
#include "flaptrim/cfd_masks.h"
#include "flaptrim/ns.h"
#include "flaptrim/ns_io.h"
#include "io/checkpoint.h"

static int solver_single(const ft_ns_solver *s)
{
    return s && ((const ft_ns_options *)(const void *)s)->precision == FT_NS_PRECISION_SINGLE;
}

#define FT_NS_SOLVER_SINGLE(s) solver_single(s)
#define FT_NS_OPTIONS_SINGLE(o) ((o) && (o)->precision == FT_NS_PRECISION_SINGLE)

/* The two builds' functions, then the dispatcher. */
#define FT_NS_ENTRY(ret, name, params, args, single)                                          \
    ret name##_d params;                                                                      \
    ret name##_f params;                                                                      \
    ret name params { return (single) ? name##_f args : name##_d args; }
#define FT_NS_VOID_ENTRY(name, params, args, single)                                          \
    void name##_d params;                                                                     \
    void name##_f params;                                                                     \
    void name params                                                                          \
    {                                                                                         \
        if (single)                                                                           \
            name##_f args;                                                                    \
        else                                                                                  \
            name##_d args;                                                                    \
    }

#include "cfd/precision_entries.h"
