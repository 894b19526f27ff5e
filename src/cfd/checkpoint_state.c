/* Solver state save/restore (cfd/checkpoint_state.h, flaptrim/ns_io.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cfd/backend.h"
#include "cfd/checkpoint_state.h"
#include "cfd/fft.h"
#include "cfd/grid.h"
#include "cfd/solver.h"
#include "flaptrim/ns_io.h"

enum {
    STATE_VERSION = 1,
    HIST_SLOTS = 3,     /* ft_ns_part.hist_*: the last three mask evaluations */
    HIST_VALUES = 7,    /* t, P[3], A[3] per slot                             */
    LOAD_VALUES = 30    /* an ft_ns_loads flattened (pack_loads)              */
};

static const char *const u_names[3] = {"ns_u_hat_x", "ns_u_hat_y", "ns_u_hat_z"};
static const char *const n_names[3] = {"ns_rhs_prev_x", "ns_rhs_prev_y", "ns_rhs_prev_z"};

/* ft_ns_loads <-> 30 doubles, in declaration order. */
static void pack_loads(const ft_ns_loads *l, double *v)
{
    const double *vec[] = {l->force,           l->force_penal,  l->force_unsteady,
                           l->moment,          l->moment_penal, l->moment_unsteady,
                           l->moment_point};
    size_t n = 0;
    v[n++] = l->t;
    for (size_t a = 0; a < sizeof vec / sizeof *vec; a++)
        for (int c = 0; c < 3; c++)
            v[n++] = vec[a][c];
    v[n++] = l->volume;
    for (int c = 0; c < 3; c++)
        v[n++] = l->centroid[c];
    for (int c = 0; c < 3; c++)
        v[n++] = l->momentum[c];
    v[n++] = l->unsteady_order;
}

static void unpack_loads(const double *v, ft_ns_loads *l)
{
    double *vec[] = {l->force,  l->force_penal,  l->force_unsteady, l->moment,
                     l->moment_penal, l->moment_unsteady, l->moment_point};
    size_t n = 0;
    l->t = v[n++];
    for (size_t a = 0; a < sizeof vec / sizeof *vec; a++)
        for (int c = 0; c < 3; c++)
            vec[a][c] = v[n++];
    l->volume = v[n++];
    for (int c = 0; c < 3; c++)
        l->centroid[c] = v[n++];
    for (int c = 0; c < 3; c++)
        l->momentum[c] = v[n++];
    l->unsteady_order = (int)v[n++];
}

/* Integer item `name` of r, or `absent` when r was written before the item
 * existed: ns_mirror_y (absent: a full box), ns_scheme (AB2), ns_precision
 * (double). */
static ft_status optional_int(const ft_ckpt_reader *r, const char *name, int64_t absent,
                              int64_t *v, ft_error *err)
{
    *v = absent;
    return ft_ckpt_has(r, name) ? ft_ckpt_get_int64(r, name, v, err) : FT_OK;
}

/* The checkpoint was written with another value of the [cfd] choice `key`
 * (the time scheme, the precision): a resume must use the same one. */
static const char *scheme_name(int v) { return ft_ns_scheme_name((ft_ns_scheme)v); }
static const char *precision_name(int v) { return ft_ns_precision_name((ft_ns_precision)v); }

static ft_status refuse_choice(const ft_ckpt_reader *r, const char *before, const char *after,
                               const char *key, int64_t got, int64_t count, int want,
                               const char *(*name)(int), ft_error *err)
{
    return ft_error_set(err, FT_EINVAL,
                        "%s: the checkpoint was written %s%s%s, this run uses %s ([cfd] %s); "
                        "resume with the same %s",
                        ft_ckpt_reader_path(r), before,
                        got >= 0 && got < count ? name((int)got) : "(unknown)", after, name(want),
                        key, key);
}

static const char *box_kind(int64_t mirror)
{
    return mirror ? "the half box of a mirror-symmetric case (symmetry)" : "the full box";
}

