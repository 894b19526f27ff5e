/* flaptrim/cfd_model.h — the Navier–Stokes solver as an aerodynamic model
 * (the contract of flaptrim/aero.h), so trim and coupling can use it
 * without knowing what it is (docs/theory.md §9).
 *
 * One evaluation: set up the box (body axes, CG at `origin`, wings and
 * body as penalized parts), impose the free stream -V_B seen by the body,
 * run cycle after cycle until the cycle-mean loads change by less than
 * `periodic_tol` between cycles (at least `min_cycles`, at most
 * `max_cycles`), and return the last cycle resampled (periodic linear
 * interpolation in time) onto the phases the caller asks for. Units inside:
 * length R, time 1/f, velocity R f, density rho; loads are returned in SI.
 */
#ifndef FLAPTRIM_CFD_MODEL_H
#define FLAPTRIM_CFD_MODEL_H

#include <stdint.h>

#include "flaptrim/aero.h"
#include "flaptrim/ns.h"

#ifdef __cplusplus
extern "C" {
#endif

enum {
    FT_CFD_PATH_MAX = 1024,        /* checkpoint and field paths           */
    FT_CFD_FIELD_PHASES_MAX = 16,  /* phases of field output per cycle     */
    FT_CFD_INFLOW_PLANES_MAX = 4   /* inflow-ratio planes                  */
};

/* Called after every step (may be NULL). */
typedef struct {
    int cycle;          /* 0-based cycle in progress      */
    double phase;       /* t f within the cycle           */
    double t;           /* solver time [1/f]              */
    double dt, cfl;
    long steps;
    double lift_N;      /* instantaneous total -Fz [N]    */
    double seconds;     /* wall time so far               */
    double eta_seconds; /* estimate to max_cycles         */
    const char *notice; /* non-NULL once: a message for the user (which
                           checkpoint a resumed run started from)   */
    const char *setup;  /* non-NULL on an evaluation's first step:
                           which box and why (ft_cfd_run.symmetry)  */
} ft_cfd_progress_info;

/* How an evaluation began (ft_cfd_run.start). */
typedef enum {
    FT_CFD_START_COLD = 0, /* fluid at rest (or the free stream)            */
    FT_CFD_START_WARM,     /* another run's flow field (warm_start, case b)  */
    FT_CFD_START_RESUMED   /* this run's own checkpoint (resume, or case a)  */
} ft_cfd_start;

/* "cold", "warm", "resumed". */
const char *ft_cfd_start_name(ft_cfd_start s);

/* Mirror symmetry about the body x–z plane (ft_cfd_options.symmetry,
 * docs/theory.md §9, "The half box"). AUTO solves a mirror-symmetric
 * evaluation (no turn rates p, r, no sideslip, the two wings' kinematics
 * identical, the body on the plane, the CG on the box's centre plane, an
 * even ny, the right wing clear of the plane, one process, no field
 * output) on the half box y >= 0 with the right wing and half the body,
 * the left wing's loads by reflection (F_y, M_x, M_z reversed), at about
 * half the cost; anything else on the full box. NONE: always the full box. */
typedef enum {
    FT_CFD_SYMMETRY_AUTO = 0,
    FT_CFD_SYMMETRY_NONE,
    FT_CFD_SYMMETRY_COUNT
} ft_cfd_symmetry;

/* "auto", "none" (NULL for anything else). */
const char *ft_cfd_symmetry_name(ft_cfd_symmetry s);

typedef void (*ft_cfd_progress_fn)(void *ctx, const ft_cfd_progress_info *p);

typedef struct {
    /* The box (flaptrim/cfd_domain.h, docs/theory.md §9): n 0 0 0 takes
     * the grid from points_per_chord, box 0 0 0 the box from the swept
     * volume of each evaluation's kinematics with `clearance` to the
     * sponge (the defaults); given values are used as they are, and an
     * evaluation whose swept volume reaches into the sponge fails. */
    int n[3];              /* grid points (default 0 0 0: automatic)            */
    double box[3];         /* box lengths [R] (default 0 0 0: automatic)        */
    double origin[3];      /* CG position [R]; negative: the swept volume in
                              the middle of an automatic box, the CG at the
                              centre of a given one                            */
    double points_per_chord; /* c̄/Δx of an automatic grid (default 6.5)       */
    double clearance;      /* swept volume to sponge [R] (default 1.5)          */
    double c_eta;          /* penalization constant [1/f] (2e-3), used as
                              given only when leak = 0                      */
    double leak;           /* > 0 (default 0.01): C_eta from the plate's leak
                              at each grid (ft_cfd_apply_leak,
                              flaptrim/cfd_domain.h), overriding c_eta;
                              0: c_eta as given                             */
    double cfl;            /* (default 0.2)                                     */
    ft_ns_scheme scheme;   /* time scheme (ft_ns_options.scheme; default RK3_SPLIT) */
    ft_ns_precision precision; /* fields and FFTs (ft_ns_options.precision;
                              default DOUBLE)                                  */
    ft_cfd_symmetry symmetry; /* half box when symmetric (default AUTO)         */
    double thickness;      /* wing thickness [R]; 0: mask_thickness grid spacings */
    double smoothing;      /* mask edge half-width [R]; 0: mask_smoothing ones   */
    double mask_thickness; /* plate thickness in grid spacings (default 1)      */
    double mask_smoothing; /* edge half-width in grid spacings (default 0.5)    */
    double sponge;         /* sponge layer thickness [R] (default 0.3)          */
    double c_sponge;       /* sponge time constant [1/f] (default 0.05)         */
    int min_cycles;        /* (default 2)                                       */
    int max_cycles;        /* (default 4)                                       */
    double periodic_tol;   /* relative change of cycle means (default 0.01)     */
    int body;              /* include the body as a solid part (default 1)      */
    int threads;           /* (default 1)                                       */
    /* FFTW planning (ft_ns_options.fft_effort; default FT_NS_FFT_ESTIMATE):
     * MEASURE plans take seconds to a minute once per evaluation and make
     * a 256^3 step ~5x faster (docs/performance.md), but may differ from
     * process to process, so a resumed run then repeats the interrupted
     * one to round-off instead of bit for bit. Not part of the checkpoint
     * identity. */
    ft_ns_fft_effort fft_effort;
    size_t memory_limit;   /* bytes; 0: no limit                                */
    /* MPI (docs/theory.md §12): the communicator over which every
     * evaluation's solver splits the grid (ft_ns_options.comm; borrowed,
     * it must outlive the model), or NULL (default): one process. Every
     * rank creates the model with the same options and evaluates it with
     * the same inputs; evaluations are then collective, rank 0 alone
     * writes checkpoints and fields, every rank gets the same loads and
     * run arrays and the same status. Not part of the checkpoint
     * identity: a checkpoint written on one rank count resumes on
     * another (agreeing to round-off). */
    const ft_ns_comm *comm;
    ft_cfd_progress_fn progress;
    void *progress_ctx;

    /* Checkpoints and resuming (docs/cli.md, "Checkpoints and --resume").
     * A checkpoint holds the solver state and this run's own arrays (the
     * loads of every step, cycle means, span loads, counters); it is written
     * atomically (the previous one kept as PATH.prev) at the end of every
     * cycle, every checkpoint_every steps, and when the run is stopped. A
     * diverged run writes none: the last good one stays. A run resumed from
     * a checkpoint repeats the uninterrupted run bit for bit at the same
     * thread count (docs/theory.md §9). */
    char checkpoint_path[FT_CFD_PATH_MAX]; /* "": no checkpoints           */
    int checkpoint_every;  /* steps between checkpoints (0: cycle ends only) */
    int resume;            /* start from checkpoint_path, or PATH.prev when
                              PATH is missing or damaged                   */
    /* Warm starts (docs/theory.md §9, "Warm starts"): without `resume`,
     * an evaluation first looks at checkpoint_path (or PATH.prev when PATH
     * is missing or damaged). (a) A checkpoint of this very run (same
     * identity) is resumed, as `resume` would, so that an interrupted
     * coupled trim does not repeat the run that was in flight and a
     * finished run is not run again (one with more cycles than max_cycles
 * is used as in b). (b) A checkpoint of another run on
     * the same grid and box (other kinematics, flight speed, viscosity ...)
     * gives its velocity field as the initial condition: time 0, empty run
     * arrays, a start step, the box-mean velocity set to this run's free
     * stream; the run then needs warm_min_cycles (instead of min_cycles)
     * before periodicity is judged. (c) Otherwise the run starts from rest.
     * The checkpoints this run writes replace the one it started from. */
    int warm_start;        /* (default 1)                                  */
    int warm_min_cycles;   /* (default 2; >= 1, at most max_cycles are run;
                              periodicity compares two cycles, so a run
                              stops after 2 cycles at the earliest, or at
                              max_cycles)                                  */
    uint64_t case_hash;    /* identity of the case (ft_case_run_hash); the
                              model mixes in its own inputs, and refuses a
                              checkpoint of anything else                  */
    int stop_after_steps;  /* > 0: stop as if interrupted once the run has
                              taken this many steps in all (testing)       */
    /* Polled between steps (may be NULL): nonzero asks the run to write a
     * checkpoint and return FT_EINTERRUPT (the CLI's callback reads the
     * flag its SIGINT/SIGTERM handler sets). */
    int (*stop_requested)(void *ctx);
    void *stop_ctx;

    /* Flow fields at chosen phases of the last cycle (docs/theory.md §9):
     * velocity, vorticity, pressure, Q and the masks as HDF5 + XDMF in
     * fields_dir, and the inflow ratio on planes parallel to the stroke
     * plane. The last cycle is only known once it ends, so every cycle that
     * may be the last (from cycle min_cycles on) writes its frames into
     * fields_dir + ".partial", which replaces fields_dir when the run ends. */
    char fields_dir[FT_CFD_PATH_MAX];      /* "": no fields                */
    int n_field_phases;
    double field_phases[FT_CFD_FIELD_PHASES_MAX]; /* t f mod 1, in [0, 1)  */
    int n_inflow_planes;
    double inflow_planes[FT_CFD_INFLOW_PLANES_MAX]; /* distance below the
                              hinges along the stroke-plane normal [R]
                              (default one plane at 0.5)                   */
} ft_cfd_options;

/* The defaults: the [cfd] rows of the key table, their one home (defined
 * in the case layer, src/case/module_defaults.c). */
void ft_cfd_options_default(ft_cfd_options *o);

/* What ft_cfd_create needs of `o` (the solver checks its own options
 * again): FT_OK, or FT_ERANGE / FT_EINVAL with the field's case-file key
 * ("a|b" for a rule across two) in err->key. */
ft_status ft_cfd_options_check(const ft_cfd_options *o, ft_error *err);

/* The CFD model; ft_aero_evaluate runs the solver. `opt` is required
 * (FT_EINVAL for NULL). */
ft_status ft_cfd_create(const ft_cfd_options *opt, ft_aero_model **out, ft_error *err);

/* What the last evaluation did, for reports: every step's loads (SI, body
 * frame; wing moments about the hinges, body moments about the CG), the
 * cycle means, and the cost. Owned by the model, valid until the next
 * evaluation. NULL if `m` is not a CFD model or has not run. */
typedef struct {
    long steps;
    double *t;                 /* [s], per step                          */
    double *F[3], *M[3];       /* [part][step*3 + k]: parts right, left, body */
    double *P[2];              /* wing power [W] per step                */
    int cycles;                /* completed cycles                       */
    double *cycle_mean;        /* [cycle*7 + k]: total Fx Fy Fz Mx My Mz about the CG, P [SI] */
    int periodic;              /* stopped because the means converged    */
    /* spanwise distributions of the last cycle at phases k / span_phases:
     * span_F[((k * 2 + wing) * span_bins + j) * 3 + c] force per unit span
     * [N/m] (body axes), span_P[(k * 2 + wing) * span_bins + j] power per
     * unit span [W/m], strip centres span_r[j] [m] from the hinge
     * (penalization part of the loads, docs/theory.md §9) */
    int span_phases, span_bins;
    double *span_r, *span_F, *span_P;
    /* their pressure/viscous split (docs/theory.md §9, "Pressure and
     * viscous loads"; surface stresses on the outer edge of the smoothed
     * plate, whose sum also holds the unsteady part the penalization
     * strips leave out), same phases and strips, per unit span:
     * split_F[((k * 2 + wing) * span_bins + j) * 6 + c]: c = 0..2 the
     * pressure force, 3..5 the viscous force [N/m] (body axes);
     * split_P[((k * 2 + wing) * span_bins + j) * 2 + {0, 1}]: pressure and
     * viscous power [W/m] */
    double *split_F, *split_P;
    double wall_seconds;       /* this run's, resumed parts included      */
    int resumed;               /* started from a checkpoint               */
    double resumed_t;          /* at this solver time [1/f]               */
    ft_cfd_start start;        /* how this evaluation began               */
    int warm;                  /* the run's initial flow field was another
                                  run's (kept through a resume of it)     */
    int cycles_run;            /* cycles this evaluation completed (cycles
                                  minus those of the resumed checkpoint) */
    int field_frames;          /* frames written per field series         */
    /* the box this evaluation used (flaptrim/cfd_domain.h): the CG in the
     * box [R], the gap from the swept volume to the sponge's inner edge
     * per axis and face (low, high) [R] and its least value, and the
     * distance to the periodic images per axis [R] */
    double origin[3], clearance[3][2], min_clearance, image_gap[3];
    int half_box;              /* solved on the half box (symmetry)       */
    ft_ns_precision precision; /* of the solver's fields ([cfd] precision) */
    /* the set-up a load is a result of (docs/validation.md): the C_η run
     * (from leak when opt.leak > 0) and the leak it gives
     * (ft_cfd_leak_estimate), the scheme, the sponge [R] and its constant */
    double c_eta, leak, sponge, c_sponge;
    ft_ns_scheme scheme;
    char symmetry[320];        /* which box and why, for the user         */
    ft_ns_grid_info grid;
    ft_ns_stats stats;
} ft_cfd_run;

const ft_cfd_run *ft_cfd_last_run(const ft_aero_model *m);

#ifdef __cplusplus
}
#endif
#endif
