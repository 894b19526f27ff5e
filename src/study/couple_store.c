/* The resume store of a coupled trim: iter_K/start.json before each
 * high-fidelity run, the iteration's files and done.json after it, and
 * the cache that a resumed run reads them back through (flaptrim/study.h,
 * ft_study_couple; docs/coupling.md, "Interrupting and resuming"). */
#include "study/internal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cJSON.h>

#include "flaptrim/external.h"
#include "io/checkpoint.h"
#include "flaptrim/csv.h"
#include "io/fsutil.h"
#include "flaptrim/json_file.h"
#include "io/json_exact.h"
#include "flaptrim/loads_io.h"

#define DEG (180.0 / M_PI)
enum { MAX_IT = FT_STUDY_MAX_ITERATIONS };

/* One coupled trim's store. */
typedef struct {
    const char *dir;
    const ft_case *c;
    int resume;
    int n;                         /* phases (trim.samples)                */
    ft_aero_model *hf;
    const ft_study_hooks *h;
    ft_couple_observer observer;   /* the caller's, after the store's own  */
    void *observer_ctx;
    ft_study_couple_log *log;
    ft_couple_start start;         /* where the iteration in progress began */
    char identity[24];             /* of the HF model's case (hf_identity) */
} store;

/* What the high-fidelity runs of a case depend on besides the kinematics:
 * the case's run identity (every vehicle, flight, air and [cfd] key that
 * shapes a CFD run, ft_case_run_hash) and the [coupling] solver with its
 * settings. A recorded iteration of another identity is not reused (a
 * finer grid, say, gives other loads at the same kinematics). Hex text. */
static void hf_identity(const ft_case *c, char out[24])
{
    const ft_coupling_options *o = &c->coupling;
    uint64_t h = ft_case_run_hash(c);
    const int v[3] = {(int)o->solver, (int)o->qs_fit, o->external_samples};
    h = ft_ckpt_hash(h, v, sizeof v);
    h = ft_ckpt_hash(h, o->command, strlen(o->command));
    snprintf(out, 24, "%016llx", (unsigned long long)h);
}

static int iter_dir(char *buf, const char *dir, int k)
{
    int m = snprintf(buf, FT_PATH_MAX, "%s/iter_%d", dir, k);
    return m < 0 || m >= FT_PATH_MAX;
}

/* {"phase": [...], "right_Fw": [[x, y, z], ...], "right_Mw", "left_Fw",
 * "left_Mw", "body_F", "body_M"} of one cycle of loads (SI), the loads
 * bit for bit (io/json_exact.h). */
static cJSON *hf_loads_json(const ft_cycle_loads *L)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddItemToObject(o, "phase", cJSON_CreateDoubleArray(L->phase, L->n));
    static const char *const names[6] = {"right_Fw", "right_Mw", "left_Fw", "left_Mw", "body_F", "body_M"};
    for (int q = 0; q < 6; q++) {
        cJSON *arr = cJSON_AddArrayToObject(o, names[q]);
        for (int i = 0; i < L->n; i++) {
            const double *v = q < 4 ? ((q & 1) ? L->wing[q / 2][i].M_w : L->wing[q / 2][i].F_w)
                                    : (q == 4 ? L->body[i].F_b : L->body[i].M_cg);
            cJSON_AddItemToArray(arr, ft_json_exact_array(v, 3));
        }
    }
    return o;
}

/* The inverse of hf_loads_json into L (same phases); 0 if it does not fit.
 * Plain numbers (done.json of earlier versions) are read as they are. */
