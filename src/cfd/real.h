/* Element type of the solver's grid-sized fields, and FFTW's names for it.
 *
 * The solver core (the sources listed as FT_CFD_PRECISION in
 * src/CMakeLists.txt) is compiled twice from the same text: once as it
 * is (ft_real = double, FFTW's double library fftw_*), once with
 * -DFT_NS_SINGLE (ft_real = float, FFTW's float library fftwf_*), so the
 * physics is written once. Both builds force-include cfd/precision_names.h,
 * which gives the single build's global symbols a suffix _f and the
 * solver's entry points a suffix _d or _f; precision.c defines the entry
 * points of flaptrim/ns.h and the private headers once, choosing the build
 * by the solver's own options (docs/theory.md §10.11).
 *
 * What is ft_real: the fields of the FFT layer (fft.h: every scalar field,
 * physical or Fourier) and nothing else. The per-axis tables, the parts'
 * masks, the loads and every local temporary of the kernels stay double:
 * a kernel reads an ft_real, computes in double and stores an ft_real, and
 * every sum over the grid (energy, forces, maxima) accumulates in double.
 */
#ifndef FT_CFD_REAL_H
#define FT_CFD_REAL_H

#ifdef FT_NS_SINGLE
typedef float ft_real;
/* FFTW's name of `name` for ft_real (as FFTW's own X(name) macro). */
#define FT_FFTW(name) fftwf_##name
#define FT_FFTW_MPI(name) fftwf_mpi_##name
enum { FT_NS_BUILD_PRECISION = 1 /* FT_NS_PRECISION_SINGLE */ };
#else
typedef double ft_real;
#define FT_FFTW(name) fftw_##name
#define FT_FFTW_MPI(name) fftw_mpi_##name
enum { FT_NS_BUILD_PRECISION = 0 /* FT_NS_PRECISION_DOUBLE */ };
#endif

#endif
