/* Grid of the Navier–Stokes solver: spacing, wavenumbers, the 2/3-rule
 * dealiasing mask and the integrating factor, all as one-dimensional
 * tables per axis (every Fourier-space operator of the solver is a product
 * or a sum of per-axis factors, so no 3-D table is ever stored).
 *
 * Physical points x_a = m Δx_a, m = 0 .. n_a − 1, Δx_a = L_a / n_a.
 * Wavenumber of Fourier index m along axis a (x: m = 0 .. nx/2 only):
 *   k_a(m) = 2π m' / L_a,  m' = m for m <= n_a/2, m − n_a otherwise.
 * Derivatives use kd_a(m) = k_a(m) except kd = 0 at the Nyquist index
 * m = n_a/2 of an even n_a (its sine part is not represented, so i k û
 * would not be the transform of a real field).
 * 2/3 rule (Orszag): keep mode m when 3 |m'| < n_a along every axis; the
 * product of two kept fields then aliases only onto discarded modes.
 * Integrating factor over Δt: exp(−ν |k|² Δt) = Π_a exp(−ν k_a² Δt),
 * the full k_a² (Nyquist included) since the Laplacian is even.
 */
#ifndef FT_CFD_GRID_H
#define FT_CFD_GRID_H

#include "cfd/fft.h"
#include "cfd/omp.h"
#include "flaptrim/status.h"

typedef struct {
    int n[3];
    double length[3], dx[3];
    double dV;               /* cell volume Δx Δy Δz                      */
    int nk[3];               /* table lengths: nx/2 + 1, ny, nz            */
    double *k[3];            /* k_a(m)                                     */
    double *kd[3];           /* derivative wavenumber                      */
    double *keep[3];         /* 1 kept, 0 discarded by the 2/3 rule        */
    int kept_x;              /* keep[0][i] = 1 exactly for i < kept_x      */
    double *decay[3];        /* exp(−ν k_a² Δt) for Δt = decay_dt           */
    double decay_dt, nu;
    double *sponge[3];       /* sponge profile along physical index m      */
    int mirror_y;            /* half box (fft.h): nk[1] = ny/2 + 1         */
} ft_ns_grid;

ft_status ft_ns_grid_init(ft_ns_grid *g, const int n[3], const double length[3], double nu,
                          ft_error *err);
void ft_ns_grid_free(ft_ns_grid *g);

/* Make g the half box's (fft.h): the y tables keep k_y >= 0 only,
 * j = 0 .. ny/2 (the same values: the first ny/2 + 1 of the full box's). */
void ft_ns_grid_mirror_y(ft_ns_grid *g);

/* Recompute the integrating-factor tables for Δt (cheap: n_x/2 + n_y + n_z
 * exponentials); no work when Δt equals the last one. */
void ft_ns_grid_set_decay(ft_ns_grid *g, double dt);

/* Global (y, z) indices of the Fourier row (p, q): outer local index p,
 * middle index q, as laid out by the FFT layer; returns the row's first
 * complex index in this rank's arrays, (p n_mid + q) nkx (its real part
 * is at twice that). */
static inline size_t ft_ns_fourier_row(const ft_fft_layout *L, int p, int q, int *jy, int *kz)
{
    int outer = L->slow0 + p;
    if (L->slow_axis == 2) {
        *kz = outer;
        *jy = q;
    } else {
        *jy = outer;
        *kz = q;
    }
    return ((size_t)p * L->n_mid + q) * L->nkx;
}

/* Every Fourier row of this rank, in parallel: the one walk of the half
 * spectrum (as Basilisk's foreach() is the one walk of its grid), so that a
 * loop body shows only its mode arithmetic:
 *
 *   FT_NS_FOREACH_ROW(L, s->opt.threads, row, jy, kz) {
 *       for (int i = 0; i < L->nkx; i++) {
 *           size_t m = 2 * (row + i);   // Re of mode (i, jy, kz); Im at m + 1
 *           ... g->kd[0][i], g->kd[1][jy], g->kd[2][kz] ...
 *       }
 *   }
 *
 * It declares, for the body, which runs once per row:
 *   row     (size_t) the row's first complex index in this rank's arrays
 *           (ft_ns_fourier_row above), its real part at 2 row;
 *   jy, kz  (int) the row's global y and z Fourier indices, which index
 *           the per-axis tables k, kd, keep, decay of ft_ns_grid.
 * The kx loop stays in the body (all nkx modes, the kept ones only, or
 * 2 nkx doubles at once), so the compiler sees the same inner loop as
 * when it was written out. The names are the caller's (no hidden ones
 * leak into the body but ft_p_, ft_q_, ft_once_).
 * Parallel: OpenMP `parallel for collapse(2) schedule(static)` over the
 * (outer, middle) index pairs with `threads` threads; FT_NS_FOREACH_ROW_WITH
 * appends more clauses (a reduction). Static: a reduction's order is fixed
 * for a given thread count (omp.h). Rows are disjoint, so a body that
 * writes only its own row needs no synchronisation. The two inner `for`s
 * run once: they only scope jy, kz and row to the body, so `continue` and
 * `break` in the body both go on to the next row. Serial without OpenMP. */
#define FT_NS_FOREACH_ROW(L, threads, row, jy, kz) FT_NS_FOREACH_ROW_WITH(L, threads, , row, jy, kz)
#define FT_NS_FOREACH_ROW_WITH(L, threads, clauses, row, jy, kz)                                  \
    FT_OMP(parallel for collapse(2) schedule(static) num_threads(threads) clauses)               \
    for (int ft_p_ = 0; ft_p_ < (L)->n_slow_local; ft_p_++)                                      \
        for (int ft_q_ = 0; ft_q_ < (L)->n_mid; ft_q_++)                                         \
            for (int jy = 0, kz = 0, ft_once_ = 1; ft_once_; ft_once_ = 0)                       \
                for (size_t row = ft_ns_fourier_row(L, ft_p_, ft_q_, &jy, &kz); ft_once_;        \
                     ft_once_ = 0)

/* Weight of kx index i in sums over the half spectrum: modes 0 < i < nx/2
 * stand for themselves and their conjugates (−kx). */
static inline double ft_ns_hermitian_weight(int i, int nx)
{
    return (i == 0 || 2 * i == nx) ? 1.0 : 2.0;
}

/* Weight of y index j in sums over the spectrum or the physical planes of
 * a half box: 0 < j < ny/2 stands for itself and its mirror image
 * (−k_y, or the plane −y); 1 on a full box. */
static inline double ft_ns_mirror_weight(const ft_ns_grid *g, int j)
{
    return (g->mirror_y && j > 0 && 2 * j < g->n[1]) ? 2.0 : 1.0;
}

#endif
