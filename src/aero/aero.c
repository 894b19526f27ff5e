/* The aerodynamic-model contract (flaptrim/aero.h): evaluation wrapper,
 * load completion and cycle means shared by every model. */
#include "flaptrim/aero.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/linalg.h"
#include "aero/aero_private.h"

struct ft_aero_model {
    const ft_aero_model_type *type;
    void *state;
    long evaluations;
};

ft_status ft_cycle_loads_create(int n, ft_cycle_loads **out, ft_error *err)
{
    if (!out)
        return ft_error_set(err, FT_EINVAL, "ft_cycle_loads_create: NULL output");
    *out = NULL;
    if (n < 1 || n > 10000000)
        return ft_error_set(err, FT_ERANGE, "samples per cycle must lie in [1, 1e7] (got %d)", n);
    ft_cycle_loads *L = calloc(1, sizeof *L);
    if (!L)
        return ft_error_set(err, FT_ENOMEM, "out of memory for %d load samples", n);
    L->n = n;
    L->phase = calloc((size_t)n, sizeof *L->phase);
    L->time = calloc((size_t)n, sizeof *L->time);
    L->body = calloc((size_t)n, sizeof *L->body);
    int ok = L->phase && L->time && L->body;
    for (int s = 0; s < FT_NWINGS; s++) {
        L->state[s] = calloc((size_t)n, sizeof *L->state[s]);
        L->wing[s] = calloc((size_t)n, sizeof *L->wing[s]);
        ok = ok && L->state[s] && L->wing[s];
    }
    if (!ok) {
        ft_cycle_loads_destroy(&L);
        return ft_error_set(err, FT_ENOMEM, "out of memory for %d load samples", n);
    }
    for (int i = 0; i < n; i++)
        L->phase[i] = (double)i / n;
    *out = L;
    return FT_OK;
}

void ft_cycle_loads_destroy(ft_cycle_loads **loads)
{
    if (!loads || !*loads)
        return;
    ft_cycle_loads *L = *loads;
    free(L->phase);
    free(L->time);
    free(L->body);
    for (int s = 0; s < FT_NWINGS; s++) {
        free(L->state[s]);
        free(L->wing[s]);
    }
    free(L);
    *loads = NULL;
}

double ft_reference_velocity(const ft_vehicle *veh, const ft_kinematics *kin)
{
    double phi = 0.5 * (kin->wing[0].phi_max + kin->wing[1].phi_max);
    return 2.0 * (2.0 * phi) * kin->frequency * veh->wing.spec.length;
}

double ft_reference_pressure(const ft_vehicle *veh, const ft_flight *flight,
                             const ft_kinematics *kin)
{
    double U = ft_reference_velocity(veh, kin);
    return 0.5 * flight->air.density * U * U;
}

/* Inertial <- body at time t of a steady turn: the heading grows as
 * psi_dot t about the inertial vertical, R_IB(t) = R_z(psi_dot t) R_IB(0). */
static void inertial_rotation(const ft_flight_state *fs, double t, double R[3][3])
{
    double Rz[3][3];
    m3_rot_z(fs->turn_rate * t, Rz);
    m3_mul(M3C(Rz), M3C(fs->R_ib), R);
}

/* F_B = R_BW F_W; M_hinge = R_BW M_W; M_cg = M_hinge + h x F_B;
 * P = -M_hinge . omega (omega: wing rate relative to the body);
 * F_I = R_IB(t) F_B; C_W = F_W / (q_ref S). */
