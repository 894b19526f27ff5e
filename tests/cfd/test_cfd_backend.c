/* Private units: the solver's compute backend (src/cfd/backend.h).
 *  - the guard backend (fields PROT_NONE outside the backend's entries
 *    and map windows) runs the solver bit for bit like the CPU backend:
 *    hover with the insect's wings and body, AB2, AB2_SPLIT and RK3_SPLIT,
 *    full and half box, double and single precision; a checkpoint written
 *    and resumed; field output and the pressure/viscous split. Any field
 *    access past the table would fault there instead;
 *  - the guard does fault: a direct read of a field outside the table
 *    kills a child process (and does not with the CPU backend), so the
 *    first check can fail;
 *  - conformance of each kernel of a table against a plain formula written
 *    here, on random fields, the penalized passes with a moving ellipsoid's
 *    masks (run for the CPU and the guard table, picked by guard_fields; a
 *    new backend gets its own selection and goes through the same loop). Tolerance 1e-12 of the field's largest
 *    value: the formulas here take other operation orders (divisions
 *    instead of reciprocals, other sums), so results differ by a few ulp
 *    of the largest term; a wrong index, sign or factor is O(1). */
#define _POSIX_C_SOURCE 200809L

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cfd/backend.h"
#include "cfd/grid.h"
#include "cfd/parts.h"
#include "cfd/rhs.h"
#include "cfd_fixtures.h"
#include "flaptrim/ns_io.h"

#ifndef FT_BINARY_DIR
#define FT_BINARY_DIR "."
#endif
#define SCRATCH FT_BINARY_DIR "/test_cfd_backend_scratch"

/* ---- the guard against the CPU backend on the insect -------------------- */

/* cfd_fixtures.h's symmetric forward flight (the baseline's wings and an
 * ellipsoid body, sponge, free stream, frame rotation: every term of the
 * step) on n³, 2 threads, with the CPU or the guard backend. */
static ft_ns_solver *insect(const fixture *fx, int n, int half, ft_ns_scheme scheme,
                            ft_ns_precision prec, int guard, int *nparts)
{
    ft_ns_options o;
    cfd_symmetric_options(&o, n, half, scheme);
    o.precision = prec;
    o.threads = 2;
    o.guard_fields = guard;
    ft_error err;
    ft_ns_solver *s = NULL;
    if (ft_ns_create(&o, &s, &err) != FT_OK)
        fail_msg("create: %s", err.message);
    int id[3];
    cfd_symmetric_parts(s, fx, n, half, id);
    *nparts = half ? 2 : 3;
    return s;
}

static void step(ft_ns_solver *s, int steps)
{
    ft_error err;
    for (int i = 0; i < steps; i++)
        if (ft_ns_step(s, 0.0, &err) != FT_OK)
            fail_msg("step %d: %s", i, err.message);
}

/* The loads of every part and the velocity and vorticity on the grid are
 * the same bits. */
static void same_state(ft_ns_solver *a, ft_ns_solver *b, int nparts, const char *what)
{
    ft_error err;
    for (int p = 0; p < nparts; p++) {
        ft_ns_loads la, lb;
        assert_int_equal(ft_ns_part_loads(a, p, &la, &err), FT_OK);
        assert_int_equal(ft_ns_part_loads(b, p, &lb, &err), FT_OK);
        if (memcmp(la.force, lb.force, sizeof la.force) ||
            memcmp(la.moment, lb.moment, sizeof la.moment))
            fail_msg("%s: part %d loads differ (F_x %.17g vs %.17g)", what, p, la.force[0],
                     lb.force[0]);
    }
    assert_true(ft_ns_time(a) == ft_ns_time(b));
    ft_ns_grid_info g;
    ft_ns_get_grid(a, &g);
    const size_t np = (size_t)g.n[0] * g.ny_stored * g.nz_local;
    double *buf = malloc(12 * np * sizeof *buf);
    assert_non_null(buf);
    double *const ua[3] = {buf, buf + np, buf + 2 * np}, *const wa[3] = {buf + 3 * np,
                                                                          buf + 4 * np,
                                                                          buf + 5 * np};
    double *const ub[3] = {buf + 6 * np, buf + 7 * np, buf + 8 * np},
                  *const wb[3] = {buf + 9 * np, buf + 10 * np, buf + 11 * np};
    assert_int_equal(ft_ns_get_velocity(a, ua, wa, &err), FT_OK);
    assert_int_equal(ft_ns_get_velocity(b, ub, wb, &err), FT_OK);
    long d = cfd_doubles_differ(buf, buf + 6 * np, 6 * np);
    if (d != 0)
        fail_msg("%s: %ld velocity/vorticity values differ", what, d);
    assert_true(ft_ns_energy(a) == ft_ns_energy(b));
    double da = 0.0, db = 0.0;
    assert_int_equal(ft_ns_max_divergence(a, &da, &err), FT_OK);
    assert_int_equal(ft_ns_max_divergence(b, &db, &err), FT_OK);
    assert_true(da == db);
    free(buf);
}

