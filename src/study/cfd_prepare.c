/* A case's [cfd] made ready for runs under a directory (flaptrim/study.h,
 * ft_study_cfd_prepare). */
#include "study/internal.h"

#include <math.h>
#include <stdio.h>
#include <unistd.h>

#include "flaptrim/cfd_domain.h"
#include "flaptrim/cfd_levels.h"

/* Physical memory, for refusing runs that cannot fit (0 if unknown). */
static double physical_bytes(void)
{
    long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGESIZE);
    return pages > 0 && size > 0 ? (double)pages * (double)size : 0.0;
}

/* Box, grid, resolution and memory before the run (for an automatic box,
 * the one the case's kinematics need; each evaluation plans its own and
 * says so); refuse what cannot fit, and a box whose sponge reaches the
 * swept volume. */
static ft_status plan_run(const ft_case *c, const ft_vehicle *v, const ft_kinematics *k,
                          ft_cfd_options *o, const ft_study_hooks *h, ft_error *err)
{
    ft_cfd_options r;
    ft_cfd_clearance cl;
    /* levels: the coarsest grid a multiple that refines to integers */
    const ft_cfd_levels_options *lv = &c->cfd_levels;
    ft_status st = ft_cfd_domain_resolve(o, v, k, ft_cfd_levels_grid_multiple(lv), &r, &cl, err);
    if (st != FT_OK)
        return st;
    /* the memory of the finest level, which runs alone */
    double fine = lv->levels > 1 ? pow(lv->ratio, lv->levels - 1) : 1.0;
    ft_ns_options so;
    ft_ns_options_default(&so);
    for (int a = 0; a < 3; a++) {
        so.n[a] = (int)lround(r.n[a] * fine);
        so.length[a] = r.box[a];
    }
    if (lv->levels > 1)
        ft_study_say(h, FT_STUDY_PROGRESS,
                     "cfd: %d grid levels refined by %g, C_eta by the %s rule; the finest is %d "
                     "x %d x %d",
                     lv->levels, lv->ratio, ft_eta_rule_name(lv->eta_rule), so.n[0], so.n[1],
                     so.n[2]);
    size_t bytes = 0;
    if ((st = ft_ns_memory_estimate(&so, &bytes, err)) != FT_OK)
        return st;
    double ram = physical_bytes(), cbar = v->wing.mean_chord / v->wing.spec.length;
    const double dx0 = ft_cfd_grid_dx(&r); /* the coarsest level's */
    char line[512];
    ft_cfd_domain_describe(&r, &cl, cbar, line, sizeof line);
    ft_study_say(h, FT_STUDY_PROGRESS, "cfd: %s%s; %.0f MiB", o->box[0] == 0.0 ? "automatic " : "",
                 line, (double)bytes / 1048576.0);
    if (cl.min_gap < o->clearance)
        ft_study_say(h, FT_STUDY_PROGRESS,
                     "cfd: warning: the swept volume %s %.3g R %s the sponge at the %s %c face, "
                     "less than cfd.clearance = %.3g R: the loads may depend on the box "
                     "(docs/validation.md, \"Box independence\")",
                     cl.min_gap < 0.0 ? "reaches" : "comes", fabs(cl.min_gap),
                     cl.min_gap < 0.0 ? "into" : "from", cl.min_side ? "high" : "low",
                     "xyz"[cl.min_axis], o->clearance);
    if (ft_cfd_placement_sensitive(cbar, dx0))
        ft_study_say(h, FT_STUDY_PROGRESS,
                     "cfd: warning: c/dx = %.2f on %s, below %g, where the loads depend by "
                     "more than 1 %% on where the vehicle sits between grid nodes (the hover "
                     "lift by 37 %% at c/dx 3.5; docs/validation.md, \"Where the grid sits\"); "
                     "no error bar contains that",
                     cbar / dx0, lv->levels > 1 ? "the coarsest level" : "this grid",
                     FT_CFD_PLACEMENT_PPC);
    /* the plate's leak (theory.md §9): on the coarsest grid and, with
     * levels, the finest, whose C_eta follows the rule */
    ft_cfd_apply_leak(&r, v, k, c->flight.speed);
    double ce1 = 0.0, leak = ft_cfd_leak_estimate(&r, v, k, c->flight.speed, &ce1);
    char fine_note[160] = "";
    if (lv->levels > 1) {
        ft_cfd_options rf = r;
        for (int a = 0; a < 3; a++)
            rf.n[a] = so.n[a];
        rf.c_eta = ft_cfd_level_c_eta(lv, r.c_eta, dx0, dx0 / fine);
        rf.leak = 0.0; /* the rule's C_eta from the coarsest level's */
        snprintf(fine_note, sizeof fine_note, "; the finest level (C_eta %.3g T) %.2g %%", rf.c_eta,
                 100.0 * ft_cfd_leak_estimate(&rf, v, k, c->flight.speed, NULL));
    }
    ft_study_say(h, FT_STUDY_PROGRESS,
                 "cfd: the penalized plate leaks about %.2g %% of the wing speed at r2 (C_eta %.3g "
                 "T%s, plate %.3g R; w/U ~ C_eta U dC_p/2t, docs/theory.md 9)%s",
                 100.0 * leak, r.c_eta, r.leak > 0.0 ? " from cfd.leak" : "",
                 ft_cfd_plate_thickness(&r, dx0), fine_note);
    if (leak > 0.02)
        ft_study_say(h, FT_STUDY_PROGRESS,
                     "cfd: warning: a leak above 2 %% lowers the lift by several %% "
                     "(docs/validation.md, \"Wing mask variants\"); without cfd.c_eta the "
                     "default cfd.leak = 0.01 (here C_eta %.2g T) keeps it at 1 %% (with scheme = "
                     "rk3_split, the default, for a step not bound by 0.9 C_eta)",
                     ce1);
    if (ram > 0.0 && (double)bytes > 0.8 * ram)
        /* the grid keys, by where they were set */
        return ft_case_blame(c, FT_ERANGE,
                             "cfd.nx|cfd.ny|cfd.nz|cfd.points_per_chord|cfd.box_x|cfd.box_y|"
                             "cfd.box_z",
                             err,
                             "the %d x %d x %d grid needs %.1f GiB but this machine has %.1f GiB "
                             "(at most 80 %% of it is used); use a coarser [cfd] grid",
                             r.n[0], r.n[1], r.n[2], (double)bytes / 1073741824.0,
                             ram / 1073741824.0);
    o->memory_limit = ram > 0.0 ? (size_t)(0.8 * ram) : 0;
    return FT_OK;
}