/* FNV-1a of the parts' provider names in order ("ellipsoid\nwing\n..."). */
static int64_t part_names_hash(const ft_ns_solver *s)
{
    uint64_t h = FT_CKPT_HASH_INIT;
    for (int i = 0; i < s->nparts; i++) {
        const char *name = s->parts[i].type->name ? s->parts[i].type->name : "unnamed";
        h = ft_ckpt_hash(h, name, strlen(name));
        h = ft_ckpt_hash(h, "\n", 1);
    }
    return (int64_t)h;
}

/* Global (nz, ny, nkx) shape of a Fourier field in the canonical order. */
static void fourier_dims(const ft_ns_solver *s, size_t dims[3])
{
    dims[0] = (size_t)s->layout->n[2];
    dims[1] = (size_t)s->layout->n[1];
    dims[2] = (size_t)s->layout->nkx;
}

/* Copy this rank's rows of kz-plane `kz` between field f (FFT layout) and
 * plane buffer b ([ky][kx] complex). to_plane: f -> b, else b -> f. */
static void plane_rows(const ft_ns_solver *s, ft_real *f, int kz, double *b, int to_plane)
{
    const ft_fft_layout *L = s->layout;
    const size_t row_doubles = 2 * (size_t)L->nkx;
    for (int p = 0; p < L->n_slow_local; p++)
        for (int q = 0; q < L->n_mid; q++) {
            int jy, kk;
            size_t row = ft_ns_fourier_row(L, p, q, &jy, &kk);
            if (kk != kz)
                continue;
            ft_real *fr = f + 2 * row;
            double *br = b + (size_t)jy * row_doubles;
            /* a float state goes out as doubles and comes back exactly */
            for (size_t i = 0; i < row_doubles; i++) {
                if (to_plane)
                    br[i] = fr[i];
                else
                    fr[i] = (ft_real)br[i];
            }
        }
}

/* Write Fourier field f as complex item `name`, one kz-plane at a time. */
static ft_status put_fourier(ft_ns_solver *s, ft_ckpt_writer *w, const char *name, ft_real *f,
                             double *plane, ft_error *err)
{
    size_t dims[3];
    fourier_dims(s, dims);
    const size_t plane_doubles = 2 * dims[1] * dims[2];
    ft_status st = w ? ft_ckpt_array_begin(w, name, 3, dims, true, err) : FT_OK;
    ft_real *h = s->be->map(s, f, FT_NS_MAP_READ);
    st = ft_fft_agree(s->fft, st, err);
    for (size_t kz = 0; st == FT_OK && kz < dims[0]; kz++) {
        memset(plane, 0, plane_doubles * sizeof(double));
        plane_rows(s, h, (int)kz, plane, 1);
        ft_fft_sum(s->fft, plane, (int)plane_doubles);
        if (w)
            st = ft_ckpt_array_slab(w, kz, 1, plane, err);
        st = ft_fft_agree(s->fft, st, err);
    }
    s->be->unmap(s, f, FT_NS_MAP_READ);
    return st;
}

/* Read complex item `name` into Fourier field f, one kz-plane at a time. */
static ft_status get_fourier(ft_ns_solver *s, const ft_ckpt_reader *r, const char *name,
                             ft_real *f, double *plane, ft_error *err)
{
    size_t dims[3];
    fourier_dims(s, dims);
    const size_t plane_doubles = 2 * dims[1] * dims[2];
    ft_status st = FT_OK;
    ft_real *h = s->be->map(s, f, FT_NS_MAP_RW); /* RW: a failed read keeps the rest */
    for (size_t kz = 0; st == FT_OK && kz < dims[0]; kz++) {
        memset(plane, 0, plane_doubles * sizeof(double));
        if (r)
            st = ft_ckpt_get_slab(r, name, 3, dims, true, kz, 1, plane, err);
        if ((st = ft_fft_agree(s->fft, st, err)) != FT_OK)
            break;
        ft_fft_sum(s->fft, plane, (int)plane_doubles); /* from rank 0 to all */
        plane_rows(s, h, (int)kz, plane, 0);
    }
    s->be->unmap(s, f, FT_NS_MAP_RW);
    return st;
}

/* The small items, gathered in one place so that rank 0 can read them and
 * hand them to every rank in one sum. */
