/* The solver's compute backend: one table of everything that touches a
 * grid-sized field (docs/backends.md), so that an accelerator (cuFFT,
 * VkFFT) can keep the fields in its own memory for the whole step without
 * touching the physics. The solver holds `const ft_ns_backend *be`, chosen
 * at creation, and `void *be_state`, the backend's own per-solver state
 * (open/close); the physics files call through the table.
 *
 * Common contract of every entry below:
 *  - s is the solver; its scalars (options, grid tables kd/keep/decay/
 *    sponge, 3 n doubles, inv_points), the parts' box arrays χ, u_s and
 *    the layout (fft.h) are host memory and are read-only to an entry; a
 *    backend that needs them in its own memory copies them (docs/backends.md
 *    gives the bytes per step);
 *  - a field (ft_real *) is a handle from field_alloc, layout.field_doubles
 *    values in fft.h's physical or Fourier layout; only entries of the
 *    same table dereference it. Host code that must see values brackets
 *    the access with map/unmap and uses the pointer map returned;
 *  - a field passed to an entry is not mapped at the time;
 *  - "local": no communication; the transforms are collective with the
 *    MPI FFT backend, as fft.h says; no entry fails (allocation aside).
 * The CPU table (backend_cpu.c) is the solver's original code; the guard
 * table (backend_guard.c) is the CPU one with field memory kept PROT_NONE
 * outside entries and map windows, for tests. */
#ifndef FT_CFD_BACKEND_H
#define FT_CFD_BACKEND_H

#include "cfd/solver.h"

typedef enum {
    FT_NS_MAP_READ = 1,  /* host reads; unmap writes nothing back        */
    FT_NS_MAP_WRITE = 2, /* host overwrites what it touches; map need not
                            fetch (an accelerator may skip the download)   */
    FT_NS_MAP_RW = 3
} ft_ns_map_mode;

