/* How much the penalized plate leaks at a case's speed and grid
 * (flaptrim/cfd_domain.h, docs/theory.md §9). */
#include <math.h>

#include "flaptrim/cfd_domain.h"

/* Samples of the cycle for the largest wing speed: the laws are smooth
 * harmonics of low order, so 256 phases find the maximum to < 0.1 %. */
enum { LEAK_PHASES = 256 };

/*   w/U = C_η U ΔC_p / (2 t),  ΔC_p = 2:  w/U = C_η U / t. */
double ft_cfd_leak_estimate(const ft_cfd_options *o, const ft_vehicle *v, const ft_kinematics *k,
                            double flight_speed, double *c_eta_1pc)
{
    const double R = v->wing.spec.length, f = k->frequency;
    const double zero[3] = {0.0, 0.0, 0.0};
    double wmax = 0.0; /* largest |ω × ê_span| [rad/s] of either wing */
    for (int side = 0; side < FT_NWINGS; side++)
        for (int i = 0; i < LEAK_PHASES; i++) {
            ft_wing_state ws;
            ft_kinematics_state(k, (ft_wing_side)side, zero, (double)i / (LEAK_PHASES * f), &ws);
            const double *w = ws.omega, *e = ws.span;
            double c[3] = {w[1] * e[2] - w[2] * e[1], w[2] * e[0] - w[0] * e[2],
                           w[0] * e[1] - w[1] * e[0]};
            wmax = fmax(wmax, sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]));
        }
    /* in R and 1/f, the solver's units */
    const double u = wmax * v->wing.r2_hat / f + flight_speed / (R * f);
    double dx = 0.0;
    for (int a = 0; a < 3; a++)
        dx = fmax(dx, o->box[a] / o->n[a]);
    const double t = o->thickness > 0.0 ? o->thickness : o->mask_thickness * dx;
    if (c_eta_1pc)
        *c_eta_1pc = u > 0.0 ? 0.01 * t / u : HUGE_VAL;
    return o->c_eta * u / t;
}

void ft_cfd_apply_leak(ft_cfd_options *o, const ft_vehicle *v, const ft_kinematics *k,
                       double flight_speed)
{
    if (!(o->leak > 0.0))
        return;
    double ce1 = 0.0;
    ft_cfd_leak_estimate(o, v, k, flight_speed, &ce1);
    o->c_eta = fmin(1.0, ce1 * o->leak / 0.01);
}
