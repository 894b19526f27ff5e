/* Private state of the Navier–Stokes solver (flaptrim/ns.h), shared by
 * the files of src/cfd/. One idea per file:
 *   solver.c      options, memory estimate, create/destroy, initial
 *                 velocity, getters
 *   rhs.c         right-hand side: nonlinear term, penalization, sponge
 *   projection.c  curl, projection and divergence in Fourier space
 *   sponge.c      sponge mask profiles
 *   stepper.c     IF-AB2 time step with its RK2 start, Δt choice
 *   stepper_strang.c  RK3_SPLIT: Strang-split relaxation and IF-RK3
 *   parts.c       part registration, bounding boxes, mask filling
 *   forces.c      part loads
 *   mask_ellipsoid.c  the ellipsoid/sphere mask provider
 *   diagnostics.c energy, dissipation, divergence, field output
 *   backend.h     the table every field access goes through: backend_cpu.c
 *                 (kernels_physical.c, kernels_spectral.c, kernels_ab2.c,
 *                 kernels_rk3.c and the passes above), backend_guard.c for tests
 *
 * Fields: every vector field is three scalar fields of ft_real (cfd/real.h:
 * double, or float in the single-precision build) allocated by the
 * backend (backend.h), used in place and touched only through it: as real values in physical space or as complex
 * Fourier coefficients (fft.h gives both layouts).
 *   uhat   the state: Fourier coefficients of u, normalised (û = FFT(u)/N)
 *   nprev  E(Δt_{n−1}) N̂^{n−1}: the last right-hand side carried to t_n
 *   work1  physical u, then the sponge source g = −(χ_sp/C_sp) ω
 *   work2  physical ω, then the nonlinear term, then N̂^n
 *   pen    (split schemes only) δ = u^p − u^n of the exact penalization,
 *          then FFT(δ); RK3_SPLIT: also the relaxed û during the stages
 *   nprev  RK3_SPLIT: the relaxation's combined increment, then the
 *          low-storage RK3 register q (no AB2 history)
 * The AB2 update also writes û^{n+1} and ω̂^{n+1} into work1, work2 (it
 * visits every mode anyway), which saves the next step a pass; work_ready
 * records that, and everything else that uses the work arrays clears it.
 */
#ifndef FT_CFD_SOLVER_H
#define FT_CFD_SOLVER_H

#include <math.h>
#include <stddef.h>

#include "cfd/fft.h"
#include "cfd/grid.h"
#include "flaptrim/ns.h"

/* A registered solid part. */
struct ft_ns_backend; /* cfd/backend.h */

typedef struct {
    const ft_ns_part_type *type;
    void *ctx;
    int cap[3];          /* largest box (points per axis) the arrays hold  */
    size_t capacity;     /* cap[0] cap[1] cap[2]                           */
    double *chi;         /* χ on the box, [(k cy + j) cx + i]              */
    double *us[3];       /* u_s on the box                                 */
    ft_real *gather;     /* 3 capacity: the physical u on the box, gathered
                            by the backend for the loads (forces.c)       */
    ft_ns_box box;       /* this rank's part of the box (global indices)   */
    int empty;           /* box misses this rank's slab                    */
    int filled;          /* a static part's arrays are valid               */
    int on_mirror;       /* half box: 1 χ > 0 on y = 0 (its own mirror
                            image), 0 clear of the plane, −1 not filled yet */
    double moment_point[3];
    /* Last mask evaluations for the unsteady terms (forces.h): times,
     * P = ∫ χ u_s dV and A = ∫ x × χ u_s dV; slot 0 newest. */
    int nhist;
    double hist_t[3];
    double hist_momentum[3][3];
    double hist_angular[3][3];
    ft_ns_loads loads;
    double impulse[6];   /* RK3_SPLIT: force, moment impulse of one relaxation */
} ft_ns_part;

struct ft_ns_solver {
    ft_ns_options opt;   /* first: cfd/precision.c reads opt.precision    */
    const struct ft_ns_backend *be; /* every access to a field (backend.h) */
    void *be_state;      /* the backend's own (its open/close)             */
    ft_fft *fft;
    const ft_fft_layout *layout;
    ft_ns_grid grid;
    int sponge_on;
    ft_real *uhat[3], *nprev[3], *work1[3], *work2[3];
    ft_real *pen[3];      /* AB2_SPLIT: the step's penalization increment δ
                            (physical, then its FFT); NULL with AB2      */
    double inv_points;   /* 1 / (nx ny nz): the transforms' normalisation */
    int work_ready;      /* work1, work2 hold û, ω̂ of the current state   */
    double *pen_rows;    /* per thread: 3 rows of n[0] penalty values     */
    size_t bytes;        /* memory held (estimate + parts)                */
    ft_ns_part *parts;
    int nparts;
    /* time stepping */
    double t;
    long steps;
    int have_prev;       /* nprev holds a valid E N̂^{n−1}                 */
    double dt_prev;      /* Δt_{n−1}                                       */
    double umax[3];      /* max |u_a| at the last right-hand side          */
    double umax_step[3]; /* AB2_SPLIT: max |u_a| of the last step's first
                            right-hand side (the next Δt's CFL basis; no
                            diagnostic changes it)                       */
    double dt_last, cfl_last;
    /* counters */
    long rhs_count;
    double mask_seconds, force_seconds, step_seconds;
};

_Static_assert(offsetof(struct ft_ns_solver, opt) == 0,
               "cfd/precision.c reads a solver's precision from its first member");

/* Fraction of the slip u − u_s that the split scheme's exact penalization
 * removes over Δt at a point with x = χΔt/C_η: 1 − e^{−x} (expm1 keeps it
 * accurate for small x, where it tends to the explicit x). */
static inline double ft_ns_split_removed(double x) { return -expm1(-x); }

/* Parity in y (half box, fft.h) of component c of a polar vector (u, the
 * nonlinear term, the penalization, a gradient: y odd) and of an axial
 * one (ω, the sponge source: x, z odd). */
static inline ft_fft_parity ft_ns_polar(int c) { return c == 1 ? FT_FFT_ODD : FT_FFT_EVEN; }
static inline ft_fft_parity ft_ns_axial(int c) { return c == 1 ? FT_FFT_EVEN : FT_FFT_ODD; }

/* Impose û(k = 0) = u_∞(t) on field f when the options ask for it. */
void ft_ns_impose_mean(const ft_ns_solver *s, double t, ft_real *const f[3]);

#endif
