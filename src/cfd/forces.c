/* Part loads: penalization integrals over the part boxes plus the
 * unsteady correction (forces.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cfd/backend.h"
#include "cfd/forces.h"
#include "cfd/omp.h"
#include "cfd/parts.h"

/* Accumulators of one box pass (x the point, r = x − x0). */
enum {
    ACC_F = 0,          /* ∫ (χ/C_η)(u − u_s)            3 */
    ACC_M = 3,          /* ∫ r × (χ/C_η)(u − u_s)        3 */
    ACC_VOL = 6,        /* ∫ χ                           1 */
    ACC_FIRST = 7,      /* ∫ χ x                         3 */
    ACC_MOMENTUM = 10,  /* P = ∫ χ u_s                   3 */
    ACC_ANGULAR = 13,   /* A = ∫ x × χ u_s (about 0)     3 */
    ACC_COUNT = 16
};

/* Sums of one z-plane kb of the part's box into out[ACC_COUNT], moments
 * about x0; rows weighted by the mirror weight (grid.h) when `mirror`. u:
 * the velocity on the part's box, in the box's layout (gather_box). */
static void plane_integrals(const ft_ns_solver *s, const ft_ns_part *p, ft_real *const u[3],
                            int want_loads, double pen_dt, int kb, const double x0[3], int mirror,
                            double out[ACC_COUNT])
{
    const double inv_eta = 1.0 / s->opt.c_eta;
    const double rate = pen_dt * inv_eta, inv_dt = pen_dt > 0.0 ? 1.0 / pen_dt : 0.0;
    const double *dx = s->grid.dx;
    const int cx = p->box.count[0], cy = p->box.count[1];
    const int *lo = p->box.lo;
    memset(out, 0, ACC_COUNT * sizeof *out);
    for (int jb = 0; jb < cy; jb++) {
        double a[ACC_COUNT] = {0};
        size_t brow = ((size_t)kb * cy + jb) * cx;
        const double y = (lo[1] + jb) * dx[1], z = (lo[2] + kb) * dx[2];
        for (int ib = 0; ib < cx; ib++) {
            double chi = p->chi[brow + ib];
            if (chi == 0.0)
                continue;
            const double x = (lo[0] + ib) * dx[0];
            double vs[3] = {p->us[0][brow + ib], p->us[1][brow + ib], p->us[2][brow + ib]};
            double m[3] = {chi * vs[0], chi * vs[1], chi * vs[2]};
            a[ACC_VOL] += chi;
            a[ACC_FIRST + 0] += chi * x;
            a[ACC_FIRST + 1] += chi * y;
            a[ACC_FIRST + 2] += chi * z;
            a[ACC_MOMENTUM + 0] += m[0];
            a[ACC_MOMENTUM + 1] += m[1];
            a[ACC_MOMENTUM + 2] += m[2];
            a[ACC_ANGULAR + 0] += y * m[2] - z * m[1];
            a[ACC_ANGULAR + 1] += z * m[0] - x * m[2];
            a[ACC_ANGULAR + 2] += x * m[1] - y * m[0];
            if (!want_loads)
                continue;
            /* explicit rate χ/C_η, or what the exact step removes per Δt */
            const double c = pen_dt > 0.0 ? ft_ns_split_removed(chi * rate) * inv_dt : chi * inv_eta;
            const double f[3] = {c * (u[0][brow + ib] - vs[0]), c * (u[1][brow + ib] - vs[1]),
                                 c * (u[2][brow + ib] - vs[2])};
            const double r[3] = {x - x0[0], y - x0[1], z - x0[2]};
            a[ACC_F + 0] += f[0];
            a[ACC_F + 1] += f[1];
            a[ACC_F + 2] += f[2];
            a[ACC_M + 0] += r[1] * f[2] - r[2] * f[1];
            a[ACC_M + 1] += r[2] * f[0] - r[0] * f[2];
            a[ACC_M + 2] += r[0] * f[1] - r[1] * f[0];
        }
        const double w = mirror ? ft_ns_mirror_weight(&s->grid, lo[1] + jb) : 1.0;
        for (int i = 0; i < ACC_COUNT; i++)
            out[i] += w * a[i];
    }
}

