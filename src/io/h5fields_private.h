/* io/h5fields_private.h — private to io/h5fields_*.c: the writer's state
 * and the rules of a field file, shared by the writer (h5fields_writer.c),
 * its frames (h5fields_frame.c), the XDMF sidecars (h5fields_xdmf.c) and
 * the reader (h5fields_read.c). */
#ifndef FT_IO_H5FIELDS_PRIVATE_H
#define FT_IO_H5FIELDS_PRIVATE_H

#include "io/h5_plumbing.h"

#include "io/fsutil.h"
#include "io/h5fields.h"

#include <stdbool.h>
#include <stddef.h>

/* One field of one frame: what XDMF needs to describe it. */
typedef struct {
    char name[FT_FIELDS_NAME_MAX + 1];
    bool vector;
} ft_fields_desc;

/* A frame listed in the collection. */
typedef struct {
    unsigned index;
    double time;
    int precision; /* bytes per value in the file: 8 or 4 */
    size_t nfields;
    ft_fields_desc *fields;
} ft_fields_entry;

struct ft_fields_writer {
    char *dir;
    char *prefix;
    char *collection_path;
    ft_fields_kind kind;
    ft_grid3 grid;
    ft_plane_grid plane;
    char length_unit[FT_FIELDS_UNIT_MAX + 1];
    char time_unit[FT_FIELDS_UNIT_MAX + 1];
    ft_fields_precision precision;
    unsigned next_index;
    ft_fields_entry *frames;
    size_t nframes, cap;
    ft_fields_frame *open_frame;
};

/* ---- names, grids and shapes (h5fields_layout.c) ------------------------ */

/* A field name: [A-Za-z_][A-Za-z0-9_]*, at most FT_FIELDS_NAME_MAX. */
bool ft_fields_valid_name(const char *s);
/* An output prefix: A-Z a-z 0-9 _ - ., not starting with '.' or '-'. */
bool ft_fields_valid_prefix(const char *s);
/* Units (NULL allowed): printable, at most FT_FIELDS_UNIT_MAX. */
bool ft_fields_valid_units(const char *s);

ft_status ft_fields_check_grid(const ft_grid3 *g, ft_error *err);
ft_status ft_fields_check_plane(const ft_plane_grid *p, ft_error *err);

/* Slowest dimension (z or v) and values per slow index. */
size_t ft_fields_kind_slow(ft_fields_kind kind, const ft_grid3 *g, const ft_plane_grid *p);
size_t ft_fields_kind_row(ft_fields_kind kind, const ft_grid3 *g, const ft_plane_grid *p);
/* HDF5 shape of a field, slowest first; returns the rank. */
int ft_fields_dims(ft_fields_kind kind, const ft_grid3 *g, const ft_plane_grid *p, bool vector,
                   hsize_t dims[4]);
/* Which HDF5 dimension the slabs run along. */
int ft_fields_slab_axis(ft_fields_kind kind);

/* ---- the writer's list of frames (h5fields_writer.c) -------------------- */

void ft_fields_entry_free(ft_fields_entry *e);
/* Append `*e` (its fields move to the list). */
ft_status ft_fields_push_entry(ft_fields_writer *w, ft_fields_entry *e, ft_error *err);

/* ---- XDMF (h5fields_xdmf.c) --------------------------------------------- */

/* The sidecar of one frame, and the temporal collection: the frames listed
 * so far plus `extra`. */
ft_status ft_fields_write_frame_xmf(ft_atomic_file *af, const ft_fields_writer *w,
                                    const ft_fields_entry *e, ft_error *err);
ft_status ft_fields_write_collection(ft_atomic_file *af, const ft_fields_writer *w,
                                     const ft_fields_entry *extra, ft_error *err);

/* ---- reading (h5fields_read.c) ------------------------------------------ */

/* ft_fields_read_info, also giving the bytes per value of the first field
 * (8 when there is none). Runs inside a quiet section. */
ft_status ft_fields_read_info_precision(const char *path, ft_fields_info *info, int *precision,
                                        ft_error *err);

#endif
