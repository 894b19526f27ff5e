/* Flow fields: the derived quantities of flaptrim/ns_io.h on the solver's
 * grid, and their output as HDF5 + XDMF frames by the CFD model
 * (cfd/fields_output.h). */
#define _POSIX_C_SOURCE 200809L

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cfd/backend.h"
#include "cfd/fft.h"
#include "cfd/fields_output.h"
#include "cfd/omp.h"
#include "cfd/parts.h"
#include "cfd/projection.h"
#include "cfd/rhs.h"
#include "cfd/solver.h"
#include "flaptrim/ns_io.h"
#include "io/h5fields.h"

/* ---- derived fields in solver units ------------------------------------- */

/* out ← i kd_axis û_comp: the Fourier coefficients of ∂u_comp/∂x_axis. */
static void gradient_hat(const ft_ns_solver *s, int comp, int axis, ft_real *out)
{
    s->be->derivative_hat(s, s->uhat[comp], axis, 1.0, out);
}

/* Physical row (k, j) of a padded field. */
static inline const ft_real *prow(const ft_fft_layout *L, const ft_real *f, int k, int j)
{
    return f + ((size_t)k * L->n[1] + j) * L->px;
}

/* Q = −½ Σ_ij A_ij A_ji, A_ij = ∂u_i/∂x_j, in two batches of transforms
 * (the work arrays hold six fields). */
static void q_criterion(ft_ns_solver *s, double *q)
{
    const ft_fft_layout *L = s->layout;
    ft_real *const *w1 = s->work1, *const *w2 = s->work2;
    /* batch 1: A00 A11 A22 | A01 A10 A02 */
    for (int c = 0; c < 3; c++)
        gradient_hat(s, c, c, w1[c]);
    gradient_hat(s, 0, 1, w2[0]);
    gradient_hat(s, 1, 0, w2[1]);
    gradient_hat(s, 0, 2, w2[2]);
    for (int c = 0; c < 3; c++) {
        s->be->backward(s, w1[c], FT_FFT_EVEN);
        s->be->backward(s, w2[c], FT_FFT_EVEN);
    }
    const int nx = L->n[0], ny = L->n[1];
    ft_real *h1[3], *h2[3]; /* the products on the host */
    ft_ns_map3(s, w1, FT_NS_MAP_READ, h1);
    ft_ns_map3(s, w2, FT_NS_MAP_READ, h2);
    FT_OMP(parallel for collapse(2) schedule(static) num_threads(s->opt.threads))
    for (int k = 0; k < L->nz_local; k++)
        for (int j = 0; j < ny; j++) {
            const ft_real *a00 = prow(L, h1[0], k, j), *a11 = prow(L, h1[1], k, j),
                         *a22 = prow(L, h1[2], k, j), *a01 = prow(L, h2[0], k, j),
                         *a10 = prow(L, h2[1], k, j);
            double *out = q + ((size_t)k * ny + j) * nx;
            for (int i = 0; i < nx; i++)
                out[i] = -0.5 * (a00[i] * a00[i] + a11[i] * a11[i] + a22[i] * a22[i]) -
                         a01[i] * a10[i];
        }
    ft_ns_unmap3(s, w1, FT_NS_MAP_READ);
    /* batch 2: A20 A12 A21 (A02 still in work2[2]) */
    gradient_hat(s, 2, 0, w1[0]);
    gradient_hat(s, 1, 2, w1[1]);
    gradient_hat(s, 2, 1, w1[2]);
    for (int c = 0; c < 3; c++)
        s->be->backward(s, w1[c], FT_FFT_EVEN);
    ft_ns_map3(s, w1, FT_NS_MAP_READ, h1);
    FT_OMP(parallel for collapse(2) schedule(static) num_threads(s->opt.threads))
    for (int k = 0; k < L->nz_local; k++)
        for (int j = 0; j < ny; j++) {
            const ft_real *a02 = prow(L, h2[2], k, j), *a20 = prow(L, h1[0], k, j),
                         *a12 = prow(L, h1[1], k, j), *a21 = prow(L, h1[2], k, j);
            double *out = q + ((size_t)k * ny + j) * nx;
            for (int i = 0; i < nx; i++)
                out[i] -= a02[i] * a20[i] + a12[i] * a21[i];
        }
    ft_ns_unmap3(s, w1, FT_NS_MAP_READ);
    ft_ns_unmap3(s, w2, FT_NS_MAP_READ);
}

