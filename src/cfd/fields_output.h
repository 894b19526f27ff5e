/* Flow-field output of the CFD model (private): the fields of
 * flaptrim/ns_io.h in SI units and body-frame coordinates as HDF5 + XDMF
 * frames (io/h5fields.h), and the inflow ratio on planes parallel to the
 * stroke plane (docs/theory.md §9).
 *
 * Frame and units of the files. Coordinates are body-frame positions
 * relative to the CG [m] (x forward, y right, z down): box point x_box [R]
 * is at (x_box − origin) R. Velocity [m/s] is that of the air relative to
 * the body, in body axes (the free stream −V_B included); vorticity [1/s];
 * pressure [Pa], ρ (R f)² p with the gauge of ns_io.h (zero box mean);
 * Q [1/s²]; mask [-] = Σ χ. Times [s].
 *
 * Series in the directory: "fields" (3-D: u, vorticity, p, Q, mask) and,
 * per plane at distance d below the hinges, "inflow_<d>R" (2-D:
 * inflow_ratio λ = u·n̂/U_ref, induced_inflow_ratio (u − u_∞)·n̂/U_ref and
 * u), n̂ the downward normal of the mean stroke plane, U_ref = 2ΦfR.
 *
 * Parallel. The fields are computed on every rank's own z-planes; each
 * z-plane is assembled on rank 0 by a sum over the ranks (the owner adds
 * the values, the others zeros: exact) and put as a slab by rank 0, the
 * only rank that holds writers. Plane values are completed the same way
 * (ft_ns_interpolate). All calls are collective.
 */
#ifndef FT_CFD_FIELDS_OUTPUT_H
#define FT_CFD_FIELDS_OUTPUT_H

#include "cfd/real.h"
#include "flaptrim/aero.h"
#include "flaptrim/cfd_model.h"


/* Where things are and how to scale them. */
typedef struct {
    double R, f, rho;        /* wing length [m], frequency [Hz], density      */
    double origin[3];        /* CG in the box [R]                              */
    double u_ref;            /* 2 Φ f R [m/s]                                  */
    double free_stream[3];   /* u_∞ = −V_B [m/s], body axes                    */
    double center[3];        /* midpoint of the hinges, body frame [m]         */
    double axis_u[3];        /* mean stroke plane: forward axis (cos β, 0, sin β) */
    double axis_v[3];        /* spanwise axis (0, 1, 0)                        */
    double normal[3];        /* downward normal (−sin β, 0, cos β) = u × v     */
    double half[2];          /* plane half-extents along u, v [m]              */
    double spacing;          /* plane point spacing [m]                        */
    int n_planes;
    double planes[FT_CFD_INFLOW_PLANES_MAX]; /* distances below the hinges [R] */
} ft_cfd_fields_geometry;

/* The geometry for the model's set-up: origin the CG in the box [R], box
 * and grid from the options. */
void ft_cfd_fields_geometry_of(const ft_aero_input *in, const ft_cfd_options *o,
                               const double origin[3], ft_cfd_fields_geometry *g);

typedef struct ft_cfd_fields_out ft_cfd_fields_out;

/* Writers for every series in `dir` (created if missing), the first frame
 * getting number first_index; frames 0 .. first_index − 1 already in dir
 * are adopted (a resumed run). FT_EPARSE when one of them is missing or
 * unreadable. Allocates the work arrays (6 scalar fields of this rank).
 * Collective; rank 0 holds the writers. */
ft_status ft_cfd_fields_open(ft_ns_solver *s, const char *dir, unsigned first_index,
                             const ft_cfd_fields_geometry *g, ft_cfd_fields_out **out,
                             ft_error *err);

/* One frame of every series at the solver's current time. Collective. */
ft_status ft_cfd_fields_write(ft_cfd_fields_out *o, ft_ns_solver *s, ft_error *err);

/* Number the next frame will get. */
unsigned ft_cfd_fields_next_index(const ft_cfd_fields_out *o);

/* Free (published frames stay); NULL or *NULL accepted. */
void ft_cfd_fields_close(ft_cfd_fields_out **o);

/* Replace directory `final` by `staging` (rename; an existing `final` is
 * moved aside first and its files removed after). Nothing to do when
 * `staging` does not exist and `final` does (a finished run resumed);
 * FT_EIO when neither exists or a rename fails. Rank 0 only. */
ft_status ft_cfd_fields_publish(const char *staging, const char *final, ft_error *err);

/* Remove directory `staging` and the files in it (a run started afresh
 * must not publish an abandoned run's frames). Best effort. */
void ft_cfd_fields_discard(const char *staging);

#endif
