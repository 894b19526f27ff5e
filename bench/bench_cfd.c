/* bench_cfd: cost of a Navier–Stokes time step, against the FFTs it does.
 *
 *   bench_cfd [n=64] [threads=1] [steps=10] [parts=insect|none] [plan=measure|estimate]
 *             [fft=serial|mpi] [scheme=ab2|ab2_split|rk3_split] [precision=double|single]
 *   mpiexec -n RANKS bench_cfd ...     (built with FLAPTRIM_MPI)
 *
 * An n³ grid in a box of 4 (wing length R = 1), viscosity of Re = 100,
 * vorticity sponge on every face, and with parts=insect three moving
 * parts rebuilt every step: a prolate body (ellipsoid 0.55 x 0.22 x 0.22,
 * translating slowly so its mask is rebuilt too) and two wing-like flat
 * ellipsoids (0.5 x 0.17 x 3 Δx) rotating about their centres at 2π
 * (a flapping frequency of 1), each with loads every step. After three
 * warm-up steps (planning excluded, the start step included), `steps`
 * steps are timed; the solver's counters split the time into FFTs,
 * mask building, load integrals and the rest. Prints one line per run:
 *   n, threads, s/step, ns/(point step), CPU s/step (the process's CPU
 *   time, steadier than the wall clock on a shared machine), FFT s/step (the floor of the
 *   method: the 12 transforms a step needs, 15 with ab2_split), step/FFT ratio, masks and
 *   loads per step, memory estimate and peak RSS per grid point.
 * Under mpiexec with more than one rank the grid is split over
 * MPI_COMM_WORLD (FFTW-MPI slabs, `threads` threads per rank); times are
 * the slowest rank's, memory the sum over the ranks. One rank runs the
 * serial backend, as in a build without MPI, unless fft=mpi asks for the
 * MPI backend on one rank (to see what the transposed layout costs).
 * precision=single runs the single-precision solver (FFTW's float
 * library): its FFT s/step is the float floor. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "flaptrim/ns.h"
#ifdef FT_BENCH_MPI
#include "flaptrim/cfd_mpi.h"
#endif

static int rank = 0, ranks = 1;

/* v ← max (or sum) over the ranks. */
static void reduce(double *v, int n, int sum)
{
#ifdef FT_BENCH_MPI
    MPI_Allreduce(MPI_IN_PLACE, v, n, MPI_DOUBLE, sum ? MPI_SUM : MPI_MAX, MPI_COMM_WORLD);
#else
    (void)v, (void)n, (void)sum;
#endif
}

static int finish(int code)
{
#ifdef FT_BENCH_MPI
    MPI_Finalize();
#endif
    return code;
}

/* CPU time of this process [s] (all its threads; on a shared machine a
 * steadier measure of the work than the wall clock). */
static double cpu_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Peak resident set size [bytes] from /proc (0 when unavailable). */
static double peak_rss(void)
{
    FILE *f = fopen("/proc/self/status", "r");
    if (!f)
        return 0.0;
    char line[256];
    double kb = 0.0;
    while (fgets(line, sizeof line, f))
        if (strncmp(line, "VmHWM:", 6) == 0)
            kb = atof(line + 6);
    fclose(f);
    return kb * 1024.0;
}

static int add_insect(ft_ns_solver *s, double dx, ft_error *err)
{
    ft_ns_ellipsoid body, wing;
    memset(&body, 0, sizeof body);
    body.center[0] = 2.0;
    body.center[1] = 2.0;
    body.center[2] = 2.0;
    body.semi_axes[0] = 0.55;
    body.semi_axes[1] = body.semi_axes[2] = 0.22;
    body.velocity[0] = 1e-3;
    if (ft_ns_add_ellipsoid(s, &body, NULL, err) != FT_OK)
        return 1;
    for (int side = -1; side <= 1; side += 2) {
        memset(&wing, 0, sizeof wing);
        wing.center[0] = 2.0;
        wing.center[1] = 2.0 + side * 0.75;
        wing.center[2] = 1.8;
        wing.semi_axes[0] = 0.17;
        wing.semi_axes[1] = 0.5;
        wing.semi_axes[2] = 3.0 * dx;
        wing.omega[0] = 2.0 * M_PI * side;
        if (ft_ns_add_ellipsoid(s, &wing, NULL, err) != FT_OK)
            return 1;
    }
    return 0;
}