static int hf_loads_read(const cJSON *o, ft_cycle_loads *L)
{
    const cJSON *ph = cJSON_GetObjectItemCaseSensitive(o, "phase");
    if (!cJSON_IsArray(ph) || cJSON_GetArraySize(ph) != L->n)
        return 0;
    for (int i = 0; i < L->n; i++) {
        const cJSON *p = cJSON_GetArrayItem(ph, i);
        if (!cJSON_IsNumber(p) || fabs(p->valuedouble - L->phase[i]) > 1e-12)
            return 0;
    }
    static const char *const names[6] = {"right_Fw", "right_Mw", "left_Fw", "left_Mw", "body_F", "body_M"};
    for (int q = 0; q < 6; q++) {
        const cJSON *arr = cJSON_GetObjectItemCaseSensitive(o, names[q]);
        if (!cJSON_IsArray(arr) || cJSON_GetArraySize(arr) != L->n)
            return 0;
        for (int i = 0; i < L->n; i++) {
            const cJSON *v = cJSON_GetArrayItem(arr, i);
            double *dst = q < 4 ? ((q & 1) ? L->wing[q / 2][i].M_w : L->wing[q / 2][i].F_w)
                                : (q == 4 ? L->body[i].F_b : L->body[i].M_cg);
            if (!ft_json_exact_array_read(v, dst, 3))
                return 0;
        }
    }
    return 1;
}

/* ---- where an iteration starts, bit for bit ----------------------------- */

static const char *const side_name[FT_NWINGS] = {"right", "left"};

/* {"right": {"phi_max", "phi_off", "beta", "alpha_mid"}, "left": {...},
 * "body_pitch", "qs_trim_residual"} in radians, exact (io/json_exact.h):
 * what the coupling loop continues from (ft_couple_start). */
static cJSON *start_exact_json(const ft_couple_start *s)
{
    cJSON *o = cJSON_CreateObject();
    for (int w = 0; w < FT_NWINGS; w++) {
        const ft_wing_motion *m = &s->kinematics.wing[w];
        cJSON *x = cJSON_AddObjectToObject(o, side_name[w]);
        cJSON_AddItemToObject(x, "phi_max", ft_json_exact(m->phi_max));
        cJSON_AddItemToObject(x, "phi_off", ft_json_exact(m->phi_off));
        cJSON_AddItemToObject(x, "beta", ft_json_exact(m->beta));
        cJSON_AddItemToObject(x, "alpha_mid", ft_json_exact(m->alpha_mid));
    }
    cJSON_AddItemToObject(o, "body_pitch", ft_json_exact(s->flight.body_pitch));
    cJSON_AddItemToObject(o, "qs_trim_residual", ft_json_exact(s->qs_trim_residual));
    return o;
}

/* The record `o` (start_exact_json) into *s, leaving the rest of *s; 0 if
 * it is incomplete. */
static int start_exact_read(const cJSON *o, ft_couple_start *s)
{
    ft_couple_start t = *s;
    static const char *const names[4] = {"phi_max", "phi_off", "beta", "alpha_mid"};
    for (int w = 0; w < FT_NWINGS; w++) {
        ft_wing_motion *m = &t.kinematics.wing[w];
        double *dst[4] = {&m->phi_max, &m->phi_off, &m->beta, &m->alpha_mid};
        const cJSON *x = cJSON_GetObjectItemCaseSensitive(o, side_name[w]);
        for (int q = 0; q < 4; q++)
            if (!ft_json_exact_get(x, names[q], dst[q]))
                return 0;
    }
    if (!ft_json_exact_get(o, "body_pitch", &t.flight.body_pitch) ||
        !ft_json_exact_get(o, "qs_trim_residual", &t.qs_trim_residual))
        return 0;
    *s = t;
    return 1;
}

/* The trim variables of a and b agree to 1e-9 deg (round-off of a
 * re-trim; any change of the case moves them by far more). exact: bit for
 * bit instead. */
static int same_start(const ft_couple_start *a, const ft_couple_start *b, int exact)
{
    const double tol = exact ? 0.0 : 1e-9 / DEG;
    for (int w = 0; w < FT_NWINGS; w++) {
        const ft_wing_motion *p = &a->kinematics.wing[w], *q = &b->kinematics.wing[w];
        if (fabs(p->phi_max - q->phi_max) > tol || fabs(p->phi_off - q->phi_off) > tol ||
            fabs(p->beta - q->beta) > tol || fabs(p->alpha_mid - q->alpha_mid) > tol)
            return 0;
    }
    return fabs(a->flight.body_pitch - b->flight.body_pitch) <= tol;
}

