/* Bench shaft (SPEC 2.3, 3.5): torsional two-mass model or rigid single mass. */
#include "sim/bench/shaft.h"

int shaft_validate(const shaft_params_t *p, const char **what)
{
    const char *bad = NULL;
    if (!(p->inertia_dm_kgm2 > 0.0))
        bad = "inertia_dm_kgm2";
    else if (!(p->inertia_dyno_kgm2 > 0.0))
        bad = "inertia_dyno_kgm2";
    else if (!(p->viscous_dm_nmspr >= 0.0) || !(p->viscous_dyno_nmspr >= 0.0))
        bad = "viscous";
    else if (!p->rigid && !(p->stiffness_nmpr > 0.0))
        bad = "stiffness_nmpr";
    else if (!p->rigid && !(p->damping_nmspr >= 0.0))
        bad = "damping_nmspr";
    if (what)
        *what = bad;
    return bad ? -1 : 0;
}

sunrealtype shaft_total_inertia_kgm2(const shaft_params_t *p)
{
    return p->inertia_dm_kgm2 + p->inertia_dyno_kgm2;
}

void shaft_eval(const shaft_params_t *p, sunrealtype torque_dm_nm, sunrealtype torque_dyno_nm,
                sunrealtype omega_dm_radps, sunrealtype omega_dyno_radps, sunrealtype twist_rad,
                shaft_eval_t *out)
{
    sunrealtype w1 = omega_dm_radps;
    if (p->rigid) {
        sunrealtype b = p->viscous_dm_nmspr + p->viscous_dyno_nmspr;
        sunrealtype dw = (torque_dm_nm + torque_dyno_nm - b * w1) / shaft_total_inertia_kgm2(p);
        out->dw_dm_dt = dw;
        out->dw_dyno_dt = dw;
        out->dtwist_dt = 0.0;
        out->shaft_torque_nm = torque_dm_nm - p->viscous_dm_nmspr * w1 - p->inertia_dm_kgm2 * dw;
        out->viscous_loss_w = b * w1 * w1;
        out->damping_loss_w = 0.0;
        out->stored_j = 0.5 * shaft_total_inertia_kgm2(p) * w1 * w1;
        return;
    }
    sunrealtype w2 = omega_dyno_radps;
    sunrealtype ts = p->stiffness_nmpr * twist_rad + p->damping_nmspr * (w1 - w2);
    out->shaft_torque_nm = ts;
    out->dw_dm_dt = (torque_dm_nm - p->viscous_dm_nmspr * w1 - ts) / p->inertia_dm_kgm2;
    out->dw_dyno_dt = (torque_dyno_nm - p->viscous_dyno_nmspr * w2 + ts) / p->inertia_dyno_kgm2;
    out->dtwist_dt = w1 - w2;
    out->viscous_loss_w = p->viscous_dm_nmspr * w1 * w1 + p->viscous_dyno_nmspr * w2 * w2;
    out->damping_loss_w = p->damping_nmspr * (w1 - w2) * (w1 - w2);
    out->stored_j = 0.5 * p->inertia_dm_kgm2 * w1 * w1 + 0.5 * p->inertia_dyno_kgm2 * w2 * w2 +
                    0.5 * p->stiffness_nmpr * twist_rad * twist_rad;
}