/* One pass over the part's box: planes in parallel, each into its own
 * partial sums, added in plane order afterwards, so the loads are the same
 * bits at any thread count (an OpenMP reduction adds the threads' sums in
 * the order they finish). Falls back to one thread's order if the partial
 * array cannot be allocated. */
static void box_integrals(const ft_ns_solver *s, const ft_ns_part *p, ft_real *const u[3],
                          int want_loads, double pen_dt, double acc[ACC_COUNT])
{
    const int cz = p->box.count[2];
    /* a part on the mirror plane: moments about x0's foot on the plane
     * (mirror_whole moves them to x0) */
    const int mirror = s->layout->mirror && p->on_mirror == 1;
    const double x0[3] = {p->moment_point[0], mirror ? 0.0 : p->moment_point[1],
                          p->moment_point[2]};
    double total[ACC_COUNT] = {0};
    double *part = malloc((size_t)(cz > 0 ? cz : 1) * ACC_COUNT * sizeof *part);
    if (part) {
        FT_OMP(parallel for schedule(static) num_threads(s->opt.threads))
        for (int kb = 0; kb < cz; kb++)
            plane_integrals(s, p, u, want_loads, pen_dt, kb, x0, mirror,
                            part + (size_t)kb * ACC_COUNT);
        for (int kb = 0; kb < cz; kb++)
            for (int i = 0; i < ACC_COUNT; i++)
                total[i] += part[(size_t)kb * ACC_COUNT + i];
        free(part);
    } else {
        double a[ACC_COUNT];
        for (int kb = 0; kb < cz; kb++) {
            plane_integrals(s, p, u, want_loads, pen_dt, kb, x0, mirror, a);
            for (int i = 0; i < ACC_COUNT; i++)
                total[i] += a[i];
        }
    }
    for (int i = 0; i < ACC_COUNT; i++)
        acc[i] = total[i] * s->grid.dV;
}

/* A part on the mirror plane of a half box is its own mirror image: with
 * the planes 0 < y < Ly/2 weighted twice (box_integrals), the integrals of
 * the components even in y are the whole part's, and the odd ones
 * (F_y, P_y, ∫χy; M_x, M_z about a point on the plane, A_x, A_z about the
 * origin, which is on it) vanish. The moment about x0 is then
 *   M = M' − (0, x0_y, 0) × F,  M' = (0, M'_y, 0) about x0's foot. */
static void mirror_whole(const ft_ns_part *p, double acc[ACC_COUNT])
{
    acc[ACC_F + 1] = acc[ACC_FIRST + 1] = acc[ACC_MOMENTUM + 1] = 0.0;
    acc[ACC_M + 0] = acc[ACC_M + 2] = acc[ACC_ANGULAR + 0] = acc[ACC_ANGULAR + 2] = 0.0;
    const double y0 = p->moment_point[1];
    acc[ACC_M + 0] = -y0 * acc[ACC_F + 2];
    acc[ACC_M + 2] = y0 * acc[ACC_F + 0];
}

/* Push (t, P, A) into the history, replacing the
 * newest entry when it has the same time (a mask evaluated twice). */
static void record(ft_ns_part *p, double t, const double acc[ACC_COUNT])
{
    if (p->nhist == 0 || p->hist_t[0] != t) {
        for (int h = 2; h > 0; h--) {
            p->hist_t[h] = p->hist_t[h - 1];
            memcpy(p->hist_momentum[h], p->hist_momentum[h - 1], sizeof p->hist_momentum[h]);
            memcpy(p->hist_angular[h], p->hist_angular[h - 1], sizeof p->hist_angular[h]);
        }
        if (p->nhist < 3)
            p->nhist++;
    }
    p->hist_t[0] = t;
    memcpy(p->hist_momentum[0], acc + ACC_MOMENTUM, sizeof p->hist_momentum[0]);
    memcpy(p->hist_angular[0], acc + ACC_ANGULAR, sizeof p->hist_angular[0]);
}

