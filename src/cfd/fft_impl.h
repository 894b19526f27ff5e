/* Private to the FFT layer's backends (fft_fftw.c, fft_mpi.c): the handle
 * and the MPI backend's entry points. fft_fftw.c implements fft.h and
 * hands every call on a handle with f->mpi set to fft_mpi.c. Without MPI
 * (FT_HAVE_MPI undefined) the entry points are stubs: a communicator is
 * refused by ft_fft_check_comm, so f->mpi is always NULL and no stub but
 * that one is ever reached.
 */
#ifndef FT_CFD_FFT_IMPL_H
#define FT_CFD_FFT_IMPL_H

#include <fftw3.h>

#include "cfd/fft.h"

/* The MPI backend's state (fft_mpi.c): the duplicated communicator. */
typedef struct ft_fft_mpi ft_fft_mpi;

struct ft_fft {
    ft_fft_layout layout;
    FT_FFTW(plan) forward, backward;
    ft_fft_mpi *mpi;     /* NULL: serial backend                          */
    /* mirror handles (fft_mirror.c): forward/backward are the (z, x)
     * transforms of every y-plane; y_dft the length-ny/2 DFT along y of one
     * z-slab in a scratch slab (one per thread), y_sin/y_cos sin, cos(π m/n) */
    FT_FFTW(plan) y_dft;
    ft_real *y_scratch;
    double *y_sin, *y_cos;
    int y_threads;
    long count;
    double seconds;
};

/* The arguments every backend checks first (FT_EINVAL). */
ft_status ft_fft_check_args(const int n[3], int threads, ft_error *err);

/* One rank's layout with FFTW's serial r2c order: z slow, y middle over
 * ny planes (the grid's, or a half box's), x fastest. */
void ft_fft_serial_layout(ft_fft_layout *L, const int n[3], int ny, size_t field_doubles);

/* FFTW planner flags of an effort. */
unsigned ft_fft_planner_flags(ft_ns_fft_effort effort);

/* The mirror handle's transforms (fft_mirror.c). */
void ft_fft_mirror_forward(ft_fft *f, ft_real *field, ft_fft_parity parity);
void ft_fft_mirror_backward(ft_fft *f, ft_real *field, ft_fft_parity parity);

#ifdef FT_HAVE_MPI

enum { FT_FFT_HAVE_MPI = 1 };

ft_status ft_fft_mpi_check(const ft_ns_comm *comm, int threads, ft_error *err);
size_t ft_fft_mpi_field_doubles(const int n[3], const ft_ns_comm *comm);
/* Fill f->layout (n already set), f->mpi and the plans. */
ft_status ft_fft_mpi_plan(ft_fft *f, const ft_ns_comm *comm, int threads, unsigned flags,
                          ft_error *err);
void ft_fft_mpi_free(ft_fft_mpi *m);
void ft_fft_mpi_forward(ft_fft *f, ft_real *field);
void ft_fft_mpi_backward(ft_fft *f, ft_real *field);
void ft_fft_mpi_reduce(const ft_fft_mpi *m, double *v, int n, int take_max);
ft_status ft_fft_mpi_agree(const ft_fft_mpi *m, ft_status st, ft_error *err);
void ft_fft_mpi_comm_max(const ft_ns_comm *comm, double *v, int n);

#else

enum { FT_FFT_HAVE_MPI = 0 };

static inline ft_status ft_fft_mpi_check(const ft_ns_comm *comm, int threads, ft_error *err)
{
    (void)comm, (void)threads;
    return ft_error_set(err, FT_EINVAL,
                        "cfd: a communicator was given, but this flaptrim was built without "
                        "MPI (configure with -DFLAPTRIM_MPI=ON)");
}
static inline size_t ft_fft_mpi_field_doubles(const int n[3], const ft_ns_comm *comm)
{
    (void)n, (void)comm;
    return 0;
}
static inline ft_status ft_fft_mpi_plan(ft_fft *f, const ft_ns_comm *comm, int threads,
                                        unsigned flags, ft_error *err)
{
    (void)f, (void)flags;
    return ft_fft_mpi_check(comm, threads, err);
}
static inline void ft_fft_mpi_free(ft_fft_mpi *m) { (void)m; }
static inline void ft_fft_mpi_forward(ft_fft *f, ft_real *field) { (void)f, (void)field; }
static inline void ft_fft_mpi_backward(ft_fft *f, ft_real *field) { (void)f, (void)field; }
static inline void ft_fft_mpi_reduce(const ft_fft_mpi *m, double *v, int n, int take_max)
{
    (void)m, (void)v, (void)n, (void)take_max;
}
static inline ft_status ft_fft_mpi_agree(const ft_fft_mpi *m, ft_status st, ft_error *err)
{
    (void)m, (void)err;
    return st;
}
static inline void ft_fft_mpi_comm_max(const ft_ns_comm *comm, double *v, int n)
{
    (void)comm, (void)v, (void)n;
}

#endif

#endif
