/* flaptrim/couple.h — delta-airloads coupling of a high-fidelity model
 * (CFD, or any model behind the aerodynamic contract) with the QS trim
 * (docs/theory.md §11; the dissertation's section 6.4 and appendix B).
 *
 *   K_0 = trim(QS)
 *   repeat: L_HF = HF(K_k); delta_k(phase) = (L_HF - L_QS(K_k)) / (q_ref(K_k) S)
 *           per wing, wing-frame force (and moment / (q_ref S R));
 *           K_{k+1} = K_k + w (trim(QS + q_ref(K) S delta_k) - K_k)
 *   until the trim variables change by less than var_tol, the HF cycle
 *   means satisfy the trim equations (forces within force_tol W, moments
 *   within moment_tol W R) and the delta's relative L2 change is below
 *   delta_tol.
 */
#ifndef FLAPTRIM_COUPLE_H
#define FLAPTRIM_COUPLE_H

#include "flaptrim/aero.h"
#include "flaptrim/qs.h"
#include "flaptrim/trim.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    FT_QREF_CYCLE = 0,   /* q_ref = 1/2 rho U_ref^2, U_ref = 2 Phi f R (default) */
    FT_QREF_INSTANT,     /* the QS strip dynamic pressure at 75 % span, floored */
    FT_QREF_COUNT
} ft_qref_mode;

const char *ft_qref_mode_name(ft_qref_mode m);

/* Delta coefficients of one coupling iteration at n phases: per wing,
 * dC[wing][(i * 6) + c], c = 0..2 force (F_W / (q S)), 3..5 moment about
 * the hinge (M_W / (q S R)); and the body's, dB[(i * 6) + c], body frame,
 * force and moment about the CG over the cycle q_ref (the trim balances
 * every load, so what the high-fidelity model puts on the body — the
 * wings' flow meeting it — is corrected too). */
typedef struct {
    int n;
    double *phase;
    double *dC[FT_NWINGS];
    double *dB;
    ft_qref_mode qref;
    double q_floor; /* fraction of the cycle q_ref below which q is floored */
} ft_delta;

ft_status ft_delta_create(int n, ft_delta **out, ft_error *err);
void ft_delta_destroy(ft_delta **d);

/* delta = (hf - qs) / q: hf and qs evaluated at the same kinematics and
 * the same phases (FT_EINVAL otherwise). */
ft_status ft_delta_compute(const ft_vehicle *veh, const ft_flight *flight,
                           const ft_kinematics *kin, const ft_cycle_loads *hf,
                           const ft_cycle_loads *qs, ft_delta *delta, ft_error *err);

/* Relative L2 change ||a - b|| / ||b|| over both wings, the body and all
 * components (0 when both vanish). */
double ft_delta_relative_change(const ft_delta *a, const ft_delta *b);

/* dst = src at dst->phase (periodic linear interpolation, as the QS +
 * delta model reads it); dst keeps its phases, takes src's q mode. */
ft_status ft_delta_resample(const ft_delta *src, ft_delta *dst, ft_error *err);

/* The QS model with a fixed delta added: QS loads + q(K) S delta(phase)
 * (periodic linear interpolation onto the caller's phases). The model
 * keeps pointers to `qs` and `delta`, which must outlive it. */
ft_status ft_qs_delta_create(ft_aero_model *qs, const ft_delta *delta, ft_aero_model **out,
                             ft_error *err);

enum { FT_COUPLE_MAX_ITERATIONS = 64 }; /* most coupling iterations */

typedef struct {
    int max_iterations;   /* coupling iterations (default 8)               */
    double var_tol;       /* [rad] (default 0.05 deg)                      */
    double force_tol;     /* fraction of W (default 0.01)                  */
    double moment_tol;    /* fraction of W R (default 0.01)                */
    double delta_tol;     /* relative L2 change of delta (default 0.02)    */
    double relaxation;    /* w in (0, 1] (default 1)                       */
    ft_qref_mode qref;    /* (default cycle)                               */
    double q_floor;       /* instantaneous q floor, fraction (default 0.05) */
} ft_couple_options;

/* The defaults: the [coupling] loop rows of the key table, their one home (defined
 * in the case layer, src/case/module_defaults.c). */
void ft_couple_options_default(ft_couple_options *o);

/* What ft_couple_run needs of `o`: FT_OK, or FT_ERANGE / FT_EINVAL with the
 * field's case-file key in err->key. */
ft_status ft_couple_options_check(const ft_couple_options *o, ft_error *err);

/* Which high-fidelity model `flaptrim couple` uses. */
typedef enum {
    FT_HF_CFD = 0, /* the built-in Navier–Stokes solver ([cfd])                */
    FT_HF_QS,      /* a second QS model with other coefficients (for checks)   */
    FT_HF_EXTERNAL, /* a user's program run through files (flaptrim/external.h) */
    FT_HF_COUNT
} ft_hf_solver;

const char *ft_hf_solver_name(ft_hf_solver s);

enum { FT_COUPLING_COMMAND_MAX = 1024 };