/* mask ← Σ_p χ_p on this rank's points (the parts' arrays of the last
 * update). */
static void mask_sum(const ft_ns_solver *s, double *mask)
{
    const ft_fft_layout *L = s->layout;
    const int nx = L->n[0], ny = L->n[1];
    memset(mask, 0, (size_t)nx * ny * L->nz_local * sizeof *mask);
    for (int ip = 0; ip < s->nparts; ip++) {
        const ft_ns_part *p = &s->parts[ip];
        if (p->empty)
            continue;
        const ft_ns_box *b = &p->box;
        for (int kb = 0; kb < b->count[2]; kb++)
            for (int jb = 0; jb < b->count[1]; jb++) {
                const double *chi = p->chi + ((size_t)kb * b->count[1] + jb) * b->count[0];
                double *out = mask + ((size_t)(b->lo[2] + kb - L->z0) * ny + (b->lo[1] + jb)) * nx +
                              b->lo[0];
                for (int ib = 0; ib < b->count[0]; ib++)
                    out[ib] += chi[ib];
            }
    }
}

ft_status ft_ns_compute_fields(ft_ns_solver *s, const ft_ns_fields *out, ft_error *err)
{
    if (!s || !out)
        return ft_error_set(err, FT_EINVAL, "cfd: compute_fields needs a solver and outputs");
    const ft_fft_layout *L = s->layout;
    if (L->mirror)
        return ft_error_set(err, FT_EINVAL, "cfd: field output needs the full box, not the half "
                                            "box of mirror_y (symmetry = none)");
    ft_status st = FT_OK;
    s->work_ready = 0;
    /* 1. Π (into out->pressure for now) and the masks, from one
     *    right-hand side at the current time. Its history entry at t is the
     *    one the next step records again (forces.c replaces an entry of the
     *    same time), so the run's future is unchanged. */
    if (out->pressure) {
        if ((st = ft_ns_rhs_transforms(s, s->t, s->uhat, 0, err)) != FT_OK)
            return st;
        s->be->pressure_hat(s, s->work1[0]);
        s->be->backward(s, s->work1[0], FT_FFT_EVEN);
        ft_ns_rows_to_host(s, s->work1[0], 1.0, 0, out->pressure);
    } else if (out->mask) {
        st = ft_fft_agree(s->fft, ft_ns_parts_update(s, s->t, err), err);
        if (st != FT_OK)
            return st;
    }
    if (out->mask)
        mask_sum(s, out->mask);
    /* 2. u and ω; p = Π − |u|²/2 + ⟨|u|²⟩/2 (Parseval: the mean of |u|² is
     *    Σ|û|², so p has zero mean to round-off). */
    const int need_u = out->u[0] || out->u[1] || out->u[2] || out->pressure;
    const int need_w = out->vorticity[0] || out->vorticity[1] || out->vorticity[2];
    if (need_u || need_w) {
        const double half_mean_u2 = need_u && out->pressure ? ft_ns_energy(s) : 0.0;
        for (int c = 0; c < 3; c++)
            s->be->field_copy(s, s->work1[c], s->uhat[c]);
        if (need_w)
            s->be->curl_hat(s, s->uhat, s->work2, NULL);
        for (int c = 0; c < 3; c++) {
            s->be->backward(s, s->work1[c], FT_FFT_EVEN);
            if (out->u[c])
                ft_ns_rows_to_host(s, s->work1[c], 1.0, 0, out->u[c]);
            if (need_w) {
                s->be->backward(s, s->work2[c], FT_FFT_EVEN);
                if (out->vorticity[c])
                    ft_ns_rows_to_host(s, s->work2[c], 1.0, 0, out->vorticity[c]);
            }
        }
        if (out->pressure) {
            const int nx = L->n[0], ny = L->n[1];
            ft_real *h[3]; /* u on the host */
            ft_ns_map3(s, s->work1, FT_NS_MAP_READ, h);
            FT_OMP(parallel for collapse(2) schedule(static) num_threads(s->opt.threads))
            for (int k = 0; k < L->nz_local; k++)
                for (int j = 0; j < ny; j++) {
                    const ft_real *u0 = prow(L, h[0], k, j), *u1 = prow(L, h[1], k, j),
                                 *u2 = prow(L, h[2], k, j);
                    double *p = out->pressure + ((size_t)k * ny + j) * nx;
                    for (int i = 0; i < nx; i++)
                        p[i] += half_mean_u2 -
                                0.5 * (u0[i] * u0[i] + u1[i] * u1[i] + u2[i] * u2[i]);
                }
            ft_ns_unmap3(s, s->work1, FT_NS_MAP_READ);
        }
    }
    /* 3. Q from the nine velocity gradients. */
    if (out->q)
        q_criterion(s, out->q);
    return FT_OK;
}

