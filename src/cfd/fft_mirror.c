/* Mirror (half-box) handles of the FFT layer (fft.h): fields even or odd
 * in y, stored on the planes y = 0 .. L_y/2.
 *
 * Forward: the y transform first, in physical space (DCT-I REDFT00 on the
 * N_y/2 + 1 planes, or DST-I RODFT00 on the N_y/2 − 1 interior ones), then
 * r2c in (z, x) on every plane, then for an odd field the factor −i.
 * Backward: the reverse (factor +i, c2r, the same r2r: both are their own
 * inverses up to the factor 2(n − 1) = N_y and 2(n' + 1) = N_y). The
 * transforms along different axes commute, so doing y on the real data
 * keeps the r2r transforms real. Plans are FFTW guru plans on a scratch
 * field, executed on any field through the new-array interface; the odd
 * plan starts one plane in (px doubles), at the same alignment in every
 * field from ft_fft_alloc_field.
 */
#include <stdlib.h>
#include <string.h>

#include <fftw3.h>

#include "cfd/fft_impl.h"

size_t ft_fft_field_doubles_mirror(const int n[3])
{
    return 2u * ((size_t)n[0] / 2 + 1) * ((size_t)n[1] / 2 + 1) * (size_t)n[2];
}

/* Plan the four transforms on scratch (layout filled in). */
static int plan(ft_fft *f, double *scratch, unsigned flags)
{
    const ft_fft_layout *L = &f->layout;
    const int nx = L->n[0], ny = L->n[1], nz = L->n[2], px = L->px, nkx = L->nkx;
    /* y along the planes of every (z, x) column; x over the real points */
    fftw_iodim cols[2] = {{nz, ny * px, ny * px}, {nx, 1, 1}};
    fftw_iodim even = {ny, px, px}, odd = {ny - 2, px, px};
    fftw_r2r_kind dct = FFTW_REDFT00, dst = FFTW_RODFT00;
    f->y_even = fftw_plan_guru_r2r(1, &even, 2, cols, scratch, scratch, &dct, flags);
    f->y_odd = fftw_plan_guru_r2r(1, &odd, 2, cols, scratch + px, scratch + px, &dst, flags);
    /* (z, x) of every plane, in FFTW's in-place r2c padding */
    fftw_iodim fw[2] = {{nz, ny * px, ny * nkx}, {nx, 1, 1}}, fw_planes = {ny, px, nkx};
    fftw_iodim bw[2] = {{nz, ny * nkx, ny * px}, {nx, 1, 1}}, bw_planes = {ny, nkx, px};
    f->forward = fftw_plan_guru_dft_r2c(2, fw, 1, &fw_planes, scratch, (fftw_complex *)scratch,
                                        flags);
    f->backward = fftw_plan_guru_dft_c2r(2, bw, 1, &bw_planes, (fftw_complex *)scratch, scratch,
                                         flags);
    return f->y_even && f->y_odd && f->forward && f->backward;
}

ft_status ft_fft_create_mirror(const int n[3], int threads, ft_ns_fft_effort effort,
                               ft_fft **out, ft_error *err)
{
    *out = NULL;
    for (int a = 0; a < 3; a++)
        if (n[a] < 1)
            return ft_error_set(err, FT_EINVAL, "FFT grid size n[%d] = %d must be >= 1", a, n[a]);
    if (n[1] < 4 || n[1] % 2 != 0)
        return ft_error_set(err, FT_EINVAL,
                            "cfd: a half box needs an even ny >= 4 (got %d): the mirror planes "
                            "y = 0 and Ly/2 must be grid planes",
                            n[1]);
    if (threads < 1)
        return ft_error_set(err, FT_EINVAL, "FFT threads = %d must be >= 1", threads);
    ft_fft *f = calloc(1, sizeof *f);
    if (!f)
        return ft_error_set(err, FT_ENOMEM, "out of memory for the FFT layer");
    ft_fft_layout *L = &f->layout;
    L->n[0] = n[0];
    L->n[1] = n[1] / 2 + 1;
    L->n[2] = n[2];
    L->z0 = 0;
    L->nz_local = n[2];
    L->nkx = n[0] / 2 + 1;
    L->px = 2 * L->nkx;
    L->slow_axis = 2;
    L->mid_axis = 1;
    L->slow0 = 0;
    L->n_slow_local = n[2];
    L->n_mid = L->n[1];
    L->field_doubles = ft_fft_field_doubles_mirror(n);
    L->ranks = 1;
    L->rank = 0;
    L->mirror = 1;
    ft_status st = FT_OK;
    double *scratch = ft_fft_alloc_field(f);
    if (!scratch) {
        st = ft_error_set(err, FT_ENOMEM, "out of memory for an FFT scratch field (%zu bytes)",
                          L->field_doubles * sizeof(double));
    } else if (!fftw_init_threads()) {
        st = ft_error_set(err, FT_EINVAL, "fftw_init_threads failed");
    } else {
        fftw_plan_with_nthreads(threads);
        int ok = plan(f, scratch, ft_fft_planner_flags(effort));
        fftw_plan_with_nthreads(1);
        if (!ok)
            st = ft_error_set(err, FT_EINVAL, "FFTW could not plan a %d x %d x %d half-box transform",
                              n[0], n[1], n[2]);
    }
    ft_fft_free_field(scratch);
    if (st != FT_OK)
        ft_fft_destroy(&f);
    *out = f;
    return st;
}

/* field ← s i field on every Fourier element (s = ±1): i (a + ib) = −b + ia. */
static void times_i(const ft_fft_layout *L, double *field, double s)
{
    const size_t n = L->field_doubles / 2;
    for (size_t m = 0; m < n; m++) {
        double re = field[2 * m], im = field[2 * m + 1];
        field[2 * m] = -s * im;
        field[2 * m + 1] = s * re;
    }
}

/* Zero the physical planes y = 0 and L_y/2 of an odd field. */
static void zero_mirror_planes(const ft_fft_layout *L, double *field)
{
    const size_t row = (size_t)L->px * sizeof(double);
    for (int k = 0; k < L->nz_local; k++) {
        memset(field + (size_t)k * L->n[1] * L->px, 0, row);
        memset(field + ((size_t)k * L->n[1] + L->n[1] - 1) * L->px, 0, row);
    }
}

/* Along y, in place on physical data. */
static void y_transform(ft_fft *f, double *field, ft_fft_parity parity)
{
    if (parity == FT_FFT_ODD) {
        double *in = field + f->layout.px;
        fftw_execute_r2r(f->y_odd, in, in);
        zero_mirror_planes(&f->layout, field);
    } else {
        fftw_execute_r2r(f->y_even, field, field);
    }
}

void ft_fft_mirror_forward(ft_fft *f, double *field, ft_fft_parity parity)
{
    y_transform(f, field, parity);
    fftw_execute_dft_r2c(f->forward, field, (fftw_complex *)field);
    if (parity == FT_FFT_ODD)
        times_i(&f->layout, field, -1.0);
}

void ft_fft_mirror_backward(ft_fft *f, double *field, ft_fft_parity parity)
{
    if (parity == FT_FFT_ODD)
        times_i(&f->layout, field, 1.0);
    fftw_execute_dft_c2r(f->backward, (fftw_complex *)field, field);
    y_transform(f, field, parity);
}
