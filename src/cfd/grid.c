/* Grid tables of the Navier–Stokes solver (grid.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cfd/grid.h"

/* Signed integer wavenumber m' of index m on n points. */
static int signed_index(int m, int n) { return (m <= n / 2) ? m : m - n; }

ft_status ft_ns_grid_init(ft_ns_grid *g, const int n[3], const double length[3], double nu,
                          ft_error *err)
{
    memset(g, 0, sizeof *g);
    g->nu = nu;
    g->decay_dt = -1.0;
    g->dV = 1.0;
    for (int a = 0; a < 3; a++) {
        g->n[a] = n[a];
        g->length[a] = length[a];
        g->dx[a] = length[a] / n[a];
        g->dV *= g->dx[a];
        g->nk[a] = (a == 0) ? n[0] / 2 + 1 : n[a];
        size_t nk = (size_t)g->nk[a];
        g->k[a] = malloc(nk * sizeof(double));
        g->kd[a] = malloc(nk * sizeof(double));
        g->keep[a] = malloc(nk * sizeof(double));
        g->decay[a] = malloc(nk * sizeof(double));
        g->sponge[a] = calloc((size_t)n[a], sizeof(double));
        if (!g->k[a] || !g->kd[a] || !g->keep[a] || !g->decay[a] || !g->sponge[a]) {
            ft_ns_grid_free(g);
            return ft_error_set(err, FT_ENOMEM, "out of memory for the wavenumber tables");
        }
        double scale = 2.0 * M_PI / length[a];
        for (int m = 0; m < g->nk[a]; m++) {
            int ms = signed_index(m, n[a]);
            g->k[a][m] = scale * ms;
            g->kd[a][m] = (n[a] % 2 == 0 && 2 * m == n[a]) ? 0.0 : scale * ms;
            g->keep[a][m] = (3 * abs(ms) < n[a]) ? 1.0 : 0.0;
            g->decay[a][m] = 1.0;
        }
    }
    g->kept_x = (n[0] + 2) / 3; /* 3 i < nx  <=>  i < ceil(nx/3) */
    return FT_OK;
}

void ft_ns_grid_free(ft_ns_grid *g)
{
    for (int a = 0; a < 3; a++) {
        free(g->k[a]);
        free(g->kd[a]);
        free(g->keep[a]);
        free(g->decay[a]);
        free(g->sponge[a]);
        g->k[a] = g->kd[a] = g->keep[a] = g->decay[a] = g->sponge[a] = NULL;
    }
}

void ft_ns_grid_mirror_y(ft_ns_grid *g)
{
    g->mirror_y = 1;
    g->nk[1] = g->n[1] / 2 + 1;
    g->decay_dt = -1.0;
}

void ft_ns_grid_set_decay(ft_ns_grid *g, double dt)
{
    if (dt == g->decay_dt)
        return;
    for (int a = 0; a < 3; a++)
        for (int m = 0; m < g->nk[a]; m++)
            g->decay[a][m] = exp(-g->nu * g->k[a][m] * g->k[a][m] * dt);
    g->decay_dt = dt;
}