/* Index m mod n in [0, n). */
static int wrap(long m, int n)
{
    long r = m % n;
    return (int)(r < 0 ? r + n : r);
}

void ft_ns_interpolate(ft_ns_solver *s, const double *field, size_t n, const double *x,
                       double *out)
{
    const ft_fft_layout *L = s->layout;
    const int nx = L->n[0], ny = L->n[1], nz = L->n[2];
    const double *dx = s->grid.dx;
    for (size_t p = 0; p < n; p++) {
        double f[3], w[3];
        long i0[3];
        for (int a = 0; a < 3; a++) {
            f[a] = x[3 * p + a] / dx[a];
            double fl = floor(f[a]);
            i0[a] = (long)fl;
            w[a] = f[a] - fl;
        }
        double v = 0.0;
        for (int c = 0; c < 8; c++) {
            int dk = (c >> 2) & 1, dj = (c >> 1) & 1, di = c & 1;
            int kz = wrap(i0[2] + dk, nz), jy = wrap(i0[1] + dj, ny), ix = wrap(i0[0] + di, nx);
            int k = kz - L->z0;
            if (k < 0 || k >= L->nz_local)
                continue; /* another rank's plane: it adds this corner */
            double wt = (dk ? w[2] : 1.0 - w[2]) * (dj ? w[1] : 1.0 - w[1]) *
                        (di ? w[0] : 1.0 - w[0]);
            v += wt * field[((size_t)k * ny + jy) * nx + ix];
        }
        out[p] = v;
    }
    /* complete the values over the ranks, in chunks an int can count */
    const size_t chunk = 1u << 30;
    for (size_t p = 0; p < n; p += chunk)
        ft_fft_sum(s->fft, out + p, (int)(n - p < chunk ? n - p : chunk));
}

/* ---- the model's field output ------------------------------------------- */

enum { WORK_FIELDS = 6 };

struct ft_cfd_fields_out {
    ft_cfd_fields_geometry g;
    ft_fields_writer *volume;                            /* rank 0 only */
    ft_fields_writer *plane[FT_CFD_INFLOW_PLANES_MAX];   /* rank 0 only */
    ft_plane_grid plane_grid[FT_CFD_INFLOW_PLANES_MAX];
    double *plane_x[FT_CFD_INFLOW_PLANES_MAX];           /* box coordinates [R], 3 per point */
    double *plane_val[4];                                /* u, v, w, scratch per point */
    size_t plane_points_max;
    double *work[WORK_FIELDS];                           /* local scalar fields */
    double *zplane;                                      /* one z-plane, nx ny */
    unsigned next;
    int rank;
};

