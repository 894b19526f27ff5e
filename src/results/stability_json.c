/* stability.json (flaptrim/results_json.h): derivatives with units, the
 * averaged system, eigenvalues, modes and the Floquet comparison. */
#include <math.h>
#include <stdio.h>

#include "flaptrim/results_json.h"

#define DEG (180.0 / M_PI)

static cJSON *matrix_json(int n, int stride, const double *A)
{
    cJSON *rows = cJSON_CreateArray();
    for (int i = 0; i < n; i++) {
        cJSON *row = cJSON_CreateArray();
        for (int j = 0; j < n; j++)
            cJSON_AddItemToArray(row, cJSON_CreateNumber(A[i * stride + j]));
        cJSON_AddItemToArray(rows, row);
    }
    return rows;
}

static cJSON *mode_json(const ft_mode *md, const char *const names[4])
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "kind", md->kind);
    cJSON_AddBoolToObject(o, "stable", md->stable);
    cJSON_AddNumberToObject(o, "re_per_s", md->re);
    cJSON_AddNumberToObject(o, "im_per_s", md->im);
    cJSON_AddNumberToObject(o, "re_nd", md->re_nd);
    cJSON_AddNumberToObject(o, "im_nd", md->im_nd);
    if (md->stable)
        cJSON_AddNumberToObject(o, "time_to_half_s", md->time_to_half);
    else if (md->re > 0.0)
        cJSON_AddNumberToObject(o, "time_to_double_s", md->time_to_double);
    if (md->oscillatory)
        cJSON_AddNumberToObject(o, "period_s", md->period);
    cJSON_AddNumberToObject(o, "damping_ratio", md->damping_ratio);
    cJSON_AddNumberToObject(o, "natural_frequency_rad_s", md->natural_frequency);
    cJSON *v = cJSON_AddObjectToObject(o, "eigenvector_nd");
    for (int c = 0; c < 4; c++) {
        cJSON *e = cJSON_AddObjectToObject(v, names[c]);
        cJSON_AddNumberToObject(e, "magnitude", md->vec_mag[c]);
        cJSON_AddNumberToObject(e, "phase_deg", md->vec_phase[c] * DEG);
    }
    return o;
}

static const char *const lon_names[4] = {"u", "w", "q", "theta"};
static const char *const lat_names[4] = {"v", "p", "r", "phi"};

/* Derivative names X_u ... N_r with SI units. */
static cJSON *derivatives_json(const ft_stability_result *r)
{
    static const char *const load[6] = {"X", "Y", "Z", "L", "M", "N"};
    static const char *const motion[6] = {"u", "v", "w", "p", "q", "r"};
    static const char *const unit[2][2] = {{"N s/m", "N s/rad"}, {"N s", "N m s/rad"}};
    cJSON *o = cJSON_CreateObject();
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < FT_SM_N; j++) {
            char name[8];
            snprintf(name, sizeof name, "%s_%s", load[i], motion[j]);
            cJSON *d = cJSON_AddObjectToObject(o, name);
            cJSON_AddNumberToObject(d, "SI", r->D[i][j]);
            cJSON_AddStringToObject(d, "unit", unit[i >= 3][j >= 3]);
            cJSON_AddNumberToObject(d, "nondim", r->D_nd[i][j]);
        }
    return o;
}

/* Per system (0 longitudinal, 1 lateral), or both (sys < 0). */
int ft_stability_adequate(const ft_stability_result *r, int sys)
{
    if (sys < 0)
        return ft_stability_adequate(r, 0) && ft_stability_adequate(r, 1);
    return r->floquet && r->block_difference[sys] < FT_STABILITY_ADEQUATE_DIFFERENCE;
}