/* iter_K/: the HF and QS histories, the delta, the HF loads in the form
 * a resumed run reads back and K_k in done.json, all committed together
 * (done.json marks a finished iteration). An iteration reused from an
 * earlier run keeps that run's files as they are. */
static ft_status observe(void *vctx, const ft_couple_iteration *it, const ft_kinematics *kin,
                         const ft_cycle_loads *hf, const ft_cycle_loads *qs, const ft_delta *d,
                         ft_error *err)
{
    store *s = vctx;
    ft_study_couple_log *lg = s->log;
    int n = s->n, k = it->iteration;
    lg->iterations = k + 1;
    const ft_cfd_run *run = ft_study_cfd_run_of(s->hf);
    const int reused = k < MAX_IT && lg->from_store[k];
    if (k < MAX_IT && !reused) {
        lg->cycles[k] = run ? run->cycles : 0;
        /* a CFD run resumed from its checkpoint counts its earlier part */
        lg->seconds[k] = run ? run->wall_seconds : it->hf_seconds;
    }
    ft_study_say(s->h, FT_STUDY_PROGRESS,
                 "couple: iteration %d: phi_max %.3f phi_off %.3f beta %.3f deg, HF trim "
                 "residual %.3g, delta change %.3g, HF %.1f s",
                 k, it->x[0] * DEG, it->x[1] * DEG, it->x[2] * DEG, it->hf_residual_norm,
                 it->delta_change, k < MAX_IT ? lg->seconds[k] : it->hf_seconds);
    ft_status st = s->observer ? s->observer(s->observer_ctx, it, kin, hf, qs, d, err) : FT_OK;
    if (reused)
        return st;
    /* under several processes rank 0 writes, and the ranks agree on how it went */
    if (st != FT_OK || ft_study_rank(s->h) != 0)
        return ft_study_agree(s->h, st, err);

    char dir[FT_PATH_MAX], path[FT_PATH_MAX];
    if (iter_dir(dir, s->dir, k))
        return ft_study_agree(s->h, ft_error_set(err, FT_EINVAL, "output path too long"), err);
    st = ft_mkdir_p(dir, err);
    ft_output_set *set = NULL;
    if (st == FT_OK)
        st = ft_output_set_create(&set, err);
    if (st == FT_OK && !ft_study_path(path, dir, "hf_history.csv"))
        st = ft_write_history_csv(set, path, hf, err);
    if (st == FT_OK && !ft_study_path(path, dir, "qs_history.csv"))
        st = ft_write_history_csv(set, path, qs, err);
    /* delta.csv */
    static const char *const dnames[19] = {
        "phase",     "right_dCx", "right_dCy", "right_dCz", "right_dCmx", "right_dCmy", "right_dCmz",
        "left_dCx",  "left_dCy",  "left_dCz",  "left_dCmx", "left_dCmy",  "left_dCmz",
        "body_dCx",  "body_dCy",  "body_dCz",  "body_dCmx", "body_dCmy",  "body_dCmz"};
    ft_csv_writer *w = NULL;
    if (st == FT_OK && !ft_study_path(path, dir, "delta.csv"))
        st = ft_csv_writer_open(path, 19, dnames, 0, &w, err);
    for (int i = 0; st == FT_OK && i < n; i++) {
        double row[19] = {d->phase[i]};
        for (int c = 0; c < 6; c++) {
            row[1 + c] = d->dC[0][6 * i + c];
            row[7 + c] = d->dC[1][6 * i + c];
            row[13 + c] = d->dB[6 * i + c];
        }
        st = ft_csv_writer_row(w, row, err);
    }
    st = ft_csv_writer_end_into(&w, set, st, err);
    /* the HF loads themselves and where the iteration began, bit for bit,
     * for --resume */
    cJSON *loads = hf_loads_json(hf);
    cJSON *done = cJSON_CreateObject();
    cJSON_AddNumberToObject(done, "iteration", k);
    cJSON_AddItemToObject(done, "kinematics", ft_kinematics_json(kin));
    cJSON_AddItemToObject(done, "exact", start_exact_json(&s->start));
    cJSON_AddStringToObject(done, "hf_identity", s->identity);
    /* exact: cJSON's %.15g keeps a number only to within an ulp, and a
     * resumed run reports the stored time as the stopped run did */
    cJSON_AddItemToObject(done, "hf_seconds",
                          ft_json_exact(k < MAX_IT ? s->log->seconds[k] : it->hf_seconds));
    cJSON_AddNumberToObject(done, "hf_cycles", k < MAX_IT ? s->log->cycles[k] : 0);
    cJSON_AddItemToObject(done, "hf_loads", loads);
    if (st == FT_OK && !ft_study_path(path, dir, "done.json"))
        st = ft_json_write_into(set, path, done, err);
    cJSON_Delete(done);
    if (st == FT_OK)
        st = ft_output_set_commit(&set, err);
    else
        ft_output_set_abort(&set);
    return ft_study_agree(s->h, st, err);
}

