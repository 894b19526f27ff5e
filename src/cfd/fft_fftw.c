/* Serial + threaded FFTW3 backend of the FFT layer (fft.h).
 *
 * One rank owns everything: z0 = 0, nz_local = nz, slow axis z, middle
 * axis y (FFTW's row-major r2c output [nz][ny][nx/2+1]). Threads: FFTW's
 * own (fftw3_threads), set with fftw_plan_with_nthreads before planning.
 * Plans are made once, in place, on a scratch field and executed on any
 * field through the new-array interface (fftw_execute_dft_r2c/c2r), which
 * requires fields of the same alignment and in-place-ness: all fields come
 * from fftw_malloc via ft_fft_alloc_field.
 *
 * This file is also the front of the FFT layer: a handle made with a
 * communicator belongs to the MPI backend (fft_mpi.c, f->mpi set), and
 * the calls below hand it on; allocation, counters and timers are shared.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <fftw3.h>

#include "cfd/fft_impl.h"

int ft_ns_mpi_available(void) { return FT_FFT_HAVE_MPI; }

double ft_fft_wtime(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

ft_status ft_fft_check_comm(const ft_ns_comm *comm, int threads, ft_error *err)
{
    return comm ? ft_fft_mpi_check(comm, threads, err) : FT_OK;
}

size_t ft_fft_field_doubles(const int n[3], const ft_ns_comm *comm)
{
    if (comm)
        return ft_fft_mpi_field_doubles(n, comm);
    /* 2 (nx/2 + 1) ny nz: the padded real array equals the complex one. */
    return 2u * ((size_t)n[0] / 2 + 1) * (size_t)n[1] * (size_t)n[2];
}

unsigned ft_fft_planner_flags(ft_ns_fft_effort effort)
{
    switch (effort) {
    case FT_NS_FFT_MEASURE:
        return FFTW_MEASURE;
    case FT_NS_FFT_PATIENT:
        return FFTW_PATIENT;
    case FT_NS_FFT_ESTIMATE:
    default:
        return FFTW_ESTIMATE;
    }
}

ft_status ft_fft_check_args(const int n[3], int threads, ft_error *err)
{
    for (int a = 0; a < 3; a++)
        if (n[a] < 1)
            return ft_error_set(err, FT_EINVAL, "FFT grid size n[%d] = %d must be >= 1", a, n[a]);
    if (threads < 1)
        return ft_error_set(err, FT_EINVAL, "FFT threads = %d must be >= 1", threads);
    return FT_OK;
}

void ft_fft_serial_layout(ft_fft_layout *L, const int n[3], int ny, size_t field_doubles)
{
    L->n[0] = n[0];
    L->n[1] = ny;
    L->n[2] = n[2];
    L->z0 = 0;
    L->nz_local = n[2];
    L->nkx = n[0] / 2 + 1;
    L->px = 2 * L->nkx;
    L->slow_axis = 2;
    L->mid_axis = 1;
    L->slow0 = 0;
    L->n_slow_local = n[2];
    L->n_mid = ny;
    L->field_doubles = field_doubles;
    L->ranks = 1;
    L->rank = 0;
}

ft_status ft_fft_create(const int n[3], int threads, ft_ns_fft_effort effort,
                        const ft_ns_comm *comm, ft_fft **out, ft_error *err)
{
    *out = NULL;
    ft_status st = ft_fft_check_args(n, threads, err);
    if (st != FT_OK)
        return st;
    ft_fft *f = calloc(1, sizeof *f);
    if (!f)
        return ft_error_set(err, FT_ENOMEM, "out of memory for the FFT layer");
    ft_fft_layout *L = &f->layout;
    memcpy(L->n, n, sizeof L->n);
    if (comm) {
        if ((st = ft_fft_mpi_plan(f, comm, threads, ft_fft_planner_flags(effort), err)) != FT_OK)
            ft_fft_destroy(&f);
        *out = f;
        return st;
    }
    ft_fft_serial_layout(L, n, n[1], ft_fft_field_doubles(n, NULL));

    ft_real *scratch = ft_fft_alloc_field(f);
    if (!scratch) {
        st = ft_error_set(err, FT_ENOMEM, "out of memory for an FFT scratch field (%zu bytes)",
                          L->field_doubles * sizeof(ft_real));
        goto cleanup;
    }
    /* fftw_init_threads guards itself against repeated calls; the thread
     * count is a planner setting, so set it for every solver's plans. */
    if (!FT_FFTW(init_threads)()) {
        st = ft_error_set(err, FT_EINVAL, "fftw_init_threads failed");
        goto cleanup;
    }
    FT_FFTW(plan_with_nthreads)(threads);
    unsigned flags = ft_fft_planner_flags(effort);
    f->forward =
        FT_FFTW(plan_dft_r2c_3d)(n[2], n[1], n[0], scratch, (FT_FFTW(complex) *)scratch, flags);
    f->backward =
        FT_FFTW(plan_dft_c2r_3d)(n[2], n[1], n[0], (FT_FFTW(complex) *)scratch, scratch, flags);
    FT_FFTW(plan_with_nthreads)(1);
    if (!f->forward || !f->backward)
        st = ft_error_set(err, FT_EINVAL, "FFTW could not plan a %d x %d x %d transform", n[0],
                          n[1], n[2]);
cleanup:
    ft_fft_free_field(scratch);
    if (st != FT_OK)
        ft_fft_destroy(&f);
    *out = f;
    return st;
}

