/* Mirror (half-box) handles of the FFT layer (fft.h): fields even or odd
 * in y, stored on the planes y = 0 .. L_y/2.
 *
 * Forward: the y transform first, in physical space, then r2c in (z, x)
 * on every plane, then for an odd field the factor −i. Backward: the
 * reverse (factor +i, c2r, the same y transform: DCT-I and DST-I are their
 * own inverses up to the factor 2n = N_y). The transforms along different
 * axes commute, and the y transforms have real coefficients, so they act
 * on the real rows read as complex pairs z = f(2q) + i f(2q + 1): the
 * transform of z is that of both columns at once.
 *
 * The y transforms (n = N_y/2; FFTW's REDFT00 / RODFT00, whose own r2r
 * plans are padded real FFTs of length 2n, strided: slower than the whole
 * full-box transform) by one complex DFT of length n per z-slab, Y_k =
 * Σ_{m<n} y_m e^{−2πi km/n}, θ_m = π m/n (Numerical Recipes' cosft1 and
 * sinft, for complex data; derivation in docs/theory.md §9):
 *   DCT-I, G_j = z_0 + (−1)^j z_n + 2 Σ_{0<m<n} z_m cos(j θ_m), j = 0..n:
 *     y_0 = z_0 + z_n,  y_m = (z_m + z_{n−m}) − 2 sin θ_m (z_m − z_{n−m});
 *     G_{2k} = (Y_k + Y_{n−k})/2,  G_{2k+1} = G_{2k−1} + (i/2)(Y_k − Y_{n−k}),
 *     G_1 = z_0 − z_n + 2 Σ_{0<m<n} z_m cos θ_m (summed directly);
 *   DST-I, S_j = 2 Σ_{0<m<n} z_m sin(j θ_m), j = 1..n−1 (z_0 = z_n = 0):
 *     y_0 = 0,  y_m = 2 sin θ_m (z_m + z_{n−m}) + (z_m − z_{n−m});
 *     S_{2k} = (i/2)(Y_k − Y_{n−k}),  S_{2k+1} = S_{2k−1} + (Y_k + Y_{n−k})/2,
 *     S_1 = Y_0/2  (Y_n ≡ Y_0).
 * The DFT runs in a scratch slab (n + 1 planes of nkx complex values, in
 * cache) with the kx index as FFTW's vector loop.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <fftw3.h>

#include "cfd/fft_impl.h"
#include "cfd/omp.h"

size_t ft_fft_field_doubles_mirror(const int n[3])
{
    return 2u * ((size_t)n[0] / 2 + 1) * ((size_t)n[1] / 2 + 1) * (size_t)n[2];
}

/* Plan the transforms on scratch (layout filled in), the y tables and
 * scratch slabs for `threads` threads. */
static int plan(ft_fft *f, ft_real *scratch, int threads, unsigned flags)
{
    const ft_fft_layout *L = &f->layout;
    const int nx = L->n[0], ny = L->n[1], nz = L->n[2], px = L->px, nkx = L->nkx, n = ny - 1;
    f->y_threads = threads;
    f->y_scratch = FT_FFTW(malloc)((size_t)threads * ny * px * sizeof(ft_real));
    f->y_sin = malloc((size_t)n * sizeof(double));
    f->y_cos = malloc((size_t)n * sizeof(double));
    if (!f->y_scratch || !f->y_sin || !f->y_cos)
        return 0;
    for (int m = 0; m < n; m++) {
        f->y_sin[m] = sin(M_PI * m / n);
        f->y_cos[m] = cos(M_PI * m / n);
    }
    /* the DFT of length n along the planes of one slab, every kx a vector
     * element; planned on the first scratch slab (executed on each), with
     * one thread: the slabs are shared among the threads (y_transform) */
    FT_FFTW(iodim) y = {n, nkx, nkx}, kx = {nkx, 1, 1};
    FT_FFTW(complex) *slab = (FT_FFTW(complex) *)f->y_scratch;
    FT_FFTW(plan_with_nthreads)(1);
    f->y_dft = FT_FFTW(plan_guru_dft)(1, &y, 1, &kx, slab, slab, FFTW_FORWARD, flags);
    FT_FFTW(plan_with_nthreads)(threads);
    /* (z, x) of every plane, in FFTW's in-place r2c padding */
    FT_FFTW(iodim) fw[2] = {{nz, ny * px, ny * nkx}, {nx, 1, 1}}, fw_planes = {ny, px, nkx};
    FT_FFTW(iodim) bw[2] = {{nz, ny * nkx, ny * px}, {nx, 1, 1}}, bw_planes = {ny, nkx, px};
    f->forward = FT_FFTW(plan_guru_dft_r2c)(2, fw, 1, &fw_planes, scratch,
                                            (FT_FFTW(complex) *)scratch, flags);
    f->backward = FT_FFTW(plan_guru_dft_c2r)(2, bw, 1, &bw_planes, (FT_FFTW(complex) *)scratch,
                                             scratch, flags);
    return f->y_dft && f->forward && f->backward;
}

