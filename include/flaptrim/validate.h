/* flaptrim/validate.h — validation cases of the Navier–Stokes solver and
 * the QS model against published references (docs/validation.md), after
 * chapters 4 and 5 of the dissertation:
 *
 *   1. sphere at Re = 10, 40, 75, 100 (smoke, quick) or 20, 40, 100 on three
 *      grids (full, with the extrapolated drag): drag against Clift, Grace &
 *      Weber (1978), recirculation length on the wake axis;
 *   2. impulsively started Drosophila-planform wing (AR 2.8, α = 30°,
 *      Re = 300): lift and drag histories, lift peak near t U / c̄ ≈ 2;
 *   3. single hovering flapping wing (3 mm, 0.75 mm root offset,
 *      φ_max = 60°): cycle-mean lift, drag, power against frequency and
 *      α_mid, CFD beside QS (Fig. 5.5, 5.6, 5.11);
 *   4. spatial and temporal convergence of case 3: observed order and the
 *      Richardson-extrapolated cycle-mean lift;
 *   5. the two-winged insect with body at the QS-trimmed hover kinematics:
 *      CFD mean loads and their distance from trim.
 *
 * Each case builds its solver directly through the public solver API
 * (flaptrim/ns.h, flaptrim/cfd_masks.h, flaptrim/cfd_model.h), runs it
 * with a progress callback and returns numbers: a result struct with the
 * data behind the plots and a list of checks (reference, computed value,
 * tolerance, pass). Nothing is printed or written; a case that cannot run
 * returns a status and fills the ft_error. A check that fails is not an
 * error: the case returns FT_OK and the check says pass = 0.
 *
 * Units inside each case are stated where the case is defined
 * (src/validate/); everything in the result structs is non-dimensional
 * as named, or SI where the name says so (_N, _W).
 */
#ifndef FLAPTRIM_VALIDATE_H
#define FLAPTRIM_VALIDATE_H

#include <stddef.h>

#include "flaptrim/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* How much to run. SMOKE: a few seconds, for sanitizer builds (coarsest
 * grids, shortened runs, loose tolerances: it checks that the pipeline
 * runs and the signs are right). QUICK: minutes on two cores, tolerances
 * from the measured errors at its resolution. FULL: publication
 * resolution, hours. */
typedef enum { FT_VALIDATE_SMOKE = 0, FT_VALIDATE_QUICK, FT_VALIDATE_FULL } ft_validate_level;

const char *ft_validate_level_name(ft_validate_level level);

/* Progress of a case, reported after every solver step. */
typedef struct {
    const char *case_name; /* "sphere", ...                              */
    const char *run_label; /* "Re 40, 48^3", ...                          */
    int run, runs;         /* 0-based run within the case, and how many   */
    double t, t_end;       /* solver time of the run and where it stops   */
    long steps;            /* steps of this run so far (resumed ones too) */
    double elapsed_s;      /* wall time in this case so far (this process) */
    double eta_s;          /* estimate of the rest of the case            */
    const char *notice;    /* non-NULL: a line for the user (a run resumed
                              or taken whole from its checkpoint); the
                              other fields then describe the run's start */
} ft_validate_progress;

typedef void (*ft_validate_progress_fn)(void *ctx, const ft_validate_progress *p);