static cJSON *block_floquet_json(const ft_stability_result *r, int sys)
{
    cJSON *o = cJSON_CreateObject();
    cJSON *expo = cJSON_AddArrayToObject(o, "exponents");
    for (int i = 0; i < 4; i++) {
        cJSON *e = cJSON_CreateObject();
        int j = r->block_match[sys][i];
        cJSON_AddNumberToObject(e, "re_per_s", r->block_mu_re[sys][i]);
        cJSON_AddNumberToObject(e, "im_per_s", r->block_mu_im[sys][i]);
        cJSON_AddNumberToObject(e, "averaged_re_per_s", r->block_eig_re[sys][j]);
        cJSON_AddNumberToObject(e, "averaged_im_per_s", r->block_eig_im[sys][j]);
        cJSON_AddItemToArray(expo, e);
    }
    cJSON_AddNumberToObject(o, "max_relative_difference", r->block_difference[sys]);
    cJSON_AddBoolToObject(o, "averaged_model_adequate", ft_stability_adequate(r, sys));
    return o;
}

static cJSON *floquet_json(const ft_stability_result *r)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddItemToObject(o, "monodromy", matrix_json(FT_SX_N, FT_SX_N, &r->monodromy[0][0]));
    cJSON *mult = cJSON_AddArrayToObject(o, "multipliers");
    cJSON *expo = cJSON_AddArrayToObject(o, "exponents");
    for (int i = 0; i < FT_SX_N; i++) {
        cJSON *m = cJSON_CreateObject();
        cJSON_AddNumberToObject(m, "re", r->rho_re[i]);
        cJSON_AddNumberToObject(m, "im", r->rho_im[i]);
        cJSON_AddNumberToObject(m, "abs", hypot(r->rho_re[i], r->rho_im[i]));
        cJSON_AddItemToArray(mult, m);
        cJSON *e = cJSON_CreateObject();
        cJSON_AddNumberToObject(e, "re_per_s", r->mu_re[i]);
        cJSON_AddNumberToObject(e, "im_per_s", r->mu_im[i]);
        cJSON_AddNumberToObject(e, "averaged_re_per_s", r->eig_re[r->match[i]]);
        cJSON_AddNumberToObject(e, "averaged_im_per_s", r->eig_im[r->match[i]]);
        cJSON_AddItemToArray(expo, e);
    }
    cJSON_AddNumberToObject(o, "max_relative_difference", r->floquet_difference);
    cJSON_AddNumberToObject(o, "mode_to_flapping_frequency", r->mode_to_flap_ratio);
    cJSON_AddNumberToObject(o, "adequacy_threshold", FT_STABILITY_ADEQUATE_DIFFERENCE);
    cJSON_AddBoolToObject(o, "averaged_model_adequate", ft_stability_adequate(r, -1));
    cJSON_AddItemToObject(o, "longitudinal", block_floquet_json(r, 0));
    cJSON_AddItemToObject(o, "lateral", block_floquet_json(r, 1));
    cJSON_AddNumberToObject(o, "rk4_steps", 0.5 * r->samples);
    return o;
}