typedef struct {
    double length[3], nu, c_eta; /* checked on rank 0 */
    double t, steps, have_prev, dt_prev, dt_last, cfl_last, umax[3], rhs_count;
    double umax_step[3]; /* AB2_SPLIT's CFL basis (absent before: zeros) */
} state_scalars;

enum { SCALAR_COUNT = sizeof(state_scalars) / sizeof(double) };

ft_status ft_ns_state_write(ft_ns_solver *s, ft_ckpt_writer *w, ft_error *err)
{
    const int np = s->nparts;
    size_t plane_doubles = 2 * (size_t)s->layout->n[1] * (size_t)s->layout->nkx;
    double *plane = malloc(plane_doubles * sizeof *plane);
    double *hist = calloc((size_t)(np > 0 ? np : 1) * HIST_SLOTS * HIST_VALUES, sizeof *hist);
    double *loads = calloc((size_t)(np > 0 ? np : 1) * LOAD_VALUES, sizeof *loads);
    double *nhist = calloc((size_t)(np > 0 ? np : 1), sizeof *nhist);
    ft_status st = (plane && hist && loads && nhist)
                       ? FT_OK
                       : ft_error_set(err, FT_ENOMEM, "cfd: out of memory for a checkpoint");
    st = ft_fft_agree(s->fft, st, err);
    if (st == FT_OK && w) {
        const ft_ns_grid *g = &s->grid;
        ft_ckpt_put_int64(w, "ns_version", STATE_VERSION, err);
        ft_ckpt_put_int64(w, "ns_nx", g->n[0], err);
        ft_ckpt_put_int64(w, "ns_ny", g->n[1], err);
        ft_ckpt_put_int64(w, "ns_nz", g->n[2], err);
        ft_ckpt_put_int64(w, "ns_mirror_y", s->layout->mirror, err);
        size_t three = 3;
        ft_ckpt_put_array(w, "ns_length", 1, &three, g->length, err);
        ft_ckpt_put_double(w, "ns_nu", s->opt.nu, err);
        ft_ckpt_put_double(w, "ns_c_eta", s->opt.c_eta, err);
        ft_ckpt_put_int64(w, "ns_nparts", np, err);
        ft_ckpt_put_int64(w, "ns_part_names_hash", part_names_hash(s), err);
        ft_ckpt_put_double(w, "ns_t", s->t, err);
        ft_ckpt_put_int64(w, "ns_steps", s->steps, err);
        ft_ckpt_put_int64(w, "ns_have_prev", s->have_prev, err);
        ft_ckpt_put_double(w, "ns_dt_prev", s->dt_prev, err);
        ft_ckpt_put_double(w, "ns_dt_last", s->dt_last, err);
        ft_ckpt_put_double(w, "ns_cfl_last", s->cfl_last, err);
        ft_ckpt_put_array(w, "ns_umax", 1, &three, s->umax, err);
        ft_ckpt_put_int64(w, "ns_rhs_count", s->rhs_count, err);
        /* the time scheme: a resume must continue with the same one */
        ft_ckpt_put_int64(w, "ns_scheme", s->opt.scheme, err);
        /* and the precision of the fields (the arrays are doubles either way) */
        ft_ckpt_put_int64(w, "ns_precision", s->opt.precision, err);
        ft_ckpt_put_array(w, "ns_umax_step", 1, &three, s->umax_step, err);
        for (int i = 0; i < np; i++) {
            const ft_ns_part *p = &s->parts[i];
            nhist[i] = p->nhist;
            for (int h = 0; h < HIST_SLOTS; h++) {
                double *v = hist + ((size_t)i * HIST_SLOTS + h) * HIST_VALUES;
                v[0] = p->hist_t[h];
                for (int c = 0; c < 3; c++) {
                    v[1 + c] = p->hist_momentum[h][c];
                    v[4 + c] = p->hist_angular[h][c];
                }
            }
            pack_loads(&p->loads, loads + (size_t)i * LOAD_VALUES);
        }
        size_t dh[3] = {(size_t)np, HIST_SLOTS, HIST_VALUES}, dl[2] = {(size_t)np, LOAD_VALUES};
        size_t dn = (size_t)np;
        ft_ckpt_put_array(w, "ns_part_nhist", 1, &dn, nhist, err);
        ft_ckpt_put_array(w, "ns_part_history", 3, dh, hist, err);
        /* the writer refuses everything after a failed put: the last one
         * reports the first failure */
        st = ft_ckpt_put_array(w, "ns_part_loads", 2, dl, loads, err);
    }
    st = ft_fft_agree(s->fft, st, err);
    for (int c = 0; c < 3 && st == FT_OK; c++)
        st = put_fourier(s, w, u_names[c], s->uhat[c], plane, err);
    for (int c = 0; c < 3 && st == FT_OK; c++)
        st = put_fourier(s, w, n_names[c], s->nprev[c], plane, err);
    free(plane);
    free(hist);
    free(loads);
    free(nhist);
    return st;
}