void ft_cycle_loads_complete(const ft_aero_input *in, ft_cycle_loads *L)
{
    double qS = L->q_ref * in->vehicle->wing.area;
    for (int i = 0; i < L->n; i++) {
        double Rib[3][3];
        inertial_rotation(in->flight_state, L->time[i], Rib);
        for (int s = 0; s < FT_NWINGS; s++) {
            const ft_wing_state *st = &L->state[s][i];
            ft_wing_loads *w = &L->wing[s][i];
            double hxF[3];
            m3_mul_v(M3C(st->R_bw), w->F_w, w->F_b);
            m3_mul_v(M3C(st->R_bw), w->M_w, w->M_hinge);
            v3_cross(st->hinge, w->F_b, hxF);
            v3_add(w->M_hinge, hxF, w->M_cg);
            w->power = -v3_dot(w->M_hinge, st->omega);
            m3_mul_v(M3C(Rib), w->F_b, w->F_i);
            for (int c = 0; c < 3; c++)
                w->C_w[c] = qS > 0.0 ? w->F_w[c] / qS : 0.0;
        }
        m3_mul_v(M3C(Rib), L->body[i].F_b, L->body[i].F_i);
    }
}

static int loads_finite(const ft_cycle_loads *L)
{
    for (int i = 0; i < L->n; i++) {
        for (int s = 0; s < FT_NWINGS; s++)
            for (int c = 0; c < 3; c++)
                if (!isfinite(L->wing[s][i].F_w[c]) || !isfinite(L->wing[s][i].M_w[c]))
                    return 0;
        for (int c = 0; c < 3; c++)
            if (!isfinite(L->body[i].F_b[c]) || !isfinite(L->body[i].M_cg[c]))
                return 0;
    }
    return 1;
}

/* The evaluation; dv, domega (may be NULL) perturb the steady flight's body
 * velocity and rate. */
static ft_status evaluate(ft_aero_model *m, const ft_vehicle *veh, const ft_flight *flight,
                          const double dv[3], const double domega[3], const ft_kinematics *kin,
                          ft_cycle_loads *L, ft_error *err)
{
    if (!m || !veh || !flight || !kin || !L)
        return ft_error_set(err, FT_EINVAL, "ft_aero_evaluate: NULL argument");
    if (!(isfinite(kin->frequency) && kin->frequency > 0.0))
        return ft_error_set(err, FT_ERANGE, "flapping frequency must be > 0");
    for (int s = 0; s < FT_NWINGS; s++) {
        ft_status st = ft_wing_motion_check(&kin->wing[s], err);
        if (st != FT_OK) {
            ft_error_prefix(err, "%s wing: ", s == FT_WING_RIGHT ? "right" : "left");
            return st;
        }
    }
    ft_flight_state fs;
    ft_status st = ft_flight_state_eval(flight, veh->spec.gravity, &fs, err);
    if (st != FT_OK)
        return st;
    for (int c = 0; dv && domega && c < 3; c++) { /* none: bit for bit the steady state */
        fs.velocity[c] += dv[c];
        fs.omega[c] += domega[c];
    }

    L->frequency = kin->frequency;
    L->q_ref = ft_reference_pressure(veh, flight, kin);
    for (int i = 0; i < L->n; i++) {
        L->time[i] = L->phase[i] / kin->frequency;
        for (int s = 0; s < FT_NWINGS; s++) {
            ft_kinematics_state(kin, (ft_wing_side)s, veh->hinge[0], L->time[i], &L->state[s][i]);
            memset(&L->wing[s][i], 0, sizeof L->wing[s][i]);
        }
        memset(&L->body[i], 0, sizeof L->body[i]);
    }
    ft_aero_input in = {veh, flight, &fs, kin};
    st = m->type->evaluate(m->state, &in, L, err);
    m->evaluations++;
    if (st != FT_OK) {
        ft_error_prefix(err, "%s model: ", m->type->name);
        return st;
    }
    if (!loads_finite(L))
        return ft_error_set(err, FT_EMODEL, "%s model returned non-finite loads", m->type->name);
    ft_cycle_loads_complete(&in, L);
    return FT_OK;
}

ft_status ft_aero_evaluate(ft_aero_model *m, const ft_vehicle *veh, const ft_flight *flight,
                           const ft_kinematics *kin, ft_cycle_loads *L, ft_error *err)
{
    return evaluate(m, veh, flight, NULL, NULL, kin, L, err);
}