typedef struct ft_ns_backend {
    const char *name;
    /* Per-solver state into s->be_state, before any field exists; close
     * after the last field_free. FT_ENOMEM when out of memory. Local. */
    ft_status (*open)(ft_ns_solver *s, ft_error *err);
    void (*close)(ft_ns_solver *s);

    /* ---- field memory (local) ---------------------------------------- */
    /* A zeroed field, NULL when out of memory; free accepts NULL. */
    ft_real *(*field_alloc)(const ft_ns_solver *s);
    void (*field_free)(const ft_ns_solver *s, ft_real *f);
    /* f ← 0 on all field_doubles values (padding included). */
    void (*field_zero)(const ft_ns_solver *s, ft_real *f);
    /* to ← from (all values); to != from. */
    void (*field_copy)(const ft_ns_solver *s, ft_real *to, const ft_real *from);
    /* out ← a + b value by value (all values); out may be a; b NULL: out ← a. */
    void (*field_add)(const ft_ns_solver *s, ft_real *out, const ft_real *a, const ft_real *b);

    /* ---- host access (local) ----------------------------------------- */
    /* A host pointer to f's field_doubles values, valid until unmap with
     * the same f and mode; windows of different fields may overlap, a field
     * is mapped once at a time. READ: values as the last entry left them;
     * WRITE: what the host stores reaches f at unmap (unstored values are
     * undefined afterwards unless mode is RW). */
    ft_real *(*map)(const ft_ns_solver *s, ft_real *f, ft_ns_map_mode mode);
    void (*unmap)(const ft_ns_solver *s, ft_real *f, ft_ns_map_mode mode);
    /* out[c][(k cy + j) cx + i] ← f[c] at physical point (lo + (i, j, k))
     * of box b (global indices, b->count points, inside this rank's
     * z-planes; cx, cy = b->count[0], [1]): a part's box of a vector field
     * without moving the field (the loads, every step). out: host memory. */
    void (*gather_box)(const ft_ns_solver *s, ft_real *const f[3], const ft_ns_box *b,
                       ft_real *const out[3]);

    /* ---- transforms (collective with MPI) ------------------------------ */
    /* In place, unnormalised, fft.h's ft_fft_forward_parity and
     * ft_fft_backward_parity on s->fft. */
    void (*forward)(const ft_ns_solver *s, ft_real *f, ft_fft_parity parity);
    void (*backward)(const ft_ns_solver *s, ft_real *f, ft_fft_parity parity);

    /* ---- reductions of fields (local; the caller sums or maxes the
     * returned double over the ranks with ft_fft_sum / ft_fft_max) -------- */
    /* max |f| over this rank's physical points (padding excluded). */
    double (*max_abs)(const ft_ns_solver *s, const ft_real *f);
    /* Σ_k w_k |k|^(2 power) |f̂_k|², power 0 or 1, over this rank's modes,
     * w the Hermitian and mirror weights (grid.h); Fourier f. */
    double (*spectral_sum)(const ft_ns_solver *s, ft_real *const f[3], int power);

    /* ---- Fourier-space kernels (local; formulas in projection.h, rhs.h) */
    /* f[c](k = 0) ← u[c] + 0 i on the rank that owns k = 0 (a no-op on
     * the others): the imposed mean flow. */
    void (*set_mean)(const ft_ns_solver *s, ft_real *const f[3], const double u[3]);
    /* out ← i k × f; copy (NULL or != f) ← f in the same pass; out must
     * not alias f. */
    void (*curl_hat)(const ft_ns_solver *s, ft_real *const f[3], ft_real *const out[3],
                     ft_real *const copy[3]);
    /* out ← i k · f (scalar); out must not alias f. */
    void (*divergence_hat)(const ft_ns_solver *s, ft_real *const f[3], ft_real *out);
    /* out ← scale · i kd_axis f; out != f. */
    void (*derivative_hat)(const ft_ns_solver *s, const ft_real *f, int axis, double scale,
                           ft_real *out);
    /* out ← −ν kd² f (ν = opt.nu); out != f. */
    void (*laplacian_hat)(const ft_ns_solver *s, const ft_real *f, ft_real *out);
    /* out ← Π̂ = −i kd·D work2 / (N |kd|²) (fields_output.h); out ∉ work2. */
    void (*pressure_hat)(const ft_ns_solver *s, ft_real *out);
    /* f ← P D [f / N] in place. */
    void (*normalise_truncate_project)(const ft_ns_solver *s, ft_real *const f[3]);
    /* work2 ← N̂ from FFT(u × ω + penalty) in work2 and FFT(g) in work1
     * (rhs.h: ft_ns_rhs_mode), in place. */
    void (*rhs_finish)(const ft_ns_solver *s);

    /* ---- physical-space kernels (local) ------------------------------- */
    /* The pointwise pass of ft_ns_rhs_complete (rhs.h) on physical u in
     * work1, ω in work2: work2 ← u × (ω + 2Ω) + explicit penalty
     * (pen_dt < 0), work1 ← sponge source (with a sponge); pen_dt > 0:
     * s->pen ← δ of the exact penalization over pen_dt (zero outside the
     * parts) and u ← u + δ before the products; pen_dt = 0: no penalty.
     * Reads the parts' χ, u_s. umax ← this rank's max |u_a|, *usum ← Σ|u|²
     * (non-finite when u is). */
    void (*nonlinear_pass)(const ft_ns_solver *s, double pen_dt, double umax[3], double *usum);
    /* RK3_SPLIT: s->pen ← δ of the exact relaxation over tau from the
     * physical u in work1 (zero outside the parts). */
    void (*relaxation_pass)(const ft_ns_solver *s, double tau);

    /* ---- time-step updates (local; stepper.c, stepper_strang.c) -------- */
    /* AB2 (stepper.c): û ← E (û [+ P D pen/N when split] + b10 N̂ + b11 Ñ),
     * Ñ ← E N̂ (nprev), work1 ← û, work2 ← i k × û, N̂ formed from the
     * transforms in work2/work1 as rhs_finish does; E from grid decay. */
    void (*ab2_update)(const ft_ns_solver *s, double b10, double b11, int split);
    /* û ← û + P D pen / N (the split start step's penalization). */
    void (*add_penalty)(const ft_ns_solver *s);
    /* Heun: work1 ← E (û + Δt N̂), nprev ← E N̂ (N̂ in work2). */
    void (*heun_predict)(const ft_ns_solver *s, double dt);
    /* Heun: û ← E û + Δt/2 (nprev + N̂*) (N̂* in work2). */
    void (*heun_correct)(const ft_ns_solver *s, double dt);
    /* RK3_SPLIT: p = P D pen / N (p(0) dropped with an imposed mean);
     * branch ← branch + p, total ← total + w p. */
    void (*add_projected_increment)(const ft_ns_solver *s, ft_real *const branch[3],
                                    ft_real *const total[3], double w);
    /* RK3_SPLIT stage: q ← a q + Δt N̂, û ← E (û + b q), q ← E q (q in
     * nprev, N̂ from the transforms as rhs_finish). */
    void (*stage_update)(const ft_ns_solver *s, double dt, double a, double b);
} ft_ns_backend;

/* The tables (const: no mutable global state). */
extern const ft_ns_backend ft_ns_backend_cpu;
extern const ft_ns_backend ft_ns_backend_guard;

/* A vector field's three maps and unmaps (host[c] ← map of f[c]). */
static inline void ft_ns_map3(const ft_ns_solver *s, ft_real *const f[3], ft_ns_map_mode mode,
                              ft_real *host[3])
{
    for (int c = 0; c < 3; c++)
        host[c] = s->be->map(s, f[c], mode);
}
static inline void ft_ns_unmap3(const ft_ns_solver *s, ft_real *const f[3], ft_ns_map_mode mode)
{
    for (int c = 0; c < 3; c++)
        s->be->unmap(s, f[c], mode);
}

/* out (unpadded local rows, [k][j][i], host doubles) ← sign · field
 * (physical, padded) [+ out when add], through a READ map: how the host
 * code (diagnostics, field output, the surface split) takes a field out. */
static inline void ft_ns_rows_to_host(const ft_ns_solver *s, ft_real *field, double sign, int add,
                                      double *out)
{
    const ft_fft_layout *L = s->layout;
    const ft_real *f = s->be->map(s, field, FT_NS_MAP_READ);
    for (int k = 0; k < L->nz_local; k++)
        for (int j = 0; j < L->n[1]; j++) {
            const ft_real *src = f + ((size_t)k * L->n[1] + j) * L->px;
            double *dst = out + ((size_t)k * L->n[1] + j) * L->n[0];
            for (int i = 0; i < L->n[0]; i++)
                dst[i] = add ? dst[i] + sign * src[i] : sign * src[i];
        }
    s->be->unmap(s, field, FT_NS_MAP_READ);
}

#endif
