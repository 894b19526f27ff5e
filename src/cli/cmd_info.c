/* flaptrim info: what a case describes, in derived numbers. */
#include <math.h>
#include <stdio.h>

#include <cJSON.h>

#include "commands.h"
#include "flaptrim/results_json.h"
#include "common.h"
#include "flaptrim/aero.h"

#define DEG (180.0 / M_PI)

typedef struct {
    ft_vehicle v;
    double U_flap, U_ref, Re_flap, Re, mach, q_ref;
} info;

/* U_flap = 2 Phi f R, Phi = 2 phi_max (mean wing-tip speed in hover);
 * U_ref = V in forward flight, U_flap in hover; Re = U_ref cbar / nu;
 * Mach = max(U_flap, V) / a. */
static void derive(const ft_case *c, info *I)
{
    I->U_flap = ft_reference_velocity(&I->v, &c->kinematics);
    I->U_ref = c->flight.speed > 0.0 ? c->flight.speed : I->U_flap;
    double nu = c->flight.air.kinematic_viscosity;
    I->Re_flap = I->U_flap * I->v.wing.mean_chord / nu;
    I->Re = I->U_ref * I->v.wing.mean_chord / nu;
    I->mach = fmax(I->U_flap, c->flight.speed) / c->flight.air.sound_speed;
    I->q_ref = ft_reference_pressure(&I->v, &c->flight, &c->kinematics);
}

static void print_text(const ft_case *c, const info *I)
{
    const ft_planform *w = &I->v.wing;
    const ft_vehicle_spec *s = &c->vehicle;
    printf("case        %s\n", c->source);
    printf("wing        %s planform, R = %.4g mm, root offset %.4g mm, pitch axis %.3g c\n",
           ft_planform_name(w->spec.kind), w->spec.length * 1e3, w->spec.root_offset * 1e3,
           w->spec.pitch_axis);
    printf("            S = %.5g mm^2, cbar = %.5g mm, AR = %.4g, max chord %.4g mm\n",
           w->area * 1e6, w->mean_chord * 1e3, w->spec.aspect_ratio, w->max_chord * 1e3);
    printf("            r1 = %.4f, r2 = %.4f, r3 = %.4f (radii of moments about the hinge)\n",
           w->r1_hat, w->r2_hat, w->r3_hat);
    printf("hinges      (%.3g, +/-%.3g, %.3g) mm from the CG (x fwd, y right, z down)\n",
           s->hinge[0] * 1e3, s->hinge[1] * 1e3, s->hinge[2] * 1e3);
    printf("body        ellipsoid %.4g x %.4g mm, centre (%.3g, 0, %.3g) mm, aerodynamics %s\n",
           s->body.length * 1e3, s->body.diameter * 1e3, s->body.center[0] * 1e3,
           s->body.center[2] * 1e3, s->body.aerodynamics ? "on" : "off");
    printf("mass        %.5g mg, weight W = %.5g uN (g = %.4g m/s^2)\n", s->mass * 1e6,
           I->v.weight * 1e6, s->gravity);
    printf("inertia     Ixx = %.4g, Iyy = %.4g, Izz = %.4g kg m^2\n", I->v.inertia[0],
           I->v.inertia[1], I->v.inertia[2]);
    for (int k = 0; k < FT_NWINGS; k++) {
        const ft_wing_motion *m = &c->kinematics.wing[k];
        printf("%-11s %s law, f = %.4g Hz, phi_max = %.4g deg, phi_off = %.4g deg, "
               "beta = %.4g deg, alpha_mid = %.4g deg\n",
               k == 0 ? "right wing" : "left wing", ft_law_name(m->law),
               c->kinematics.frequency, m->phi_max * DEG, m->phi_off * DEG, m->beta * DEG,
               m->alpha_mid * DEG);
    }
    printf("flight      V = %.4g m/s, path angle %.4g deg, turn rate %.4g deg/s, body pitch "
           "%.4g deg\n",
           c->flight.speed, c->flight.path_angle * DEG, c->flight.turn_rate * DEG,
           c->flight.body_pitch * DEG);
    printf("reference   U_flap = 2 Phi f R = %.4g m/s, U_ref = %.4g m/s, q_ref = %.4g Pa\n",
           I->U_flap, I->U_ref, I->q_ref);
    printf("            Re = U_ref cbar / nu = %.4g (flapping Re %.4g), Mach = %.3g\n", I->Re,
           I->Re_flap, I->mach);
}

/* The library's info JSON (flaptrim/results_json.h), the C entry layer's too. */
static int print_json(const ft_case *c, const info *I)
{
    cJSON *o = ft_info_json(c, &I->v);
    if (!o)
        return EXIT_FAILURE_OTHER;
    char *text = cJSON_Print(o);
    cJSON_Delete(o);
    if (!text)
        return EXIT_FAILURE_OTHER;
    printf("%s\n", text);
    cJSON_free(text);
    return EXIT_OK;
}

int cmd_info(int argc, char **argv)
{
    static const cli_command cmd = {
        "info", "Print the derived geometry (S, cbar, AR, radii of moments), mass, weight,\n"
                "reference speed, Reynolds and Mach numbers of a case.",
        "flaptrim info CASE [--set S.K=V]... [--json]", {{0}}, 1};
    cli_args a;
    ft_case c;
    int rc = cli_begin(&cmd, argc, argv, &a, &c);
    if (rc >= 0)
        return rc;
    info I;
    ft_error err;
    if (ft_vehicle_init(&c.vehicle, &I.v, &err) != FT_OK)
        return cli_fail(&err);
    derive(&c, &I);
    if (a.json)
        return print_json(&c, &I);
    print_text(&c, &I);
    return EXIT_OK;
}
