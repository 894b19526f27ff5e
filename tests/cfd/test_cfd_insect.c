/* The insect in the Navier–Stokes solver: wing-mask geometry, mirror
 * symmetry of the two wings, and the CFD model behind the aero contract. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <stdlib.h>

#include "cfd_fixtures.h"

/* Volume and centroid of a wing mask against the plate: volume S t (in
 * R^3) and centroid hinge + R_BW (x_c, +-r_c, 0), r_c = \int c r dr / S,
 * x_c = (x0 - 1/2) \int c^2 dr / S. The smoothed edges (h = 1.5 dx)
 * perturb the volume at second order in h where the plate's edges meet:
 * measured 1.7 % at 48^3 and 0.27 % at 96^3 in a 3 R box. Tolerances: 1 %
 * at 96^3, the error falling at least as h^1.5 (factor 2.8) between the
 * grids, and the centroid within 0.005 R (measured 0.001 R). */
static void test_wing_mask_geometry(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    const ft_planform *pf = &fx.vehicle.wing;
    double R = pf->spec.length, S = pf->area / (R * R);
    double c2 = 0.0;
    const int panels = 2000;
    for (int j = 0; j <= panels; j++) {
        double r = pf->spec.root_offset + (R - pf->spec.root_offset) * j / panels;
        double c = ft_planform_chord(pf, r), wgt = (j == 0 || j == panels) ? 1 : (j % 2 ? 4 : 2);
        c2 += wgt * c * c;
    }
    c2 *= (R - pf->spec.root_offset) / (3.0 * panels) / (R * R * R);
    double rc = pf->r1_hat, xc = (pf->spec.pitch_axis - 0.5) * c2 / S;
    double err_vol[2];
    const int grids[2] = {48, 96};
    for (int g = 0; g < 2; g++) {
        ft_ns_solver *s = cfd_wing_box(grids[g], 3.0);
        ft_cfd_wing w = cfd_wing_desc(&fx, FT_WING_LEFT, 3.0 / grids[g]);
        ft_error err;
        int id;
        assert_int_equal(ft_cfd_add_wing(s, &w, &id, &err), FT_OK);
        assert_int_equal(ft_ns_step(s, 0.0, &err), FT_OK);
        ft_ns_loads L;
        assert_int_equal(ft_ns_part_loads(s, id, &L, &err), FT_OK);
        err_vol[g] = fabs(L.volume - S * w.thickness) / (S * w.thickness);
        ft_wing_state st;
        ft_kinematics_state(&fx.c.kinematics, FT_WING_LEFT, fx.vehicle.hinge[0],
                            (L.t - w.t0) / w.frequency, &st);
        double expect[3];
        for (int k = 0; k < 3; k++)
            expect[k] = w.origin[k] + st.hinge[k] / R + st.R_bw[k][0] * xc + st.span[k] * rc;
        if (g == 1) {
            assert_true(err_vol[g] < 0.01);
            for (int k = 0; k < 3; k++)
                if (fabs(L.centroid[k] - expect[k]) > 0.005)
                    fail_msg("centroid[%d] %g, plate %g", k, L.centroid[k], expect[k]);
        }
        ft_ns_destroy(&s);
    }
    assert_true(err_vol[0] > 2.8 * err_vol[1]);
}

/* Symmetric kinematics on a grid whose mirror plane through the CG maps
 * grid points onto grid points: the two wings' loads are mirror images at
 * every step (equal Fx, Fz, My; opposite Fy, Mx, Mz), to 1e-9 of the
 * largest load (FFT round-off only). */
static void test_wings_mirror_symmetric(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    ft_ns_solver *s = cfd_wing_box(32, 3.0);
    ft_error err;
    int id[2];
    for (int side = 0; side < 2; side++) {
        ft_cfd_wing w = cfd_wing_desc(&fx, (ft_wing_side)side, 3.0 / 32);
        assert_int_equal(ft_cfd_add_wing(s, &w, &id[side], &err), FT_OK);
    }
    for (int step = 0; step < 30; step++)
        assert_int_equal(ft_ns_step(s, 0.0, &err), FT_OK);
    ft_ns_loads a, b;
    assert_int_equal(ft_ns_part_loads(s, id[0], &a, &err), FT_OK);
    assert_int_equal(ft_ns_part_loads(s, id[1], &b, &err), FT_OK);
    double scale = 0.0;
    for (int k = 0; k < 3; k++)
        scale = fmax(scale, fabs(a.force[k]) + fabs(a.moment[k]));
    assert_true(scale > 0.0);
    const double sign[3] = {1, -1, 1};
    for (int k = 0; k < 3; k++) {
        assert_true(fabs(a.force[k] - sign[k] * b.force[k]) < 1e-9 * scale);
        assert_true(fabs(a.moment[k] + sign[k] * b.moment[k]) < 1e-9 * scale);
    }
    ft_ns_destroy(&s);
}

