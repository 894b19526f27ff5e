/* validate/internal.h — private: what the validation cases share
 * (progress and ETA bookkeeping, the penalization rule, the single
 * flapping-wing run of cases 3 and 4). */
#ifndef FT_VALIDATE_INTERNAL_H
#define FT_VALIDATE_INTERNAL_H

#include <stdint.h>
#include <string.h>

#include "flaptrim/ns.h"
#include "flaptrim/validate.h"

/* Progress of one case: runs with estimated work (grid points × steps),
 * so the ETA of the case is elapsed (1 − f)/f with f the work done. */
typedef struct {
    const ft_validate_options *opt;
    const char *case_name;
    char label[64];
    int run, runs;
    double total_work, done_work, run_work;
    double t0;        /* wall clock at the case start [s] */
    double last_call; /* wall clock of the last callback  */
    double resumed_work; /* work done by earlier processes (resumed runs) */
    long steps_here;     /* solver steps this process took (stop_after_steps) */
} ft_val_case;

double ft_val_wall(void);
void ft_val_case_begin(ft_val_case *c, const ft_validate_options *o, const char *name, int runs,
                       double total_work);
/* Start run `run` with estimated work `work` and a label (printf). */
void ft_val_case_run(ft_val_case *c, int run, double work, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
/* After each step of the current run. */
void ft_val_case_step(ft_val_case *c, double t, double t_end, long steps);
void ft_val_case_run_done(ft_val_case *c);
/* The current run was resumed at t of t_end (t = t_end: read back whole);
 * `notice` goes to the progress callback once. */
void ft_val_case_resumed(ft_val_case *c, double t, double t_end, const char *notice);
double ft_val_case_elapsed(const ft_val_case *c);

/* Each case plans its runs per level in a const table with one entry per
 * level, indexed by ft_validate_level (smoke, quick, full).
 * FT_VAL_PLAN_OF(table, level, plan): *plan = table[level], or a zeroed
 * plan (no runs) for a level outside the table. */
enum { FT_VAL_LEVELS = FT_VALIDATE_FULL + 1 };
#define FT_VAL_PLAN_OF(table, level, plan)                                                         \
    do {                                                                                           \
        memset((plan), 0, sizeof *(plan));                                                         \
        if ((unsigned)(level) < FT_VAL_LEVELS)                                                     \
            *(plan) = (table)[(level)];                                                            \
    } while (0)

/* FT_EINVAL when the options cannot be run (c_eta_scale not > 0). */
ft_status ft_val_options_check(const ft_validate_options *o, ft_error *err);

/* Penalization constant of every case (docs/validation.md): the
 * penalization layer √(ν C_η) a fixed fraction K of the cell where the
 * flow is viscous enough, and C_η U/Δx = K where it is not, K = 0.2:
 *   C_η = min((K Δx)²/ν, K Δx/U). */
double ft_val_c_eta(double dx, double nu, double u);

/* One run of the single flapping wing of cases 3 and 4: the blowfly
 * planform of dissertation §4.3/5.1 (R = 3 mm, root offset 0.75 mm,
 * AR 2.7, pitch axis at the leading edge), φ_max = 60°, β = 0, hover. */
typedef struct {
    double alpha_deg, freq_hz;
    int n;          /* grid points per side of the cubic box            */
    double box;     /* box side [R]                                     */
    double cfl;     /* adaptive per-component CFL (dt_fixed = 0)        */
    double cfl_tip; /* > 0: fixed Δt = cfl_tip Δx / U_tip               */
    int cycles;
} ft_val_flap_setup;

double ft_val_flap_work(const ft_val_flap_setup *s);
ft_status ft_val_flap_run(ft_val_case *vc, const ft_val_flap_setup *s, ft_validate_flap_run *out,
                          ft_error *err);

/* ---- checkpoints and progressive histories (runstore.c) -------------- */

enum { FT_VAL_COLS = 8, FT_VAL_PATH = 1024 };

/* A run's history: n rows of m columns, kept column by column. */
typedef struct {
    int m;
    const char *header; /* CSV header line (no newline)    */
    long n, cap;
    double *col[FT_VAL_COLS];
} ft_val_series;

ft_status ft_val_series_push(ft_val_series *s, const double *row, ft_error *err);
void ft_val_series_free(ft_val_series *s);

/* Identity of a run for its checkpoint: a tag and the numbers that
 * define it, mixed with the solver options that shape its state. */
uint64_t ft_val_run_hash(const char *tag, const ft_ns_options *so, const double *v, size_t n);

/* The files of one run (flaptrim/validate.h, run_dir): RUN_DIR/NAME/
 * checkpoint.h5 and history.csv. `extra` (n_extra doubles, the caller's)
 * are the run's results beyond its history, kept in the checkpoint of a
 * finished run. With no run_dir every call is a no-op but the stop. */
typedef struct {
    ft_val_case *vc;
    char ckpt[FT_VAL_PATH], hist[FT_VAL_PATH]; /* "" : no files          */
    char from[FT_VAL_PATH + 8]; /* the checkpoint a load read (PATH or PATH.prev) */
    uint64_t hash;
    long steps;      /* steps of the run, resumed ones included */
    long hist_step;  /* step of the last history write          */
    int every;       /* steps between checkpoints               */
    double *extra;
    size_t n_extra;
} ft_val_store;

/* How a run is set up and named, for ft_val_store_begin. */
typedef struct {
    const char *name; /* RUN_DIR/NAME                                   */
    uint64_t hash;    /* ft_val_run_hash                                */
    double *extra;    /* results beyond the history (may be NULL)       */
    size_t n_extra;
    const ft_ns_options *so;
    /* the run's solid parts into s (part id of the loads in *id) */
    ft_status (*add_parts)(ft_ns_solver *s, void *ctx, int *id, ft_error *err);
    void *ctx;
    double t_end;     /* solver time at the run's end                   */
    const char *unit; /* the time the notices print: solver time / scale */
    double scale;
} ft_val_run;

/* The start of a run: its files opened, its checkpoint read when resuming
 * (the history into ser, the results into extra, the steps into
 * st->steps) and, unless the run is finished (*finished = 1, *s NULL:
 * everything is in ser and extra), the solver created with its parts
 * and, from that checkpoint, its state; a resumed or finished run is
 * announced to the progress callback. */
ft_status ft_val_store_begin(ft_val_store *st, ft_val_case *vc, const ft_val_run *run,
                             ft_val_series *ser, ft_ns_solver **s, int *id, int *finished,
                             ft_error *err);

/* ft_val_run.add_parts for one ft_cfd_wing (ctx). */
ft_status ft_val_add_wing(ft_ns_solver *s, void *ctx, int *id, ft_error *err);

enum { FT_VAL_AT_SAMPLE = 1, FT_VAL_AT_CYCLE = 2 };
/* After each step, the series updated: the history at a sample, a cycle
 * end or every 50 steps; a checkpoint at a cycle end, every `every`
 * steps and on a stop, which then returns FT_EINTERRUPT. */
ft_status ft_val_store_step(ft_val_store *st, ft_ns_solver *s, const ft_val_series *ser,
                            unsigned at, ft_error *err);
/* The run is over: the full history, and a checkpoint of the results
 * (series and extra, no solver state). */
ft_status ft_val_store_finish(ft_val_store *st, const ft_val_series *ser, ft_error *err);

#endif