/* iter_k/start.json: {"iteration", "kinematics" (degrees, to read),
 * "exact" (start_exact_json), "hf_identity"}, written before the HF run,
 * so that a run interrupted during it resumes at the same K_k bit for bit. */
static ft_status write_start(const char *dir, int k, const ft_couple_start *s,
                             const char *identity, ft_error *err)
{
    char path[FT_PATH_MAX];
    if (ft_study_path(path, dir, "start.json"))
        return ft_error_set(err, FT_EINVAL, "output path too long");
    ft_status st = ft_mkdir_p(dir, err);
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "iteration", k);
    cJSON_AddItemToObject(o, "kinematics", ft_kinematics_json(&s->kinematics));
    cJSON_AddItemToObject(o, "exact", start_exact_json(s));
    cJSON_AddStringToObject(o, "hf_identity", identity);
    if (st == FT_OK)
        st = ft_json_write_file(path, o, err);
    cJSON_Delete(o);
    return st;
}

/* The "exact" record of DIR/NAME into *s when it agrees with *s to
 * round-off (same_start) and is of this HF identity (records of earlier
 * versions have none); 0 otherwise (no file, another case). */
static int recorded_start(const char *dir, const char *name, const char *identity,
                          ft_couple_start *s, cJSON **doc)
{
    char path[FT_PATH_MAX];
    ft_error err;
    *doc = NULL;
    if (ft_study_path(path, dir, name) || ft_json_read_file(path, doc, &err) != FT_OK)
        return 0;
    ft_couple_start t = *s;
    const cJSON *id = cJSON_GetObjectItemCaseSensitive(*doc, "hf_identity");
    if ((id && !(cJSON_IsString(id) && strcmp(id->valuestring, identity) == 0)) ||
        !start_exact_read(cJSON_GetObjectItemCaseSensitive(*doc, "exact"), &t) ||
        !same_start(&t, s, 0))
        return 0;
    *s = t;
    return 1;
}

/* Resume: iteration k starts where the interrupted run's did (its
 * start.json, bit for bit), and takes its HF loads from done.json when
 * that run finished it at exactly these kinematics. A fresh start is
 * recorded in start.json first. */
