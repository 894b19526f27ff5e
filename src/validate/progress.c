/* Progress and ETA bookkeeping of the validation cases, and the
 * penalization rule they share (validate/internal.h). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "validate/internal.h"

double ft_val_wall(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void ft_val_case_begin(ft_val_case *c, const ft_validate_options *o, const char *name, int runs,
                       double total_work)
{
    memset(c, 0, sizeof *c);
    c->opt = o;
    c->case_name = name;
    c->runs = runs;
    c->total_work = total_work > 0.0 ? total_work : 1.0;
    c->t0 = ft_val_wall();
}

void ft_val_case_run(ft_val_case *c, int run, double work, const char *fmt, ...)
{
    c->run = run;
    c->run_work = work;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(c->label, sizeof c->label, fmt, ap);
    va_end(ap);
    ft_val_case_step(c, 0.0, 1.0, 0);
}

double ft_val_case_elapsed(const ft_val_case *c) { return ft_val_wall() - c->t0; }

/* f = (work done + work of this run × t/t_end) / total, ETA = elapsed (1 − f)/f. */
void ft_val_case_step(ft_val_case *c, double t, double t_end, long steps)
{
    if (!c->opt || !c->opt->progress)
        return;
    double now = ft_val_wall();
    if (steps > 0 && now - c->last_call < 0.2 && t < t_end)
        return; /* the callback rate-limits further; this keeps it cheap */
    c->last_call = now;
    double f = (c->done_work + c->run_work * (t_end > 0.0 ? t / t_end : 0.0)) / c->total_work;
    /* the rate of this process: work done here, not by the runs resumed */
    double here = f - c->resumed_work / c->total_work;
    double el = now - c->t0;
    ft_validate_progress p = {c->case_name,
                              c->label,
                              c->run,
                              c->runs,
                              t,
                              t_end,
                              steps,
                              el,
                              here > 1e-6 ? el * (1.0 - fmin(f, 1.0)) / here : NAN,
                              NULL};
    c->opt->progress(c->opt->progress_ctx, &p);
}

void ft_val_case_resumed(ft_val_case *c, double t, double t_end, const char *notice)
{
    c->resumed_work += c->run_work * (t_end > 0.0 ? fmin(t / t_end, 1.0) : 1.0);
    if (!c->opt || !c->opt->progress)
        return;
    ft_validate_progress p = {c->case_name, c->label, c->run, c->runs, t,     t_end,
                              0,            ft_val_wall() - c->t0,     NAN,    notice};
    c->opt->progress(c->opt->progress_ctx, &p);
}

void ft_val_case_run_done(ft_val_case *c) { c->done_work += c->run_work; }

/* C_η = min((K Δx)²/ν, K Δx/U), K = 0.2. */
double ft_val_c_eta(double dx, double nu, double u)
{
    const double K = 0.2;
    return fmin(K * K * dx * dx / nu, K * dx / u);
}