void ft_cfd_fields_geometry_of(const ft_aero_input *in, const ft_cfd_options *o,
                               const double origin[3], ft_cfd_fields_geometry *g)
{
    memset(g, 0, sizeof *g);
    const ft_vehicle *v = in->vehicle;
    const ft_kinematics *k = in->kinematics;
    g->R = v->wing.spec.length;
    g->f = k->frequency;
    g->rho = in->flight->air.density;
    for (int a = 0; a < 3; a++) {
        g->origin[a] = origin[a];
        g->center[a] = 0.5 * (v->hinge[0][a] + v->hinge[1][a]);
        g->free_stream[a] = -in->flight_state->velocity[a];
    }
    g->u_ref = ft_reference_velocity(v, k); /* 2 Φ f R, Φ = 2 φ_max */
    /* mean stroke plane: body x–y pitched nose-down by the mean β */
    double beta = 0.5 * (k->wing[0].beta + k->wing[1].beta);
    g->axis_u[0] = cos(beta), g->axis_u[2] = sin(beta);
    g->axis_v[1] = 1.0;
    g->normal[0] = -sin(beta), g->normal[2] = cos(beta);
    double dx = fmin(o->box[0] / o->n[0], fmin(o->box[1] / o->n[1], o->box[2] / o->n[2]));
    g->spacing = dx * g->R;
    /* both wings' sweep, inside the box (points beyond it would be
     * periodic images) */
    g->half[0] = fmin(1.1 * g->R, 0.45 * o->box[0] * g->R);
    g->half[1] = fmin(fabs(v->hinge[0][1]) + 1.1 * g->R, 0.45 * o->box[1] * g->R);
    g->n_planes = o->n_inflow_planes;
    for (int i = 0; i < o->n_inflow_planes && i < FT_CFD_INFLOW_PLANES_MAX; i++)
        g->planes[i] = o->inflow_planes[i];
}

void ft_cfd_fields_close(ft_cfd_fields_out **po)
{
    if (!po || !*po)
        return;
    ft_cfd_fields_out *o = *po;
    ft_fields_writer_destroy(&o->volume);
    for (int i = 0; i < FT_CFD_INFLOW_PLANES_MAX; i++) {
        ft_fields_writer_destroy(&o->plane[i]);
        free(o->plane_x[i]);
    }
    for (int i = 0; i < 4; i++)
        free(o->plane_val[i]);
    for (int i = 0; i < WORK_FIELDS; i++)
        free(o->work[i]);
    free(o->zplane);
    free(o);
    *po = NULL;
}

/* Plane i: grid in body coordinates [m] and its points in box coordinates. */
static ft_status plane_setup(ft_cfd_fields_out *o, int i, ft_error *err)
{
    const ft_cfd_fields_geometry *g = &o->g;
    ft_plane_grid *pg = &o->plane_grid[i];
    memset(pg, 0, sizeof *pg);
    for (int a = 0; a < 2; a++) {
        pg->spacing[a] = g->spacing;
        pg->n[a] = (size_t)floor(2.0 * g->half[a] / g->spacing) + 1;
    }
    for (int a = 0; a < 3; a++) {
        double c = g->center[a] + g->planes[i] * g->R * g->normal[a];
        pg->origin[a] = c - g->half[0] * g->axis_u[a] - g->half[1] * g->axis_v[a];
        pg->axis_u[a] = g->axis_u[a];
        pg->axis_v[a] = g->axis_v[a];
    }
    size_t np = pg->n[0] * pg->n[1];
    if (!(o->plane_x[i] = malloc(3 * np * sizeof(double))))
        return ft_error_set(err, FT_ENOMEM, "cfd: out of memory for an inflow plane");
    for (size_t jv = 0; jv < pg->n[1]; jv++)
        for (size_t iu = 0; iu < pg->n[0]; iu++)
            for (int a = 0; a < 3; a++) {
                double xb = pg->origin[a] + (double)iu * pg->spacing[0] * pg->axis_u[a] +
                            (double)jv * pg->spacing[1] * pg->axis_v[a];
                o->plane_x[i][3 * (jv * pg->n[0] + iu) + a] = g->origin[a] + xb / g->R;
            }
    if (np > o->plane_points_max)
        o->plane_points_max = np;
    return FT_OK;
}

