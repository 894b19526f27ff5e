/* The CPU backend's kernels (backend_cpu.c puts them in its table; the
 * guard table, backend_guard.c, wraps them). Contracts: the entries of
 * the same names in backend.h. Only the backends call these; the physics
 * goes through s->be. */
#ifndef FT_CFD_KERNELS_CPU_H
#define FT_CFD_KERNELS_CPU_H

#include "cfd/solver.h"

/* kernels_physical.c */
void ft_ns_cpu_nonlinear_pass(const ft_ns_solver *s, double pen_dt, double umax[3],
                              double *usum);
void ft_ns_cpu_relaxation_pass(const ft_ns_solver *s, double tau);
double ft_ns_cpu_max_abs(const ft_ns_solver *s, const ft_real *f);

/* kernels_spectral.c */
void ft_ns_cpu_pressure_hat(const ft_ns_solver *s, ft_real *out);
void ft_ns_cpu_laplacian_hat(const ft_ns_solver *s, const ft_real *u, ft_real *out);
double ft_ns_cpu_spectral_sum(const ft_ns_solver *s, ft_real *const f[3], int power);

/* kernels_ab2.c */
void ft_ns_cpu_ab2_update(const ft_ns_solver *s, double b10, double b11, int split);
void ft_ns_cpu_add_penalty(const ft_ns_solver *s);
void ft_ns_cpu_heun_predict(const ft_ns_solver *s, double dt);
void ft_ns_cpu_heun_correct(const ft_ns_solver *s, double dt);

/* kernels_rk3.c */
void ft_ns_cpu_add_projected_increment(const ft_ns_solver *s, ft_real *const branch[3],
                                       ft_real *const total[3], double w);
void ft_ns_cpu_stage_update(const ft_ns_solver *s, double dt, double a, double b);

/* projection.c (the step's spectral operators, projection.h) and rhs.c
 * (ft_ns_rhs_finish, rhs.h) keep their own names. */

#endif