/* Rank 0: read the scalars and the part arrays, check them against s. */
static ft_status read_small(const ft_ns_solver *s, const ft_ckpt_reader *r, state_scalars *v,
                            double *nhist, double *hist, double *loads, ft_error *err)
{
    int64_t version = 0, n[3] = {0, 0, 0}, nparts = 0, names = 0, steps = 0, have_prev = 0,
            rhs = 0;
    ft_status st = ft_ckpt_get_int64(r, "ns_version", &version, err);
    if (st == FT_OK && version != STATE_VERSION)
        return ft_error_set(err, FT_EPARSE,
                            "%s: solver state version %lld, this program reads version %d",
                            ft_ckpt_reader_path(r), (long long)version, STATE_VERSION);
    static const char *const nn[3] = {"ns_nx", "ns_ny", "ns_nz"};
    for (int a = 0; a < 3 && st == FT_OK; a++)
        st = ft_ckpt_get_int64(r, nn[a], &n[a], err);
    if (st != FT_OK)
        return st;
    const ft_ns_grid *g = &s->grid;
    if (n[0] != g->n[0] || n[1] != g->n[1] || n[2] != g->n[2])
        return ft_error_set(err, FT_EINVAL,
                            "%s: the checkpoint is of a %lld x %lld x %lld grid, this run has "
                            "%d x %d x %d",
                            ft_ckpt_reader_path(r), (long long)n[0], (long long)n[1],
                            (long long)n[2], g->n[0], g->n[1], g->n[2]);
    int64_t mirror = 0;
    if ((st = optional_int(r, "ns_mirror_y", 0, &mirror, err)) != FT_OK)
        return st;
    if (mirror != s->layout->mirror)
        return ft_error_set(err, FT_EINVAL,
                            "%s: the checkpoint holds the flow of %s, this run solves on %s: "
                            "resume with the symmetry it was written with",
                            ft_ckpt_reader_path(r), box_kind(mirror), box_kind(s->layout->mirror));
    size_t three = 3;
    if ((st = ft_ckpt_get_array(r, "ns_length", 1, &three, v->length, err)) != FT_OK ||
        (st = ft_ckpt_get_double(r, "ns_nu", &v->nu, err)) != FT_OK ||
        (st = ft_ckpt_get_double(r, "ns_c_eta", &v->c_eta, err)) != FT_OK ||
        (st = ft_ckpt_get_int64(r, "ns_nparts", &nparts, err)) != FT_OK ||
        (st = ft_ckpt_get_int64(r, "ns_part_names_hash", &names, err)) != FT_OK)
        return st;
    for (int a = 0; a < 3; a++)
        if (v->length[a] != g->length[a])
            return ft_error_set(err, FT_EINVAL,
                                "%s: the checkpoint's box is %.17g x %.17g x %.17g, this run's "
                                "%.17g x %.17g x %.17g",
                                ft_ckpt_reader_path(r), v->length[0], v->length[1], v->length[2],
                                g->length[0], g->length[1], g->length[2]);
    if (v->nu != s->opt.nu)
        return ft_error_set(err, FT_EINVAL,
                            "%s: the checkpoint has viscosity nu = %.17g, this run %.17g",
                            ft_ckpt_reader_path(r), v->nu, s->opt.nu);
    if (v->c_eta != s->opt.c_eta)
        return ft_error_set(err, FT_EINVAL,
                            "%s: the checkpoint has c_eta = %.17g, this run %.17g",
                            ft_ckpt_reader_path(r), v->c_eta, s->opt.c_eta);
    if (nparts != s->nparts)
        return ft_error_set(err, FT_EINVAL,
                            "%s: the checkpoint has %lld solid parts, this run %d",
                            ft_ckpt_reader_path(r), (long long)nparts, s->nparts);
    if (names != part_names_hash(s))
        return ft_error_set(err, FT_EINVAL,
                            "%s: the checkpoint's solid parts are of other kinds (or in "
                            "another order) than this run's",
                            ft_ckpt_reader_path(r));
    int64_t scheme = 0, precision = 0;
    if ((st = optional_int(r, "ns_scheme", FT_NS_SCHEME_AB2, &scheme, err)) != FT_OK ||
        (st = optional_int(r, "ns_precision", FT_NS_PRECISION_DOUBLE, &precision, err)) != FT_OK)
        return st;
    if (scheme != (int64_t)s->opt.scheme)
        return refuse_choice(r, "by the time scheme ", "", "scheme", scheme,
                             (int64_t)FT_NS_SCHEME_COUNT, s->opt.scheme, scheme_name, err);
    if (precision != (int64_t)s->opt.precision)
        return refuse_choice(r, "in ", " precision", "precision", precision,
                             (int64_t)FT_NS_PRECISION_COUNT, s->opt.precision, precision_name,
                             err);
    if (ft_ckpt_has(r, "ns_umax_step") &&
        (st = ft_ckpt_get_array(r, "ns_umax_step", 1, &three, v->umax_step, err)) != FT_OK)
        return st;
    if ((st = ft_ckpt_get_double(r, "ns_t", &v->t, err)) != FT_OK ||
        (st = ft_ckpt_get_int64(r, "ns_steps", &steps, err)) != FT_OK ||
        (st = ft_ckpt_get_int64(r, "ns_have_prev", &have_prev, err)) != FT_OK ||
        (st = ft_ckpt_get_double(r, "ns_dt_prev", &v->dt_prev, err)) != FT_OK ||
        (st = ft_ckpt_get_double(r, "ns_dt_last", &v->dt_last, err)) != FT_OK ||
        (st = ft_ckpt_get_double(r, "ns_cfl_last", &v->cfl_last, err)) != FT_OK ||
        (st = ft_ckpt_get_array(r, "ns_umax", 1, &three, v->umax, err)) != FT_OK ||
        (st = ft_ckpt_get_int64(r, "ns_rhs_count", &rhs, err)) != FT_OK)
        return st;
    v->steps = (double)steps;
    v->have_prev = (double)have_prev;
    v->rhs_count = (double)rhs;
    size_t np = (size_t)s->nparts;
    size_t dh[3] = {np, HIST_SLOTS, HIST_VALUES}, dl[2] = {np, LOAD_VALUES};
    if ((st = ft_ckpt_get_array(r, "ns_part_nhist", 1, &np, nhist, err)) != FT_OK ||
        (st = ft_ckpt_get_array(r, "ns_part_history", 3, dh, hist, err)) != FT_OK ||
        (st = ft_ckpt_get_array(r, "ns_part_loads", 2, dl, loads, err)) != FT_OK)
        return st;
    for (size_t i = 0; i < np; i++)
        if (!(nhist[i] >= 0 && nhist[i] <= HIST_SLOTS))
            return ft_error_set(err, FT_EPARSE, "%s: ns_part_nhist[%zu] = %g is not in [0, 3]",
                                ft_ckpt_reader_path(r), i, nhist[i]);
    if (!isfinite(v->t) || v->steps < 0)
        return ft_error_set(err, FT_EPARSE, "%s: invalid solver time or step count",
                            ft_ckpt_reader_path(r));
    return FT_OK;
}