ft_status ft_cfd_fields_open(ft_ns_solver *s, const char *dir, unsigned first_index,
                             const ft_cfd_fields_geometry *g, ft_cfd_fields_out **out,
                             ft_error *err)
{
    *out = NULL;
    const ft_fft_layout *L = s->layout;
    if (L->mirror)
        return ft_error_set(err, FT_EINVAL, "cfd: field output needs the full box, not the half "
                                            "box of mirror_y (symmetry = none)");
    ft_cfd_fields_out *o = calloc(1, sizeof *o);
    ft_status st = o ? FT_OK : ft_error_set(err, FT_ENOMEM, "cfd: out of memory for fields");
    if (st == FT_OK) {
        o->g = *g;
        o->rank = L->rank;
        o->next = first_index;
        size_t local = (size_t)L->n[0] * L->n[1] * L->nz_local;
        for (int i = 0; i < WORK_FIELDS && st == FT_OK; i++)
            if (!(o->work[i] = malloc(local * sizeof(double))))
                st = ft_error_set(err, FT_ENOMEM, "cfd: out of memory for the field output");
        if (st == FT_OK && !(o->zplane = malloc((size_t)L->n[0] * L->n[1] * sizeof(double))))
            st = ft_error_set(err, FT_ENOMEM, "cfd: out of memory for the field output");
        for (int i = 0; i < g->n_planes && st == FT_OK; i++)
            st = plane_setup(o, i, err);
        for (int i = 0; i < 4 && st == FT_OK; i++)
            if (!(o->plane_val[i] = malloc((o->plane_points_max + 1) * sizeof(double))))
                st = ft_error_set(err, FT_ENOMEM, "cfd: out of memory for an inflow plane");
    }
    if (st == FT_OK && L->rank == 0) {
        ft_fields_options fo;
        ft_fields_options_default(&fo);
        fo.first_index = first_index;
        ft_grid3 grid;
        for (int a = 0; a < 3; a++) {
            grid.n[a] = (size_t)L->n[a];
            grid.spacing[a] = s->grid.dx[a] * g->R;
            grid.origin[a] = -g->origin[a] * g->R; /* box point 0, body frame */
        }
        st = ft_fields_writer_create(dir, "fields", &grid, &fo, &o->volume, err);
        if (st == FT_OK && ft_fields_writer_frame_count(o->volume) != first_index)
            st = ft_error_set(err, FT_EPARSE,
                              "%s: %u frames of the cycle in progress should be there, %zu "
                              "are: the interrupted run's field files were removed",
                              dir, first_index, ft_fields_writer_frame_count(o->volume));
        for (int i = 0; i < g->n_planes && st == FT_OK; i++) {
            char prefix[64];
            snprintf(prefix, sizeof prefix, "inflow_%gR", g->planes[i]);
            st = ft_fields_writer_create_plane(dir, prefix, &o->plane_grid[i], &fo, &o->plane[i],
                                               err);
            if (st == FT_OK && ft_fields_writer_frame_count(o->plane[i]) != first_index)
                st = ft_error_set(err, FT_EPARSE, "%s: frames of %s are missing", dir, prefix);
        }
    }
    st = ft_fft_agree(s->fft, st, err);
    if (st != FT_OK)
        ft_cfd_fields_close(&o);
    *out = o;
    return st;
}

unsigned ft_cfd_fields_next_index(const ft_cfd_fields_out *o) { return o->next; }

/* Scale a local field in place. */
static void scale(double *f, size_t n, double a)
{
    for (size_t i = 0; i < n; i++)
        f[i] *= a;
}

/* Put local fields comp[0..ncomp) (scalar or vector) plane by plane: each
 * z-plane summed over the ranks onto rank 0, which puts it. */
