/* io/airloads_file.h — private: the strict reader of the airloads file an
 * external high-fidelity solver leaves (docs/coupling.md, "The airloads
 * file").
 *
 * A CSV table (flaptrim/csv.h) with exactly the columns
 *   phase,
 *   right_Fx_N, right_Fy_N, right_Fz_N, right_Mx_Nm, right_My_Nm, right_Mz_Nm,
 *   left_Fx_N,  left_Fy_N,  left_Fz_N,  left_Mx_Nm,  left_My_Nm,  left_Mz_Nm,
 * in any order, optionally all six of body_Fx_N .. body_Mz_Nm, and no
 * others. Wing loads are in each wing's frame W, moments about its hinge;
 * body loads in the body frame, moments about the CG.
 */
#ifndef FT_IO_AIRLOADS_FILE_H
#define FT_IO_AIRLOADS_FILE_H

#include "flaptrim/status.h"

/* Quantities of one sample, in this order. */
enum {
    FT_AIRLOADS_RIGHT = 0, /* right F_W (3), M_W (3)   */
    FT_AIRLOADS_LEFT = 6,  /* left  F_W (3), M_W (3)   */
    FT_AIRLOADS_BODY = 12, /* body  F_B (3), M_CG (3)  */
    FT_AIRLOADS_NQ = 18
};

/* Name of column q (0..FT_AIRLOADS_NQ) or "phase" for q = -1. */
const char *ft_airloads_column_name(int q);

typedef struct {
    int min_samples;       /* fewest rows                                 */
    double max_gap;        /* largest phase gap, wrap-around included [-] */
    double force_scale;    /* |F| limit [N]                               */
    double moment_scale;   /* |M| limit [N m]                             */
} ft_airloads_limits;

typedef struct {
    int n;          /* samples                                              */
    int has_body;   /* the body columns were given (else body loads are 0)  */
    double *phase;  /* [n], strictly increasing in [0, 1)                   */
    double *v;      /* [n * FT_AIRLOADS_NQ]                                 */
} ft_airloads;

/* Read and check `path` into `*a` (overwritten; free with ft_airloads_free).
 * FT_EPARSE (structure, phases: the message names the file, line and column,
 * also in err->file, err->line, err->key), FT_ERANGE (a magnitude over the
 * limits), FT_EIO (unreadable), FT_ENOMEM. On failure `*a` is empty. */
ft_status ft_airloads_file_read(const char *path, const ft_airloads_limits *lim, ft_airloads *a,
                                ft_error *err);

/* The loads at phase `ph` (any real; taken modulo 1) by periodic linear
 * interpolation between the samples. */
void ft_airloads_at(const ft_airloads *a, double ph, double out[FT_AIRLOADS_NQ]);

void ft_airloads_free(ft_airloads *a);

#endif