/* Checkpoint and field paths under the output directory: an empty
 * checkpoint_path is DIR/checkpoint.h5, a relative one is relative to
 * DIR; fields go to DIR/fields when field_phases are set. */
static ft_status place_run_files(ft_cfd_options *o, const char *dir, ft_error *err)
{
    char path[FT_PATH_MAX];
    const char *name = o->checkpoint_path[0] ? o->checkpoint_path : "checkpoint.h5";
    if (name[0] == '/' ? snprintf(path, sizeof path, "%s", name) >= (int)sizeof path
                       : ft_study_path(path, dir, name) != 0)
        return ft_error_set(err, FT_EINVAL, "checkpoint path too long");
    snprintf(o->checkpoint_path, sizeof o->checkpoint_path, "%s", path);
    o->fields_dir[0] = '\0';
    if (o->n_field_phases > 0 && ft_study_path(o->fields_dir, dir, "fields") != 0)
        return ft_error_set(err, FT_EINVAL, "output path too long");
    return FT_OK;
}

ft_status ft_study_cfd_prepare(ft_case *c, const ft_vehicle *v, const char *dir, int resume,
                               const ft_study_hooks *h, ft_error *err)
{
    ft_cfd_options *o = &c->cfd;
    o->progress = h ? h->cfd_progress : NULL;
    o->progress_ctx = h ? h->ctx : NULL;
    ft_status st = plan_run(c, v, &c->kinematics, o, h, err);
    if (st != FT_OK)
        return st;
    if (c->vehicle.wing.thickness > 0.0)
        o->thickness = c->vehicle.wing.thickness / c->vehicle.wing.length;
    /* the case's identity before the run paths are filled in */
    o->case_hash = ft_case_run_hash(c);
    if ((st = place_run_files(o, dir, err)) != FT_OK)
        return st;
    o->resume = resume;
    o->comm = h ? h->comm : NULL; /* the ranks of mpiexec, or NULL: one process */
    o->stop_requested = h ? h->stop_requested : NULL;
    o->stop_ctx = h ? h->ctx : NULL;
    char every[64] = "";
    if (o->checkpoint_every > 0)
        snprintf(every, sizeof every, " and every %d steps", o->checkpoint_every);
    if (h && h->stop_hint)
        ft_study_say(h, FT_STUDY_PROGRESS,
                     "cfd: checkpoints to %s at the end of every cycle%s; %s writes one and stops",
                     o->checkpoint_path, every, h->stop_hint);
    else
        ft_study_say(h, FT_STUDY_PROGRESS, "cfd: checkpoints to %s at the end of every cycle%s",
                     o->checkpoint_path, every);
    return FT_OK;
}
