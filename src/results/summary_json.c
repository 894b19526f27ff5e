/* `flaptrim info --json` and the summary of one evaluated cycle
 * (flaptrim/results_json.h; docs/cli.md). */
#include <math.h>

#include "flaptrim/trim.h"
#include "flaptrim/loads_io.h"
#include "flaptrim/results_json.h"

/* U_flap = 2 Phi f R, Phi = 2 phi_max (mean wing-tip speed in hover);
 * U_ref = V in forward flight, U_flap in hover; Re = U_ref cbar / nu;
 * Mach = max(U_flap, V) / a. */
cJSON *ft_info_json(const ft_case *c, const ft_vehicle *v)
{
    const ft_planform *w = &v->wing;
    double U_flap = ft_reference_velocity(v, &c->kinematics);
    double U_ref = c->flight.speed > 0.0 ? c->flight.speed : U_flap;
    double nu = c->flight.air.kinematic_viscosity;
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "case", c->source);
    cJSON_AddStringToObject(o, "planform", ft_planform_name(w->spec.kind));
    cJSON_AddNumberToObject(o, "length_m", w->spec.length);
    cJSON_AddNumberToObject(o, "root_offset_m", w->spec.root_offset);
    cJSON_AddNumberToObject(o, "area_m2", w->area);
    cJSON_AddNumberToObject(o, "mean_chord_m", w->mean_chord);
    cJSON_AddNumberToObject(o, "aspect_ratio", w->spec.aspect_ratio);
    cJSON_AddNumberToObject(o, "r1_hat", w->r1_hat);
    cJSON_AddNumberToObject(o, "r2_hat", w->r2_hat);
    cJSON_AddNumberToObject(o, "r3_hat", w->r3_hat);
    cJSON_AddNumberToObject(o, "mass_kg", c->vehicle.mass);
    cJSON_AddNumberToObject(o, "weight_N", v->weight);
    cJSON *in = cJSON_AddArrayToObject(o, "inertia_kg_m2");
    for (int k = 0; k < 3; k++)
        cJSON_AddItemToArray(in, cJSON_CreateNumber(v->inertia[k]));
    cJSON_AddNumberToObject(o, "U_flap_mps", U_flap);
    cJSON_AddNumberToObject(o, "U_ref_mps", U_ref);
    cJSON_AddNumberToObject(o, "Re", U_ref * w->mean_chord / nu);
    cJSON_AddNumberToObject(o, "Re_flap", U_flap * w->mean_chord / nu);
    cJSON_AddNumberToObject(o, "Mach", fmax(U_flap, c->flight.speed) / c->flight.air.sound_speed);
    cJSON_AddNumberToObject(o, "q_ref_Pa", ft_reference_pressure(v, &c->flight, &c->kinematics));
    cJSON_AddItemToObject(o, "kinematics", ft_kinematics_json(&c->kinematics));
    return o;
}

/* The normalised trim residual of the cycle's mean loads for the case's
 * flight (docs/theory.md §7), then the means, the kinematics, the case. */
cJSON *ft_cycle_summary_json(const char *command, const ft_case *c, const ft_vehicle *v,
                             const ft_cycle_loads *L)
{
    ft_mean_loads m;
    ft_cycle_loads_mean(L, &m);
    double res[6] = {0, 0, 0, 0, 0, 0};
    ft_flight_state fs;
    if (ft_flight_state_eval(&c->flight, v->spec.gravity, &fs, NULL) == FT_OK)
        ft_trim_residual(v, &fs, &m, res);
    cJSON *o = ft_summary_json(&m, v->weight, res);
    cJSON *kin = ft_kinematics_json(&c->kinematics);
    if (!o || !kin) {
        cJSON_Delete(o);
        cJSON_Delete(kin);
        return NULL;
    }
    cJSON_AddStringToObject(o, "command", command);
    cJSON_AddStringToObject(o, "case", c->source);
    cJSON_AddNumberToObject(o, "samples", L->n);
    cJSON_AddItemToObject(o, "kinematics", kin);
    return o;
}