typedef struct {
    ft_validate_level level;
    int threads; /* solver threads (default 1)         */
    /* Multiplies every case's penalization constant C_eta (1, the default:
     * the rules each case documents). A sensitivity knob: below 1 the
     * plates leak less (w/U ~ C_eta U dC_p / 2t, docs/theory.md 9) and the
     * explicit steps shrink with C_eta; case 4's fixed-step time study
     * needs >= 0.89 (its steps sit just under 0.9 C_eta). > 0. */
    double c_eta_scale;
    /* Case file of the insect in case 5; NULL or "": the built-in
     * defaults, which are those of examples/drosophila.ini. */
    const char *insect_case;
    ft_validate_progress_fn progress; /* may be NULL                      */
    void *progress_ctx;

    /* Checkpoints and progressive histories (docs/validation.md,
     * "Resuming a long validation"). With run_dir set, every CFD run of a
     * case keeps RUN_DIR/NAME/: checkpoint.h5 (solver state plus the run's
     * own arrays, written atomically with the previous one as .prev, every
     * checkpoint_every steps, at each cycle end of a flapping run and when
     * the run is stopped; once the run is over it holds the run's results
     * only) and history.csv (the run's history so far, rewritten
     * atomically at least every 50 steps, at every sample of case 2 and at
     * each cycle end). NAME says which run ("wing", "hover_a45_f200_n96",
     * ...). With `resume`, a run whose checkpoint is there continues from
     * it and a finished one is read back instead of run again; a resumed
     * case gives the same results and files bit for bit at the same
     * thread count. Without `resume` every run starts afresh and replaces
     * its files. NULL or "": no files, no resuming. */
    const char *run_dir;
    int resume;
    int checkpoint_every; /* steps between checkpoints; 0: 200             */
    long stop_after_steps; /* > 0: stop as if interrupted once a case has
                              taken this many solver steps in this call
                              (testing; counted per case, from 0 in each) */
    /* Polled after every step (may be NULL): nonzero stops the run with a
     * checkpoint and FT_EINTERRUPT (the CLI's SIGINT/SIGTERM flag). */
    int (*stop_requested)(void *ctx);
    void *stop_ctx;
} ft_validate_options;

void ft_validate_options_default(ft_validate_options *o);

/* ---------------------------------------------------------------- */
/* Checks                                                           */
/* ---------------------------------------------------------------- */

typedef enum {
    FT_CHECK_RELATIVE = 0, /* pass: |computed/reference − 1| <= tolerance  */
    FT_CHECK_ABSOLUTE,     /* pass: |computed − reference| <= tolerance    */
    FT_CHECK_BELOW,        /* pass: computed < reference (tolerance unused) */
    FT_CHECK_ABOVE         /* pass: computed > reference                    */
} ft_check_kind;

enum { FT_VALIDATE_MAX_CHECKS = 48, FT_VALIDATE_LABEL = 112 };

typedef struct {
    char quantity[FT_VALIDATE_LABEL]; /* "C_D at Re 40 (48^3)"             */
    char source[FT_VALIDATE_LABEL];   /* where the reference comes from    */
    ft_check_kind kind;
    double reference, computed;
    double error; /* relative (computed/reference − 1) for RELATIVE,
                     computed − reference otherwise                 */
    double tolerance;
    int pass;
} ft_validate_check;

typedef struct {
    int n;
    ft_validate_check c[FT_VALIDATE_MAX_CHECKS];
} ft_validate_checks;

/* Record a check (evaluates error and pass). Silently ignored when the
 * list is full (FT_VALIDATE_MAX_CHECKS is sized for every case). */
void ft_validate_add_check(ft_validate_checks *list, ft_check_kind kind, const char *quantity,
                           const char *source, double reference, double computed, double tolerance);

/* 1 when every check in the list passed (and there is at least one). */
int ft_validate_all_pass(const ft_validate_checks *list);

/* ---------------------------------------------------------------- */
/* Numerical helpers (src/validate/numerics.c)                      */
/* ---------------------------------------------------------------- */

/* Standard drag curve of a sphere, Clift, Grace & Weber (1978), Table 5.2:
 *   C_D = 24/Re (1 + 0.1315 Re^(0.82 − 0.05 log10 Re)),   0.01 < Re <= 20,
 *   C_D = 24/Re (1 + 0.1935 Re^0.6305),                   20 < Re <= 260.
 * NaN outside (0.01, 260]. */
double ft_clift_sphere_cd(double re);

/* Length of the recirculation bubble behind a sphere, in diameters, from
 * its rear stagnation point, the correlation of Taneda's (1956)
 * measurements quoted in docs/validation.md:
 *   L/D = 0.6 ln(Re/20)  for 20 < Re <= 130,  0 for Re <= 20.
 * NaN outside (0, 130]. */
double ft_sphere_wake_length_ref(double re);

/* Observed order and Richardson extrapolation from three solutions f[i]
 * at mesh sizes (or time steps) h[0] > h[1] > h[2] > 0, assuming
 * f(h) = f_∞ + a h^p: p solves
 *   (f0 − f1)/(f1 − f2) = (h0^p − h1^p)/(h1^p − h2^p)
 * (closed form ln((f0 − f1)/(f1 − f2)) / ln r for a constant ratio
 * r = h0/h1 = h1/h2; bisection otherwise), and
 *   f_∞ = f2 + (f2 − f1) / ((h1/h2)^p − 1).
 * FT_ENOCONV (NaN outputs) when the differences change sign or vanish
 * (oscillatory or converged to round-off) or p falls outside [0.05, 20];
 * FT_EINVAL for unordered h. */
