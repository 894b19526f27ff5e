/* Right-hand side of the penalized Navier–Stokes equations, without the
 * viscous term (the integrating factor takes it):
 *
 *   N̂(û, t) = P D { FFT[ u × ω − Σ_p (χ_p/C_η)(u − u_s,p) ] / N
 *                  + i k × FFT[ −(χ_sp/C_sp) ω ] / (N |k|²) },
 *
 * P the projection (projection.h), D the 2/3-rule truncation (grid.h),
 * N = nx ny nz, u and ω = ∇ × u from û by inverse FFTs. The products are
 * formed pointwise in physical space (pseudo-spectral); the rotational
 * form u × ω differs from −(u·∇)u by ∇(|u|²/2), which P absorbs into Π.
 * With u band-limited to D, ⟨u, D(u × ω)⟩ = ⟨u, u × ω⟩ = 0: the
 * discrete nonlinear term conserves energy exactly, as the continuous
 * one does.
 */
#ifndef FT_CFD_RHS_H
#define FT_CFD_RHS_H

#include "cfd/projection.h"
#include "cfd/solver.h"

/* Everything of N̂(src, t) up to the Fourier-space finish: the inverse
 * transforms of û and ω̂ (skipped when s->work_ready says work1, work2
 * already hold them for src = s->uhat), the parts' masks at t and, when
 * want_loads, their loads at t, the pointwise products, and the forward
 * transforms; work2 then holds FFT(u × ω + penalty), work1 FFT(g) with a
 * sponge. src: Fourier coefficients, may be s->work1, left unchanged
 * otherwise. Sets s->umax = max |u_a| of src. FT_EDIVERGE when src is not
 * finite; provider errors pass through. 6 (9 with a sponge) transforms.
 * Collective. */
ft_status ft_ns_rhs_transforms(ft_ns_solver *s, double t, ft_real *const src[3], int want_loads,
                               ft_error *err);

/* ft_ns_rhs_transforms in two halves, for a step that chooses Δt from the
 * masks (the split scheme): prepare does the inverse transforms and the
 * masks at t; complete the loads, the pointwise pass and the forward
 * transforms. pen_dt: FT_NS_PEN_EXPLICIT (< 0) for the explicit penalty
 * in N̂; 0 for none; Δt > 0 for the exact penalization over Δt, whose
 * increment δ goes to s->pen (its FFT, unnormalised) instead of N̂, with
 * the loads taken from it (forces.h). Collective. */
#define FT_NS_PEN_EXPLICIT (-1.0)
/* The fluid part alone (RK3_SPLIT's stages, which carry no penalty):
 * prepare at t = FT_NS_NO_MASKS leaves the masks as they are, and
 * complete with want_loads < 0 and pen_dt = 0 neither records the mask
 * history nor computes loads. */
#define FT_NS_NO_MASKS (-HUGE_VAL)
ft_status ft_ns_rhs_prepare(ft_ns_solver *s, double t, ft_real *const src[3], ft_error *err);
ft_status ft_ns_rhs_complete(ft_ns_solver *s, double t, int want_loads, double pen_dt,
                             ft_error *err);

/* The penalty on the stretch [*xa, *xb) of the physical row (k, j) that
 * the parts cover (kernels_physical.c: the explicit rate with pen_dt < 0, the exact
 * increment δ over pen_dt > 0 from the physical u in work1) into
 * pen[c n[0] + i]; 0 when no part covers the row. */
int ft_ns_penalty_row(const ft_ns_solver *s, int k, int j, size_t row, double pen_dt,
                      double *pen, int *xa, int *xb);

/* What ft_ns_rhs_mode reads, copied into a local value so that the
 * compiler need not reload it after every store into a field. */
typedef struct {
    const double *kd[3], *keep[3];
    const ft_real *nl[3]; /* work2: FFT(u × ω + penalty) */
    const ft_real *g[3];  /* work1: FFT(g), with a sponge */
    double norm;
    int sponge;
} ft_ns_rhs_view;

static inline ft_ns_rhs_view ft_ns_rhs_view_of(const ft_ns_solver *s)
{
    ft_ns_rhs_view v;
    for (int a = 0; a < 3; a++) {
        v.kd[a] = s->grid.kd[a];
        v.keep[a] = s->grid.keep[a];
        v.nl[a] = s->work2[a];
        v.g[a] = s->work1[a];
    }
    v.norm = s->inv_points;
    v.sponge = s->sponge_on;
    return v;
}

/* N̂ at Fourier element m = 2 (row nkx + i) of the row with global (y, z)
 * indices (jy, kz), from the transforms ft_ns_rhs_transforms left:
 * (re, im) = P D (work2 + i k × work1 / |k|²) / N, zero where the 2/3
 * rule discards the mode. */
static inline void ft_ns_rhs_mode(const ft_ns_rhs_view *v, int i, int jy, int kz, size_t m,
                                  double re[3], double im[3])
{
    const double keep = v->keep[0][i] * v->keep[1][jy] * v->keep[2][kz];
    if (keep == 0.0) {
        re[0] = re[1] = re[2] = im[0] = im[1] = im[2] = 0.0;
        return;
    }
    const double norm = v->norm;
    const double k[3] = {v->kd[0][i], v->kd[1][jy], v->kd[2][kz]};
    const double k2 = k[0] * k[0] + k[1] * k[1] + k[2] * k[2];
    for (int c = 0; c < 3; c++) {
        re[c] = norm * v->nl[c][m];
        im[c] = norm * v->nl[c][m + 1];
    }
    if (k2 <= 0.0)
        return; /* k = 0: no sponge velocity, nothing to project */
    const double inv_k2 = 1.0 / k2; /* one division per mode */
    if (v->sponge) {
        double gre[3], gim[3], sre[3], sim[3];
        for (int c = 0; c < 3; c++) {
            gre[c] = norm * inv_k2 * v->g[c][m];
            gim[c] = norm * inv_k2 * v->g[c][m + 1];
        }
        ft_ns_curl_mode(k, gre, gim, sre, sim);
        for (int c = 0; c < 3; c++) {
            re[c] += sre[c];
            im[c] += sim[c];
        }
    }
    double dr = (k[0] * re[0] + k[1] * re[1] + k[2] * re[2]) * inv_k2;
    double di = (k[0] * im[0] + k[1] * im[1] + k[2] * im[2]) * inv_k2;
    for (int c = 0; c < 3; c++) {
        re[c] -= k[c] * dr; /* the projection of projection.h */
        im[c] -= k[c] * di;
    }
}

/* work2 ← N̂ on every mode, after ft_ns_rhs_transforms. */
void ft_ns_rhs_finish(const ft_ns_solver *s);

/* N̂(src, t) into s->work2: ft_ns_rhs_transforms, then ft_ns_rhs_finish.
 * Collective. */
ft_status ft_ns_rhs(ft_ns_solver *s, double t, ft_real *const src[3], int want_loads,
                    ft_error *err);

#endif
