/* Pressure and viscous loads of the solid parts (flaptrim/ns_io.h,
 * flaptrim/cfd_masks.h; docs/theory.md §9, "Pressure and viscous loads").
 *
 * Surface integrals. On a solid part with outward unit normal n, with
 * ρ = 1 and the strain rate S = (∇u + ∇uᵀ)/2, the fluid's force is
 *   F = F_p + F_v,   F_p = −∮ p n dS,   F_v = ∮ 2ν S·n dS,
 * and the power the part spends on the fluid, with u_s its velocity,
 *   P = P_p + P_v,   P_p = ∮ p n·u_s dS,   P_v = −∮ 2ν (S·n)·u_s dS.
 *
 * Volume penalization has no sharp surface: the smoothed mask χ (1 inside,
 * 0 outside) changes across an edge layer. For a smooth weight w that is 1
 * inside a surface Σ and 0 outside, n dS on Σ → −∇w dV, so
 *   F_p = ∫ p ∇w dV,   F_v = −∫ 2ν S·∇w dV,
 *   P_p = −∫ p ∇w·u_s dV,   P_v = ∫ 2ν (S·∇w)·u_s dV,
 * and integrating by parts over the periodic box moves the derivative off
 * the weight:
 *   F_p = −∫ w ∇p dV,
 *   F_v = ∫ w ∇·(2νS) dV = ν ∫ w ∇²u dV           (∇·(2S) = ∇²u, ∇·u = 0),
 *   P_p = ∫ w ∇p·u_s dV (+ ∫ w p ∇·u_s dV = 0 for a rigid motion),
 *   P_v = −ν ∫ w ∇²u·u_s dV (− 2ν ∫ w S:∇u_s dV = 0: ∇u_s of a rigid
 *         rotation is antisymmetric, S symmetric),
 * i.e. with the force densities f_p = −∇p and f_v = ν ∇²u,
 *   F_p = ∫ w f_p,  F_v = ∫ w f_v,  P_p = −∫ w f_p·u_s,  P_v = −∫ w f_v·u_s.
 * On the grid the derivatives are spectral (i kd, the solver's own), for
 * which summation by parts is exact (Σ p D w = −Σ w D p), and D·û = 0
 * holds exactly for the projected velocity.
 *
 * Which surface. The momentum equation gives, pointwise,
 *   f_p + f_v = ∂u/∂t + (u·∇)u + (χ/C_η)(u − u_s) − f_sponge,
 * so ∫ w (f_p + f_v) = ∫ w Du/Dt + ∫ w (χ/C_η)(u − u_s). The weight w = χ
 * itself (∫ p ∇χ dV: the surface integral averaged over the level sets of
 * χ through the layer) catches only ∫ (χ²/C_η)(u − u_s): half the drag of
 * a sphere at 32³–48³ (measured, tests/cfd/test_cfd_split.c), since each level
 * surface encloses only the penalization inside it. The surface that
 * encloses the whole penalization force is the outer edge of the layer,
 * the level χ → 0⁺: w = 1 where χ > 0, 0 elsewhere (the mask's support on
 * the grid). Then F_p + F_v = ∫χ/C_η (u − u_s) + ∫_supp Du/Dt: the
 * penalization force plus the inertia of the fluid inside the support,
 * which for a part moving rigidly is close to the unsteady correction
 * d/dt ∫ χ u_s of the solver's loads, and otherwise the momentum of the
 * fluid crossing the smoothed (not impermeable) surface — 4 % of a
 * sphere's drag at Re = 0.5, 10–12 % at Re = 40 (32³–48³), falling with
 * the layer width. The split of the solver's force between pressure and
 * viscosity is thus that of the stresses on the outer surface of the
 * smoothed body, the surface on which the body acts.
 *
 * The pressure is the solver's (flaptrim/ns_io.h): Π̂ = −i k·N̂/|k|² from
 * the unprojected right-hand side N at the current time, p = Π − |u|²/2
 * (the constant gauge has no gradient), so
 *   f_p = −∇Π + ∇(|u|²/2),
 * the second term by a forward transform of |u|²/2 on the grid (not
 * dealiased: a diagnostic, like the pressure field). f_v = −ν kd² û.
 *
 * Cost: one right-hand side (6 transforms, 9 with a sponge, plus 3
 * forward), 3 for ∇Π, 3 + 1 + 3 for ∇(|u|²/2), 3 for ∇²u: 25–28 3-D
 * transforms, about two steps.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cfd/backend.h"
#include "cfd/fft.h"
#include "cfd/fields_output.h"
#include "cfd/omp.h"
#include "cfd/parts.h"
#include "cfd/projection.h"
#include "cfd/rhs.h"
#include "cfd/solver.h"
#include "cfd/wing_strips.h"
#include "flaptrim/cfd_masks.h"
#include "flaptrim/ns_io.h"

ft_status ft_ns_split_density(ft_ns_solver *s, double *const pressure[3],
                              double *const viscous[3], ft_error *err)
{
    if (!s || !pressure || !viscous)
        return ft_error_set(err, FT_EINVAL, "cfd: split_density needs a solver and outputs");
    for (int c = 0; c < 3; c++)
        if (!pressure[c] || !viscous[c])
            return ft_error_set(err, FT_EINVAL, "cfd: split_density needs six output arrays");
    const ft_fft_layout *L = s->layout;
    const ft_ns_backend *be = s->be;
    ft_real *const *w1 = s->work1, *const *w2 = s->work2;
    s->work_ready = 0;
    /* 1. Π̂ from one right-hand side at the current time (its load-history
     *    entry at t is the one the next step records again: the run's
     *    future is unchanged), then f_p = −∇Π. work2 holds N until Π̂ is
     *    formed, then the three derivatives. */
    ft_status st = ft_ns_rhs_transforms(s, s->t, s->uhat, 0, err);
    if (st != FT_OK)
        return st;
    be->pressure_hat(s, w1[0]);
    for (int a = 0; a < 3; a++) {
        be->derivative_hat(s, w1[0], a, 1.0, w2[a]);
        be->backward(s, w2[a], ft_ns_polar(a)); /* ∂_a Π */
        ft_ns_rows_to_host(s, w2[a], -1.0, 0, pressure[a]);
    }
    /* 2. + ∇(|u|²/2): u on the grid, e = |u|²/2 (on the host), ê = FFT(e)/N. */
    for (int c = 0; c < 3; c++) {
        be->field_copy(s, w1[c], s->uhat[c]);
        be->backward(s, w1[c], ft_ns_polar(c));
    }
    ft_real *u[3];
    ft_ns_map3(s, w1, FT_NS_MAP_READ, u);
    ft_real *e = be->map(s, w2[0], FT_NS_MAP_WRITE);
    FT_OMP(parallel for collapse(2) schedule(static) num_threads(s->opt.threads))
    for (int k = 0; k < L->nz_local; k++)
        for (int j = 0; j < L->n[1]; j++) {
            size_t row = ((size_t)k * L->n[1] + j) * L->px;
            for (int i = 0; i < L->n[0]; i++) {
                double u0 = u[0][row + i], u1 = u[1][row + i], u2 = u[2][row + i];
                e[row + i] = 0.5 * (u0 * u0 + u1 * u1 + u2 * u2);
            }
        }
    be->unmap(s, w2[0], FT_NS_MAP_WRITE);
    ft_ns_unmap3(s, w1, FT_NS_MAP_READ);
    be->forward(s, w2[0], FT_FFT_EVEN); /* |u|²/2 */
    for (int a = 0; a < 3; a++) {
        be->derivative_hat(s, w2[0], a, s->inv_points, w1[a]);
        be->backward(s, w1[a], ft_ns_polar(a));
        ft_ns_rows_to_host(s, w1[a], 1.0, 1, pressure[a]);
    }
    /* 3. f_v = ν ∇²u. */
    for (int c = 0; c < 3; c++) {
        be->laplacian_hat(s, s->uhat[c], w1[c]);
        be->backward(s, w1[c], ft_ns_polar(c));
        ft_ns_rows_to_host(s, w1[c], 1.0, 0, viscous[c]);
    }
    return FT_OK;
}

