/* Vorticity sponge mask profiles (sponge.h). */
#include <math.h>

#include "cfd/sponge.h"

int ft_ns_sponge_init(ft_ns_grid *g, const double thickness[3])
{
    int on = 0;
    for (int a = 0; a < 3; a++) {
        double delta = thickness[a];
        /* half box: the planes y = 0 .. Ly/2 about the mirror plane, whose
         * faces are at y = ±Ly/2 (the full box's y + Ly/2) */
        const int mirror = a == 1 && g->mirror_y;
        for (int m = 0; m < (mirror ? g->n[a] / 2 + 1 : g->n[a]); m++) {
            double x = m * g->dx[a] + (mirror ? 0.5 * g->length[a] : 0.0);
            double d = fmin(x, g->length[a] - x);
            g->sponge[a][m] =
                (delta > 0.0 && d < delta) ? 0.5 * (1.0 + cos(M_PI * d / delta)) : 0.0;
        }
        on |= delta > 0.0;
    }
    return on;
}