void ft_fft_destroy(ft_fft **pf)
{
    if (!pf || !*pf)
        return;
    ft_fft *f = *pf;
    if (f->forward)
        FT_FFTW(destroy_plan)(f->forward);
    if (f->backward)
        FT_FFTW(destroy_plan)(f->backward);
    if (f->y_dft)
        FT_FFTW(destroy_plan)(f->y_dft);
    FT_FFTW(free)(f->y_scratch);
    free(f->y_sin);
    free(f->y_cos);
    ft_fft_mpi_free(f->mpi);
    free(f);
    *pf = NULL;
}

const ft_fft_layout *ft_fft_get_layout(const ft_fft *f) { return &f->layout; }

ft_real *ft_fft_alloc_field(const ft_fft *f)
{
    size_t n = f->layout.field_doubles;
    if (n > SIZE_MAX / sizeof(ft_real))
        return NULL;
    ft_real *p = FT_FFTW(malloc)(n * sizeof(ft_real));
    if (p)
        memset(p, 0, n * sizeof(ft_real));
    return p;
}

void ft_fft_free_field(ft_real *field)
{
    if (field)
        FT_FFTW(free)(field);
}

void ft_fft_forward(ft_fft *f, ft_real *field) { ft_fft_forward_parity(f, field, FT_FFT_EVEN); }

void ft_fft_backward(ft_fft *f, ft_real *field) { ft_fft_backward_parity(f, field, FT_FFT_EVEN); }

void ft_fft_forward_parity(ft_fft *f, ft_real *field, ft_fft_parity parity)
{
    double t0 = ft_fft_wtime();
    if (f->layout.mirror)
        ft_fft_mirror_forward(f, field, parity);
    else if (f->mpi)
        ft_fft_mpi_forward(f, field);
    else
        FT_FFTW(execute_dft_r2c)(f->forward, field, (FT_FFTW(complex) *)field);
    f->seconds += ft_fft_wtime() - t0;
    f->count++;
}

void ft_fft_backward_parity(ft_fft *f, ft_real *field, ft_fft_parity parity)
{
    double t0 = ft_fft_wtime();
    if (f->layout.mirror)
        ft_fft_mirror_backward(f, field, parity);
    else if (f->mpi)
        ft_fft_mpi_backward(f, field);
    else
        FT_FFTW(execute_dft_c2r)(f->backward, (FT_FFTW(complex) *)field, field);
    f->seconds += ft_fft_wtime() - t0;
    f->count++;
}

void ft_fft_counters(const ft_fft *f, long *count, double *seconds)
{
    if (count)
        *count = f->count;
    if (seconds)
        *seconds = f->seconds;
}

/* Serial: the local values are the global ones. */
void ft_fft_sum(const ft_fft *f, double *v, int n)
{
    if (f->mpi)
        ft_fft_mpi_reduce(f->mpi, v, n, 0);
}

void ft_fft_max(const ft_fft *f, double *v, int n)
{
    if (f->mpi)
        ft_fft_mpi_reduce(f->mpi, v, n, 1);
}

ft_status ft_fft_agree(const ft_fft *f, ft_status st, ft_error *err)
{
    return f->mpi ? ft_fft_mpi_agree(f->mpi, st, err) : st;
}

void ft_fft_comm_max(const ft_ns_comm *comm, double *v, int n)
{
    if (comm)
        ft_fft_mpi_comm_max(comm, v, n);
}
