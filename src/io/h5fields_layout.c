/* The rules of a field file (io/h5fields_private.h): valid names, prefixes
 * and units, grid and plane checks, and the datasets' shapes, shared by the
 * writer and the reader. */
#define _POSIX_C_SOURCE 200809L

#include "io/h5fields_private.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

static bool is_ident_char(char c, bool first)
{
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_' ||
           (!first && c >= '0' && c <= '9');
}

bool ft_fields_valid_name(const char *s)
{
    if (!s || !s[0] || strlen(s) > FT_FIELDS_NAME_MAX)
        return false;
    for (size_t i = 0; s[i]; i++)
        if (!is_ident_char(s[i], i == 0))
            return false;
    return true;
}

bool ft_fields_valid_prefix(const char *s)
{
    if (!s || !s[0] || strlen(s) > FT_FIELDS_NAME_MAX || s[0] == '.' || s[0] == '-')
        return false;
    for (size_t i = 0; s[i]; i++)
        if (!is_ident_char(s[i], false) && s[i] != '-' && s[i] != '.')
            return false;
    return true;
}

/* Units go into HDF5 attributes only; keep them printable one-liners. */
bool ft_fields_valid_units(const char *s)
{
    if (!s)
        return true;
    if (strlen(s) > FT_FIELDS_UNIT_MAX)
        return false;
    for (size_t i = 0; s[i]; i++)
        if ((unsigned char)s[i] < 0x20 || s[i] == 0x7f)
            return false;
    return true;
}

static bool finite3(const double v[3])
{
    return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}

/* n[0] * ... * n[k-1] * extra without overflowing size_t (and hsize_t). */
static bool product_fits(const size_t *n, size_t k, size_t extra)
{
    size_t p = extra;
    for (size_t i = 0; i < k; i++) {
        if (n[i] == 0 || p > SIZE_MAX / n[i])
            return false;
        p *= n[i];
    }
    return true;
}

ft_status ft_fields_check_grid(const ft_grid3 *g, ft_error *err)
{
    if (!g)
        return ft_error_set(err, FT_EINVAL, "field grid: NULL");
    for (int d = 0; d < 3; d++) {
        if (g->n[d] == 0)
            return ft_error_set(err, FT_EINVAL, "field grid: n[%d] is 0", d);
        if (!(g->spacing[d] > 0.0) || !isfinite(g->spacing[d]))
            return ft_error_set(err, FT_EINVAL, "field grid: spacing[%d] = %g must be > 0", d,
                                g->spacing[d]);
    }
    if (!finite3(g->origin))
        return ft_error_set(err, FT_EINVAL, "field grid: origin is not finite");
    if (!product_fits(g->n, 3, 3 * sizeof(double)))
        return ft_error_set(err, FT_EINVAL, "field grid: %zu x %zu x %zu points is too large",
                            g->n[0], g->n[1], g->n[2]);
    return FT_OK;
}

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

ft_status ft_fields_check_plane(const ft_plane_grid *p, ft_error *err)
{
    if (!p)
        return ft_error_set(err, FT_EINVAL, "field plane: NULL");
    for (int d = 0; d < 2; d++) {
        if (p->n[d] == 0)
            return ft_error_set(err, FT_EINVAL, "field plane: n[%d] is 0", d);
        if (!(p->spacing[d] > 0.0) || !isfinite(p->spacing[d]))
            return ft_error_set(err, FT_EINVAL, "field plane: spacing[%d] = %g must be > 0", d,
                                p->spacing[d]);
    }
    if (!finite3(p->origin) || !finite3(p->axis_u) || !finite3(p->axis_v))
        return ft_error_set(err, FT_EINVAL, "field plane: origin or axes not finite");
    const double tol = 1e-9;
    if (fabs(dot3(p->axis_u, p->axis_u) - 1.0) > tol ||
        fabs(dot3(p->axis_v, p->axis_v) - 1.0) > tol)
        return ft_error_set(err, FT_EINVAL, "field plane: axis_u and axis_v must be unit vectors");
    if (fabs(dot3(p->axis_u, p->axis_v)) > tol)
        return ft_error_set(err, FT_EINVAL, "field plane: axis_u and axis_v must be orthogonal");
    if (!product_fits(p->n, 2, 3 * sizeof(double)))
        return ft_error_set(err, FT_EINVAL, "field plane: %zu x %zu points is too large", p->n[0],
                            p->n[1]);
    return FT_OK;
}

/* Slowest dimension (z or v) and values per slow index (a z-plane or a
 * row of the plane). */
size_t ft_fields_kind_slow(ft_fields_kind kind, const ft_grid3 *g, const ft_plane_grid *p)
{
    return kind == FT_FIELDS_VOLUME ? g->n[2] : p->n[1];
}

size_t ft_fields_kind_row(ft_fields_kind kind, const ft_grid3 *g, const ft_plane_grid *p)
{
    return kind == FT_FIELDS_VOLUME ? g->n[0] * g->n[1] : p->n[0];
}


/* HDF5 shape of a field, slowest first; returns the rank. A plane's
 * datasets have a leading dimension of 1, (1, nv, nu[, 3]), matching its
 * 3DSMesh topology "1 nv nu": ParaView's XDMF (2) reader reads attributes
 * of the same rank as the topology only. */
int ft_fields_dims(ft_fields_kind kind, const ft_grid3 *g, const ft_plane_grid *p, bool vector,
                   hsize_t dims[4])
{
    int r = 0;
    if (kind == FT_FIELDS_VOLUME) {
        dims[r++] = g->n[2];
        dims[r++] = g->n[1];
        dims[r++] = g->n[0];
    } else {
        dims[r++] = 1;
        dims[r++] = p->n[1];
        dims[r++] = p->n[0];
    }
    if (vector)
        dims[r++] = 3;
    return r;
}

/* Which HDF5 dimension the slabs run along: z, or a plane's v. */
int ft_fields_slab_axis(ft_fields_kind kind)
{
    return kind == FT_FIELDS_VOLUME ? 0 : 1;
}
