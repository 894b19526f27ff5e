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
 * Layout of one scalar field (a buffer of layout.field_doubles ft_real
 * values, cfd/real.h: double, or float in the single-precision build;
 * "doubles" below means those values):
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
 *
 * Mirror (half-box) handles (ft_fft_create_mirror, fft_mirror.c, serial):
 * for fields even or odd in y about the planes y = 0 and y = L_y/2 of a
 * box of N_y points (N_y even), only the planes y_m = m Δy, m = 0 .. N_y/2,
 * and the wavenumbers k_j = 2π j / L_y, j = 0 .. N_y/2, are stored:
 * layout.n[1] = n_mid = N_y/2 + 1 (layout.mirror = 1), same x–z layout as
 * the serial backend. Along y an even field goes through a DCT-I (FFTW
 * REDFT00 on the N_y/2 + 1 planes), an odd one through a DST-I (RODFT00
 * on the N_y/2 − 1 interior planes; the planes y = 0 and L_y/2 are zero),
 * then r2c/c2r in (z, x) per plane, scaled so that the stored coefficient
 * is the full box's: f̂(k_j) of the mirrored field, whose f̂(−k_j) is
 * +f̂(k_j) (even) or −f̂(k_j) (odd). With
 *   even: f̂_j = f_0 + (−1)^j f_{N/2} + 2 Σ_{0<m<N/2} f_m cos(2π jm/N)  = REDFT00,
 *   odd:  f̂_j = −2i Σ_{0<m<N/2} f_m sin(2π jm/N)                      = −i RODFT00,
 * and the inverses REDFT00 and RODFT00(i f̂), backward(forward(f)) = N f
 * with N = nx N_y nz, as on the full box; so every spectral operator
 * written with i k_y (curl, projection, dealiasing, viscous factor) is the
 * full box's. Sums over the spectrum weight 0 < j < N_y/2 twice; the odd
 * rows j = 0 and N_y/2 are not part of a field and are ignored.
 */
#ifndef FT_CFD_FFT_H
#define FT_CFD_FFT_H

#include <stddef.h>

#include "flaptrim/ns.h"
#include "cfd/real.h"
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
    size_t field_doubles; /* ft_real values to allocate per scalar field  */
    int ranks, rank;      /* decomposition (serial backend: 1, 0)        */
    int mirror;           /* 1: half box in y (n[1] = N_y/2 + 1 planes)   */
} ft_fft_layout;

/* Parity of a field in y on a mirror handle (ignored on a full box). */
typedef enum { FT_FFT_EVEN = 0, FT_FFT_ODD = 1 } ft_fft_parity;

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
ft_real *ft_fft_alloc_field(const ft_fft *f);
void ft_fft_free_field(ft_real *field);

/* In-place transforms of one scalar field. backward destroys nothing but
 * its own field. Each call adds to the counters below. */
void ft_fft_forward(ft_fft *f, ft_real *field);
void ft_fft_backward(ft_fft *f, ft_real *field);

/* A mirror handle (see above) for a full-box grid n (n[1] even, >= 4),
 * serial: FT_EINVAL otherwise. */
ft_status ft_fft_create_mirror(const int n[3], int threads, ft_ns_fft_effort effort,
                               ft_fft **out, ft_error *err);
/* Doubles per scalar field of a mirror handle for the full-box grid n. */
size_t ft_fft_field_doubles_mirror(const int n[3]);

/* The transforms of a field of the given parity in y: on a mirror handle
 * the DCT-I / DST-I described above, on a full box ft_fft_forward and
 * ft_fft_backward (parity ignored). ft_fft_forward and ft_fft_backward on
 * a mirror handle are the even ones. */
void ft_fft_forward_parity(ft_fft *f, ft_real *field, ft_fft_parity parity);
void ft_fft_backward_parity(ft_fft *f, ft_real *field, ft_fft_parity parity);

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
