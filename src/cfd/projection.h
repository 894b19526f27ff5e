/* Fourier-space vector operators of one mode, and whole-field uses.
 *
 * A complex 3-vector is held as re[3], im[3]; k is the real derivative
 * wavenumber vector (grid.h: kd, Nyquist zeroed), |k|² = k·k.
 *   projection  v ← v − k (k·v)/|k|²   (k ≠ 0): removes the gradient part,
 *               so i k·v = 0 afterwards (∇·u = 0), exactly per mode;
 *   curl        ω̂ = i k × v,  i.e. Re ω̂ = −k × Im v,  Im ω̂ = k × Re v;
 *   inverse curl of a solenoidal w (Biot–Savart):  v = i k × w / |k|²,
 *               so that i k × v = w − k (k·w)/|k|² (the solenoidal part of w).
 */
#ifndef FT_CFD_PROJECTION_H
#define FT_CFD_PROJECTION_H

#include "cfd/omp.h"
#include "cfd/solver.h"

static inline void ft_ns_project_mode(const double k[3], double k2, double re[3], double im[3])
{
    if (k2 <= 0.0)
        return;
    double dr = (k[0] * re[0] + k[1] * re[1] + k[2] * re[2]) / k2;
    double di = (k[0] * im[0] + k[1] * im[1] + k[2] * im[2]) / k2;
    for (int c = 0; c < 3; c++) {
        re[c] -= k[c] * dr;
        im[c] -= k[c] * di;
    }
}

/* (ore, oim) = i k × (re, im) (outputs must not alias inputs). */
static inline void ft_ns_curl_mode(const double k[3], const double re[3], const double im[3],
                                   double ore[3], double oim[3])
{
    ore[0] = -(k[1] * im[2] - k[2] * im[1]);
    ore[1] = -(k[2] * im[0] - k[0] * im[2]);
    ore[2] = -(k[0] * im[1] - k[1] * im[0]);
    oim[0] = k[1] * re[2] - k[2] * re[1];
    oim[1] = k[2] * re[0] - k[0] * re[2];
    oim[2] = k[0] * re[1] - k[1] * re[0];
}

/* out ← scale · i kd_axis f̂ for a Fourier field f (out must not alias f):
 * the coefficients of scale · ∂f/∂x_axis (the CPU backend's
 * derivative_hat, backend_cpu.c; scale 1.0 is exact). */
static inline void ft_ns_derivative_hat(const ft_ns_solver *s, const ft_real *f, int axis,
                                        double scale, ft_real *out)
{
    const ft_fft_layout *L = s->layout;
    const ft_ns_grid *g = &s->grid;
    FT_NS_FOREACH_ROW(L, s->opt.threads, row, jy, kz) {
        const int idx[3] = {0, jy, kz};
        for (int i = 0; i < L->nkx; i++) {
            size_t m = 2 * (row + i);
            double k = scale * (axis == 0 ? g->kd[0][i] : g->kd[axis][idx[axis]]);
            double re = f[m], im = f[m + 1];
            out[m] = -k * im; /* i k (re + i im) */
            out[m + 1] = k * re;
        }
    }
}

/* f ← P D [f / N] for a freshly forward-transformed vector field: D the
 * 2/3-rule truncation (grid.h; it also removes the Nyquist modes, on which
 * no derivative acts). The solver keeps û inside D at all times: the
 * right-hand side is truncated too, so the modes outside stay zero and the
 * time step need not visit them. */
void ft_ns_normalise_truncate_project(const ft_ns_solver *s, ft_real *const f[3]);

/* Scalar field out = i k · f (the divergence, in Fourier space). */
void ft_ns_divergence_hat(const ft_ns_solver *s, ft_real *const f[3], ft_real *out);

/* out = i k × f (the curl, in Fourier space); out must not alias f.
 * copy (may be NULL) also receives f, in the same pass. */
void ft_ns_curl_hat(const ft_ns_solver *s, ft_real *const f[3], ft_real *const out[3],
                    ft_real *const copy[3]);

#endif