/* The spanwise strips add up to the wing's penalization force: strips at
 * time t from u(t), then the next step, whose loads refer to its start t.
 * Tolerance 1e-11 relative (the same terms summed in another order). */
static void test_span_loads_add_up(void **state)
{
    (void)state;
    fixture fx;
    assert_int_equal(fixture_baseline(&fx), 0);
    ft_ns_solver *s = cfd_wing_box(32, 3.0);
    ft_error err;
    int id;
    ft_cfd_wing w = cfd_wing_desc(&fx, FT_WING_RIGHT, 3.0 / 32);
    assert_int_equal(ft_cfd_add_wing(s, &w, &id, &err), FT_OK);
    for (int step = 0; step < 20; step++)
        assert_int_equal(ft_ns_step(s, 0.0, &err), FT_OK);
    ft_ns_grid_info g;
    ft_ns_get_grid(s, &g);
    size_t np = (size_t)g.n[0] * g.n[1] * g.nz_local;
    double *u[3];
    for (int c = 0; c < 3; c++)
        u[c] = malloc(np * sizeof *u[c]);
    assert_int_equal(ft_ns_get_velocity(s, u, NULL, &err), FT_OK);
    enum { NB = 12 };
    double F[3 * NB], P[NB], sum[3] = {0, 0, 0};
    assert_int_equal(ft_cfd_wing_span_loads(s, id, (const double *const *)u, NB, F, P, &err), FT_OK);
    for (int j = 0; j < NB; j++)
        for (int c = 0; c < 3; c++)
            sum[c] += F[3 * j + c];
    assert_int_equal(ft_ns_step(s, 0.0, &err), FT_OK);
    ft_ns_loads L;
    assert_int_equal(ft_ns_part_loads(s, id, &L, &err), FT_OK);
    double scale = fabs(L.force_penal[0]) + fabs(L.force_penal[1]) + fabs(L.force_penal[2]);
    assert_true(scale > 0.0);
    for (int c = 0; c < 3; c++)
        if (fabs(sum[c] - L.force_penal[c]) > 1e-11 * scale)
            fail_msg("component %d: strips %.17g, part %.17g", c, sum[c], L.force_penal[c]);
    assert_int_equal(ft_cfd_wing_span_loads(s, -1, (const double *const *)u, NB, F, P, &err),
                     FT_EINVAL);
    for (int c = 0; c < 3; c++)
        free(u[c]);
    ft_ns_destroy(&s);
}

/* The CFD model answers the aerodynamic contract: finite loads at the
 * requested phases, mirrored wings in symmetric hover, positive power, the
 * run's cycle means recorded, and the requested cycle count honoured. A
 * coarse CI-sized run (32^3, one cycle): no accuracy is claimed here. */
static void test_cfd_model_contract(void **state)
{
    (void)state;
    fixture fx;
    ft_cfd_options o = cfd_options(32, 2, 2); /* the last cycle not the first */
    cfd_model_run mr;
    cfd_model_run_baseline(&o, 40, &fx, &mr);
    assert_string_equal(ft_aero_name(mr.m), "cfd");
    const ft_cfd_run *run = mr.r;
    const ft_cycle_loads *L = mr.L;
    assert_non_null(run);
    assert_int_equal(run->cycles, 2);
    assert_true(run->steps > 100);
    ft_mean_loads M;
    ft_cycle_loads_mean(L, &M);
    assert_true(M.power > 0.0);
    double W = fx.vehicle.weight;
    /* each phase is its cell's mean of the step history, so at equispaced
     * phases the contract's cycle mean is the run's (trapezoidal) cycle
     * mean to round-off: forces and moments about the CG, both linear in
     * the loads (point samples do not: +-3 % of the default hover's lift at
     * 100 phases, docs/theory.md 9). */
    const double *cm = run->cycle_mean + 7 * (run->cycles - 1);
    for (int k = 0; k < 3; k++) {
        assert_true(fabs(M.F[k] - cm[k]) < 1e-12 * W);
        assert_true(fabs(M.M[k] - cm[3 + k]) < 1e-12 * W * fx.vehicle.wing.spec.length);
    }
    for (int i = 0; i < L->n; i++) {
        const ft_wing_loads *a = &L->wing[0][i], *b = &L->wing[1][i];
        assert_true(fabs(a->F_b[2] - b->F_b[2]) < 1e-6 * W);
        assert_true(fabs(a->F_b[1] + b->F_b[1]) < 1e-6 * W);
    }
    assert_null(ft_cfd_last_run(NULL));
    cfd_model_run_free(&mr);
    ft_aero_model *m = NULL;
    ft_error err;
    o.max_cycles = 0;
    assert_int_equal(ft_cfd_create(&o, &m, &err), FT_ERANGE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_wing_mask_geometry),
        cmocka_unit_test(test_wings_mirror_symmetric),
        cmocka_unit_test(test_span_loads_add_up),
        cmocka_unit_test(test_cfd_model_contract),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