ft_status ft_richardson(const double h[3], const double f[3], double *order, double *f_inf,
                        ft_error *err);

/* Recirculation length behind a body on a sampled axial line: x[0..n)
 * increasing, u[i] the streamwise velocity (free stream along +x).
 * Starting at the first sample with x >= x_rear, the bubble is the first
 * run of samples with u < 0; its end x_e is where u returns to >= 0,
 * linearly interpolated between the two samples around the sign change:
 *   x_e = x_j − u_j (x_{j+1} − x_j)/(u_{j+1} − u_j),   L = x_e − x_rear.
 * *length = 0 when u >= 0 everywhere behind x_rear. FT_ENOCONV when the
 * bubble does not close before the end of the line; FT_EINVAL for n < 2. */
ft_status ft_recirculation_length(const double *x, const double *u, int n, double x_rear,
                                  double *length, ft_error *err);

/* Largest sample of y on t_lo <= t[i] <= t_hi (t increasing), refined by
 * the vertex of the parabola through it and its two neighbours when both
 * exist and are in range:
 *   t* = t_i − ½ [(Δ_-)² (y_i − y_+) − (Δ_+)² (y_i − y_-)]
 *              / [Δ_- (y_i − y_+) + Δ_+ (y_i − y_-)],
 * Δ_- = t_i − t_{i−1}, Δ_+ = t_{i+1} − t_i, y* the parabola at t*.
 * FT_EINVAL when no sample lies in the window. */
ft_status ft_find_peak(const double *t, const double *y, int n, double t_lo, double t_hi,
                       double *t_peak, double *y_peak, ft_error *err);

/* Mean of a periodic signal sampled at non-uniform times t[0..n) inside
 * one period [t0, t0 + T): trapezoids between consecutive samples and
 * across the wrap from the last sample to the first + T. */
double ft_periodic_mean(const double *t, const double *y, int n, double T);

/* Periodic linear interpolation of the same samples at time tq. */
double ft_periodic_interp(const double *t, const double *y, int n, double T, double tq);

/* ---------------------------------------------------------------- */
/* Case 1: sphere                                                   */
/* ---------------------------------------------------------------- */

enum { FT_VAL_SPHERE_RE = 4, FT_VAL_GRIDS = 3, FT_VAL_LINE = 512 };

typedef struct {
    int n_re;
    double re[FT_VAL_SPHERE_RE];
    int n_grids;
    int grid[FT_VAL_GRIDS]; /* points per side, coarse to fine */
    double box_D;           /* box side in diameters           */
    double cd[FT_VAL_SPHERE_RE][FT_VAL_GRIDS];
    double wake_D[FT_VAL_SPHERE_RE][FT_VAL_GRIDS]; /* recirculation length / D */
    double drift[FT_VAL_SPHERE_RE][FT_VAL_GRIDS];  /* |ΔC_D|/C_D over the last time unit */
    double cd_ref[FT_VAL_SPHERE_RE], wake_ref[FT_VAL_SPHERE_RE];
    double cd_extrap[FT_VAL_SPHERE_RE]; /* Richardson (3 grids), else NaN  */
    double cd_order[FT_VAL_SPHERE_RE];
    /* axial velocity u/U on the wake axis of the finest grid, x/D from
     * the sphere centre */
    int n_line;
    double line_x[FT_VAL_LINE];
    double line_u[FT_VAL_SPHERE_RE][FT_VAL_LINE];
    double seconds;
    ft_validate_checks checks;
} ft_validate_sphere_result;

ft_status ft_validate_sphere(const ft_validate_options *o, ft_validate_sphere_result *r,
                             ft_error *err);

/* ---------------------------------------------------------------- */
/* Case 2: impulsively started wing                                 */
/* ---------------------------------------------------------------- */

enum { FT_VAL_HIST = 1024 };

