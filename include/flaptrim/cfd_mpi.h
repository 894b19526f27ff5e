/* flaptrim/cfd_mpi.h — the MPI side of flaptrim/ns.h, for programs
 * compiled with MPI against a library built with it (CMake FLAPTRIM_MPI;
 * ft_ns_mpi_available() says so at run time). It completes ft_ns_comm, the
 * typed handle through which ft_ns_options takes a communicator, so that
 * ns.h itself never needs <mpi.h>.
 *
 *   int provided;
 *   MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
 *   ft_ns_comm world = ft_ns_comm_of(MPI_COMM_WORLD);
 *   ft_ns_options o;
 *   ft_ns_options_default(&o);
 *   o.comm = &world;            (read by ft_ns_create only)
 *   ... ft_ns_create, parts, steps, as in one process, on every rank ...
 *   ft_ns_destroy(&s);          (collective, before MPI_Finalize)
 *   MPI_Finalize();
 *
 * MPI_Comm's representation differs between MPI implementations (a
 * pointer in Open MPI, an int in MPICH): compile against the MPI the
 * library was built with.
 */
#ifndef FLAPTRIM_CFD_MPI_H
#define FLAPTRIM_CFD_MPI_H

#include <mpi.h>

#include "flaptrim/ns.h"

#ifdef __cplusplus
extern "C" {
#endif

struct ft_ns_comm {
    MPI_Comm comm;
};

/* The handle of communicator c (by value; keep it alive until
 * ft_ns_create returns). */
static inline ft_ns_comm ft_ns_comm_of(MPI_Comm c)
{
    ft_ns_comm h;
    h.comm = c;
    return h;
}

#ifdef __cplusplus
}
#endif
#endif