static int cached(void *vctx, int k, ft_couple_start *start, ft_cycle_loads *hf)
{
    store *s = vctx;
    ft_study_couple_log *lg = s->log;
    /* an external solver numbers its iter_K/ files by the coupling's K,
     * reused or not */
    if (ft_external_next_index(s->hf) >= 0)
        ft_external_set_index(s->hf, k, NULL);
    char dir[FT_PATH_MAX];
    ft_error err;
    if (k >= MAX_IT || iter_dir(dir, s->dir, k))
        return 0;
    cJSON *doc = NULL;
    int have = s->resume && recorded_start(dir, "start.json", s->identity, start, &doc);
    cJSON_Delete(doc);
    cJSON *done = NULL;
    ft_couple_start fin = *start;
    int ok = 0;
    /* every rank has read before rank 0 writes start.json below */
    ft_study_agree(s->h, FT_OK, &err);
    if (s->resume &&
        (have ? recorded_start(dir, "done.json", s->identity, &fin, &done) &&
                    same_start(&fin, start, 1)
              : recorded_start(dir, "done.json", s->identity, start, &done))) {
        ok = hf_loads_read(cJSON_GetObjectItemCaseSensitive(done, "hf_loads"), hf);
    } else if (s->resume && !have && done) {
        /* done.json of an earlier version: kinematics in degrees only */
        static const char *const keys[] = {"phi_max_deg", "phi_off_deg", "beta_deg", "alpha_mid_deg"};
        ok = 1;
        for (int w = 0; w < FT_NWINGS && ok; w++) {
            const ft_wing_motion *m = &start->kinematics.wing[w];
            const double vals[] = {m->phi_max * DEG, m->phi_off * DEG, m->beta * DEG, m->alpha_mid * DEG};
            for (int q = 0; q < 4 && ok; q++) {
                char key[64];
                double v;
                snprintf(key, sizeof key, "kinematics.%s.%s", side_name[w], keys[q]);
                ok = ft_json_get_number(done, key, &v, &err) == FT_OK && fabs(v - vals[q]) < 1e-9;
            }
        }
        ok = ok && !cJSON_HasObjectItem(done, "exact") &&
             hf_loads_read(cJSON_GetObjectItemCaseSensitive(done, "hf_loads"), hf);
    }
    double x = 0.0;
    if (ok) {
        lg->cycles[k] = ft_json_get_number(done, "hf_cycles", &x, &err) == FT_OK ? (int)x : 0;
        lg->seconds[k] = ft_json_exact_get(done, "hf_seconds", &x) ? x : 0.0;
    }
    cJSON_Delete(done);
    s->start = *start;
    lg->from_store[k] = ok;
    if (ok) {
        lg->reused++;
        ft_study_say(s->h, FT_STUDY_PROGRESS,
                     "couple: iteration %d: high-fidelity loads from %s (resume)", k, dir);
    } else if (!have && ft_study_rank(s->h) == 0 &&
               write_start(dir, k, start, s->identity, &err) != FT_OK) {
        /* the run goes on; only an exact resume of this iteration is lost */
        ft_study_say(s->h, FT_STUDY_WARNING, "%s", err.message);
    }
    return ok;
}

ft_status ft_study_couple(const ft_case *c, const ft_vehicle *v, const char *dir,
                          ft_aero_model *qs, ft_aero_model *hf, int resume,
                          const ft_delta *delta0, ft_delta *delta_out,
                          const ft_study_hooks *hooks, ft_couple_observer observer,
                          void *observer_ctx, ft_study_couple_log *log,
                          ft_couple_result *result, ft_error *err)
{
    memset(log, 0, sizeof *log);
    store s = {.dir = dir, .c = c, .resume = resume, .n = c->trim.samples, .hf = hf, .h = hooks,
               .observer = observer, .observer_ctx = observer_ctx, .log = log};
    hf_identity(c, s.identity);
    /* an external solver's files go under this run's iter_K/ */
    if (ft_external_next_index(hf) >= 0) {
        ft_status st = ft_external_set_work_dir(hf, dir, err);
        if (st != FT_OK) {
            memset(result, 0, sizeof *result);
            return st;
        }
    }
    return ft_couple_continue(qs, hf, v, &c->flight, &c->kinematics, &c->trim, &c->coupling.opt,
                              delta0, delta_out, observe, cached, &s, result, err);
}
