/* couple/kinematics_file.h — private: the kinematics file flaptrim writes for an
 * external high-fidelity solver (docs/coupling.md, "The kinematics file").
 *
 * One CSV file: '#' lines "# name = value" with every parameter (SI units in
 * the names, lists comma-separated), then a header row and one row per
 * phase: phase, t_s and per wing (right_, left_) the flap angle phi,
 * pitch psi and deviation theta with first and second time derivatives.
 * Numbers are written with 17 significant digits, so they read back exactly.
 */
#ifndef FT_COUPLE_KINEMATICS_FILE_H
#define FT_COUPLE_KINEMATICS_FILE_H

#include "flaptrim/aero.h"

/* Format version written in the first line ("# flaptrim kinematics, format 1"). */
enum { FT_KINEMATICS_FILE_FORMAT = 1 };

/* Write `path` atomically for the evaluation `iteration` of `in` at the n
 * phases `phase[0..n)` (each in [0, 1)). FT_EIO, FT_ENOMEM, FT_EINVAL. */
ft_status ft_kinematics_file_write(const char *path, const ft_aero_input *in, int iteration,
                                   int n, const double *phase, ft_error *err);

#endif