static void test_guard_matches_cpu(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    for (int pr = 0; pr < 2; pr++)
        for (int sc = 0; sc < FT_NS_SCHEME_COUNT; sc++)
            for (int half = 0; half < 2; half++) {
                ft_ns_precision prec = pr ? FT_NS_PRECISION_SINGLE : FT_NS_PRECISION_DOUBLE;
                int np = 0;
                ft_ns_solver *cpu = insect(&fx, 16, half, (ft_ns_scheme)sc, prec, 0, &np);
                ft_ns_solver *grd = insect(&fx, 16, half, (ft_ns_scheme)sc, prec, 1, &np);
                step(cpu, 6);
                step(grd, 6);
                char what[96];
                snprintf(what, sizeof what, "%s %s %s", ft_ns_precision_name(prec),
                         ft_ns_scheme_name((ft_ns_scheme)sc), half ? "half box" : "full box");
                same_state(cpu, grd, np, what);
                print_message("%s: guard = cpu bit for bit after 6 steps\n", what);
                ft_ns_destroy(&cpu);
                ft_ns_destroy(&grd);
            }
}

/* 3 steps, a checkpoint, a new solver resumed from it, 3 more steps. */
static ft_ns_solver *resumed(const fixture *fx, ft_ns_precision prec, int guard,
                             const char *path, int *np)
{
    ft_error err;
    ft_ns_solver *s = insect(fx, 16, 0, FT_NS_SCHEME_AB2, prec, guard, np);
    step(s, 3);
    if (ft_ns_save_state(s, path, 42, &err) != FT_OK)
        fail_msg("save: %s", err.message);
    ft_ns_destroy(&s);
    s = insect(fx, 16, 0, FT_NS_SCHEME_AB2, prec, guard, np);
    if (ft_ns_load_state(s, path, 42, &err) != FT_OK)
        fail_msg("load: %s", err.message);
    step(s, 3);
    return s;
}

/* A checkpoint written and resumed by guarded solvers goes on as with the
 * CPU backend (in double also as the uninterrupted run; in single the
 * resumed run's first ω̂ comes from the stored float û, the uninterrupted
 * one's from the update's double values, so only the resumed runs are
 * compared); field output and the pressure/viscous split of both are the
 * same bits, and the run goes on unchanged after them. */
static void test_guard_checkpoint_and_fields(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    const char *path[2] = {SCRATCH "_cpu.h5", SCRATCH "_guard.h5"};
    for (int pr = 0; pr < 2; pr++) {
        ft_ns_precision prec = pr ? FT_NS_PRECISION_SINGLE : FT_NS_PRECISION_DOUBLE;
        int np = 0;
        ft_error err;
        ft_ns_solver *cpu = resumed(&fx, prec, 0, path[0], &np);
        ft_ns_solver *grd = resumed(&fx, prec, 1, path[1], &np);
        same_state(cpu, grd, np, "resumed");
        if (!pr) {
            ft_ns_solver *straight = insect(&fx, 16, 0, FT_NS_SCHEME_AB2, prec, 0, &np);
            step(straight, 6);
            same_state(straight, grd, np, "resumed against uninterrupted");
            ft_ns_destroy(&straight);
        }
        /* field output: u, ω, p, Q, mask */
        const size_t n = 16 * 16 * 16;
        double *buf = calloc(2 * 9 * n, sizeof *buf);
        assert_non_null(buf);
        ft_ns_fields f[2];
        for (int r = 0; r < 2; r++) {
            double *b = buf + (size_t)r * 9 * n;
            for (int c = 0; c < 3; c++) {
                f[r].u[c] = b + c * n;
                f[r].vorticity[c] = b + (3 + c) * n;
            }
            f[r].pressure = b + 6 * n;
            f[r].q = b + 7 * n;
            f[r].mask = b + 8 * n;
        }
        assert_int_equal(ft_ns_compute_fields(cpu, &f[0], &err), FT_OK);
        assert_int_equal(ft_ns_compute_fields(grd, &f[1], &err), FT_OK);
        assert_int_equal(cfd_doubles_differ(buf, buf + 9 * n, 9 * n), 0);
        double *const pa[3] = {buf, buf + n, buf + 2 * n}, *const va[3] = {buf + 3 * n,
                                                                            buf + 4 * n,
                                                                            buf + 5 * n};
        double *const pb[3] = {buf + 9 * n, buf + 10 * n, buf + 11 * n},
                      *const vb[3] = {buf + 12 * n, buf + 13 * n, buf + 14 * n};
        assert_int_equal(ft_ns_split_density(cpu, pa, va, &err), FT_OK);
        assert_int_equal(ft_ns_split_density(grd, pb, vb, &err), FT_OK);
        assert_int_equal(cfd_doubles_differ(buf, buf + 9 * n, 6 * n), 0);
        same_state(cpu, grd, np, "after output");
        step(cpu, 2);
        step(grd, 2);
        same_state(cpu, grd, np, "stepped after output");
        print_message("%s: checkpoint resume, fields, split: guard = cpu\n",
                      ft_ns_precision_name(prec));
        free(buf);
        ft_ns_destroy(&cpu);
        ft_ns_destroy(&grd);
    }
    for (int i = 0; i < 2; i++) {
        char prev[256];
        snprintf(prev, sizeof prev, "%s.prev", path[i]);
        remove(path[i]);
        remove(prev);
    }
}

/* A read of û straight from the solver's field, not through the table. */
static int touch_in_child(ft_ns_solver *s)
{
    fflush(NULL);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        /* die of the fault: cmocka's (and a sanitizer's) handlers would
         * turn it into a failed test and run the rest in the child */
        signal(SIGSEGV, SIG_DFL);
        signal(SIGBUS, SIG_DFL);
        volatile ft_real v = s->uhat[0][0];
        (void)v;
        _exit(0);
    }
    int status = 0;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    if (!WIFEXITED(status))
        assert_true(WIFSIGNALED(status) &&
                    (WTERMSIG(status) == SIGSEGV || WTERMSIG(status) == SIGBUS));
    return WIFEXITED(status) && WEXITSTATUS(status) == 0; /* 1: the read went through */
}

