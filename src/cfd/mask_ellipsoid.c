/* Mask provider: a rigidly moving ellipsoid (a sphere when the semi-axes
 * are equal) with a smoothed edge (flaptrim/ns.h, ft_ns_ellipsoid).
 *
 * At time t, centre c(t) = c0 + V (t − t0) and axes e_j(t) = R(t) e_j(0),
 * R(t) the rotation by |Ω| (t − t0) about Ω/|Ω| (Rodrigues). A point x has
 * body coordinates ξ_j = e_j · (x − c) and
 *   ρ = (Σ_j ξ_j²/a_j²)^{1/2},   q = (Σ_j ξ_j²/a_j⁴)^{1/2} = ρ |∇ρ|,
 *   d = (ρ − 1)/|∇ρ| = ρ (ρ − 1)/q,
 * the first-order signed distance to the surface ρ = 1 (exact for a
 * sphere: d = r − a). Mask and velocity:
 *   χ = 1 (d <= −h),  ½ (1 − sin(π d/(2h))) (|d| < h),  0 (d >= h),
 *   u_s = V + Ω × (x − c).
 * The χ = ½ level is the surface, so the smoothed body has the volume of
 * the sharp one to O(h²). Support: since q <= ρ/a_min, d < h implies
 * ρ < 1 + h/a_min, so the box of the ellipsoid with semi-axes
 * a_j (1 + h/a_min) contains it; its half-width along grid axis i is
 * (Σ_j (â_j e_j,i)²)^{1/2}.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cfd/mask_step.h"
#include "cfd/solver.h"
#include "core/linalg.h"

typedef struct {
    ft_ns_ellipsoid e; /* axes orthonormal, smoothing > 0 */
    double t0;
    double a_min;
} ellipsoid;

/* Centre and axes (rows) at time t. */
static void pose(const ellipsoid *el, double t, double c[3], double axes[3][3])
{
    double tau = t - el->t0;
    for (int i = 0; i < 3; i++)
        c[i] = el->e.center[i] + el->e.velocity[i] * tau;
    double w = v3_norm(el->e.omega), angle = w * tau;
    if (w == 0.0 || angle == 0.0) {
        memcpy(axes, el->e.axes, sizeof el->e.axes);
        return;
    }
    double n[3] = {el->e.omega[0] / w, el->e.omega[1] / w, el->e.omega[2] / w};
    double co = cos(angle), si = sin(angle);
    for (int j = 0; j < 3; j++) {
        const double *v = el->e.axes[j];
        double nxv[3];
        v3_cross(n, v, nxv);
        double nv = v3_dot(n, v);
        for (int i = 0; i < 3; i++)
            axes[j][i] = v[i] * co + nxv[i] * si + n[i] * nv * (1.0 - co);
    }
}

/* Half-widths of the support box along the grid axes (see top). */
static void half_widths(const ellipsoid *el, const double axes[3][3], double hw[3])
{
    double grow = 1.0 + el->e.smoothing / el->a_min;
    for (int i = 0; i < 3; i++) {
        double s2 = 0.0;
        for (int j = 0; j < 3; j++) {
            double v = el->e.semi_axes[j] * grow * axes[j][i];
            s2 += v * v;
        }
        hw[i] = sqrt(s2);
    }
}

static ft_status ellipsoid_bounds(void *ctx, double t, double lo[3], double hi[3], ft_error *err)
{
    (void)err;
    const ellipsoid *el = ctx;
    double c[3], axes[3][3], hw[3];
    pose(el, t, c, axes);
    half_widths(el, M3C(axes), hw);
    for (int i = 0; i < 3; i++) {
        lo[i] = c[i] - hw[i];
        hi[i] = c[i] + hw[i];
    }
    return FT_OK;
}