ft_status ft_fft_create_mirror(const int n[3], int threads, ft_ns_fft_effort effort,
                               ft_fft **out, ft_error *err)
{
    *out = NULL;
    ft_status st = ft_fft_check_args(n, threads, err);
    if (st != FT_OK)
        return st;
    if (n[1] < 4 || n[1] % 2 != 0)
        return ft_error_set(err, FT_EINVAL,
                            "cfd: a half box needs an even ny >= 4 (got %d): the mirror planes "
                            "y = 0 and Ly/2 must be grid planes",
                            n[1]);
    ft_fft *f = calloc(1, sizeof *f);
    if (!f)
        return ft_error_set(err, FT_ENOMEM, "out of memory for the FFT layer");
    ft_fft_layout *L = &f->layout;
    ft_fft_serial_layout(L, n, n[1] / 2 + 1, ft_fft_field_doubles_mirror(n));
    L->mirror = 1;
    ft_real *scratch = ft_fft_alloc_field(f);
    if (!scratch) {
        st = ft_error_set(err, FT_ENOMEM, "out of memory for an FFT scratch field (%zu bytes)",
                          L->field_doubles * sizeof(ft_real));
    } else if (!FT_FFTW(init_threads)()) {
        st = ft_error_set(err, FT_EINVAL, "fftw_init_threads failed");
    } else {
        FT_FFTW(plan_with_nthreads)(threads);
        int ok = plan(f, scratch, threads, ft_fft_planner_flags(effort));
        FT_FFTW(plan_with_nthreads)(1);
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
static void times_i(const ft_fft_layout *L, ft_real *field, double s)
{
    const size_t n = L->field_doubles / 2;
    for (size_t m = 0; m < n; m++) {
        double re = field[2 * m], im = field[2 * m + 1];
        field[2 * m] = -s * im;
        field[2 * m + 1] = s * re;
    }
}

/* One z-slab (n + 1 planes of nkx complex pairs z, row stride nkx) through
 * the DCT-I or DST-I, using the scratch slab w (header comment). */
static void y_slab(const ft_fft *f, ft_real *slab, ft_real *w, ft_fft_parity parity)
{
    const int nkx = f->layout.nkx, n = f->layout.n[1] - 1;
    const size_t row = 2 * (size_t)nkx;
    const double *sn = f->y_sin, *cs = f->y_cos;
    const int odd = parity == FT_FFT_ODD;
    /* y_m into the scratch planes 0 .. n−1; DCT: G_1 into plane n */
    ft_real *g1 = w + (size_t)n * row;
    for (size_t q = 0; q < row; q++) {
        const double z0 = slab[q], zn = slab[(size_t)n * row + q];
        w[q] = odd ? 0.0 : z0 + zn;
        g1[q] = z0 - zn;
    }
    for (int m = 1; m < n; m++) {
        const ft_real *a = slab + (size_t)m * row, *b = slab + (size_t)(n - m) * row;
        ft_real *y = w + (size_t)m * row;
        const double s2 = 2.0 * sn[m], c2 = 2.0 * cs[m];
        if (odd)
            for (size_t q = 0; q < row; q++)
                y[q] = s2 * (a[q] + b[q]) + (a[q] - b[q]);
        else
            for (size_t q = 0; q < row; q++) {
                y[q] = (a[q] + b[q]) - s2 * (a[q] - b[q]);
                g1[q] += c2 * a[q];
            }
    }
    FT_FFTW(execute_dft)(f->y_dft, (FT_FFTW(complex) *)w, (FT_FFTW(complex) *)w);
    /* the recurrences, plane by plane (k and n − k: Y_n is Y_0) */
    ft_real *out1 = slab + row; /* G_1 or S_1 */
    if (odd) {
        for (size_t q = 0; q < row; q++) {
            slab[q] = 0.0;
            slab[(size_t)n * row + q] = 0.0;
            out1[q] = 0.5 * w[q];
        }
    } else {
        for (size_t q = 0; q < row; q++) {
            slab[q] = w[q];
            out1[q] = g1[q];
        }
    }
    for (int k = 1; 2 * k <= n; k++) {
        const ft_real *yk = w + (size_t)k * row, *yl = w + (size_t)(n - k) * row;
        ft_real *even = slab + (size_t)(2 * k) * row;
        const ft_real *prev = slab + (size_t)(2 * k - 1) * row;
        ft_real *next = 2 * k + 1 <= n ? slab + (size_t)(2 * k + 1) * row : NULL;
        for (size_t q = 0; q < row; q += 2) {
            /* h = (Y_k + Y_{n−k})/2,  d = (i/2)(Y_k − Y_{n−k}) */
            const double hr = 0.5 * (yk[q] + yl[q]), hi = 0.5 * (yk[q + 1] + yl[q + 1]);
            const double dr = -0.5 * (yk[q + 1] - yl[q + 1]), di = 0.5 * (yk[q] - yl[q]);
            if (odd) {
                if (2 * k < n) {
                    even[q] = dr;
                    even[q + 1] = di;
                }
                if (next && 2 * k + 1 < n) {
                    next[q] = prev[q] + hr;
                    next[q + 1] = prev[q + 1] + hi;
                }
            } else {
                even[q] = hr;
                even[q + 1] = hi;
                if (next) {
                    next[q] = prev[q] + dr;
                    next[q + 1] = prev[q + 1] + di;
                }
            }
        }
    }
}

/* Along y, in place on physical data: every z-slab, the threads sharing
 * the slabs (each its own scratch). The row padding (px − nx doubles) is
 * zeroed first: it rides along as the imaginary part of the last pair,
 * and junk there would reach the real part through the complex DFT. */
static void y_transform(ft_fft *f, ft_real *field, ft_fft_parity parity)
{
    const ft_fft_layout *L = &f->layout;
    const size_t slab = (size_t)L->n[1] * L->px;
    const int pad = L->px - L->n[0];
    FT_OMP(parallel for schedule(static) num_threads(f->y_threads))
    for (int k = 0; k < L->nz_local; k++) {
        ft_real *s = field + (size_t)k * slab;
        for (int j = 0; j < L->n[1]; j++)
            memset(s + (size_t)j * L->px + L->n[0], 0, (size_t)pad * sizeof(ft_real));
        y_slab(f, s, f->y_scratch + (size_t)ft_omp_thread() * slab, parity);
    }
}

void ft_fft_mirror_forward(ft_fft *f, ft_real *field, ft_fft_parity parity)
{
    y_transform(f, field, parity);
    FT_FFTW(execute_dft_r2c)(f->forward, field, (FT_FFTW(complex) *)field);
    if (parity == FT_FFT_ODD)
        times_i(&f->layout, field, -1.0);
}

void ft_fft_mirror_backward(ft_fft *f, ft_real *field, ft_fft_parity parity)
{
    if (parity == FT_FFT_ODD)
        times_i(&f->layout, field, 1.0);
    FT_FFTW(execute_dft_c2r)(f->backward, (FT_FFTW(complex) *)field, field);
    y_transform(f, field, parity);
}
