/* The guard backend (backend.h), for tests: the CPU backend's kernels, but
 * every field is its own page-aligned mapping kept PROT_NONE whenever
 * control is outside an entry of this table or a map/unmap window of that
 * field. Physics code that touches a field past the table then faults at
 * the access, so a test run with it proves the physics fits an accelerator
 * that keeps the fields in its own memory. Results are the CPU backend's
 * bit for bit (same kernels, same order). mmap'd memory is outside
 * AddressSanitizer's shadow, which is fine: the guard is the check. */
#define _DEFAULT_SOURCE /* MAP_ANONYMOUS */
#include <stdlib.h>
#include <sys/mman.h>
#include <unistd.h>

#include "cfd/backend.h"

enum { GUARD_FIELDS = 32 }; /* the solver holds 15; room for scratch ones */

typedef struct {
    ft_real *p;
    size_t bytes; /* whole pages */
    int maps;     /* open map windows (0 or 1) */
} guard_field;

typedef struct {
    size_t page;
    int depth; /* entries running (an entry may call another) */
    int n;
    guard_field f[GUARD_FIELDS];
} guard_state;

static void protect(const guard_state *g, const guard_field *f)
{
    const int open = g->depth > 0 || f->maps > 0;
    /* mprotect fails only on a range not mapped: never for a live field */
    (void)mprotect(f->p, f->bytes, open ? PROT_READ | PROT_WRITE : PROT_NONE);
}

static guard_field *find(guard_state *g, const ft_real *p)
{
    for (int i = 0; i < g->n; i++)
        if (g->f[i].p == p)
            return &g->f[i];
    return NULL;
}

static void enter(const ft_ns_solver *s)
{
    guard_state *g = s->be_state;
    if (g->depth++ == 0)
        for (int i = 0; i < g->n; i++)
            protect(g, &g->f[i]);
}

static void leave(const ft_ns_solver *s)
{
    guard_state *g = s->be_state;
    if (--g->depth == 0)
        for (int i = 0; i < g->n; i++)
            protect(g, &g->f[i]);
}

static ft_status guard_open(ft_ns_solver *s, ft_error *err)
{
    guard_state *g = calloc(1, sizeof *g);
    if (!g)
        return ft_error_set(err, FT_ENOMEM, "cfd: out of memory for the guard backend");
    long page = sysconf(_SC_PAGESIZE);
    g->page = page > 0 ? (size_t)page : 4096;
    s->be_state = g;
    return FT_OK;
}

static void guard_close(ft_ns_solver *s)
{
    free(s->be_state);
    s->be_state = NULL;
}

static ft_real *guard_field_alloc(const ft_ns_solver *s)
{
    guard_state *g = s->be_state;
    if (g->n == GUARD_FIELDS)
        return NULL;
    size_t bytes = s->layout->field_doubles * sizeof(ft_real);
    bytes = (bytes + g->page - 1) / g->page * g->page;
    void *p = mmap(NULL, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED)
        return NULL;
    guard_field *f = &g->f[g->n++];
    *f = (guard_field){.p = p, .bytes = bytes, .maps = 0};
    protect(g, f); /* zeroed by mmap */
    return p;
}

static void guard_field_free(const ft_ns_solver *s, ft_real *p)
{
    guard_state *g = s->be_state;
    guard_field *f = p ? find(g, p) : NULL;
    if (!f)
        return;
    (void)munmap(f->p, f->bytes);
    *f = g->f[--g->n];
}

static ft_real *guard_map(const ft_ns_solver *s, ft_real *p, ft_ns_map_mode mode)
{
    (void)mode;
    guard_state *g = s->be_state;
    guard_field *f = find(g, p);
    if (f) {
        f->maps++;
        protect(g, f);
    }
    return p;
}

static void guard_unmap(const ft_ns_solver *s, ft_real *p, ft_ns_map_mode mode)
{
    (void)mode;
    guard_state *g = s->be_state;
    guard_field *f = find(g, p);
    if (f && f->maps > 0) {
        f->maps--;
        protect(g, f);
    }
}

/* An entry of the CPU table between enter and leave. */
#define GUARD_VOID(name, params, args)                                                        \
    static void guard_##name params                                                           \
    {                                                                                         \
        enter(s);                                                                             \
        ft_ns_backend_cpu.name args;                                                          \
        leave(s);                                                                             \
    }