/* [coupling] of a case file. */
typedef struct {
    ft_hf_solver solver;
    ft_coef_fit qs_fit;     /* fit of the FT_HF_QS model                    */
    ft_couple_options opt;
    /* FT_HF_EXTERNAL (docs/coupling.md): the command template with
     * {kinematics} {airloads} {dir} {iteration}, its time limit and the
     * phases per cycle written to the kinematics file (0: trim.samples). */
    char command[FT_COUPLING_COMMAND_MAX];
    double command_timeout; /* [s] (default 86400)                          */
    int external_samples;   /* (default 0)                                  */
    /* also the high-fidelity model's own trim Jacobian at the final
     * kinematics, by n perturbed HF runs (appendix A; default 0) */
    int hf_jacobian;
    double hf_jacobian_step; /* [rad] its forward-difference step: above the
                                HF model's noise (default 1 deg)           */
} ft_coupling_options;

/* The defaults: the [coupling] rows of the key table, their one home (defined
 * in the case layer, src/case/module_defaults.c). */
void ft_coupling_options_default(ft_coupling_options *o);

/* ft_couple_options_check and the rest of [coupling]: FT_OK, or FT_ERANGE /
 * FT_EINVAL with the field's case-file key in err->key. */
ft_status ft_coupling_options_check(const ft_coupling_options *o, ft_error *err);

/* One iteration's record. */
typedef struct {
    int iteration;                  /* 0, 1, ...                          */
    int n;                          /* unknowns                           */
    double x[FT_TRIM_MAX_UNKNOWNS]; /* kinematics K_k (trim variables)    */
    double qs_trim_residual;        /* of the QS(+delta) trim giving K_k  */
    ft_mean_loads hf_mean;          /* HF cycle means at K_k              */
    double hf_residual[6];          /* normalised trim residual of them   */
    double hf_residual_norm;        /* max over the trimmed equations     */
    double delta_norm;              /* ||delta_k||                        */
    double delta_change;            /* relative change from delta_{k-1}   */
    double variable_change;         /* max |K_k - K_{k-1}| [rad]          */
    double hf_seconds;              /* wall time of the HF evaluation     */
} ft_couple_iteration;

/* Called after every high-fidelity evaluation, with the loads and delta of
 * that iteration (for writing iter_K/ files; may be NULL). Returning
 * non-FT_OK stops the coupling with that status. `hf_cached`: the
 * evaluation was not run but supplied by `cache` below. */
typedef ft_status (*ft_couple_observer)(void *ctx, const ft_couple_iteration *it,
                                        const ft_kinematics *kin, const ft_cycle_loads *hf,
                                        const ft_cycle_loads *qs, const ft_delta *delta,
                                        ft_error *err);

/* Where iteration k starts: K_k (the trim variables live in `kinematics`
 * and, for body pitch, `flight`) and the residual of the trim that gave it. */
typedef struct {
    ft_kinematics kinematics;
    ft_flight flight;
    double qs_trim_residual;
} ft_couple_start;

/* Called at the start of every iteration, before its high-fidelity run,
 * with `start` as this run computed it. For a resumed run (docs/cli.md,
 * "couple --resume") the cache may replace *start by what an earlier,
 * interrupted run recorded for iteration k, when that agrees with it (to
 * round-off), so that the loop continues with that run's numbers bit for
 * bit; and it may supply that run's finished HF evaluation: fill `hf`
 * (wing-frame F_W, M_W and body loads at hf->phase) and return 1. Return 0
 * to have the HF model run at *start. */
typedef int (*ft_couple_cache)(void *ctx, int k, ft_couple_start *start, ft_cycle_loads *hf);

typedef struct {
    ft_status status;              /* FT_OK when converged               */
    int converged, iterations;
    ft_couple_iteration history[FT_COUPLE_MAX_ITERATIONS];
    ft_trim_result trim;           /* the final QS + delta trim          */
    ft_kinematics kinematics;      /* final kinematics                   */
    ft_flight flight;
    ft_mean_loads hf_mean;         /* HF means at the final kinematics   */
    double hf_seconds;             /* total HF wall time                 */
    char why[512];
} ft_couple_result;

/* Run the coupling. `qs` is the reduced model (its options define the
 * QS); `hf` any model behind the contract. */
ft_status ft_couple_run(ft_aero_model *qs, ft_aero_model *hf, const ft_vehicle *veh,
                        const ft_flight *flight, const ft_kinematics *guess,
                        const ft_trim_options *trim_opt, const ft_couple_options *opt,
                        ft_couple_observer observer, ft_couple_cache cache, void *ctx,
                        ft_couple_result *result, ft_error *err);

/* ft_couple_run for continuation (a coupled sweep): the first trim is of
 * QS + delta0 (resampled onto the trim's phases) instead of QS alone, so a
 * neighbouring condition's correction carries over (NULL: QS alone), and
 * the last delta is copied into delta_out (resampled onto its phases;
 * NULL: not wanted). */
ft_status ft_couple_continue(ft_aero_model *qs, ft_aero_model *hf, const ft_vehicle *veh,
                             const ft_flight *flight, const ft_kinematics *guess,
                             const ft_trim_options *trim_opt, const ft_couple_options *opt,
                             const ft_delta *delta0, ft_delta *delta_out,
                             ft_couple_observer observer, ft_couple_cache cache, void *ctx,
                             ft_couple_result *result, ft_error *err);

#ifdef __cplusplus
}
#endif
#endif
