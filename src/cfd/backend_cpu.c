/* The CPU backend (backend.h): the solver's own kernels on host memory
 * from the FFT layer's allocator, FFTW through fft.h. map is the identity:
 * the fields are host memory already. */
#include <string.h>

#include "cfd/backend.h"
#include "cfd/kernels_cpu.h"
#include "cfd/omp.h"
#include "cfd/projection.h"
#include "cfd/rhs.h"

static ft_status cpu_open(ft_ns_solver *s, ft_error *err)
{
    (void)err;
    s->be_state = NULL;
    return FT_OK;
}

static void cpu_close(ft_ns_solver *s) { (void)s; }

static ft_real *cpu_field_alloc(const ft_ns_solver *s) { return ft_fft_alloc_field(s->fft); }

static void cpu_field_free(const ft_ns_solver *s, ft_real *f)
{
    (void)s;
    ft_fft_free_field(f);
}

static void cpu_field_zero(const ft_ns_solver *s, ft_real *f)
{
    memset(f, 0, s->layout->field_doubles * sizeof(ft_real));
}

static void cpu_field_copy(const ft_ns_solver *s, ft_real *to, const ft_real *from)
{
    memcpy(to, from, s->layout->field_doubles * sizeof(ft_real));
}

static void cpu_field_add(const ft_ns_solver *s, ft_real *out, const ft_real *a, const ft_real *b)
{
    const long n = (long)s->layout->field_doubles;
    FT_OMP(parallel for schedule(static) num_threads(s->opt.threads))
    for (long i = 0; i < n; i++)
        out[i] = b ? a[i] + b[i] : a[i];
}

static ft_real *cpu_map(const ft_ns_solver *s, ft_real *f, ft_ns_map_mode mode)
{
    (void)s, (void)mode;
    return f;
}

static void cpu_unmap(const ft_ns_solver *s, ft_real *f, ft_ns_map_mode mode)
{
    (void)s, (void)f, (void)mode;
}

static void cpu_gather_box(const ft_ns_solver *s, ft_real *const f[3], const ft_ns_box *b,
                           ft_real *const out[3])
{
    const ft_fft_layout *L = s->layout;
    const int cx = b->count[0], cy = b->count[1], cz = b->count[2];
    for (int c = 0; c < 3; c++)
        for (int k = 0; k < cz; k++)
            for (int j = 0; j < cy; j++) {
                const ft_real *src =
                    f[c] + ((size_t)(b->lo[2] + k - L->z0) * L->n[1] + (b->lo[1] + j)) * L->px +
                    b->lo[0];
                memcpy(out[c] + ((size_t)k * cy + j) * cx, src, (size_t)cx * sizeof(ft_real));
            }
}

static void cpu_forward(const ft_ns_solver *s, ft_real *f, ft_fft_parity parity)
{
    ft_fft_forward_parity(s->fft, f, parity);
}

static void cpu_backward(const ft_ns_solver *s, ft_real *f, ft_fft_parity parity)
{
    ft_fft_backward_parity(s->fft, f, parity);
}

static void cpu_set_mean(const ft_ns_solver *s, ft_real *const f[3], const double u[3])
{
    const ft_fft_layout *L = s->layout;
    if (L->slow0 != 0 || L->n_slow_local < 1)
        return; /* k = 0 lives on the rank owning outer index 0 */
    for (int c = 0; c < 3; c++) {
        f[c][0] = u[c];
        f[c][1] = 0.0;
    }
}

static void cpu_derivative_hat(const ft_ns_solver *s, const ft_real *f, int axis, double scale,
                               ft_real *out)
{
    ft_ns_derivative_hat(s, f, axis, scale, out);
}

const ft_ns_backend ft_ns_backend_cpu = {
    .name = "cpu",
    .open = cpu_open,
    .close = cpu_close,
    .field_alloc = cpu_field_alloc,
    .field_free = cpu_field_free,
    .field_zero = cpu_field_zero,
    .field_copy = cpu_field_copy,
    .field_add = cpu_field_add,
    .map = cpu_map,
    .unmap = cpu_unmap,
    .gather_box = cpu_gather_box,
    .forward = cpu_forward,
    .backward = cpu_backward,
    .max_abs = ft_ns_cpu_max_abs,
    .spectral_sum = ft_ns_cpu_spectral_sum,
    .set_mean = cpu_set_mean,
    .curl_hat = ft_ns_curl_hat,
    .divergence_hat = ft_ns_divergence_hat,
    .derivative_hat = cpu_derivative_hat,
    .laplacian_hat = ft_ns_cpu_laplacian_hat,
    .pressure_hat = ft_ns_cpu_pressure_hat,
    .normalise_truncate_project = ft_ns_normalise_truncate_project,
    .rhs_finish = ft_ns_rhs_finish,
    .nonlinear_pass = ft_ns_cpu_nonlinear_pass,
    .relaxation_pass = ft_ns_cpu_relaxation_pass,
    .ab2_update = ft_ns_cpu_ab2_update,
    .add_penalty = ft_ns_cpu_add_penalty,
    .heun_predict = ft_ns_cpu_heun_predict,
    .heun_correct = ft_ns_cpu_heun_correct,
    .add_projected_increment = ft_ns_cpu_add_projected_increment,
    .stage_update = ft_ns_cpu_stage_update,
};