ft_status ft_aero_evaluate_motion(ft_aero_model *m, const ft_vehicle *veh, const ft_flight *flight,
                                  const double dv[3], const double domega[3],
                                  const ft_kinematics *kin, ft_cycle_loads *L, ft_error *err)
{
    if (!m || !dv || !domega)
        return ft_error_set(err, FT_EINVAL, "ft_aero_evaluate_motion: NULL argument");
    for (int c = 0; c < 3; c++)
        if (!isfinite(dv[c]) || !isfinite(domega[c]))
            return ft_error_set(err, FT_ERANGE, "body velocity or rate perturbation not finite");
    if (!m->type->body_motion)
        return ft_error_set(err, FT_EINVAL,
                            "the %s model takes only steady flight conditions, not a perturbed "
                            "body velocity and rate (stability derivatives need them: use the qs "
                            "model, or qs+delta from a coupled trim)",
                            m->type->name);
    return evaluate(m, veh, flight, dv, domega, kin, L, err);
}

int ft_aero_takes_body_motion(const ft_aero_model *m) { return m && m->type->body_motion; }

/* Plain mean of equispaced periodic samples (the trapezoidal rule). */
void ft_cycle_loads_mean(const ft_cycle_loads *L, ft_mean_loads *M)
{
    memset(M, 0, sizeof *M);
    double inv = 1.0 / L->n;
    for (int i = 0; i < L->n; i++) {
        for (int s = 0; s < FT_NWINGS; s++) {
            const ft_wing_loads *w = &L->wing[s][i];
            v3_axpy(inv, w->F_b, M->wing_F[s]);
            v3_axpy(inv, w->M_cg, M->wing_M[s]);
            M->wing_power[s] += inv * w->power;
            M->drag += inv * fabs(v3_dot(w->F_b, L->state[s][i].tangent));
        }
        v3_axpy(inv, L->body[i].F_b, M->body_F);
        v3_axpy(inv, L->body[i].M_cg, M->body_M);
    }
    for (int c = 0; c < 3; c++) {
        M->F[c] = M->wing_F[0][c] + M->wing_F[1][c] + M->body_F[c];
        M->M[c] = M->wing_M[0][c] + M->wing_M[1][c] + M->body_M[c];
    }
    M->power = M->wing_power[0] + M->wing_power[1];
    M->lift = -M->F[2];
    M->lift_to_drag = M->drag > 0.0 ? M->lift / M->drag : 0.0;
    M->lift_to_power = M->power > 0.0 ? M->lift / M->power : 0.0;
}

ft_status ft_aero_create(const ft_aero_model_type *type, void *state, ft_aero_model **out,
                         ft_error *err)
{
    if (!out || !type || !type->evaluate) {
        if (type && type->destroy && state)
            type->destroy(state);
        return ft_error_set(err, FT_EINVAL, "ft_aero_create: incomplete model type");
    }
    *out = NULL;
    ft_aero_model *m = calloc(1, sizeof *m);
    if (!m) {
        if (type->destroy && state)
            type->destroy(state);
        return ft_error_set(err, FT_ENOMEM, "out of memory creating model %s", type->name);
    }
    m->type = type;
    m->state = state;
    *out = m;
    return FT_OK;
}

const char *ft_aero_name(const ft_aero_model *m) { return m ? m->type->name : "(none)"; }

long ft_aero_evaluations(const ft_aero_model *m) { return m ? m->evaluations : 0; }

void ft_aero_destroy(ft_aero_model **m)
{
    if (!m || !*m)
        return;
    if ((*m)->type->destroy && (*m)->state)
        (*m)->type->destroy((*m)->state);
    free(*m);
    *m = NULL;
}

const ft_aero_model_type *ft_aero_type_of(const ft_aero_model *m) { return m ? m->type : NULL; }
void *ft_aero_state_of(const ft_aero_model *m) { return m ? m->state : NULL; }