static void test_guard_faults_outside_entries(void **state)
{
    (void)state;
    for (int guard = 0; guard < 2; guard++) {
        ft_ns_options o;
        ft_ns_options_default(&o);
        for (int a = 0; a < 3; a++)
            o.n[a] = 8;
        o.guard_fields = guard;
        ft_ns_solver *s = NULL;
        ft_error err;
        assert_int_equal(ft_ns_create(&o, &s, &err), FT_OK);
        assert_string_equal(s->be->name, guard ? "guard" : "cpu");
        assert_int_equal(touch_in_child(s), !guard);
        /* inside a map window the read is allowed */
        s->be->map(s, s->uhat[0], FT_NS_MAP_READ);
        assert_int_equal(touch_in_child(s), 1);
        s->be->unmap(s, s->uhat[0], FT_NS_MAP_READ);
        assert_int_equal(touch_in_child(s), !guard);
        ft_ns_destroy(&s);
    }
}

/* ---- kernel conformance ------------------------------------------------- */

enum { NX = 12, NY = 10, NZ = 8, FIELDS = 24 };

/* A solver of a table on a small odd-shaped grid (all three axes differ,
 * so a swapped index shows), its fields, and host copies of them. */
typedef struct {
    ft_ns_solver *s;
    const ft_fft_layout *L;
    const ft_ns_grid *g;
    size_t nd;     /* values per field */
    double *ref;   /* FIELDS host buffers for the reference */
    double *H[FIELDS]; /* ref, field by field */
} conf;

static void conf_make(conf *c, int guard, int sponge)
{
    ft_ns_options o;
    ft_ns_options_default(&o);
    o.n[0] = NX, o.n[1] = NY, o.n[2] = NZ;
    o.length[0] = 3.0, o.length[1] = 2.5, o.length[2] = 2.0;
    o.nu = 0.05;
    o.guard_fields = guard;
    o.threads = 2;
    o.scheme = FT_NS_SCHEME_RK3_SPLIT; /* allocates s->pen */
    o.frame_rotation[0] = 0.3, o.frame_rotation[1] = -0.2, o.frame_rotation[2] = 0.1;
    if (sponge) {
        for (int a = 0; a < 3; a++)
            o.sponge_thickness[a] = 0.4;
        o.c_sponge = 0.1;
    }
    ft_error err;
    assert_int_equal(ft_ns_create(&o, &c->s, &err), FT_OK);
    c->L = c->s->layout;
    c->g = &c->s->grid;
    c->nd = c->L->field_doubles;
    c->ref = calloc(FIELDS * c->nd, sizeof *c->ref);
    assert_non_null(c->ref);
    for (int i = 0; i < FIELDS; i++)
        c->H[i] = c->ref + (size_t)i * c->nd;
}

static void conf_free(conf *c)
{
    ft_ns_destroy(&c->s);
    free(c->ref);
}

static uint64_t rng_next(uint64_t *x)
{
    *x ^= *x << 13, *x ^= *x >> 7, *x ^= *x << 17;
    return *x;
}

/* Random values in [−1, 1) into field f and its host copy h. */
static void fill(conf *c, ft_real *f, double *h, uint64_t seed)
{
    uint64_t x = 0x9e3779b97f4a7c15ULL ^ seed;
    ft_real *m = c->s->be->map(c->s, f, FT_NS_MAP_WRITE);
    for (size_t i = 0; i < c->nd; i++) {
        h[i] = (double)(rng_next(&x) >> 11) / 9007199254740992.0 * 2.0 - 1.0;
        m[i] = h[i];
    }
    c->s->be->unmap(c->s, f, FT_NS_MAP_WRITE);
}

/* max |f − h| over the values `which` selects (0: Fourier modes, all;
 * 1: physical points without padding), relative to max |h| (or 1). */
static double differ(conf *c, ft_real *f, const double *h, int physical)
{
    const ft_fft_layout *L = c->L;
    const ft_real *m = c->s->be->map(c->s, f, FT_NS_MAP_READ);
    double d = 0.0, big = 0.0;
    if (physical) {
        for (int k = 0; k < L->nz_local; k++)
            for (int j = 0; j < L->n[1]; j++)
                for (int i = 0; i < L->n[0]; i++) {
                    size_t at = ((size_t)k * L->n[1] + j) * L->px + i;
                    d = fmax(d, fabs(m[at] - h[at]));
                    big = fmax(big, fabs(h[at]));
                }
    } else {
        size_t modes = 2 * (size_t)L->n_slow_local * L->n_mid * L->nkx;
        for (size_t i = 0; i < modes; i++) {
            d = fmax(d, fabs(m[i] - h[i]));
            big = fmax(big, fabs(h[i]));
        }
    }
    c->s->be->unmap(c->s, f, FT_NS_MAP_READ);
    return d / (big > 0.0 ? big : 1.0);
}

/* Wavenumbers of the Fourier element at complex index r (layout of fft.h). */
static void mode_of(const conf *c, size_t r, int *i, int *jy, int *kz)
{
    const ft_fft_layout *L = c->L;
    *i = (int)(r % (size_t)L->nkx);
    size_t row = r / (size_t)L->nkx;
    int q = (int)(row % (size_t)L->n_mid), p = (int)(row / (size_t)L->n_mid);
    int idx[3] = {0, 0, 0};
    idx[L->slow_axis] = L->slow0 + p;
    idx[L->mid_axis] = q;
    *jy = idx[1];
    *kz = idx[2];
}

