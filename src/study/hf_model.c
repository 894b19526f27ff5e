/* The [coupling] solver as an aerodynamic model (flaptrim/study.h,
 * ft_study_hf_model_create), and the CFD model of a case. */
#include "study/internal.h"

#include <stdio.h>

#include "flaptrim/cfd_levels.h"
#include "flaptrim/external.h"
#include "flaptrim/qs.h"

ft_status ft_study_cfd_model_create(const ft_case *c, ft_aero_model **m, ft_error *err)
{
    if (c->cfd_levels.levels > 1)
        return ft_cfd_levels_create(&c->cfd, &c->cfd_levels, m, err);
    return ft_cfd_create(&c->cfd, m, err);
}

const ft_cfd_run *ft_study_cfd_run_of(const ft_aero_model *m)
{
    const ft_cfd_levels_result *r = ft_cfd_levels_last(m);
    return r ? r->run[r->levels - 1] : ft_cfd_last_run(m);
}

ft_status ft_study_hf_model_create(ft_case *c, const ft_vehicle *v, const char *dir,
                                   const ft_study_hooks *h, ft_aero_model **hf, ft_error *err)
{
    if (h && h->ranks > 1 && c->coupling.solver != FT_HF_CFD)
        return ft_error_set(err, FT_EINVAL,
                            "under mpiexec the ranks run the CFD; [coupling] solver = %s runs in "
                            "one process (start it without mpiexec)",
                            ft_hf_solver_name(c->coupling.solver));
    switch (c->coupling.solver) {
    case FT_HF_QS: {
        ft_qs_options ho = c->qs;
        ho.fit = c->coupling.qs_fit;
        return ft_qs_create(&ho, hf, err);
    }
    case FT_HF_CFD: {
        /* coupling resumes whole iterations (iter_K/done.json), not the
         * CFD run that was in flight */
        ft_status st = ft_study_cfd_prepare(c, v, dir, 0, h, err);
        return st == FT_OK ? ft_study_cfd_model_create(c, hf, err) : st;
    }
    case FT_HF_EXTERNAL: {
        /* evaluation K's files in DIR/iter_K/, K counted from 0 like the
         * coupling iterations (docs/coupling.md) */
        ft_external_options eo;
        ft_external_options_default(&eo);
        snprintf(eo.command, sizeof eo.command, "%s", c->coupling.command);
        int m = snprintf(eo.work_dir, sizeof eo.work_dir, "%s", dir);
        if (m < 0 || (size_t)m >= sizeof eo.work_dir)
            return ft_error_set(err, FT_EINVAL, "output directory path too long: %s", dir);
        eo.timeout = c->coupling.command_timeout;
        eo.samples = c->coupling.external_samples;
        eo.stop_requested = h ? h->stop_requested : NULL;
        eo.stop_ctx = h ? h->ctx : NULL;
        return ft_external_create(&eo, hf, err);
    }
    default:
        return ft_error_set(err, FT_EINVAL, "unknown [coupling] solver %d",
                            (int)c->coupling.solver);
    }
}
