/* PMSM d-q model and analytic field-oriented current loop (SPEC 3.5). */
#include "sim/bench/pmsm.h"

#include <math.h>

#define PMSM_TWO_PI 6.283185307179586
#define PMSM_SQRT3 1.7320508075688772

int pmsm_validate(const pmsm_params_t *p, const char **what)
{
    const char *bad = NULL;
    if (p->pole_pairs < 1)
        bad = "pole_pairs";
    else if (!(p->rs_ohm > 0.0))
        bad = "rs_ohm";
    else if (!(p->ld_h > 0.0) || !(p->lq_h > 0.0))
        bad = "ld_h/lq_h";
    else if (!(p->flux_wb > 0.0))
        bad = "flux_wb";
    else if (!(p->current_max_a > 0.0))
        bad = "current_max_a";
    else if (!(p->current_bw_hz > 0.0))
        bad = "current_bw_hz";
    else if (!(p->modulation_max > 0.0) || !(p->modulation_max <= 1.0))
        bad = "modulation_max";
    else
        bad = speed_loop_invalid_field(&p->loop);
    if (what)
        *what = bad;
    return bad ? -1 : 0;
}

sunrealtype pmsm_torque_constant_nmpa(const pmsm_params_t *p)
{
    return 1.5 * p->pole_pairs * p->flux_wb;
}

sunrealtype pmsm_current_bw_radps(const pmsm_params_t *p)
{
    return PMSM_TWO_PI * p->current_bw_hz;
}

/* i_d reference: 0 below base speed; above it, the d current that keeps the voltage inside the
 * limit (resistance neglected): (lambda + L_d i_d)^2 + (L_q i_q)^2 = (V/w_e)^2. */
static sunrealtype field_weakening_id(const pmsm_params_t *p, sunrealtype omega_e, sunrealtype iq,
                                      sunrealtype vmax)
{
    sunrealtype we = fabs(omega_e);
    if (we < 1e-6)
        return 0.0;
    sunrealtype psi = 0.95 * vmax / we;
    sunrealtype lq_iq = p->lq_h * iq;
    sunrealtype rad = psi * psi - lq_iq * lq_iq;
    sunrealtype psi_d = rad > 0.0 ? sqrt(rad) : 0.0;
    sunrealtype id = (psi_d - p->flux_wb) / p->ld_h;
    if (id > 0.0)
        id = 0.0;
    if (id < -p->current_max_a)
        id = -p->current_max_a;
    return id;
}

void pmsm_eval(const pmsm_params_t *p, sunrealtype id_a, sunrealtype iq_a, sunrealtype omega_radps,
               sunrealtype v_dc_v, sunrealtype torque_ref_nm, pmsm_eval_t *out)
{
    sunrealtype kt = pmsm_torque_constant_nmpa(p);
    sunrealtype wc = pmsm_current_bw_radps(p);
    sunrealtype we = p->pole_pairs * omega_radps;
    sunrealtype vmax = p->modulation_max * v_dc_v / PMSM_SQRT3;
    sunrealtype iq_ref = torque_ref_nm / kt;
    sunrealtype id_ref = field_weakening_id(p, we, iq_ref, vmax);
    sunrealtype iq_cap = sqrt(p->current_max_a * p->current_max_a - id_ref * id_ref);
    out->diq_dtorque = wc / kt;
    out->current_limited = false;
    if (fabs(iq_ref) > iq_cap) {
        iq_ref = iq_ref > 0.0 ? iq_cap : -iq_cap;
        out->diq_dtorque = 0.0;
        out->current_limited = true;
    }
    out->id_ref_a = id_ref;
    out->iq_ref_a = iq_ref;
    /* back-EMF and cross-coupling (the decoupling feed-forward compensates them) */
    sunrealtype ed = -we * p->lq_h * iq_a;
    sunrealtype eq = we * (p->ld_h * id_a + p->flux_wb);
    sunrealtype vd = p->rs_ohm * id_a + p->ld_h * wc * (id_ref - id_a) + ed;
    sunrealtype vq = p->rs_ohm * iq_a + p->lq_h * wc * (iq_ref - iq_a) + eq;
    sunrealtype vmag = sqrt(vd * vd + vq * vq);
    out->voltage_limited = vmag > vmax;
    if (out->voltage_limited) {
        sunrealtype s = vmax / vmag;
        vd *= s;
        vq *= s;
        out->did_dt = (vd - p->rs_ohm * id_a - ed) / p->ld_h;
        out->diq_dt = (vq - p->rs_ohm * iq_a - eq) / p->lq_h;
    } else {
        out->did_dt = wc * (id_ref - id_a);
        out->diq_dt = wc * (iq_ref - iq_a);
    }
    out->vd_v = vd;
    out->vq_v = vq;
    out->torque_nm = 1.5 * p->pole_pairs * (p->flux_wb * iq_a + (p->ld_h - p->lq_h) * id_a * iq_a);
    out->ac_power_w = 1.5 * (vd * id_a + vq * iq_a);
    out->copper_loss_w = 1.5 * p->rs_ohm * (id_a * id_a + iq_a * iq_a);
    out->magnetic_energy_j = 0.75 * (p->ld_h * id_a * id_a + p->lq_h * iq_a * iq_a);
}