#define TOL 1e-12
#define CHECK(what, v)                                                                        \
    do {                                                                                      \
        double v_ = (v);                                                                      \
        if (!(v_ <= TOL))                                                                     \
            fail_msg("%s: %s differs by %.3g", be->name, what, v_);                           \
    } while (0)

static void conform(int guard)
{
    conf c;
    conf_make(&c, guard, 0);
    ft_ns_solver *s = c.s;
    const ft_ns_backend *be = s->be;
    const ft_ns_grid *g = c.g;
    const size_t nd = c.nd, modes = (size_t)c.L->n_slow_local * c.L->n_mid * c.L->nkx;
    double *const *H = c.H;
    ft_real *const *U = s->uhat, *const *W1 = s->work1, *const *W2 = s->work2,
                   *const *NP = s->nprev;
    /* ---- field_zero, field_copy, field_add ---- */
    fill(&c, U[0], H[0], 1);
    fill(&c, U[1], H[1], 2);
    be->field_add(s, W1[0], U[0], U[1]);
    for (size_t i = 0; i < nd; i++)
        H[2][i] = H[0][i] + H[1][i];
    CHECK("field_add", differ(&c, W1[0], H[2], 0));
    be->field_add(s, W1[0], U[0], NULL);
    CHECK("field_add (b NULL)", differ(&c, W1[0], H[0], 0));
    be->field_copy(s, W1[1], U[1]);
    CHECK("field_copy", differ(&c, W1[1], H[1], 0));
    be->field_zero(s, W1[1]);
    memset(H[3], 0, nd * sizeof(double));
    CHECK("field_zero", differ(&c, W1[1], H[3], 0));
    /* ---- gather_box: a box of a physical vector field, box layout ---- */
    {
        const ft_ns_box b = {.lo = {2, 3, 1}, .count = {5, 4, 3}, .dx = {0, 0, 0}};
        const size_t nb = 5 * 4 * 3;
        ft_real box[3 * 60];
        ft_real *const out[3] = {box, box + nb, box + 2 * nb};
        for (int a = 0; a < 3; a++)
            fill(&c, W1[a], H[a], 5 + (uint64_t)a);
        be->gather_box(s, W1, &b, out);
        double d = 0.0;
        for (int a = 0; a < 3; a++)
            for (int k = 0; k < 3; k++)
                for (int j = 0; j < 4; j++)
                    for (int i = 0; i < 5; i++) {
                        size_t at = ((size_t)(1 + k) * NY + 3 + j) * c.L->px + 2 + i;
                        d = fmax(d, fabs(out[a][((size_t)k * 4 + j) * 5 + i] - H[a][at]));
                    }
        CHECK("gather_box", d);
    }
    /* ---- curl, divergence, derivative, Laplacian ---- */
    for (int a = 0; a < 3; a++)
        fill(&c, U[a], H[a], 10 + (uint64_t)a);
    be->curl_hat(s, U, W2, W1);
    be->divergence_hat(s, U, NP[0]);
    be->derivative_hat(s, U[1], 2, 0.5, NP[1]);
    be->laplacian_hat(s, U[2], NP[2]);
    for (size_t r = 0; r < modes; r++) {
        int i, jy, kz;
        mode_of(&c, r, &i, &jy, &kz);
        const double k[3] = {g->kd[0][i], g->kd[1][jy], g->kd[2][kz]};
        const size_t m = 2 * r;
        double re[3], im[3];
        for (int a = 0; a < 3; a++)
            re[a] = H[a][m], im[a] = H[a][m + 1];
        /* i k × (re + i im) = −k × im + i k × re */
        for (int a = 0; a < 3; a++) {
            int b = (a + 1) % 3, d = (a + 2) % 3;
            H[3 + a][m] = -(k[b] * im[d] - k[d] * im[b]);
            H[3 + a][m + 1] = k[b] * re[d] - k[d] * re[b];
        }
        H[6][m] = -(k[0] * im[0] + k[1] * im[1] + k[2] * im[2]);
        H[6][m + 1] = k[0] * re[0] + k[1] * re[1] + k[2] * re[2];
        H[7][m] = -0.5 * k[2] * im[1];
        H[7][m + 1] = 0.5 * k[2] * re[1];
        const double lap = -s->opt.nu * (k[0] * k[0] + k[1] * k[1] + k[2] * k[2]);
        H[8][m] = lap * re[2];
        H[8][m + 1] = lap * im[2];
    }
    for (int a = 0; a < 3; a++) {
        CHECK("curl_hat", differ(&c, W2[a], H[3 + a], 0));
        CHECK("curl_hat copy", differ(&c, W1[a], H[a], 0));
    }
    CHECK("divergence_hat", differ(&c, NP[0], H[6], 0));
    CHECK("derivative_hat", differ(&c, NP[1], H[7], 0));
    CHECK("laplacian_hat", differ(&c, NP[2], H[8], 0));
    /* ---- normalise_truncate_project: P D f / N ---- */
    for (int a = 0; a < 3; a++)
        fill(&c, W1[a], H[a], 20 + (uint64_t)a);
    be->normalise_truncate_project(s, W1);
    for (size_t r = 0; r < modes; r++) {
        int i, jy, kz;
        mode_of(&c, r, &i, &jy, &kz);
        const double k[3] = {g->kd[0][i], g->kd[1][jy], g->kd[2][kz]};
        const double k2 = k[0] * k[0] + k[1] * k[1] + k[2] * k[2];
        const double keep = g->keep[0][i] * g->keep[1][jy] * g->keep[2][kz];
        for (int part = 0; part < 2; part++) {
            const size_t m = 2 * r + (size_t)part;
            double v[3] = {H[0][m], H[1][m], H[2][m]};
            double kv = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
            for (int a = 0; a < 3; a++) {
                double p = k2 > 0.0 ? v[a] - k[a] * kv / k2 : v[a];
                H[3 + a][m] = keep * s->inv_points * p;
            }
        }
    }
    for (int a = 0; a < 3; a++)
        CHECK("normalise_truncate_project", differ(&c, W1[a], H[3 + a], 0));
    /* ---- transforms: backward(forward(f)) = N f on the physical points ---- */
    fill(&c, W1[0], H[0], 30);
    be->forward(s, W1[0], FT_FFT_EVEN);
    be->backward(s, W1[0], FT_FFT_EVEN);
    for (size_t i = 0; i < nd; i++)
        H[1][i] = H[0][i] * (double)(NX * NY * NZ);
    CHECK("forward/backward", differ(&c, W1[0], H[1], 1));
    /* ---- reductions ---- */
    fill(&c, W1[1], H[1], 31);
    double mx = 0.0;
    for (int k = 0; k < c.L->nz_local; k++)
        for (int j = 0; j < NY; j++)
            for (int i = 0; i < NX; i++)
                mx = fmax(mx, fabs(H[1][((size_t)k * NY + j) * c.L->px + i]));
    CHECK("max_abs", fabs(be->max_abs(s, W1[1]) - mx));
    for (int a = 0; a < 3; a++)
        fill(&c, U[a], H[a], 40 + (uint64_t)a);
    for (int power = 0; power < 2; power++) {
        double sum = 0.0;
        for (size_t r = 0; r < modes; r++) {
            int i, jy, kz;
            mode_of(&c, r, &i, &jy, &kz);
            double w = (i == 0 || 2 * i == NX) ? 1.0 : 2.0;
            if (power)
                w *= g->k[0][i] * g->k[0][i] + g->k[1][jy] * g->k[1][jy] +
                     g->k[2][kz] * g->k[2][kz];
            for (int a = 0; a < 3; a++)
                sum += w * (H[a][2 * r] * H[a][2 * r] + H[a][2 * r + 1] * H[a][2 * r + 1]);
        }
        CHECK("spectral_sum", fabs(be->spectral_sum(s, U, power) - sum) / sum);
    }
    /* ---- set_mean ---- */
    const double u0[3] = {0.25, -0.5, 2.0};
    be->set_mean(s, U, u0);
    for (int a = 0; a < 3; a++) {
        H[a][0] = u0[a], H[a][1] = 0.0;
        CHECK("set_mean", differ(&c, U[a], H[a], 0));
    }
    /* ---- Heun: work1 ← E (û + Δt N̂), nprev ← E N̂; û ← E û + Δt/2 (nprev + N̂*) ---- */
    const double dt = 0.01;
    ft_ns_grid_set_decay(&s->grid, dt);
    for (int a = 0; a < 3; a++) {
        fill(&c, U[a], H[a], 50 + (uint64_t)a);
        fill(&c, W2[a], H[3 + a], 60 + (uint64_t)a);
    }
    be->heun_predict(s, dt);
    for (size_t r = 0; r < modes; r++) {
        int i, jy, kz;
        mode_of(&c, r, &i, &jy, &kz);
        const double e = exp(-s->opt.nu * dt *
                             (g->k[0][i] * g->k[0][i] + g->k[1][jy] * g->k[1][jy] +
                              g->k[2][kz] * g->k[2][kz]));
        for (int a = 0; a < 3; a++)
            for (int part = 0; part < 2; part++) {
                size_t m = 2 * r + (size_t)part;
                H[6 + a][m] = e * (H[a][m] + dt * H[3 + a][m]);
                H[9 + a][m] = e * H[3 + a][m];
                H[12 + a][m] = e * H[a][m] + 0.5 * dt * (H[9 + a][m] + H[3 + a][m]);
            }
    }
    for (int a = 0; a < 3; a++) {
        CHECK("heun_predict star", differ(&c, W1[a], H[6 + a], 0));
        CHECK("heun_predict nprev", differ(&c, NP[a], H[9 + a], 0));
    }
    be->heun_correct(s, dt);
    for (int a = 0; a < 3; a++)
        CHECK("heun_correct", differ(&c, U[a], H[12 + a], 0));
    conf_free(&c);
}