static ft_status put_field(ft_cfd_fields_out *o, ft_ns_solver *s, ft_fields_frame *fr,
                           const char *name, const char *units, int ncomp,
                           double *const *comp, ft_error *err)
{
    const ft_fft_layout *L = s->layout;
    const size_t plane = (size_t)L->n[0] * L->n[1];
    double *planes[3] = {NULL, NULL, NULL};
    ft_status st = FT_OK;
    for (int c = 0; c < ncomp && st == FT_OK; c++)
        if (!(planes[c] = malloc(plane * sizeof(double))))
            st = ft_error_set(err, FT_ENOMEM, "cfd: out of memory writing %s", name);
    st = ft_fft_agree(s->fft, st, err);
    for (int kz = 0; kz < L->n[2] && st == FT_OK; kz++) {
        int k = kz - L->z0;
        for (int c = 0; c < ncomp; c++) {
            if (k >= 0 && k < L->nz_local)
                memcpy(planes[c], comp[c] + (size_t)k * plane, plane * sizeof(double));
            else
                memset(planes[c], 0, plane * sizeof(double));
            ft_fft_sum(s->fft, planes[c], (int)plane);
        }
        if (fr)
            st = ncomp == 1
                     ? ft_fields_frame_scalar(fr, name, units, (size_t)kz, 1, planes[0], err)
                     : ft_fields_frame_vector(fr, name, units, (size_t)kz, 1,
                                              (const double *const *)planes, err);
        st = ft_fft_agree(s->fft, st, err);
    }
    for (int c = 0; c < 3; c++)
        free(planes[c]);
    return st;
}

/* The inflow planes of this frame: u interpolated at every plane point,
 * then λ = u·n̂ / U_ref (solver units: U_ref / (R f)). */
static ft_status write_planes(ft_cfd_fields_out *o, ft_ns_solver *s, double *const u[3],
                              double t_s, ft_error *err)
{
    const ft_cfd_fields_geometry *g = &o->g;
    const double vs = g->R * g->f, uref = g->u_ref / vs;
    double uinf[3];
    for (int a = 0; a < 3; a++)
        uinf[a] = g->free_stream[a] / vs;
    ft_status st = FT_OK;
    for (int i = 0; i < g->n_planes && st == FT_OK; i++) {
        const ft_plane_grid *pg = &o->plane_grid[i];
        size_t np = pg->n[0] * pg->n[1];
        for (int c = 0; c < 3; c++)
            ft_ns_interpolate(s, u[c], np, o->plane_x[i], o->plane_val[c]);
        if (o->rank != 0)
            continue;
        double *lam = o->plane_val[3];
        ft_fields_frame *fr = NULL;
        st = ft_fields_frame_begin(o->plane[i], t_s, &fr, err);
        for (int pass = 0; pass < 2 && st == FT_OK; pass++) {
            for (size_t p = 0; p < np; p++) {
                double un = 0.0;
                for (int a = 0; a < 3; a++)
                    un += (o->plane_val[a][p] - (pass ? uinf[a] : 0.0)) * g->normal[a];
                lam[p] = un / uref;
            }
            st = ft_fields_frame_scalar(fr, pass ? "induced_inflow_ratio" : "inflow_ratio", "",
                                        0, pg->n[1], lam, err);
        }
        for (int c = 0; c < 3 && st == FT_OK; c++)
            scale(o->plane_val[c], np, vs);
        if (st == FT_OK)
            st = ft_fields_frame_vector(fr, "u", "m/s", 0, pg->n[1],
                                        (const double *const *)o->plane_val, err);
        if (st == FT_OK)
            st = ft_fields_frame_commit(&fr, err);
        else
            ft_fields_frame_abort(&fr);
    }
    return ft_fft_agree(s->fft, st, err);
}

