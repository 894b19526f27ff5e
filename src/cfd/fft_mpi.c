/* FFTW-MPI backend of the FFT layer (fft.h), built with FLAPTRIM_MPI.
 *
 * Decomposition: FFTW's slab decomposition of the nz × ny × nx real grid
 * (row-major, x fastest) over the ranks of the communicator, planned with
 * FFTW_MPI_TRANSPOSED_OUT for the forward transform and
 * FFTW_MPI_TRANSPOSED_IN for the backward one:
 *   physical space  [nz_local][ny][2 (nx/2 + 1)], z-planes z0 .. z0 + nz_local − 1
 *                   (FFTW's local_n0, local_0_start);
 *   Fourier space   [n_slow_local][nz][nx/2 + 1], ky-planes slow0 ..
 *                   (local_n1, local_1_start): slow axis y, middle axis z.
 * The solver reads the axes from the layout, so it runs unchanged; the
 * transposed Fourier layout saves the transpose back, so each transform
 * does one all-to-all exchange. On one rank the layout is still the
 * transposed one: one code path for 1 rank or many.
 *
 * Sizes come from fftw_mpi_local_size_3d_transposed with the last
 * dimension nx/2 + 1 (complex values), whose result, the complex values to
 * allocate, may exceed both slabs; field_doubles is twice that.
 *
 * Threads: fftw_init_threads before fftw_mpi_init (FFTW manual, "Combining
 * MPI and Threads"; both may be called again harmlessly), the thread count
 * set around planning as in the serial backend. MPI is called only from
 * the thread calling the solver, never inside a parallel loop, so
 * MPI_THREAD_FUNNELED is enough; ft_fft_mpi_check insists on it when
 * threads > 1.
 *
 * Communicator: every collective of the solver and the plans runs on a
 * duplicate of the caller's communicator (MPI_Comm_dup), so they can never
 * match a collective of the caller's own; the duplicate is released by
 * ft_fft_destroy (collective).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <fftw3-mpi.h>
#include <mpi.h>

#include "cfd/fft_impl.h"
#include "flaptrim/cfd_mpi.h"

struct ft_fft_mpi {
    MPI_Comm comm; /* the duplicate */
    int rank, size;
};

ft_status ft_fft_mpi_check(const ft_ns_comm *comm, int threads, ft_error *err)
{
    int flag = 0;
    MPI_Initialized(&flag);
    if (!flag)
        return ft_error_set(err, FT_EINVAL,
                            "cfd: a communicator was given, but MPI is not initialised (call "
                            "MPI_Init_thread before creating the solver)");
    MPI_Finalized(&flag);
    if (flag)
        return ft_error_set(err, FT_EINVAL,
                            "cfd: a communicator was given, but MPI is already finalised");
    if (comm->comm == MPI_COMM_NULL)
        return ft_error_set(err, FT_EINVAL, "cfd: the communicator is MPI_COMM_NULL");
    if (threads > 1) {
        int provided = MPI_THREAD_SINGLE;
        MPI_Query_thread(&provided);
        if (provided < MPI_THREAD_FUNNELED)
            return ft_error_set(err, FT_EINVAL,
                                "cfd: threads = %d with MPI needs MPI initialised by "
                                "MPI_Init_thread with MPI_THREAD_FUNNELED or higher (this "
                                "process has thread level %d; use threads = 1 or MPI_Init_thread)",
                                threads, provided);
    }
    return FT_OK;
}

/* FFTW's slab sizes of grid n over comm. */
typedef struct {
    ptrdiff_t alloc, n0, start0, n1, start1;
} slabs;

static slabs local_slabs(const int n[3], MPI_Comm comm)
{
    slabs sl;
    sl.alloc = FT_FFTW_MPI(local_size_3d_transposed)(n[2], n[1], n[0] / 2 + 1, comm, &sl.n0,
                                                 &sl.start0, &sl.n1, &sl.start1);
    return sl;
}

size_t ft_fft_mpi_field_doubles(const int n[3], const ft_ns_comm *comm)
{
    FT_FFTW(init_threads)();
    FT_FFTW_MPI(init)();
    return 2u * (size_t)local_slabs(n, comm->comm).alloc;
}