int main(int argc, char **argv)
{
#ifdef FT_BENCH_MPI
    int provided;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    ft_ns_comm world = ft_ns_comm_of(MPI_COMM_WORLD);
#endif
    int n = argc > 1 ? atoi(argv[1]) : 64;
    int threads = argc > 2 ? atoi(argv[2]) : 1;
    int steps = argc > 3 ? atoi(argv[3]) : 10;
    int insect = !(argc > 4 && strcmp(argv[4], "none") == 0);
    int measure = !(argc > 5 && strcmp(argv[5], "estimate") == 0);
    int mpi_backend = ranks > 1 || (argc > 6 && strcmp(argv[6], "mpi") == 0);
    ft_ns_scheme scheme = FT_NS_SCHEME_AB2;
    for (int k = 0; argc > 7 && k < FT_NS_SCHEME_COUNT; k++)
        if (strcmp(argv[7], ft_ns_scheme_name((ft_ns_scheme)k)) == 0)
            scheme = (ft_ns_scheme)k;
    int single = argc > 8 && strcmp(argv[8], "single") == 0;
    if (n < 8 || threads < 1 || steps < 1) {
        fprintf(stderr, "usage: bench_cfd [n>=8] [threads>=1] [steps>=1] [insect|none] "
                        "[measure|estimate] [serial|mpi] [ab2|ab2_split|rk3_split] [double|single]\n");
        return finish(2);
    }
#ifndef FT_BENCH_MPI
    if (mpi_backend) {
        fprintf(stderr, "bench_cfd: fft=mpi needs a build with FLAPTRIM_MPI\n");
        return 2;
    }
#endif
    ft_ns_options o;
    ft_ns_options_default(&o);
    o.n[0] = o.n[1] = o.n[2] = n;
    for (int a = 0; a < 3; a++) {
        o.length[a] = 4.0;
        o.sponge_thickness[a] = 0.4;
    }
    const double dx = 4.0 / n;
    o.nu = 1.0 / 100.0;
    o.c_eta = fmax(1e-3, 0.04 * dx * dx / o.nu);
    o.c_sponge = 0.1;
    o.cfl = 0.2;
    o.scheme = scheme;
    o.precision = single ? FT_NS_PRECISION_SINGLE : FT_NS_PRECISION_DOUBLE;
    o.impose_mean_flow = 1;
    o.mean_flow[0] = 0.3;
    o.threads = threads;
    o.fft_effort = measure ? FT_NS_FFT_MEASURE : FT_NS_FFT_ESTIMATE;
#ifdef FT_BENCH_MPI
    if (mpi_backend)
        o.comm = &world;
#endif
    ft_error err;
    size_t estimate = 0;
    ft_ns_solver *s = NULL;
    if (ft_ns_memory_estimate(&o, &estimate, &err) != FT_OK ||
        ft_ns_create(&o, &s, &err) != FT_OK || (insect && add_insect(s, dx, &err))) {
        fprintf(stderr, "bench_cfd: %s\n", err.message);
        ft_ns_destroy(&s);
        return finish(1);
    }
    for (int i = 0; i < 3; i++)
        if (ft_ns_step(s, 0.0, &err) != FT_OK) {
            fprintf(stderr, "bench_cfd: %s\n", err.message);
            ft_ns_destroy(&s);
            return finish(1);
        }
    ft_ns_stats a, b;
    ft_ns_get_stats(s, &a);
    double cpu0 = cpu_seconds();
    for (int i = 0; i < steps; i++)
        if (ft_ns_step(s, 0.0, &err) != FT_OK) {
            fprintf(stderr, "bench_cfd: %s\n", err.message);
            ft_ns_destroy(&s);
            return finish(1);
        }
    ft_ns_get_stats(s, &b);
    double cpu = (cpu_seconds() - cpu0) / steps;
    reduce(&cpu, 1, 0); /* the slowest rank */
    double points = (double)n * n * n;
    double t[4] = {(b.step_seconds - a.step_seconds) / steps,
                   (b.fft_seconds - a.fft_seconds) / steps,
                   (b.mask_seconds - a.mask_seconds) / steps,
                   (b.force_seconds - a.force_seconds) / steps};
    reduce(t, 4, 0); /* the slowest rank */
    double mem[2] = {(double)estimate, peak_rss()};
    reduce(mem, 2, 1); /* all ranks */
    double step = t[0], fft = t[1], mask = t[2], force = t[3];
    double ffts = (double)(b.fft_count - a.fft_count) / steps;
    if (rank == 0) {
        printf("n=%d ranks=%d threads=%d parts=%s plan=%s steps=%d fft=%s precision=%s\n", n,
               ranks, threads, insect ? "insect" : "none", measure ? "measure" : "estimate", steps,
               mpi_backend ? "mpi" : "serial", single ? "single" : "double");
        printf("  step        %10.4f s   %8.2f ns per point\n", step, 1e9 * step / points);
        printf("  CPU/step    %10.4f s   %8.2f ns per point (process CPU time, all threads)\n",
               cpu, 1e9 * cpu / points);
        printf("  FFTs        %10.4f s   (%.0f transforms, %.2f ms each)  step/FFT = %.2f\n", fft,
               ffts, 1e3 * fft / ffts, step / fft);
        printf("  masks       %10.4f s   (%.1f %% of the step)\n", mask, 100 * mask / step);
        printf("  loads       %10.4f s   (%.1f %% of the step)\n", force, 100 * force / step);
        printf("  other       %10.4f s   (pointwise products, Fourier-space passes)\n",
               step - fft - mask - force);
        printf("  memory      %10.1f MiB estimate, %.1f bytes per point; peak RSS %.1f bytes per "
               "point\n",
               mem[0] / 1048576.0, mem[0] / points, mem[1] / points);
    }
    ft_ns_destroy(&s);
    return finish(0);
}
