/* The XDMF 2 sidecars of the field files (io/h5fields_private.h): one per
 * frame and the temporal collection of every frame, which ParaView opens. */
#define _POSIX_C_SOURCE 200809L

#include "io/h5fields_private.h"

#include <stdio.h>

/* ---- XDMF --------------------------------------------------------------- */

/* One <Grid GridType="Uniform"> for frame `e` of writer `w`, indented by
 * `ind` spaces. Dimensions, origin and spacing are slowest first (z y x). */
static ft_status xdmf_grid(ft_atomic_file *af, const ft_fields_writer *w, const ft_fields_entry *e,
                           int ind, ft_error *err)
{
    char h5[FT_FIELDS_NAME_MAX + 32];
    snprintf(h5, sizeof h5, "%s_%04u.h5", w->prefix, e->index);
    ft_status st = ft_atomic_printf(af, err,
                                    "%*s<Grid Name=\"%s_%04u\" GridType=\"Uniform\">\n"
                                    "%*s  <Time Value=\"%.17g\"/>\n",
                                    ind, "", w->prefix, e->index, ind, "", e->time);
    if (st != FT_OK)
        return st;
    char dims[96], vdims[104];
    if (w->kind == FT_FIELDS_VOLUME) {
        const ft_grid3 *g = &w->grid;
        snprintf(dims, sizeof dims, "%zu %zu %zu", g->n[2], g->n[1], g->n[0]);
        st = ft_atomic_printf(
            af, err,
            "%*s  <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"%s\"/>\n"
            "%*s  <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n"
            "%*s    <DataItem Name=\"Origin\" Dimensions=\"3\" NumberType=\"Float\" "
            "Precision=\"8\" Format=\"XML\">%.17g %.17g %.17g</DataItem>\n"
            "%*s    <DataItem Name=\"Spacing\" Dimensions=\"3\" NumberType=\"Float\" "
            "Precision=\"8\" Format=\"XML\">%.17g %.17g %.17g</DataItem>\n"
            "%*s  </Geometry>\n",
            ind, "", dims, ind, "", ind, "", g->origin[2], g->origin[1], g->origin[0], ind, "",
            g->spacing[2], g->spacing[1], g->spacing[0], ind, "");
    } else {
        const ft_plane_grid *p = &w->plane;
        snprintf(dims, sizeof dims, "1 %zu %zu", p->n[1], p->n[0]);
        st = ft_atomic_printf(af, err,
                              "%*s  <Topology TopologyType=\"3DSMesh\" Dimensions=\"%s\"/>\n"
                              "%*s  <Geometry GeometryType=\"XYZ\">\n"
                              "%*s    <DataItem Dimensions=\"%s 3\" NumberType=\"Float\" "
                              "Precision=\"8\" Format=\"HDF\">%s:/mesh/xyz</DataItem>\n"
                              "%*s  </Geometry>\n",
                              ind, "", dims, ind, "", ind, "", dims, h5, ind, "");
    }
    for (size_t k = 0; st == FT_OK && k < e->nfields; k++) {
        const ft_fields_desc *fd = &e->fields[k];
        snprintf(vdims, sizeof vdims, "%s%s", dims, fd->vector ? " 3" : "");
        st = ft_atomic_printf(af, err,
                              "%*s  <Attribute Name=\"%s\" AttributeType=\"%s\" Center=\"Node\">\n"
                              "%*s    <DataItem Dimensions=\"%s\" NumberType=\"Float\" "
                              "Precision=\"%d\" Format=\"HDF\">%s:/%s</DataItem>\n"
                              "%*s  </Attribute>\n",
                              ind, "", fd->name, fd->vector ? "Vector" : "Scalar", ind, "", vdims,
                              e->precision, h5, fd->name, ind, "");
    }
    if (st == FT_OK)
        st = ft_atomic_printf(af, err, "%*s</Grid>\n", ind, "");
    return st;
}

static ft_status xdmf_head(ft_atomic_file *af, ft_error *err)
{
    return ft_atomic_printf(af, err,
                            "<?xml version=\"1.0\" ?>\n"
                            "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
                            "<Xdmf Version=\"2.0\">\n"
                            "  <Domain>\n");
}

static ft_status xdmf_tail(ft_atomic_file *af, ft_error *err)
{
    return ft_atomic_printf(af, err, "  </Domain>\n</Xdmf>\n");
}

ft_status ft_fields_write_frame_xmf(ft_atomic_file *af, const ft_fields_writer *w,
                                    const ft_fields_entry *e, ft_error *err)
{
    ft_status st = xdmf_head(af, err);
    if (st == FT_OK)
        st = xdmf_grid(af, w, e, 4, err);
    if (st == FT_OK)
        st = xdmf_tail(af, err);
    return st;
}

/* The temporal collection: the frames listed so far plus `extra`. */
ft_status ft_fields_write_collection(ft_atomic_file *af, const ft_fields_writer *w,
                                     const ft_fields_entry *extra, ft_error *err)
{
    ft_status st = xdmf_head(af, err);
    if (st == FT_OK)
        st = ft_atomic_printf(af, err,
                              "    <Grid Name=\"%s\" GridType=\"Collection\" "
                              "CollectionType=\"Temporal\">\n",
                              w->prefix);
    for (size_t i = 0; st == FT_OK && i < w->nframes; i++)
        st = xdmf_grid(af, w, &w->frames[i], 6, err);
    if (st == FT_OK)
        st = xdmf_grid(af, w, extra, 6, err);
    if (st == FT_OK)
        st = ft_atomic_printf(af, err, "    </Grid>\n");
    if (st == FT_OK)
        st = xdmf_tail(af, err);
    return st;
}