/* Backward-difference weights w[0..2] of d/dt at the newest time (forces.h);
 * returns the order. */
static int derivative_weights(const ft_ns_part *p, double w[3])
{
    w[0] = w[1] = w[2] = 0.0;
    if (p->nhist >= 3) {
        double h1 = p->hist_t[0] - p->hist_t[1], h2 = p->hist_t[1] - p->hist_t[2];
        w[0] = (2.0 * h1 + h2) / (h1 * (h1 + h2));
        w[1] = -(h1 + h2) / (h1 * h2);
        w[2] = h1 / (h2 * (h1 + h2));
        return 2;
    }
    if (p->nhist == 2) {
        double h1 = p->hist_t[0] - p->hist_t[1];
        w[0] = 1.0 / h1;
        w[1] = -1.0 / h1;
        return 1;
    }
    return 0;
}

/* The box integrals of part p from the physical velocity `field`,
 * gathered by the backend on the part's box into its own buffer (a few
 * points cross to the host). */
static void part_integrals(ft_ns_solver *s, const ft_ns_part *p, ft_real *const field[3],
                           int want_loads, double pen_dt, double acc[ACC_COUNT])
{
    const size_t n = (size_t)p->box.count[0] * p->box.count[1] * p->box.count[2];
    ft_real *const u[3] = {p->gather, p->gather + n, p->gather + 2 * n};
    s->be->gather_box(s, field, &p->box, u);
    box_integrals(s, p, u, want_loads, pen_dt, acc);
}

void ft_ns_forces_compute(ft_ns_solver *s, double t, ft_real *const field[3], int want_loads,
                          double pen_dt)
{
    double t_start = ft_fft_wtime();
    for (int i = 0; i < s->nparts; i++) {
        ft_ns_part *p = &s->parts[i];
        double acc[ACC_COUNT] = {0};
        if (!p->empty)
            part_integrals(s, p, field, want_loads, pen_dt, acc);
        ft_fft_sum(s->fft, acc, ACC_COUNT);
        if (s->layout->mirror && p->on_mirror == 1)
            mirror_whole(p, acc);
        record(p, t, acc);
        if (!want_loads)
            continue;
        ft_ns_loads *l = &p->loads;
        memset(l, 0, sizeof *l);
        l->t = t;
        double w[3];
        l->unsteady_order = derivative_weights(p, w);
        l->volume = acc[ACC_VOL];
        for (int c = 0; c < 3; c++) {
            l->force_penal[c] = acc[ACC_F + c];
            l->moment_penal[c] = acc[ACC_M + c];
            l->momentum[c] = acc[ACC_MOMENTUM + c];
            l->moment_point[c] = p->moment_point[c];
            l->centroid[c] = l->volume > 0.0 ? acc[ACC_FIRST + c] / l->volume : p->moment_point[c];
            for (int h = 0; h < p->nhist; h++) {
                l->force_unsteady[c] += w[h] * p->hist_momentum[h][c];
                l->moment_unsteady[c] += w[h] * p->hist_angular[h][c]; /* dA/dt */
            }
        }
        /* About x0 (fixed): d/dt ∫ (x − x0) × χ u_s = dA/dt − x0 × dP/dt. */
        const double *x0 = p->moment_point, *dp = l->force_unsteady;
        l->moment_unsteady[0] -= x0[1] * dp[2] - x0[2] * dp[1];
        l->moment_unsteady[1] -= x0[2] * dp[0] - x0[0] * dp[2];
        l->moment_unsteady[2] -= x0[0] * dp[1] - x0[1] * dp[0];
        for (int c = 0; c < 3; c++) {
            l->force[c] = l->force_penal[c] + l->force_unsteady[c];
            l->moment[c] = l->moment_penal[c] + l->moment_unsteady[c];
        }
    }
    s->force_seconds += ft_fft_wtime() - t_start;
}