ft_status ft_ns_state_read(ft_ns_solver *s, const ft_ckpt_reader *r, ft_error *err)
{
    const int np = s->nparts;
    const size_t nh = (size_t)(np > 0 ? np : 1);
    size_t plane_doubles = 2 * (size_t)s->layout->n[1] * (size_t)s->layout->nkx;
    double *plane = malloc(plane_doubles * sizeof *plane);
    double *hist = calloc(nh * HIST_SLOTS * HIST_VALUES, sizeof *hist);
    double *loads = calloc(nh * LOAD_VALUES, sizeof *loads);
    double *nhist = calloc(nh, sizeof *nhist);
    state_scalars v;
    memset(&v, 0, sizeof v);
    ft_status st = (plane && hist && loads && nhist)
                       ? FT_OK
                       : ft_error_set(err, FT_ENOMEM, "cfd: out of memory reading a checkpoint");
    if (st == FT_OK && r)
        st = read_small(s, r, &v, nhist, hist, loads, err);
    st = ft_fft_agree(s->fft, st, err);
    if (st == FT_OK) {
        /* hand rank 0's values to every rank (the others add zeros) */
        double *all[] = {(double *)&v, nhist, hist, loads};
        const size_t count[] = {SCALAR_COUNT, (size_t)np, (size_t)np * HIST_SLOTS * HIST_VALUES,
                                (size_t)np * LOAD_VALUES};
        for (int a = 0; a < 4; a++) {
            if (!r)
                memset(all[a], 0, count[a] * sizeof(double));
            if (count[a] > 0)
                ft_fft_sum(s->fft, all[a], (int)count[a]);
        }
    }
    for (int c = 0; c < 3 && st == FT_OK; c++)
        st = get_fourier(s, r, u_names[c], s->uhat[c], plane, err);
    for (int c = 0; c < 3 && st == FT_OK; c++)
        st = get_fourier(s, r, n_names[c], s->nprev[c], plane, err);
    if (st == FT_OK) {
        s->t = v.t;
        s->steps = (long)v.steps;
        s->have_prev = v.have_prev != 0.0;
        s->dt_prev = v.dt_prev;
        s->dt_last = v.dt_last;
        s->cfl_last = v.cfl_last;
        for (int a = 0; a < 3; a++) {
            s->umax[a] = v.umax[a];
            s->umax_step[a] = v.umax_step[a];
        }
        s->rhs_count = (long)v.rhs_count;
        s->work_ready = 0; /* the work arrays belong to the old state */
        for (int i = 0; i < np; i++) {
            ft_ns_part *p = &s->parts[i];
            p->nhist = (int)nhist[i];
            for (int h = 0; h < HIST_SLOTS; h++) {
                const double *hv = hist + ((size_t)i * HIST_SLOTS + h) * HIST_VALUES;
                p->hist_t[h] = hv[0];
                for (int c = 0; c < 3; c++) {
                    p->hist_momentum[h][c] = hv[1 + c];
                    p->hist_angular[h][c] = hv[4 + c];
                }
            }
            unpack_loads(loads + (size_t)i * LOAD_VALUES, &p->loads);
        }
    }
    free(plane);
    free(hist);
    free(loads);
    free(nhist);
    return st;
}

