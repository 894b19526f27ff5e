/* io/h5fields.h — private: flow fields as HDF5 files with XDMF sidecars that
 * ParaView opens directly.
 *
 * One writer per output series (e.g. prefix "fields" for the 3-D fields,
 * "inflow" for a plane). Each output time is a *frame*:
 *
 *   DIR/PREFIX_0003.h5    the data of frame 3 (datasets + attributes)
 *   DIR/PREFIX_0003.xmf   XDMF 2 description of that one file
 *   DIR/PREFIX.xmf        temporal collection of every frame so far
 *
 * All three are written to temporaries in DIR and renamed into place when the
 * frame is committed (.h5 first, then its .xmf, then the collection), so an
 * interrupted run never leaves a half-written file under a final name and the
 * collection only ever lists complete frames. docs/fields-and-checkpoints.md
 * describes the layout for users.
 *
 * Grid and layout. Fields live on the points of a uniform periodic grid:
 * point (i, j, k) is at origin + (i dx, j dy, k dz), 0 <= i < nx, ... The box
 * is nx dx × ny dy × nz dz; point nx is point 0 again, so it is not stored.
 * Arrays are row-major with x fastest: value (i, j, k) of a scalar is at
 * [(k * ny + j) * nx + i]. In the HDF5 file a scalar is a dataset of shape
 * (nz, ny, nx) and a vector one of shape (nz, ny, nx, 3) (components
 * interleaved: what ParaView's XDMF readers take as AttributeType="Vector").
 * XDMF lists dimensions, origin and spacing slowest first (z y x); the
 * writer does that, callers always pass x, y, z.
 *
 * Slab decomposition. Every put call carries a range [first, first + count)
 * of the slowest index (z for a volume, v for a plane) and only that slab's
 * data: a rank of a z-slab decomposition passes its local planes as they
 * are. This implementation writes with serial HDF5 from one process: the
 * other ranks send their slabs to that process, which may put them one after
 * another as they arrive (no full gather needed). Slabs of one field may come
 * in any order; overlaps are refused and a frame whose fields are not
 * complete is refused at commit. A parallel-HDF5 implementation can keep
 * this API (each rank putting its own slab into the shared file).
 *
 * Errors. HDF5's automatic error printing is switched off for the duration
 * of each call here (saved with H5Eget_auto2 and restored before returning,
 * so the host's own setting is back when we return; with Debian's
 * thread-safe HDF5 the setting is per thread). The innermost HDF5 message is
 * appended to ours instead.
 *
 * Threads: writers are caller-owned objects with no shared state; do not use
 * one writer from two threads at once. Numbers in XML use "%.17g", which
 * assumes the "C" numeric locale (the flaptrim program never changes it).
 */
#ifndef FT_IO_H5FIELDS_H
#define FT_IO_H5FIELDS_H

#include "flaptrim/status.h"

#include <stdbool.h>
#include <stddef.h>

enum {
    /* Longest field name, writer prefix; both are [A-Za-z_][A-Za-z0-9_]* (a
     * prefix may also contain '-' and '.'). */
    FT_FIELDS_NAME_MAX = 63,
    FT_FIELDS_UNIT_MAX = 63,
    /* Most fields in one frame. */
    FT_FIELDS_MAX = 64,
    /* Format version written in the "format_version" root attribute. */
    FT_FIELDS_FORMAT_VERSION = 1
};

/* Value written in the "format" root attribute of every field file. */
#define FT_FIELDS_FORMAT "flaptrim-fields"

/* A uniform periodic 3-D grid (see the header comment). */
typedef struct ft_grid3 {
    size_t n[3];       /* nx, ny, nz: points per direction (the period), >= 1 */
    double origin[3];  /* position of point (0, 0, 0), length unit */
    double spacing[3]; /* dx, dy, dz > 0, length unit */
} ft_grid3;

/* A plane placed in 3-D space: point (i, j) is at
 * origin + i du axis_u + j dv axis_v, 0 <= i < nu, 0 <= j < nv. Values are
 * row-major with u fastest: [j * nu + i]; datasets have shape (1, nv, nu) or
 * (1, nv, nu, 3) (the leading 1 is what ParaView's XDMF 2 reader needs). The
 * plane need not be aligned with the box (a plane parallel to the stroke
 * plane is not), so its XDMF gives every point's position (/mesh/xyz). */
typedef struct ft_plane_grid {
    size_t n[2];       /* nu, nv >= 1 */
    double origin[3];  /* position of point (0, 0) */
    double axis_u[3];  /* unit vector along u */
    double axis_v[3];  /* unit vector along v, orthogonal to axis_u */
    double spacing[2]; /* du, dv > 0 */
} ft_plane_grid;

/* Precision of the values in the file (callers always pass doubles). */
typedef enum { FT_FIELDS_DOUBLE = 0, FT_FIELDS_FLOAT = 1 } ft_fields_precision;

typedef struct ft_fields_options {
    const char *length_unit;       /* stored as an attribute; default "m" */
    const char *time_unit;         /* default "s" */
    ft_fields_precision precision; /* default FT_FIELDS_DOUBLE (exact) */
    /* Index of the first frame this writer writes. Frames PREFIX_NNNN.h5
     * with NNNN < first_index already in DIR (a run being resumed) are read
     * back and listed in the collection before the new ones; missing ones
     * are skipped, unreadable ones are an error. Default 0. */
    unsigned first_index;
} ft_fields_options;

