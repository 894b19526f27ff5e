/* flaptrim/cfd_levels.h — the Navier–Stokes model on a sequence of grids,
 * with the answer extrapolated to zero spacing and an error bar on each
 * cycle mean (docs/theory.md §9, "Grid convergence and error bars").
 *
 * One evaluation plans one box (flaptrim/cfd_domain.h, the coarsest grid
 * a multiple of 4 so that every level is an integer grid), then runs the
 * CFD model of flaptrim/cfd_model.h on `levels` grids n_l = n_0 r^l,
 * l = 0 (coarsest) .. levels − 1, r = `ratio` (1.5 or 2), in that box,
 * with the penalization refined with the grid by `eta_rule`:
 *   FIXED:  C_η,l = C_η                         (the penalization error
 *           stays, the grid error goes),
 *   K_ETA:  C_η,l = C_η (Δx_l/Δx_0)²: the penalization layer √(ν C_η)
 *           stays the same number of grid spacings, K_η = √(ν C_η)/Δx
 *           fixed (FLUSI's rule; Engels et al. 2015),
 *   LINEAR: C_η,l = C_η Δx_l/Δx_0.
 * The loads returned through the contract are, per phase and component,
 *   finest + (finest − next)/(r^p − 1),
 * p the observed order of the cycle-mean lift (three levels) or the
 * formal order (two), when that order is in its band; otherwise the
 * finest grid's loads (never an extrapolation with an order outside the
 * band). Each level keeps its own checkpoint (PATH.L<l>, so warm starts
 * and resume work per level); fields come from the finest level only.
 */
#ifndef FLAPTRIM_CFD_LEVELS_H
#define FLAPTRIM_CFD_LEVELS_H

#include "flaptrim/cfd_model.h"
#include "flaptrim/richardson.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { FT_CFD_LEVELS_MAX = 3 };

typedef enum {
    FT_ETA_FIXED = 0,
    FT_ETA_K_ETA,
    FT_ETA_LINEAR,
    FT_ETA_RULE_COUNT
} ft_eta_rule;

/* "fixed", "k_eta", "linear". */
const char *ft_eta_rule_name(ft_eta_rule r);

/* The cycle means that get an error bar: total Fx Fy Fz Mx My Mz about
 * the CG (body frame), wing power P, lift L = −Fz. */
enum { FT_LEVEL_Q_COUNT = 8 };
/* "Fx_N", "Fy_N", "Fz_N", "Mx_Nm", "My_Nm", "Mz_Nm", "P_W", "lift_N". */
const char *ft_level_quantity_name(int q);

typedef struct {
    int levels;            /* 1..3 (default 1)                            */
    double ratio;          /* 1.5 or 2 (default 1.5)                      */
    ft_eta_rule eta_rule;  /* (default FT_ETA_K_ETA)                      */
    ft_rich_options rich;  /* formal order and band (default 1; 0.5..3)   */
} ft_cfd_levels_options;

/* The defaults: the [cfd] levels rows of the key table, their one home (defined
 * in the case layer, src/case/module_defaults.c). */
void ft_cfd_levels_options_default(ft_cfd_levels_options *o);

/* What ft_cfd_levels_create needs of `o`: FT_OK, or FT_ERANGE / FT_EINVAL
 * with the field's case-file key in err->key. */
ft_status ft_cfd_levels_options_check(const ft_cfd_levels_options *o, ft_error *err);

/* The multiple the coarsest grid must be of so that every level is an
 * integer grid (ratio 1.5: 2 for two levels, 4 for three; else 1): the
 * `multiple` of ft_cfd_domain_resolve. */
int ft_cfd_levels_grid_multiple(const ft_cfd_levels_options *o);

/* The C_eta of the level of spacing dx from the coarsest level's c_eta at
 * dx0, by o->eta_rule: k_eta c_eta (dx/dx0)², linear c_eta dx/dx0, fixed
 * c_eta. */
double ft_cfd_level_c_eta(const ft_cfd_levels_options *o, double c_eta, double dx0, double dx);

/* `cfd` are the coarsest level's options: its grid and box rule, C_eta,
 * checkpoint path (PATH.L<l> per level), progress, fields (finest level
 * only). Both are copied. */
ft_status ft_cfd_levels_create(const ft_cfd_options *cfd, const ft_cfd_levels_options *o,
                               ft_aero_model **out, ft_error *err);

/* What the last evaluation found. Owned by the model, valid until the
 * next evaluation; NULL if `m` is not a levels model or has not run. */
typedef struct {
    int levels;
    double ratio;
    int n[FT_CFD_LEVELS_MAX][3];      /* level grids, coarsest first     */
    double dx[FT_CFD_LEVELS_MAX];     /* [R]                            */
    double c_eta[FT_CFD_LEVELS_MAX];  /* [1/f]                          */
    double box[3], origin[3];         /* [R], shared by the levels      */
    double mean[FT_CFD_LEVELS_MAX][FT_LEVEL_Q_COUNT]; /* per level, SI  */
    ft_rich_result q[FT_LEVEL_Q_COUNT];               /* per quantity   */
    double history_order;   /* p applied to the per-phase loads (NaN:
                               the finest grid's loads are returned)    */
    int extrapolated;       /* the returned loads are extrapolated      */
    int unsettled;          /* a level stopped by cfd.max_cycles before
                               it was periodic: nothing extrapolated    */
    const ft_cfd_run *run[FT_CFD_LEVELS_MAX]; /* each level's run       */
} ft_cfd_levels_result;

const ft_cfd_levels_result *ft_cfd_levels_last(const ft_aero_model *m);

/* The cycle-mean quantities of `L` in the order of ft_level_quantity_name. */
void ft_level_quantities(const ft_cycle_loads *L, double q[FT_LEVEL_Q_COUNT]);

#ifdef __cplusplus
}
#endif
#endif