#define GUARD_DOUBLE(name, params, args)                                                      \
    static double guard_##name params                                                         \
    {                                                                                         \
        enter(s);                                                                             \
        double r = ft_ns_backend_cpu.name args;                                               \
        leave(s);                                                                             \
        return r;                                                                             \
    }

typedef const ft_ns_solver *solver_p;
typedef ft_real *const *vec_p;

GUARD_VOID(field_zero, (solver_p s, ft_real *f), (s, f))
GUARD_VOID(field_copy, (solver_p s, ft_real *to, const ft_real *from), (s, to, from))
GUARD_VOID(field_add, (solver_p s, ft_real *o, const ft_real *a, const ft_real *b), (s, o, a, b))
GUARD_VOID(gather_box, (solver_p s, vec_p f, const ft_ns_box *b, vec_p out), (s, f, b, out))
GUARD_VOID(forward, (solver_p s, ft_real *f, ft_fft_parity p), (s, f, p))
GUARD_VOID(backward, (solver_p s, ft_real *f, ft_fft_parity p), (s, f, p))
GUARD_DOUBLE(max_abs, (solver_p s, const ft_real *f), (s, f))
GUARD_DOUBLE(spectral_sum, (solver_p s, vec_p f, int power), (s, f, power))
GUARD_VOID(set_mean, (solver_p s, vec_p f, const double u[3]), (s, f, u))
GUARD_VOID(curl_hat, (solver_p s, vec_p f, vec_p out, vec_p copy), (s, f, out, copy))
GUARD_VOID(divergence_hat, (solver_p s, vec_p f, ft_real *out), (s, f, out))
GUARD_VOID(derivative_hat, (solver_p s, const ft_real *f, int axis, double scale, ft_real *out),
           (s, f, axis, scale, out))
GUARD_VOID(laplacian_hat, (solver_p s, const ft_real *f, ft_real *out), (s, f, out))
GUARD_VOID(pressure_hat, (solver_p s, ft_real *out), (s, out))
GUARD_VOID(normalise_truncate_project, (solver_p s, vec_p f), (s, f))
GUARD_VOID(rhs_finish, (solver_p s), (s))
GUARD_VOID(nonlinear_pass, (solver_p s, double pen_dt, double umax[3], double *usum),
           (s, pen_dt, umax, usum))
GUARD_VOID(relaxation_pass, (solver_p s, double tau), (s, tau))
GUARD_VOID(ab2_update, (solver_p s, double b10, double b11, int split), (s, b10, b11, split))
GUARD_VOID(add_penalty, (solver_p s), (s))
GUARD_VOID(heun_predict, (solver_p s, double dt), (s, dt))
GUARD_VOID(heun_correct, (solver_p s, double dt), (s, dt))
GUARD_VOID(add_projected_increment, (solver_p s, vec_p branch, vec_p total, double w),
           (s, branch, total, w))
GUARD_VOID(stage_update, (solver_p s, double dt, double a, double b), (s, dt, a, b))

const ft_ns_backend ft_ns_backend_guard = {
    .name = "guard",
    .open = guard_open,
    .close = guard_close,
    .field_alloc = guard_field_alloc,
    .field_free = guard_field_free,
    .field_zero = guard_field_zero,
    .field_copy = guard_field_copy,
    .field_add = guard_field_add,
    .map = guard_map,
    .unmap = guard_unmap,
    .gather_box = guard_gather_box,
    .forward = guard_forward,
    .backward = guard_backward,
    .max_abs = guard_max_abs,
    .spectral_sum = guard_spectral_sum,
    .set_mean = guard_set_mean,
    .curl_hat = guard_curl_hat,
    .divergence_hat = guard_divergence_hat,
    .derivative_hat = guard_derivative_hat,
    .laplacian_hat = guard_laplacian_hat,
    .pressure_hat = guard_pressure_hat,
    .normalise_truncate_project = guard_normalise_truncate_project,
    .rhs_finish = guard_rhs_finish,
    .nonlinear_pass = guard_nonlinear_pass,
    .relaxation_pass = guard_relaxation_pass,
    .ab2_update = guard_ab2_update,
    .add_penalty = guard_add_penalty,
    .heun_predict = guard_heun_predict,
    .heun_correct = guard_heun_correct,
    .add_projected_increment = guard_add_projected_increment,
    .stage_update = guard_stage_update,
};
