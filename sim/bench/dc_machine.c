/* Separately excited DC machine + averaged 4-quadrant chopper + armature current loop. */
#include "sim/bench/dc_machine.h"

#include <math.h>

#define DCM_TWO_PI 6.283185307179586

int dc_machine_validate(const dc_machine_params_t *p, const char **what)
{
    const char *bad = NULL;
    if (!(p->k_vspr > 0.0))
        bad = "k_vspr";
    else if (!(p->ra_ohm > 0.0))
        bad = "ra_ohm";
    else if (!(p->la_h > 0.0))
        bad = "la_h";
    else if (!(p->current_max_a > 0.0))
        bad = "current_max_a";
    else if (!(p->current_bw_hz > 0.0))
        bad = "current_bw_hz";
    else if (!(p->link_voltage_v > 0.0))
        bad = "link_voltage_v";
    else
        bad = speed_loop_invalid_field(&p->loop);
    if (what)
        *what = bad;
    return bad ? -1 : 0;
}

sunrealtype dc_machine_current_bw_radps(const dc_machine_params_t *p)
{
    return DCM_TWO_PI * p->current_bw_hz;
}

void dc_machine_eval(const dc_machine_params_t *p, sunrealtype ia_a, sunrealtype omega_radps,
                     sunrealtype torque_ref_nm, dc_machine_eval_t *out)
{
    sunrealtype wc = dc_machine_current_bw_radps(p);
    sunrealtype ia_ref = torque_ref_nm / p->k_vspr;
    out->dia_dtorque = wc / p->k_vspr;
    if (fabs(ia_ref) > p->current_max_a) {
        ia_ref = ia_ref > 0.0 ? p->current_max_a : -p->current_max_a;
        out->dia_dtorque = 0.0;
    }
    out->ia_ref_a = ia_ref;
    sunrealtype emf = p->k_vspr * omega_radps;
    sunrealtype va = p->ra_ohm * ia_a + p->la_h * wc * (ia_ref - ia_a) + emf;
    out->voltage_limited = fabs(va) > p->link_voltage_v;
    if (out->voltage_limited) {
        va = va > 0.0 ? p->link_voltage_v : -p->link_voltage_v;
        out->dia_dt = (va - p->ra_ohm * ia_a - emf) / p->la_h;
    } else {
        out->dia_dt = wc * (ia_ref - ia_a);
    }
    out->va_v = va;
    out->duty = va / p->link_voltage_v;
    out->torque_nm = p->k_vspr * ia_a;
    out->copper_loss_w = p->ra_ohm * ia_a * ia_a;
}