typedef struct {
    int grid[3];
    double box[3];      /* [R]                                       */
    double chord_cells; /* mean chord / Δx                            */
    double c_eta;       /* penalization constant used [R/U]           */
    double alpha_deg, re, aspect_ratio;
    int n;                  /* samples of the histories                   */
    double tc[FT_VAL_HIST]; /* t U / c̄                                    */
    double cl[FT_VAL_HIST], cd[FT_VAL_HIST];
    double peak_tc, peak_cl; /* the lift peak after the start transient    */
    double cl_late, cd_late; /* means over the last 25 % of the run        */
    double seconds;
    ft_validate_checks checks;
} ft_validate_wing_result;

ft_status ft_validate_impulsive_wing(const ft_validate_options *o, ft_validate_wing_result *r,
                                     ft_error *err);

/* ---------------------------------------------------------------- */
/* Cases 3 and 4: single hovering flapping wing                     */
/* ---------------------------------------------------------------- */

enum { FT_VAL_PHASES = 100, FT_VAL_ALPHAS = 4, FT_VAL_FREQS = 5 };

/* One flapping-wing run: cycle means of the last cycle and its histories
 * at FT_VAL_PHASES equispaced phases; lift = −F_z (body), drag = the
 * force component opposing the stroke velocity, power = −M_hinge · ω. */
typedef struct {
    double alpha_deg, freq_hz, re;
    int grid;
    double dx_R, dt_fixed; /* dt_fixed 0: adaptive (CFL)              */
    long steps;
    double lift_N, drag_N, power_W; /* CFD                           */
    double qs_lift_N, qs_drag_N, qs_power_W;
    double periodic_change; /* |L̄_last − L̄_previous| / |L̄_last|        */
    double phase[FT_VAL_PHASES];
    double L[FT_VAL_PHASES], D[FT_VAL_PHASES], P[FT_VAL_PHASES];
    double qs_L[FT_VAL_PHASES], qs_D[FT_VAL_PHASES], qs_P[FT_VAL_PHASES];
    double seconds;
} ft_validate_flap_run;

typedef struct {
    int n_alpha, n_freq;
    double alpha_deg[FT_VAL_ALPHAS], freq_hz[FT_VAL_FREQS];
    int grid_sweep; /* grid of the sweep      */
    ft_validate_flap_run sweep[FT_VAL_ALPHAS][FT_VAL_FREQS];
    double seconds;
    ft_validate_checks checks;
} ft_validate_hover_result;

ft_status ft_validate_hover(const ft_validate_options *o, ft_validate_hover_result *r,
                            ft_error *err);

typedef struct {
    double alpha_deg, freq_hz;
    int grid[FT_VAL_GRIDS];
    double dx[FT_VAL_GRIDS];
    ft_validate_flap_run space[FT_VAL_GRIDS]; /* coarse to fine         */
    double order_space, lift_extrap_space;    /* NaN if not monotone    */
    int grid_time;                            /* grid of the Δt study   */
    double cfl[FT_VAL_GRIDS];                 /* tip-speed CFL, large to small */
    ft_validate_flap_run time[FT_VAL_GRIDS];
    double order_time, lift_extrap_time;
    double seconds;
    ft_validate_checks checks;
} ft_validate_convergence_result;

ft_status ft_validate_convergence(const ft_validate_options *o, ft_validate_convergence_result *r,
                                  ft_error *err);

/* ---------------------------------------------------------------- */
/* Case 5: the insect at the QS-trimmed hover kinematics            */
/* ---------------------------------------------------------------- */

typedef struct {
    double phi_max_deg, phi_off_deg, beta_deg; /* QS trim                   */
    double qs_residual;                        /* max |normalised residual| of the QS trim   */
    double weight_N;
    double qs_F_N[3], qs_My_Nm; /* QS cycle means at the trim       */
    double cfd_F_N[3], cfd_M_Nm[3], cfd_power_W;
    double cfd_residual[6]; /* normalised trim residual of the CFD means */
    double vertical_ratio;  /* CFD −F̄_z / QS −F̄_z                         */
    int grid, cycles, periodic;
    double phase[FT_VAL_PHASES];
    double qs_Fz[FT_VAL_PHASES], cfd_Fz[FT_VAL_PHASES]; /* −F_z, total [N] */
    double seconds;
    ft_validate_checks checks;
} ft_validate_insect_result;

ft_status ft_validate_insect(const ft_validate_options *o, ft_validate_insect_result *r,
                             ft_error *err);

#ifdef __cplusplus
}
#endif
#endif