/* Reference N̂ = P D nl / N (no sponge) per Fourier element into N[3]. */
static void ref_rhs(const conf *c, double *const nl[3], double *const N[3])
{
    const ft_ns_grid *g = c->g;
    const size_t modes = (size_t)c->L->n_slow_local * c->L->n_mid * c->L->nkx;
    for (size_t r = 0; r < modes; r++) {
        int i, jy, kz;
        mode_of(c, r, &i, &jy, &kz);
        const double k[3] = {g->kd[0][i], g->kd[1][jy], g->kd[2][kz]};
        const double k2 = k[0] * k[0] + k[1] * k[1] + k[2] * k[2];
        const int kept = g->keep[0][i] * g->keep[1][jy] * g->keep[2][kz] != 0.0;
        for (int part = 0; part < 2; part++) {
            const size_t m = 2 * r + (size_t)part;
            double v[3] = {nl[0][m], nl[1][m], nl[2][m]};
            double kv = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
            for (int a = 0; a < 3; a++)
                N[a][m] = kept ? c->s->inv_points * (k2 > 0.0 ? v[a] - k[a] * kv / k2 : v[a])
                               : 0.0;
        }
    }
}

/* Integrating factor of element r for the Δt of the decay tables. */
static double ref_decay(const conf *c, size_t r, double dt)
{
    int i, jy, kz;
    mode_of(c, r, &i, &jy, &kz);
    const ft_ns_grid *g = c->g;
    return exp(-c->s->opt.nu * dt *
               (g->k[0][i] * g->k[0][i] + g->k[1][jy] * g->k[1][jy] + g->k[2][kz] * g->k[2][kz]));
}

