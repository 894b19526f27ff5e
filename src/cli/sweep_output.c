/* Sweep output (cli/sweep_output.h): the files are the library's
 * (flaptrim/sweep_output.h); this locks the directory and prints. */
#include "sweep_output.h"

#include <stdio.h>
#include <stdlib.h>

#include "flaptrim/results_json.h"
#include "flaptrim/sweep_output.h"

int sweep_write(const cli_args *a, const ft_case *c, const ft_sweep_range *r,
                const ft_sweep_point *pts, const char *stem)
{
    const char *dir;
    int rc = cli_output_dir(a, c, &dir);
    if (rc != EXIT_OK)
        return rc;
    ft_error err;
    char *text = NULL;
    ft_status st = ft_sweep_write_outputs(NULL, dir, stem, c, r, pts, a->json ? &text : NULL, &err);
    if (st == FT_OK && text)
        printf("%s\n", text);
    free(text);
    return st == FT_OK ? EXIT_OK : cli_fail(&err);
}

void sweep_print(const ft_case *c, const ft_sweep_range *r, const ft_sweep_point *pts)
{
    printf("%14s", r->key);
    for (int v = 0; v < c->trim.n_vars; v++)
        printf(" %10s", ft_trim_var_name(c->trim.vars[v]));
    printf(" %10s %10s  %s\n", "P [uW]", "L/P [N/W]", "status");
    for (int i = 0; i < r->n; i++) {
        const ft_sweep_point *p = &pts[i];
        printf("%10.4g %-3s", p->value, r->unit);
        if (!p->converged) {
            for (int v = 0; v < c->trim.n_vars + 2; v++)
                printf(" %10s", "-");
            printf("  no trim: %s\n", p->bound[0] ? p->bound : ft_status_describe(p->status));
            continue;
        }
        for (int v = 0; v < c->trim.n_vars; v++)
            printf(" %10.4f", ft_sweep_var_value(p, c->trim.vars[v], FT_WING_RIGHT));
        printf(" %10.4f %10.4f  trimmed\n", p->mean.power * 1e6, p->mean.lift_to_power);
    }
}