cJSON *ft_stability_result_json(const ft_case *c, const char *model, const ft_stability_result *r)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "case", c->source);
    cJSON_AddStringToObject(o, "model", model);
    cJSON_AddNumberToObject(o, "evaluations", r->evaluations);
    const ft_wing_motion *w = &c->kinematics.wing[0];
    cJSON *k = cJSON_AddObjectToObject(o, "kinematics");
    cJSON_AddNumberToObject(k, "frequency_Hz", c->kinematics.frequency);
    cJSON_AddNumberToObject(k, "phi_max_deg", w->phi_max * DEG);
    cJSON_AddNumberToObject(k, "phi_off_deg", w->phi_off * DEG);
    cJSON_AddNumberToObject(k, "beta_deg", w->beta * DEG);
    cJSON_AddNumberToObject(k, "alpha_mid_deg", w->alpha_mid * DEG);
    cJSON_AddNumberToObject(k, "body_pitch_deg", c->flight.body_pitch * DEG);
    cJSON *ref = cJSON_AddObjectToObject(o, "references");
    cJSON_AddStringToObject(ref, "definition", "Sun & Xiong 2005: U_ref = 2 Phi f r2, "
                                               "t_ref = cbar / U_ref, S_t = 2 S");
    cJSON_AddNumberToObject(ref, "U_ref_m_s", r->u_ref);
    cJSON_AddNumberToObject(ref, "c_ref_m", r->c_ref);
    cJSON_AddNumberToObject(ref, "t_ref_s", r->t_ref);
    cJSON_AddNumberToObject(ref, "S_t_m2", r->s_ref);
    cJSON_AddNumberToObject(ref, "period_s", r->period);
    cJSON_AddNumberToObject(ref, "mass_kg", r->body.mass);
    cJSON *I = cJSON_AddArrayToObject(ref, "inertia_kg_m2");
    for (int i = 0; i < 3; i++)
        cJSON_AddItemToArray(I, cJSON_CreateNumber(r->body.inertia[i]));
    cJSON *x0 = cJSON_AddObjectToObject(o, "trim_state");
    static const char *const xu[FT_SX_N] = {"m_s", "m_s", "rad_s", "deg", "m_s", "rad_s",
                                            "rad_s", "deg"};
    cJSON *res = cJSON_AddObjectToObject(o, "equilibrium_residual");
    for (int i = 0; i < FT_SX_N; i++) {
        char name[32];
        int angle = (i == FT_SX_THETA || i == FT_SX_PHI);
        snprintf(name, sizeof name, "%s_%s", ft_stability_state_name(i), xu[i]);
        cJSON_AddNumberToObject(x0, name, r->x0[i] * (angle ? DEG : 1.0));
        cJSON_AddNumberToObject(res, ft_stability_state_name(i), r->residual[i]);
    }
    cJSON *pert = cJSON_AddObjectToObject(o, "perturbation");
    cJSON_AddNumberToObject(pert, "dv_m_s", r->dv);
    cJSON_AddNumberToObject(pert, "domega_rad_s", r->domega);
    cJSON_AddNumberToObject(pert, "samples", r->samples);
    cJSON_AddItemToObject(o, "derivatives", derivatives_json(r));
    cJSON *sys = cJSON_AddObjectToObject(o, "system");
    cJSON *st = cJSON_AddArrayToObject(sys, "states");
    for (int i = 0; i < FT_SX_N; i++)
        cJSON_AddItemToArray(st, cJSON_CreateString(ft_stability_state_name(i)));
    cJSON_AddItemToObject(sys, "A", matrix_json(FT_SX_N, FT_SX_N, &r->A[0][0]));
    cJSON_AddItemToObject(sys, "A_longitudinal", matrix_json(4, FT_SX_N, &r->A[0][0]));
    cJSON_AddItemToObject(sys, "A_lateral", matrix_json(4, FT_SX_N, &r->A[4][4]));
    cJSON_AddNumberToObject(sys, "longitudinal_lateral_coupling", r->coupling);
    cJSON *ev = cJSON_AddArrayToObject(o, "eigenvalues");
    for (int i = 0; i < FT_SX_N; i++) {
        cJSON *e = cJSON_CreateObject();
        cJSON_AddNumberToObject(e, "re_per_s", r->eig_re[i]);
        cJSON_AddNumberToObject(e, "im_per_s", r->eig_im[i]);
        cJSON_AddNumberToObject(e, "re_nd", r->eig_re[i] * r->t_ref);
        cJSON_AddNumberToObject(e, "im_nd", r->eig_im[i] * r->t_ref);
        cJSON_AddItemToArray(ev, e);
    }
    cJSON *modes = cJSON_AddObjectToObject(o, "modes");
    cJSON *lon = cJSON_AddArrayToObject(modes, "longitudinal");
    for (int i = 0; i < r->n_lon; i++)
        cJSON_AddItemToArray(lon, mode_json(&r->lon[i], lon_names));
    cJSON *lat = cJSON_AddArrayToObject(modes, "lateral");
    for (int i = 0; i < r->n_lat; i++)
        cJSON_AddItemToArray(lat, mode_json(&r->lat[i], lat_names));
    if (r->floquet)
        cJSON_AddItemToObject(o, "floquet", floquet_json(r));
    return o;
}