static int ref_kept(const conf *c, size_t r)
{
    int i, jy, kz;
    mode_of(c, r, &i, &jy, &kz);
    return c->g->keep[0][i] * c->g->keep[1][jy] * c->g->keep[2][kz] != 0.0;
}

/* The right-hand side's finish and the step updates that form N̂ from the
 * transforms (no sponge: N̂ = P D work2 / N), the split schemes'
 * penalty increments, and the pointwise pass without parts. */
static void conform_step(int guard)
{
    conf c;
    conf_make(&c, guard, 0);
    ft_ns_solver *s = c.s;
    const ft_ns_backend *be = s->be;
    const ft_ns_grid *g = c.g;
    const size_t nd = c.nd, modes = (size_t)c.L->n_slow_local * c.L->n_mid * c.L->nkx;
    double *const *H = c.H;
    ft_real *const *U = s->uhat, *const *W1 = s->work1, *const *W2 = s->work2,
                   *const *NP = s->nprev, *const *PEN = s->pen;
    double *const Hu[3] = {H[0], H[1], H[2]}, *const Hnl[3] = {H[3], H[4], H[5]},
                  *const Hn[3] = {H[6], H[7], H[8]}, *const Hq[3] = {H[9], H[10], H[11]};
    double *const Ru[3] = {H[12], H[13], H[14]}, *const Rq[3] = {H[15], H[16], H[17]},
                  *const Rw[3] = {H[18], H[19], H[20]};
    /* ---- rhs_finish ---- */
    for (int a = 0; a < 3; a++)
        fill(&c, W2[a], Hnl[a], 70 + (uint64_t)a);
    ref_rhs(&c, Hnl, Hn);
    be->rhs_finish(s);
    for (int a = 0; a < 3; a++)
        CHECK("rhs_finish", differ(&c, W2[a], Hn[a], 0));
    /* ---- ab2_update: û ← E (û + b10 N̂ + b11 Ñ), Ñ ← E N̂, work1 ← û,
     * work2 ← i k × û on the kept modes; elsewhere û, Ñ stay and work1,
     * work2 are cleared ---- */
    const double dt = 0.02, b10 = 0.015, b11 = -0.005;
    ft_ns_grid_set_decay(&s->grid, dt);
    for (int a = 0; a < 3; a++) {
        fill(&c, W2[a], Hnl[a], 70 + (uint64_t)a);
        fill(&c, U[a], Hu[a], 80 + (uint64_t)a);
        fill(&c, NP[a], Hq[a], 90 + (uint64_t)a);
    }
    be->ab2_update(s, b10, b11, 0);
    for (size_t r = 0; r < modes; r++) {
        int i, jy, kz;
        mode_of(&c, r, &i, &jy, &kz);
        const double k[3] = {g->kd[0][i], g->kd[1][jy], g->kd[2][kz]};
        const double e = ref_decay(&c, r, dt);
        const int kept = ref_kept(&c, r);
        for (int a = 0; a < 3; a++)
            for (int part = 0; part < 2; part++) {
                size_t m = 2 * r + (size_t)part;
                Ru[a][m] = kept ? e * (Hu[a][m] + b10 * Hn[a][m] + b11 * Hq[a][m]) : Hu[a][m];
                Rq[a][m] = kept ? e * Hn[a][m] : Hq[a][m];
            }
        for (int a = 0; a < 3; a++) {
            int b = (a + 1) % 3, d = (a + 2) % 3;
            size_t m = 2 * r;
            Rw[a][m] = kept ? -(k[b] * Ru[d][m + 1] - k[d] * Ru[b][m + 1]) : 0.0;
            Rw[a][m + 1] = kept ? k[b] * Ru[d][m] - k[d] * Ru[b][m] : 0.0;
        }
    }
    for (int a = 0; a < 3; a++) {
        CHECK("ab2_update u", differ(&c, U[a], Ru[a], 0));
        CHECK("ab2_update nprev", differ(&c, NP[a], Rq[a], 0));
        CHECK("ab2_update curl", differ(&c, W2[a], Rw[a], 0));
        for (size_t r = 0; r < modes; r++)
            if (!ref_kept(&c, r))
                Ru[a][2 * r] = Ru[a][2 * r + 1] = 0.0;
        CHECK("ab2_update work1", differ(&c, W1[a], Ru[a], 0));
    }
    /* ---- stage_update: q ← α q + Δt N̂, û ← E (û + β q), q ← E q (kept) ---- */
    const double alpha = -5.0 / 9.0, beta = 15.0 / 16.0;
    for (int a = 0; a < 3; a++) {
        fill(&c, W2[a], Hnl[a], 70 + (uint64_t)a);
        fill(&c, U[a], Hu[a], 100 + (uint64_t)a);
        fill(&c, NP[a], Hq[a], 110 + (uint64_t)a);
    }
    be->stage_update(s, dt, alpha, beta);
    for (size_t r = 0; r < modes; r++) {
        const double e = ref_decay(&c, r, dt);
        const int kept = ref_kept(&c, r);
        for (int a = 0; a < 3; a++)
            for (int part = 0; part < 2; part++) {
                size_t m = 2 * r + (size_t)part;
                double q = alpha * Hq[a][m] + dt * Hn[a][m];
                Ru[a][m] = kept ? e * (Hu[a][m] + beta * q) : Hu[a][m];
                Rq[a][m] = kept ? e * q : Hq[a][m];
            }
    }
    for (int a = 0; a < 3; a++) {
        CHECK("stage_update u", differ(&c, U[a], Ru[a], 0));
        CHECK("stage_update q", differ(&c, NP[a], Rq[a], 0));
    }
    /* ---- add_penalty: û ← û + P D pen / N (every mode) ---- */
    for (int a = 0; a < 3; a++) {
        fill(&c, PEN[a], Hnl[a], 120 + (uint64_t)a);
        fill(&c, U[a], Hu[a], 130 + (uint64_t)a);
    }
    ref_rhs(&c, Hnl, Hn); /* P D pen / N */
    be->add_penalty(s);
    for (int a = 0; a < 3; a++) {
        for (size_t i = 0; i < 2 * modes; i++)
            Ru[a][i] = Hu[a][i] + Hn[a][i];
        CHECK("add_penalty", differ(&c, U[a], Ru[a], 0));
    }
    /* ---- add_projected_increment: branch += p, total += w p (kept) ---- */
    const double wgt = -1.0;
    for (int a = 0; a < 3; a++) {
        fill(&c, W2[a], Hu[a], 140 + (uint64_t)a);
        fill(&c, NP[a], Hq[a], 150 + (uint64_t)a);
    }
    be->add_projected_increment(s, W2, NP, wgt);
    for (int a = 0; a < 3; a++) {
        for (size_t i = 0; i < 2 * modes; i++) {
            Ru[a][i] = Hu[a][i] + Hn[a][i];
            Rq[a][i] = Hq[a][i] + wgt * Hn[a][i];
        }
        CHECK("add_projected_increment branch", differ(&c, W2[a], Ru[a], 0));
        CHECK("add_projected_increment total", differ(&c, NP[a], Rq[a], 0));
    }
    /* ---- nonlinear_pass, no parts, no sponge: work2 ← u × (ω + 2Ω) ---- */
    for (int a = 0; a < 3; a++) {
        fill(&c, W1[a], Hu[a], 160 + (uint64_t)a);
        fill(&c, W2[a], Hnl[a], 170 + (uint64_t)a);
    }
    double umax[3], usum;
    be->nonlinear_pass(s, 0.0, umax, &usum);
    const double *f = s->opt.frame_rotation;
    double rmax[3] = {0, 0, 0}, rsum = 0.0;
    for (size_t i = 0; i < nd; i++) {
        const double q[3] = {Hnl[0][i] + 2 * f[0], Hnl[1][i] + 2 * f[1], Hnl[2][i] + 2 * f[2]};
        const double u[3] = {Hu[0][i], Hu[1][i], Hu[2][i]};
        Rw[0][i] = u[1] * q[2] - u[2] * q[1];
        Rw[1][i] = u[2] * q[0] - u[0] * q[2];
        Rw[2][i] = u[0] * q[1] - u[1] * q[0];
    }
    for (int k = 0; k < c.L->nz_local; k++)
        for (int j = 0; j < NY; j++)
            for (int i = 0; i < NX; i++) {
                size_t at = ((size_t)k * NY + j) * c.L->px + i;
                for (int a = 0; a < 3; a++) {
                    rmax[a] = fmax(rmax[a], fabs(Hu[a][at]));
                    rsum += Hu[a][at] * Hu[a][at];
                }
            }
    for (int a = 0; a < 3; a++) {
        CHECK("nonlinear_pass products", differ(&c, W2[a], Rw[a], 1));
        CHECK("nonlinear_pass u kept", differ(&c, W1[a], Hu[a], 1));
        CHECK("nonlinear_pass max", fabs(umax[a] - rmax[a]));
    }
    CHECK("nonlinear_pass sum", fabs(usum - rsum) / rsum);
    conf_free(&c);
}