/* Rank 0: whether r's grid and box are s's (*same), and its time. */
static ft_status same_grid(const ft_ns_solver *s, const ft_ckpt_reader *r, int *same, double *t,
                           char *why, size_t why_len, ft_error *err)
{
    static const char *const nn[3] = {"ns_nx", "ns_ny", "ns_nz"};
    int64_t n[3] = {0, 0, 0};
    double length[3] = {0, 0, 0};
    size_t three = 3;
    ft_status st = FT_OK;
    for (int a = 0; a < 3 && st == FT_OK; a++)
        st = ft_ckpt_get_int64(r, nn[a], &n[a], err);
    if (st == FT_OK)
        st = ft_ckpt_get_array(r, "ns_length", 1, &three, length, err);
    if (st == FT_OK)
        st = ft_ckpt_get_double(r, "ns_t", t, err);
    int64_t mirror = 0;
    if (st == FT_OK)
        st = optional_int(r, "ns_mirror_y", 0, &mirror, err);
    if (st != FT_OK)
        return st;
    const ft_ns_grid *g = &s->grid;
    *same = 1;
    for (int a = 0; a < 3; a++)
        if (n[a] != g->n[a] || length[a] != g->length[a])
            *same = 0;
    if (*same && mirror != s->layout->mirror) {
        *same = 0;
        if (why && why_len)
            snprintf(why, why_len, "%s holds the flow of %s, this run solves on %s",
                     ft_ckpt_reader_path(r), box_kind(mirror), box_kind(s->layout->mirror));
        return FT_OK;
    }
    if (!*same && why && why_len)
        snprintf(why, why_len, "%s is of a %lld x %lld x %lld grid in a %.6g x %.6g x %.6g box, "
                 "this run %d x %d x %d in %.6g x %.6g x %.6g",
                 ft_ckpt_reader_path(r), (long long)n[0], (long long)n[1], (long long)n[2],
                 length[0], length[1], length[2], g->n[0], g->n[1], g->n[2], g->length[0],
                 g->length[1], g->length[2]);
    return FT_OK;
}

