/* Whether a CFD evaluation may run on the half box (cfd/symmetry.h). */
#include "cfd/symmetry.h"

#include <math.h>
#include <stdio.h>

const char *ft_cfd_symmetry_name(ft_cfd_symmetry s)
{
    switch (s) {
    case FT_CFD_SYMMETRY_AUTO:
        return "auto";
    case FT_CFD_SYMMETRY_NONE:
        return "none";
    default:
        return NULL;
    }
}

static int same_values(const double *a, const double *b, int n)
{
    for (int i = 0; i < n; i++)
        if (a[i] != b[i])
            return 0;
    return 1;
}

/* The left wing's motion is the right one's mirror image exactly when the
 * two parameter sets are equal (ft_wing_state_eval mirrors the left). */
static int same_motion(const ft_wing_motion *r, const ft_wing_motion *l)
{
    const double rv[] = {r->phi_max, r->phi_off, r->beta, r->alpha_mid, r->pitch_sharpness,
                         r->pitch_mean, r->dev_mean};
    const double lv[] = {l->phi_max, l->phi_off, l->beta, l->alpha_mid, l->pitch_sharpness,
                         l->pitch_mean, l->dev_mean};
    return r->law == l->law && r->n_harmonics == l->n_harmonics &&
           same_values(rv, lv, (int)(sizeof rv / sizeof *rv)) &&
           same_values(r->flap_cos, l->flap_cos, FT_FOURIER_MAX) &&
           same_values(r->flap_sin, l->flap_sin, FT_FOURIER_MAX) &&
           same_values(r->pitch_cos, l->pitch_cos, FT_FOURIER_MAX) &&
           same_values(r->pitch_sin, l->pitch_sin, FT_FOURIER_MAX) &&
           same_values(r->dev_cos, l->dev_cos, FT_FOURIER_MAX) &&
           same_values(r->dev_sin, l->dev_sin, FT_FOURIER_MAX);
}

/* The half box solves the full box's discrete equations whenever the right
 * wing's χ is 0 on the plane y = 0 at every step (the solver checks it:
 * parts.c), i.e. whenever its support stays clear of the plane. The check
 * samples 256 phases and 64 span stations: the least gap over time, at
 * which its rate is zero, is missed by about |ÿ| Δt²/2 < 1e-3 R (ÿ ~
 * (2π)² 0.2 R per period² at the root), below the margin of a tenth of a
 * grid spacing; the solver's own check stops a run that does cross. */
enum { GAP_PHASES = 256 };
static const double GAP_MARGIN = 0.1; /* grid spacings */

int ft_cfd_symmetry_half_box(const ft_cfd_options *o, const ft_aero_input *in,
                             const ft_cfd_wing *right, char *why, size_t why_len)
{
    const ft_flight_state *fs = in->flight_state;
    const char *no = NULL;
    double gap = 0.0, dy = o->box[1] / o->n[1];
    int near = 0;
    if (o->symmetry != FT_CFD_SYMMETRY_AUTO)
        no = "cfd.symmetry = none";
    else if (o->comm)
        no = "MPI: the half box is serial only";
    else if (o->n_field_phases > 0 && o->fields_dir[0])
        no = "field output needs the full box";
    else if (fs->omega[0] != 0.0 || fs->omega[2] != 0.0)
        no = "a turn: body rates about x or z";
    else if (fs->velocity[1] != 0.0)
        no = "sideslip: a lateral velocity";
    else if (!same_motion(&in->kinematics->wing[FT_WING_RIGHT],
                          &in->kinematics->wing[FT_WING_LEFT]))
        no = "the two wings' kinematics differ";
    else if (o->body && in->vehicle->spec.body.center[1] != 0.0)
        no = "the body is off the x-z plane";
    else if (o->n[1] < 4 || o->n[1] % 2 != 0)
        no = "ny is odd";
    else if (fabs(o->origin[1] - 0.5 * o->box[1]) > 1e-9 * o->box[1])
        no = "the CG is off the box's centre plane in y";
    else if ((near = (gap = ft_cfd_wing_mirror_gap(right, GAP_PHASES)) < GAP_MARGIN * dy))
        no = "the right wing comes within a tenth of a grid spacing of the x-z plane";
    if (why && why_len) {
        if (!no)
            snprintf(why, why_len, "half box: the case is mirror-symmetric about the x-z plane "
                                   "(right wing and half the body solved, the left wing by "
                                   "reflection; the wing keeps %.3g R from the plane)",
                     gap);
        else if (near)
            snprintf(why, why_len, "full box: %s (%.3g R, dy = %.3g R)", no, gap, dy);
        else
            snprintf(why, why_len, "full box: %s", no);
    }
    return no == NULL;
}