static ft_status ellipsoid_fill(void *ctx, double t, const ft_ns_box *box, double *chi,
                                double *const us[3], ft_error *err)
{
    (void)err;
    const ellipsoid *el = ctx;
    double c[3], axes[3][3];
    pose(el, t, c, axes);
    const double *a = el->e.semi_axes, *V = el->e.velocity, *W = el->e.omega;
    const double h = el->e.smoothing;
    size_t n = 0;
    for (int k = 0; k < box->count[2]; k++)
        for (int j = 0; j < box->count[1]; j++)
            for (int i = 0; i < box->count[0]; i++, n++) {
                double r[3] = {(box->lo[0] + i) * box->dx[0] - c[0],
                               (box->lo[1] + j) * box->dx[1] - c[1],
                               (box->lo[2] + k) * box->dx[2] - c[2]};
                double rho2 = 0.0, q2 = 0.0;
                for (int m = 0; m < 3; m++) {
                    double xi = v3_dot(axes[m], r), s = xi / (a[m] * a[m]);
                    rho2 += xi * s;
                    q2 += s * s;
                }
                double x = 1.0;
                if (q2 > 0.0) {
                    double rho = sqrt(rho2);
                    x = ft_smooth_step(rho * (rho - 1.0) / sqrt(q2), h);
                }
                chi[n] = x;
                double wr[3];
                v3_cross(W, r, wr);
                for (int m = 0; m < 3; m++)
                    us[m][n] = V[m] + wr[m];
            }
    return FT_OK;
}

static void ellipsoid_destroy(void *ctx) { free(ctx); }

static const ft_ns_part_type moving_ellipsoid = {
    "ellipsoid", 0, ellipsoid_bounds, ellipsoid_fill, ellipsoid_destroy};
static const ft_ns_part_type fixed_ellipsoid = {
    "ellipsoid", FT_NS_PART_STATIC, ellipsoid_bounds, ellipsoid_fill, ellipsoid_destroy};

ft_status ft_ns_add_ellipsoid(ft_ns_solver *s, const ft_ns_ellipsoid *e, int *part_id,
                              ft_error *err)
{
    ellipsoid *el = calloc(1, sizeof *el);
    if (!el)
        return ft_error_set(err, FT_ENOMEM, "cfd: out of memory for an ellipsoid");
    el->e = *e;
    el->t0 = s->opt.t0;
    double any = 0.0;
    for (int j = 0; j < 3; j++)
        for (int i = 0; i < 3; i++)
            any += fabs(e->axes[j][i]);
    if (any == 0.0)
        m3_identity(el->e.axes);
    for (int j = 0; j < 3; j++)
        for (int i = 0; i < 3; i++) {
            double dot = v3_dot(el->e.axes[j], el->e.axes[i]);
            if (fabs(dot - (i == j)) > 1e-9) {
                free(el);
                return ft_error_set(err, FT_EINVAL, "cfd: ellipsoid axes are not orthonormal");
            }
        }
    el->a_min = INFINITY;
    for (int j = 0; j < 3; j++) {
        if (!(e->semi_axes[j] > 0.0) || !isfinite(e->semi_axes[j]) || !isfinite(e->center[j]) ||
            !isfinite(e->velocity[j]) || !isfinite(e->omega[j])) {
            free(el);
            return ft_error_set(err, FT_EINVAL,
                                "cfd: ellipsoid needs finite centre, velocity, omega and "
                                "semi-axes > 0");
        }
        el->a_min = fmin(el->a_min, e->semi_axes[j]);
    }
    if (!(el->e.smoothing > 0.0))
        el->e.smoothing =
            1.5 * fmax(s->grid.dx[0], fmax(s->grid.dx[1], s->grid.dx[2]));
    int rotating = v3_norm(e->omega) > 0.0;
    int moving = rotating || v3_norm(e->velocity) > 0.0;
    double hw[3], max_extent[3];
    half_widths(el, M3C(el->e.axes), hw);
    double r_max = 0.0;
    for (int j = 0; j < 3; j++)
        r_max = fmax(r_max, e->semi_axes[j] * (1.0 + el->e.smoothing / el->a_min));
    for (int i = 0; i < 3; i++)
        max_extent[i] = rotating ? 2.0 * r_max : 2.0 * hw[i];
    return ft_ns_add_part(s, moving ? &moving_ellipsoid : &fixed_ellipsoid, el, max_extent,
                          part_id, err);
}