ft_status ft_cfd_fields_write(ft_cfd_fields_out *o, ft_ns_solver *s, ft_error *err)
{
    const ft_cfd_fields_geometry *g = &o->g;
    const ft_fft_layout *L = s->layout;
    const size_t local = (size_t)L->n[0] * L->n[1] * L->nz_local;
    const double t_s = ft_ns_time(s) / g->f;
    double *const u[3] = {o->work[0], o->work[1], o->work[2]};
    double *const w[3] = {o->work[3], o->work[4], o->work[5]};
    ft_fields_frame *fr = NULL;
    ft_status st = FT_OK;
    /* pass 1: u, ω (and the planes from u) */
    ft_ns_fields f1 = {{u[0], u[1], u[2]}, {w[0], w[1], w[2]}, NULL, NULL, NULL};
    st = ft_ns_compute_fields(s, &f1, err);
    if (st == FT_OK)
        st = write_planes(o, s, u, t_s, err);
    if (st == FT_OK && o->rank == 0)
        st = ft_fields_frame_begin(o->volume, t_s, &fr, err);
    st = ft_fft_agree(s->fft, st, err);
    const double vs = g->R * g->f;
    for (int c = 0; c < 3; c++) {
        scale(u[c], local, vs);
        scale(w[c], local, g->f);
    }
    if (st == FT_OK)
        st = put_field(o, s, fr, "u", "m/s", 3, u, err);
    if (st == FT_OK)
        st = put_field(o, s, fr, "vorticity", "1/s", 3, w, err);
    /* pass 2: p, Q, mask into the same arrays */
    ft_ns_fields f2 = {{NULL, NULL, NULL}, {NULL, NULL, NULL}, u[0], u[1], u[2]};
    if (st == FT_OK)
        st = ft_ns_compute_fields(s, &f2, err);
    st = ft_fft_agree(s->fft, st, err);
    if (st == FT_OK) {
        scale(u[0], local, g->rho * vs * vs);
        scale(u[1], local, g->f * g->f);
        double *p = u[0], *q = u[1], *mask = u[2];
        st = put_field(o, s, fr, "p", "Pa", 1, &p, err);
        if (st == FT_OK)
            st = put_field(o, s, fr, "Q", "1/s^2", 1, &q, err);
        if (st == FT_OK)
            st = put_field(o, s, fr, "mask", "", 1, &mask, err);
    }
    if (fr) {
        if (st == FT_OK)
            st = ft_fields_frame_commit(&fr, err);
        else
            ft_fields_frame_abort(&fr);
    }
    st = ft_fft_agree(s->fft, st, err);
    if (st == FT_OK)
        o->next++;
    return st;
}

/* ---- publishing --------------------------------------------------------- */

static int is_dir(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 && S_ISDIR(sb.st_mode);
}

/* Remove the files of a flat directory, then the directory (best effort:
 * what cannot be removed stays). */
static void remove_flat_dir(const char *path)
{
    DIR *d = opendir(path);
    if (!d)
        return;
    struct dirent *e;
    char file[2 * FT_CFD_PATH_MAX];
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        if (snprintf(file, sizeof file, "%s/%s", path, e->d_name) < (int)sizeof file)
            unlink(file);
    }
    closedir(d);
    rmdir(path);
}

ft_status ft_cfd_fields_publish(const char *staging, const char *final, ft_error *err)
{
    if (!is_dir(staging)) {
        if (is_dir(final))
            return FT_OK;
        return ft_error_set(err, FT_EIO, "%s: the fields of the last cycle are missing", staging);
    }
    char old[2 * FT_CFD_PATH_MAX];
    int moved = 0;
    if (is_dir(final)) {
        snprintf(old, sizeof old, "%s.old.%ld", final, (long)getpid());
        if (rename(final, old) != 0)
            return ft_error_set(err, FT_EIO, "%s: cannot move the previous fields aside: %s",
                                final, strerror(errno));
        moved = 1;
    }
    if (rename(staging, final) != 0) {
        int e = errno;
        if (moved)
            rename(old, final);
        return ft_error_set(err, FT_EIO, "%s: cannot publish the fields as %s: %s", staging,
                            final, strerror(e));
    }
    if (moved)
        remove_flat_dir(old);
    return FT_OK;
}

void ft_cfd_fields_discard(const char *staging)
{
    if (is_dir(staging))
        remove_flat_dir(staging);
}