ft_status ft_ns_state_read_velocity(ft_ns_solver *s, const ft_ckpt_reader *r, int *used,
                                    double *source_t, char *why, size_t why_len, ft_error *err)
{
    *used = 0;
    *source_t = 0.0;
    if (why && why_len)
        why[0] = '\0';
    double v[2] = {0.0, 0.0}; /* same grid, source time: rank 0's, shared */
    ft_status st = FT_OK;
    if (r) {
        int same = 0;
        st = same_grid(s, r, &same, &v[1], why, why_len, err);
        if (st == FT_EKEY) { /* a checkpoint, but of no solver state */
            if (why && why_len)
                snprintf(why, why_len, "%s holds no flow field (%s)", ft_ckpt_reader_path(r),
                         err ? err->message : "an item is missing");
            ft_error_clear(err);
            st = FT_OK;
            same = 0;
        }
        v[0] = same;
    }
    if ((st = ft_fft_agree(s->fft, st, err)) != FT_OK)
        return st;
    ft_fft_sum(s->fft, v, 2);
    if (v[0] == 0.0)
        return FT_OK;
    size_t plane_doubles = 2 * (size_t)s->layout->n[1] * (size_t)s->layout->nkx;
    double *plane = malloc(plane_doubles * sizeof *plane);
    st = plane ? FT_OK : ft_error_set(err, FT_ENOMEM, "cfd: out of memory reading a checkpoint");
    st = ft_fft_agree(s->fft, st, err);
    for (int c = 0; c < 3 && st == FT_OK; c++)
        st = get_fourier(s, r, u_names[c], s->uhat[c], plane, err);
    free(plane);
    if (st != FT_OK)
        return st;
    /* the state is truncated and solenoidal already; only the mean (the
     * old free stream) and the multistep history belong to the old run */
    ft_ns_impose_mean(s, s->t, s->uhat);
    s->have_prev = 0;
    s->work_ready = 0;
    *used = 1;
    *source_t = v[1];
    return FT_OK;
}

/* ---- public wrappers (flaptrim/ns_io.h) -------------------------------- */

ft_status ft_ns_save_state(ft_ns_solver *s, const char *path, uint64_t case_hash, ft_error *err)
{
    if (!s || !path || !path[0])
        return ft_error_set(err, FT_EINVAL, "cfd: save_state needs a solver and a path");
    ft_ckpt_writer *w = NULL;
    ft_status st = FT_OK;
    if (s->layout->rank == 0)
        st = ft_ckpt_writer_open(path, case_hash, &w, err);
    if ((st = ft_fft_agree(s->fft, st, err)) == FT_OK)
        st = ft_ns_state_write(s, w, err);
    st = ft_ckpt_writer_finish(&w, st, err);
    return ft_fft_agree(s->fft, st, err);
}

ft_status ft_ns_load_state(ft_ns_solver *s, const char *path, uint64_t case_hash, ft_error *err)
{
    if (!s || !path || !path[0])
        return ft_error_set(err, FT_EINVAL, "cfd: load_state needs a solver and a path");
    ft_ckpt_reader *r = NULL;
    ft_status st = FT_OK;
    if (s->layout->rank == 0)
        st = ft_ckpt_open(path, case_hash, 0, &r, err);
    if ((st = ft_fft_agree(s->fft, st, err)) == FT_OK)
        st = ft_ns_state_read(s, r, err);
    ft_ckpt_reader_close(&r);
    return st;
}