/* Fill `o` with the defaults above. */
void ft_fields_options_default(ft_fields_options *o);

typedef struct ft_fields_writer ft_fields_writer;
typedef struct ft_fields_frame ft_fields_frame;

/* Start a series of 3-D frames in directory `dir` (created if missing) with
 * file names from `prefix`. `grid` is copied; `opts` may be NULL (defaults).
 * Errors: FT_EINVAL (bad prefix, grid or options), FT_EIO, FT_ENOMEM, and
 * FT_EPARSE for an unreadable earlier frame when resuming. */
ft_status ft_fields_writer_create(const char *dir, const char *prefix, const ft_grid3 *grid,
                                  const ft_fields_options *opts, ft_fields_writer **out,
                                  ft_error *err);

/* Same for 2-D frames on a plane. */
ft_status ft_fields_writer_create_plane(const char *dir, const char *prefix,
                                        const ft_plane_grid *plane,
                                        const ft_fields_options *opts, ft_fields_writer **out,
                                        ft_error *err);

/* Free the writer (aborting an open frame). Published files stay. NULL or
 * *NULL is accepted; sets *w to NULL. */
void ft_fields_writer_destroy(ft_fields_writer **w);

/* Index the next frame will get (store it in a checkpoint to resume). */
unsigned ft_fields_writer_next_index(const ft_fields_writer *w);

/* Frames listed in the collection (adopted plus committed). */
size_t ft_fields_writer_frame_count(const ft_fields_writer *w);

/* Path of the collection file, DIR/PREFIX.xmf (owned by the writer). */
const char *ft_fields_writer_collection_path(const ft_fields_writer *w);

/* Open frame number ft_fields_writer_next_index(w) at time `time` (finite,
 * later than every frame already listed). One frame at a time per writer.
 * `*out` is owned by the writer until committed or aborted. */
ft_status ft_fields_frame_begin(ft_fields_writer *w, double time, ft_fields_frame **out,
                                ft_error *err);

/* Put slab [first, first + count) of the slowest index of scalar field
 * `name` (units `units`, e.g. "1/s"; NULL or "" for none): `data` holds
 * count * ny * nx values (volume) or count * nu values (plane) in the layout
 * of the header comment. The first put of a name creates the field; later
 * puts of it must agree on kind and units and must not overlap. A rejected
 * put writes nothing and leaves the frame usable. Errors: FT_EINVAL (bad
 * name, range, overlap, kind/units mismatch, too many fields), FT_EIO. */
ft_status ft_fields_frame_scalar(ft_fields_frame *f, const char *name, const char *units,
                                 size_t first, size_t count, const double *data, ft_error *err);

/* Same for a vector field given as three component arrays comp[0..2] (x, y,
 * z components), each in the scalar layout; stored interleaved. */
ft_status ft_fields_frame_vector(ft_fields_frame *f, const char *name, const char *units,
                                 size_t first, size_t count, const double *const comp[3],
                                 ft_error *err);

/* Finish the frame: every field must be complete (FT_EINVAL naming the
 * field and its missing range otherwise). Writes and publishes PREFIX_NNNN.h5,
 * PREFIX_NNNN.xmf and the updated PREFIX.xmf; on failure none of the three
 * changes and the frame index is not used up. Always frees `*f`. */
ft_status ft_fields_frame_commit(ft_fields_frame **f, ft_error *err);

/* Drop the frame; nothing is published. NULL or *NULL is accepted. */
void ft_fields_frame_abort(ft_fields_frame **f);

/* ---- reading back ------------------------------------------------------- */

typedef enum { FT_FIELDS_VOLUME = 3, FT_FIELDS_PLANE = 2 } ft_fields_kind;

/* What a field file holds (no field data). */
typedef struct ft_fields_info {
    ft_fields_kind kind;
    double time;
    unsigned index;
    ft_grid3 grid;        /* kind == FT_FIELDS_VOLUME */
    ft_plane_grid plane;  /* kind == FT_FIELDS_PLANE */
    size_t nfields;                               /* <= FT_FIELDS_MAX */
    char names[FT_FIELDS_MAX][FT_FIELDS_NAME_MAX + 1]; /* in name order */
    bool is_vector[FT_FIELDS_MAX];
} ft_fields_info;

/* Read the attributes of field file `path`. FT_EIO if it cannot be opened,
 * FT_EPARSE if it is not a flaptrim field file of a known version. */
ft_status ft_fields_read_info(const char *path, ft_fields_info *info, ft_error *err);

/* Read slab [first, first + count) of scalar field `name` of `path` into
 * `data` (layout as for ft_fields_frame_scalar). FT_EKEY if there is no
 * such field, FT_EINVAL for a vector field or a range outside the grid. */
ft_status ft_fields_read_scalar(const char *path, const char *name, size_t first, size_t count,
                                double *data, ft_error *err);

/* Same for a vector field, into three component arrays. */
ft_status ft_fields_read_vector(const char *path, const char *name, size_t first, size_t count,
                                double *const comp[3], ft_error *err);

#endif
