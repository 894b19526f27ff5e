/* FFT layer of the Navier–Stokes solver: in-place real-to-complex 3-D
 * transforms on a slab decomposition, behind one interface so that the
 * backends can change without touching the solver. Two exist:
 *  - serial/threaded FFTW (fft_fftw.c): no communicator, one rank;
 *  - FFTW-MPI (fft_mpi.c, built with FLAPTRIM_MPI): a communicator of one
 *    or more ranks, FFTW's transposed slab decomposition, FFTW threads on
 *    each rank.
 * A pencil decomposition or a GPU FFT would be a third.
 *
 * Transforms (unnormalised, FFTW's convention):
 *   forward   û(k) = Σ_x u(x) e^{−i k·x},
 *   backward  u(x) = Σ_k û(k) e^{+i k·x},
 * so backward(forward(u)) = N u, N = nx ny nz; the solver folds 1/N into a
 * pass it makes anyway.
 *
 * Layout of one scalar field (a buffer of layout.field_doubles doubles):
 *  - physical space: real values [nz_local][ny][px], x fastest, padded to
 *    px = 2 (nx/2 + 1) doubles per row (FFTW's in-place r2c padding); this
 *    rank owns the z-planes z0 .. z0 + nz_local − 1, all of y and x.
 *  - Fourier space: complex values (re, im pairs) [n_slow_local][n_mid][nkx],
 *    nkx = nx/2 + 1 (the kx >= 0 half of the Hermitian spectrum, fastest).
 *    The outer index runs along grid axis slow_axis, the middle one along
 *    mid_axis: serial FFTW gives slow = z, mid = y; FFTW-MPI's
 *    FFTW_MPI_TRANSPOSED_OUT gives slow = y (distributed), mid = z. This
 *    rank owns outer indices slow0 .. slow0 + n_slow_local − 1.
 * Code that loops over Fourier space reads the axis of each index from the
 * layout, so the same loops serve both backends.
 */
#ifndef FT_CFD_FFT_H
#define FT_CFD_FFT_H

#include <stddef.h>

#include "flaptrim/ns.h"
#include "flaptrim/status.h"

typedef struct ft_fft ft_fft;

typedef struct {
    int n[3];             /* global points along x, y, z                 */
    int z0, nz_local;     /* physical space: owned z-planes              */
    int px;               /* doubles per physical row, 2 (nx/2 + 1)       */
    int nkx;              /* complex values per Fourier row, nx/2 + 1     */
    int slow_axis;        /* grid axis (1 or 2) of the Fourier outer index */
    int mid_axis;         /* grid axis of the Fourier middle index        */
    int slow0, n_slow_local; /* owned outer indices                      */
    int n_mid;            /* middle indices (all of them)                 */
    size_t field_doubles; /* doubles to allocate per scalar field         */
    int ranks, rank;      /* decomposition (serial backend: 1, 0)        */
} ft_fft_layout;

/* Whether comm can carry a decomposition with `threads` threads per rank:
 * FT_OK for NULL (serial); with a communicator, FT_EINVAL when this build
 * has no MPI, MPI is not initialised (or already finalised), or threads > 1
 * and MPI was not initialised with MPI_THREAD_FUNNELED or higher. Local. */
ft_status ft_fft_check_comm(const ft_ns_comm *comm, int threads, ft_error *err);

/* Doubles per scalar field for grid n on this rank, before planning
 * (for memory estimates); comm as in ft_fft_create, already checked.
 * Local. */
size_t ft_fft_field_doubles(const int n[3], const ft_ns_comm *comm);

/* Plan forward and backward in-place transforms for grid n with `threads`
 * threads, over comm (NULL: serial backend; otherwise the MPI backend on a
 * duplicate of comm, collective, even on one rank). Planning with
 * MEASURE/PATIENT overwrites a scratch field only. With MPI, FT_EINVAL
 * (on every rank) when a rank would own no z-plane or no ky-plane. */
ft_status ft_fft_create(const int n[3], int threads, ft_ns_fft_effort effort,
                        const ft_ns_comm *comm, ft_fft **out, ft_error *err);
/* Accepts NULL and sets *f to NULL. Collective with the MPI backend. */
void ft_fft_destroy(ft_fft **f);

const ft_fft_layout *ft_fft_get_layout(const ft_fft *f);

/* A zeroed, SIMD-aligned field of layout.field_doubles doubles (NULL when
 * out of memory); free with ft_fft_free_field. Every field passed to the
 * transforms must come from here (FFTW's new-array execute needs the
 * planning alignment). */
double *ft_fft_alloc_field(const ft_fft *f);
void ft_fft_free_field(double *field);

/* In-place transforms of one scalar field. backward destroys nothing but
 * its own field. Each call adds to the counters below. */
void ft_fft_forward(ft_fft *f, double *field);
void ft_fft_backward(ft_fft *f, double *field);

/* Transforms performed and wall-clock seconds spent in them. */
void ft_fft_counters(const ft_fft *f, long *count, double *seconds);

/* Reductions over the decomposition (MPI_Allreduce with the MPI backend;
 * nothing to do with the serial one): v[0..n) ← Σ or max over ranks.
 * Collective. */
void ft_fft_sum(const ft_fft *f, double *v, int n);
void ft_fft_max(const ft_fft *f, double *v, int n);

/* Agree on the outcome of a step every rank took locally: FT_OK when st is
 * FT_OK on every rank; otherwise a rank that failed keeps its own status
 * and message, and the others get the status of the lowest failing rank
 * with its message prefixed "rank R: ". Call it before the next
 * collective whenever st may differ between ranks (allocations, mask
 * providers), so that no rank goes on into a transform alone. Serial:
 * returns st. Collective. */
ft_status ft_fft_agree(const ft_fft *f, ft_status st, ft_error *err);

/* v[0..n) ← max over the ranks of comm (NULL: nothing to do), for
 * decisions taken before the FFT layer exists (the memory limit).
 * Collective over comm. */
void ft_fft_comm_max(const ft_ns_comm *comm, double *v, int n);

/* Wall clock [s] (CLOCK_MONOTONIC), for the solver's timers. */
double ft_fft_wtime(void);

#endif