/* The sponge's source in the pointwise pass: work1 ← −(χ_sp/C_sp) ω,
 * χ_sp = max over the axes of the sponge profiles. */
static void conform_sponge(int guard)
{
    conf c;
    conf_make(&c, guard, 1);
    ft_ns_solver *s = c.s;
    const ft_ns_backend *be = s->be;
    const ft_ns_grid *g = c.g;
    double *const *H = c.H;
    assert_true(s->sponge_on);
    for (int a = 0; a < 3; a++) {
        fill(&c, s->work1[a], H[a], 180 + (uint64_t)a);
        fill(&c, s->work2[a], H[3 + a], 190 + (uint64_t)a);
    }
    double umax[3], usum;
    be->nonlinear_pass(s, 0.0, umax, &usum);
    for (int k = 0; k < c.L->nz_local; k++)
        for (int j = 0; j < NY; j++)
            for (int i = 0; i < NX; i++) {
                size_t at = ((size_t)k * NY + j) * c.L->px + i;
                double chi =
                    fmax(g->sponge[0][i], fmax(g->sponge[1][j], g->sponge[2][c.L->z0 + k]));
                for (int a = 0; a < 3; a++)
                    H[6 + a][at] = -chi / s->opt.c_sponge * H[3 + a][at];
            }
    for (int a = 0; a < 3; a++)
        CHECK("nonlinear_pass sponge", differ(&c, s->work1[a], H[6 + a], 1));
    conf_free(&c);
}

