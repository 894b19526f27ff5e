/* Memory estimate of a solver (flaptrim/cfd.h: ft_ns_memory_estimate).
 *
 * Four vector fields of the FFT layer's size (state û, the carried
 * right-hand side Ñ, two work fields), i.e. 12 scalar fields of
 * 2 (nx/2 + 1) ny nz_local doubles (with MPI, FFTW's local allocation,
 * which may exceed the slab by a little): 96 (1 + 2/nx) bytes per grid point,
 * plus per-axis tables and per-thread penalty rows; the split scheme adds
 * three fields for its penalization increment (15 in all).
 * Parts add 4 doubles per point of their largest box (ft_ns_add_part).
 */
#include <stdint.h>

#include "cfd/fft.h"
#include "cfd/solver.h"

enum { FIELDS = 12, AXIS_TABLES = 5 };

size_t ft_ns_field_bytes(const ft_ns_options *opt)
{
    /* AB2_SPLIT keeps the penalization increment in three more fields. */
    size_t fields = FIELDS + (opt->scheme == FT_NS_SCHEME_AB2_SPLIT ? 3 : 0);
    size_t doubles = opt->mirror_y ? ft_fft_field_doubles_mirror(opt->n)
                                   : ft_fft_field_doubles(opt->n, opt->comm);
    return fields * doubles * sizeof(double);
}

ft_status ft_ns_memory_estimate(const ft_ns_options *opt, size_t *bytes, ft_error *err)
{
    ft_status st = ft_ns_options_check(opt, err);
    if (st != FT_OK)
        return st;
    /* n <= 65536 per axis (checked): the product of three needs 48 bits,
     * times 12 x 8 bytes still fits in 64-bit size_t. */
    size_t total = ft_ns_field_bytes(opt);
    for (int a = 0; a < 3; a++)
        total += (size_t)AXIS_TABLES * ((size_t)opt->n[a] + 1) * sizeof(double);
    total += (size_t)opt->threads * 3 * (size_t)opt->n[0] * sizeof(double);
    total += sizeof(ft_ns_solver);
    *bytes = total;
    return FT_OK;
}
