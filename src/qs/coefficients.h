/* qs/coefficients.h — private: the coefficient-fit table and a trig-free
 * evaluation for the strip loop. */
#ifndef FT_QS_COEFFICIENTS_H
#define FT_QS_COEFFICIENTS_H

#include <math.h>

#include "flaptrim/qs.h"

typedef struct {
    const char *name;
    double l0, la, lk, lphase; /* C_L = l0 + la sin(lk a - lphase)  */
    double d0, da, dk, dphase; /* C_D = d0 - da cos(dk a - dphase)  */
} ft_coef_fit_data;

extern const ft_coef_fit_data ft_coef_fits[FT_COEF_COUNT];

/* sin and cos of a small angle |d| <= 0.25 by their Taylor series to
 * d^13 and d^14 (truncation below 3e-18). */
static inline void ft_small_sincos(double d, double *s, double *c)
{
    /* Horner form; constants as reciprocals so no division is emitted */
    double d2 = d * d;
    *s = d * (1 - d2 * (1.0 / 6) * (1 - d2 * (1.0 / 20) * (1 - d2 * (1.0 / 42) *
                                   (1 - d2 * (1.0 / 72) * (1 - d2 * (1.0 / 110) * (1 - d2 * (1.0 / 156)))))));
    *c = 1 - d2 * 0.5 * (1 - d2 * (1.0 / 12) * (1 - d2 * (1.0 / 30) *
                         (1 - d2 * (1.0 / 56) * (1 - d2 * (1.0 / 90) * (1 - d2 * (1.0 / 132))))));
}

/* Fits with k a near 2a: given sin 2a and cos 2a (from the velocity
 * components, no trig), sin(k a - p) = sin 2a cos d + cos 2a sin d with
 * d = (k - 2) a - p, small for every fit on a in [0, pi/2]: |d| <= 0.21
 * (tests/qs/test_qs.c checks |d| <= 0.25, where ft_small_sincos is exact to
 * rounding); the same for cos. Branch-free, so the strip loop vectorises. */
static inline void ft_coef_eval_fast(const ft_coef_fit_data *f, double a, double s2, double c2,
                                     double *cl, double *cd)
{
    double sl, cl_, sd, cd_;
    ft_small_sincos((f->lk - 2.0) * a - f->lphase, &sl, &cl_);
    ft_small_sincos((f->dk - 2.0) * a - f->dphase, &sd, &cd_);
    *cl = f->l0 + f->la * (s2 * cl_ + c2 * sl);
    *cd = f->d0 - f->da * (c2 * cd_ - s2 * sd);
}

#endif
