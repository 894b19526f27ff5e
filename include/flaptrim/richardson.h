/* flaptrim/richardson.h — observed order, Richardson extrapolation and an
 * error bar from a sequence of grids (docs/theory.md §9, "Grid
 * convergence and error bars").
 *
 * Three grids (Celik et al. 2008, J. Fluids Eng. 130, 078001, the
 * procedure the ASME V&V standard adopts): spacings h1 < h2 < h3 (1 the
 * finest), values φ1 φ2 φ3, r21 = h2/h1, r32 = h3/h2, ε21 = φ2 − φ1,
 * ε32 = φ3 − φ2, s = sign(ε32/ε21); the observed order p solves
 *   p = |ln|ε32/ε21| + q(p)| / ln r21,  q(p) = ln((r21^p − s)/(r32^p − s)),
 * by fixed-point iteration; then
 *   φ_ext = (r21^p φ1 − φ2)/(r21^p − 1),
 *   U = F_s |φ1 − φ2| / (r21^p − 1),  F_s = 1.25,
 * U the grid convergence index GCI_fine times |φ1| (Roache 1994), written
 * without the division by φ1 so that it holds for quantities near zero
 * (the side force of a symmetric hover). Two grids: p = p_formal (stated
 * by the caller: 1 for the penalized plate, docs/validation.md case 4) and
 * F_s = 3 (Roache's two-grid safety factor).
 *
 * Never silently: when s < 0 (oscillatory), when p falls outside
 * [p_lo, p_hi], when the iteration does not settle, or when the caller
 * says a grid's value has not settled (`unsettled`: a CFD level stopped
 * by its cycle limit before it was periodic still carries its start-up,
 * which no power law of h describes), the result is the finest value with
 * |φ1 − φ2| as its error bar, and `status` says why.
 */
#ifndef FLAPTRIM_RICHARDSON_H
#define FLAPTRIM_RICHARDSON_H

#include "flaptrim/status.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { FT_RICH_MAX = 3 };

typedef enum {
    FT_RICH_SINGLE = 0,  /* one grid: no error bar (NaN)                    */
    FT_RICH_THREE_GRID,  /* observed order in the band: extrapolated        */
    FT_RICH_TWO_GRID,    /* formal order: extrapolated, F_s = 3             */
    FT_RICH_CONVERGED,   /* the grids agree to round-off: U = 0             */
    FT_RICH_OSCILLATORY, /* s < 0: finest value, U = |φ1 − φ2|              */
    FT_RICH_ORDER_OUT,   /* p outside [p_lo, p_hi]: finest value, U = |φ1 − φ2| */
    FT_RICH_UNSETTLED,   /* a grid's value not settled: finest, U = |φ1 − φ2| */
    FT_RICH_STATUS_COUNT
} ft_rich_status;

/* "single", "three-grid", "two-grid", "converged", "oscillatory",
 * "order-out-of-band", "unsettled". */
const char *ft_rich_status_name(ft_rich_status s);

typedef struct {
    double p_formal;      /* order assumed with two grids (default 1)     */
    double p_lo, p_hi;    /* sane band of the observed order (0.5, 3)     */
    double floor;         /* values within this of each other (absolute,
                             units of φ; default 0) count as converged: the
                             round-off of quantities that vanish by symmetry */
    int unsettled;        /* nonzero: some grid's value has not settled, so
                             never extrapolate (default 0)                  */
} ft_rich_options;

void ft_rich_options_default(ft_rich_options *o);

typedef struct {
    int n;                    /* grids used                                 */
    double h[FT_RICH_MAX];    /* spacing, finest first                      */
    double phi[FT_RICH_MAX];  /* value, finest first                        */
    double order;             /* observed (3 grids) or formal (2); NaN else */
    double extrapolated;      /* φ_ext; NaN when not extrapolated           */
    double value;             /* what to report: φ_ext, or φ1 on fallback   */
    double error_bar;         /* U (absolute, units of φ); NaN for 1 grid   */
    double safety;            /* F_s used (0 on fallback)                   */
    ft_rich_status status;
} ft_rich_result;

/* n = 1..3 grids, h[] and phi[] finest first, h strictly increasing and
 * > 0. FT_EINVAL on bad arguments. */
ft_status ft_gci(int n, const double *h, const double *phi, const ft_rich_options *o,
                        ft_rich_result *out, ft_error *err);

/* Extrapolate one more quantity with a known order p (the per-phase
 * histories use the order of the cycle-mean lift): φ1 + (φ1 − φ2)/(r^p − 1),
 * r = h2/h1. */
double ft_gci_apply(double h1, double h2, double phi1, double phi2, double p);

#ifdef __cplusplus
}
#endif
#endif