/* The penalized pointwise passes with one moving ellipsoid: with the
 * masks χ, u_s of the part's box (filled by ft_ns_parts_update), the
 * explicit penalty −(χ/C_η)(u − u_s) added to u × (ω + 2Ω); the exact
 * increment δ = (1 − e^{−χτ/C_η})(u_s − u) into pen, with u + δ in the
 * products; and relaxation_pass's δ from u alone. */
static void conform_parts(int guard)
{
    conf c;
    conf_make(&c, guard, 0);
    ft_ns_solver *s = c.s;
    const ft_ns_backend *be = s->be;
    double *const *H = c.H;
    ft_ns_ellipsoid e;
    memset(&e, 0, sizeof e);
    e.center[0] = 1.4, e.center[1] = 1.2, e.center[2] = 1.0;
    e.semi_axes[0] = 0.6, e.semi_axes[1] = 0.4, e.semi_axes[2] = 0.3;
    e.velocity[0] = 0.3, e.velocity[2] = -0.2;
    e.omega[1] = 1.5;
    e.smoothing = 0.3;
    int id;
    ft_error err;
    assert_int_equal(ft_ns_add_ellipsoid(s, &e, &id, &err), FT_OK);
    assert_int_equal(ft_ns_parts_update(s, 0.0, &err), FT_OK);
    const ft_ns_part *p = &s->parts[id];
    const double inv_eta = 1.0 / s->opt.c_eta, tau = 0.7 * s->opt.c_eta;
    const double *f = s->opt.frame_rotation;
    for (int mode = 0; mode < 3; mode++) { /* explicit, exact, relaxation */
        for (int a = 0; a < 3; a++) {
            fill(&c, s->work1[a], H[a], 200 + (uint64_t)a);
            fill(&c, s->work2[a], H[3 + a], 210 + (uint64_t)a);
            fill(&c, s->pen[a], H[6 + a], 220 + (uint64_t)a);
        }
        /* reference: δ (or the rate) on the box, zero elsewhere */
        for (int a = 0; a < 3; a++)
            memset(H[9 + a], 0, c.nd * sizeof(double));
        long covered = 0;
        for (int kb = 0; kb < p->box.count[2]; kb++)
            for (int jb = 0; jb < p->box.count[1]; jb++)
                for (int ib = 0; ib < p->box.count[0]; ib++) {
                    size_t bi = ((size_t)kb * p->box.count[1] + jb) * p->box.count[0] + ib;
                    size_t at = ((size_t)(p->box.lo[2] + kb - c.L->z0) * NY + p->box.lo[1] + jb) *
                                    c.L->px +
                                p->box.lo[0] + ib;
                    const double chi = p->chi[bi];
                    covered += chi > 0.0;
                    for (int a = 0; a < 3; a++)
                        H[9 + a][at] = mode == 0 ? -chi * inv_eta * (H[a][at] - p->us[a][bi])
                                                 : (1.0 - exp(-chi * tau * inv_eta)) *
                                                       (p->us[a][bi] - H[a][at]);
                }
        assert_true(covered > 10);
        double umax[3], usum;
        if (mode == 2)
            be->relaxation_pass(s, tau);
        else
            be->nonlinear_pass(s, mode == 0 ? FT_NS_PEN_EXPLICIT : tau, umax, &usum);
        for (size_t i = 0; i < c.nd; i++) {
            double u[3];
            for (int a = 0; a < 3; a++)
                u[a] = H[a][i] + (mode == 1 ? H[9 + a][i] : 0.0);
            const double q[3] = {H[3][i] + 2 * f[0], H[4][i] + 2 * f[1], H[5][i] + 2 * f[2]};
            H[12][i] = u[1] * q[2] - u[2] * q[1] + (mode == 0 ? H[9][i] : 0.0);
            H[13][i] = u[2] * q[0] - u[0] * q[2] + (mode == 0 ? H[10][i] : 0.0);
            H[14][i] = u[0] * q[1] - u[1] * q[0] + (mode == 0 ? H[11][i] : 0.0);
            for (int a = 0; a < 3; a++)
                H[15 + a][i] = u[a];
        }
        for (int a = 0; a < 3; a++) {
            if (mode == 2) {
                CHECK("relaxation_pass δ", differ(&c, s->pen[a], H[9 + a], 1));
                CHECK("relaxation_pass keeps u", differ(&c, s->work1[a], H[a], 1));
                continue;
            }
            CHECK("nonlinear_pass penalized products", differ(&c, s->work2[a], H[12 + a], 1));
            if (mode == 1) {
                CHECK("nonlinear_pass δ", differ(&c, s->pen[a], H[9 + a], 1));
                CHECK("nonlinear_pass u + δ", differ(&c, s->work1[a], H[15 + a], 1));
            }
        }
    }
    conf_free(&c);
}

static void test_kernels_conform(void **state)
{
    (void)state;
    for (int guard = 0; guard < 2; guard++) {
        conform(guard);
        conform_step(guard);
        conform_sponge(guard);
        conform_parts(guard);
        print_message("%s: every kernel conforms\n", guard ? "guard" : "cpu");
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_guard_faults_outside_entries),
        cmocka_unit_test(test_kernels_conform),
        cmocka_unit_test(test_guard_matches_cpu),
        cmocka_unit_test(test_guard_checkpoint_and_fields),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