ft_status ft_fft_mpi_plan(ft_fft *f, const ft_ns_comm *comm, int threads, unsigned flags,
                          ft_error *err)
{
    ft_status st = ft_fft_mpi_check(comm, threads, err);
    if (st != FT_OK)
        return st; /* the same on every rank: nothing collective yet */
    /* Local failures before the first collective of our own are agreed on
     * over the caller's communicator (one reduction). */
    int threads_ok = FT_FFTW(init_threads)();
    FT_FFTW_MPI(init)();
    ft_fft_mpi *m = calloc(1, sizeof *m);
    int bad = !threads_ok || !m;
    MPI_Allreduce(MPI_IN_PLACE, &bad, 1, MPI_INT, MPI_MAX, comm->comm);
    if (bad) {
        free(m);
        return ft_error_set(err, !threads_ok ? FT_EINVAL : FT_ENOMEM,
                            "cfd: the FFT layer could not start on every rank (%s)",
                            !threads_ok ? "fftw_init_threads failed" : "out of memory");
    }
    MPI_Comm_dup(comm->comm, &m->comm);
    MPI_Comm_rank(m->comm, &m->rank);
    MPI_Comm_size(m->comm, &m->size);
    f->mpi = m;

    ft_fft_layout *L = &f->layout;
    const int *n = L->n;
    slabs sl = local_slabs(n, m->comm);
    L->z0 = (int)sl.start0;
    L->nz_local = (int)sl.n0;
    L->nkx = n[0] / 2 + 1;
    L->px = 2 * L->nkx;
    L->slow_axis = 1;
    L->mid_axis = 2;
    L->slow0 = (int)sl.start1;
    L->n_slow_local = (int)sl.n1;
    L->n_mid = n[2];
    L->field_doubles = 2u * (size_t)sl.alloc;
    L->ranks = m->size;
    L->rank = m->rank;

    /* Same grid on every rank, and no rank without planes (FFTW's blocks of
     * ceil(n/ranks) planes can leave the last ranks empty): one reduction
     * of max(n_a), max(−n_a), max(−nz_local), max(−n_slow_local). */
    int v[8] = {n[0], n[1], n[2], -n[0], -n[1], -n[2], -L->nz_local, -L->n_slow_local};
    MPI_Allreduce(MPI_IN_PLACE, v, 8, MPI_INT, MPI_MAX, m->comm);
    if (v[0] != -v[3] || v[1] != -v[4] || v[2] != -v[5])
        return ft_error_set(err, FT_EINVAL,
                            "cfd: the ranks asked for different grids (nx in [%d, %d], ny in "
                            "[%d, %d], nz in [%d, %d]); every rank must pass the same options",
                            -v[3], v[0], -v[4], v[1], -v[5], v[2]);
    if (v[6] >= 0 || v[7] >= 0)
        return ft_error_set(err, FT_EINVAL,
                            "cfd: FFTW's slab decomposition of nz = %d z-planes and ny = %d "
                            "y-planes over %d ranks leaves a rank with none; use fewer ranks "
                            "(at most min(nz, ny), best a divisor of both)",
                            n[2], n[1], m->size);

    ft_real *scratch = ft_fft_alloc_field(f);
    if (!scratch)
        st = ft_error_set(err, FT_ENOMEM, "out of memory for an FFT scratch field (%zu bytes)",
                          L->field_doubles * sizeof(ft_real));
    if ((st = ft_fft_mpi_agree(m, st, err)) != FT_OK)
        goto cleanup;
    FT_FFTW(plan_with_nthreads)(threads);
    f->forward = FT_FFTW_MPI(plan_dft_r2c_3d)(n[2], n[1], n[0], scratch,
                                              (FT_FFTW(complex) *)scratch, m->comm,
                                              flags | FFTW_MPI_TRANSPOSED_OUT);
    f->backward = FT_FFTW_MPI(plan_dft_c2r_3d)(n[2], n[1], n[0], (FT_FFTW(complex) *)scratch,
                                               scratch, m->comm, flags | FFTW_MPI_TRANSPOSED_IN);
    FT_FFTW(plan_with_nthreads)(1);
    if (!f->forward || !f->backward)
        st = ft_error_set(err, FT_EINVAL,
                          "FFTW-MPI could not plan a %d x %d x %d transform over %d ranks", n[0],
                          n[1], n[2], m->size);
    st = ft_fft_mpi_agree(m, st, err);
cleanup:
    ft_fft_free_field(scratch);
    return st;
}

void ft_fft_mpi_free(ft_fft_mpi *m)
{
    if (!m)
        return;
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized) /* after MPI_Finalize (a misuse) the handle is gone anyway */
        MPI_Comm_free(&m->comm);
    free(m);
}

void ft_fft_mpi_forward(ft_fft *f, ft_real *field)
{
    FT_FFTW_MPI(execute_dft_r2c)(f->forward, field, (FT_FFTW(complex) *)field);
}

void ft_fft_mpi_backward(ft_fft *f, ft_real *field)
{
    FT_FFTW_MPI(execute_dft_c2r)(f->backward, (FT_FFTW(complex) *)field, field);
}

void ft_fft_mpi_reduce(const ft_fft_mpi *m, double *v, int n, int take_max)
{
    if (n > 0)
        MPI_Allreduce(MPI_IN_PLACE, v, n, MPI_DOUBLE, take_max ? MPI_MAX : MPI_SUM, m->comm);
}

/* One reduction finds the lowest failing rank (size when none); only
 * then does that rank broadcast its status and message. */
ft_status ft_fft_mpi_agree(const ft_fft_mpi *m, ft_status st, ft_error *err)
{
    int first = st != FT_OK ? m->rank : m->size;
    MPI_Allreduce(MPI_IN_PLACE, &first, 1, MPI_INT, MPI_MIN, m->comm);
    if (first == m->size)
        return FT_OK;
    int code = (int)st;
    char msg[FT_ERROR_MSG_LEN];
    memset(msg, 0, sizeof msg);
    if (m->rank == first)
        snprintf(msg, sizeof msg, "%s",
                 (err && err->message[0]) ? err->message : ft_status_describe(st));
    MPI_Bcast(&code, 1, MPI_INT, first, m->comm);
    MPI_Bcast(msg, (int)sizeof msg, MPI_CHAR, first, m->comm);
    if (st != FT_OK)
        return st;
    msg[sizeof msg - 1] = '\0';
    return ft_error_set(err, (ft_status)code, "rank %d: %s", first, msg);
}

void ft_fft_mpi_comm_max(const ft_ns_comm *comm, double *v, int n)
{
    if (n > 0)
        MPI_Allreduce(MPI_IN_PLACE, v, n, MPI_DOUBLE, MPI_MAX, comm->comm);
}