/* Add point n of part p (a point of the mask's support) to *out, with
 * densities at local index g: F += f dV, P −= f·u_s dV (weight w = 1). */
static void add_point(const ft_ns_part *p, size_t n, size_t g, double dV,
                      const double *const fp[3], const double *const fv[3],
                      ft_ns_split_loads *out)
{
    const double w = dV; /* the support indicator (header comment) */
    for (int c = 0; c < 3; c++) {
        const double a = w * fp[c][g], b = w * fv[c][g];
        out->force_pressure[c] += a;
        out->force_viscous[c] += b;
        out->power_pressure -= a * p->us[c][n];
        out->power_viscous -= b * p->us[c][n];
    }
}

/* Sums over this rank's share of part `ip`'s box into out[bin[n]] (bin
 * NULL: all into out[0]). */
static void part_sums(const ft_ns_solver *s, int ip, const double *const fp[3],
                      const double *const fv[3], const int *bin, ft_ns_split_loads *out)
{
    const ft_ns_part *p = &s->parts[ip];
    if (p->empty)
        return;
    const ft_ns_box *b = &p->box;
    const int nx = s->layout->n[0], ny = s->layout->n[1];
    const double dV = s->grid.dV;
    size_t n = 0;
    for (int k = 0; k < b->count[2]; k++)
        for (int j = 0; j < b->count[1]; j++)
            for (int i = 0; i < b->count[0]; i++, n++) {
                if (p->chi[n] <= 0.0)
                    continue;
                size_t g = ((size_t)(b->lo[2] + k - s->layout->z0) * ny + (size_t)(b->lo[1] + j)) *
                               (size_t)nx + (size_t)(b->lo[0] + i);
                add_point(p, n, g, dV, fp, fv, bin ? &out[bin[n]] : out);
            }
}

enum { SPLIT_VALUES = sizeof(ft_ns_split_loads) / sizeof(double) };

ft_status ft_ns_part_split(ft_ns_solver *s, int part, const double *const pressure[3],
                           const double *const viscous[3], ft_ns_split_loads *out,
                           ft_error *err)
{
    if (!s || part < 0 || part >= s->nparts || !out)
        return ft_error_set(err, FT_EINVAL, "cfd: part_split needs a part and an output");
    memset(out, 0, sizeof *out);
    part_sums(s, part, pressure, viscous, NULL, out);
    ft_fft_sum(s->fft, (double *)out, SPLIT_VALUES);
    return FT_OK;
}

ft_status ft_cfd_wing_span_split(ft_ns_solver *s, int part, const double *const pressure[3],
                                 const double *const viscous[3], int nbins,
                                 ft_ns_split_loads *strips, ft_error *err)
{
    if (!s || part < 0 || part >= s->nparts || nbins < 1 || !strips)
        return ft_error_set(err, FT_EINVAL, "cfd: span split needs a wing part and >= 1 strip");
    const ft_ns_part *p = &s->parts[part];
    size_t np = p->empty ? 1
                         : (size_t)p->box.count[0] * p->box.count[1] * p->box.count[2] + 1;
    int *bin = malloc(np * sizeof *bin);
    ft_status st = bin ? FT_OK : ft_error_set(err, FT_ENOMEM, "cfd: out of memory for strips");
    if (st == FT_OK && !p->empty)
        st = ft_cfd_wing_strips(s, part, nbins, bin, err);
    st = ft_fft_agree(s->fft, st, err);
    if (st == FT_OK) {
        memset(strips, 0, (size_t)nbins * sizeof *strips);
        part_sums(s, part, pressure, viscous, bin, strips);
        ft_fft_sum(s->fft, (double *)strips, nbins * SPLIT_VALUES);
    }
    free(bin);
    return st;
}
