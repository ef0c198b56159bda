/* A drive's torque command: torque mode with speed fold-back, or speed PI with anti-windup. */
#include "sim/bench/speed_loop.h"

#include <math.h>

#define SPEED_LOOP_TWO_PI 6.283185307179586

const char *speed_loop_invalid_field(const speed_loop_params_t *p)
{
    if (!(p->torque_max_nm > 0.0))
        return "torque_max_nm";
    if (!(p->power_max_w > 0.0))
        return "power_max_w";
    if (!(p->speed_max_radps > 0.0))
        return "speed_max_rpm";
    if (!(p->speed_kp_nmspr > 0.0) || !(p->speed_ki_nmpr >= 0.0))
        return "speed_bw_hz";
    return NULL;
}

void speed_loop_tune(speed_loop_params_t *p, sunrealtype inertia_kgm2, sunrealtype bandwidth_hz)
{
    sunrealtype wc = SPEED_LOOP_TWO_PI * bandwidth_hz;
    p->speed_kp_nmspr = inertia_kgm2 * wc;
    p->speed_ki_nmpr = p->speed_kp_nmspr * wc / 4.0;
    p->inertia_ff_kgm2 = inertia_kgm2;
    p->bandwidth_hz = bandwidth_hz;
}

sunrealtype speed_loop_reference(const speed_loop_params_t *p, const plant_drive_cmd_t *c,
                                 sunrealtype t_s)
{
    sunrealtype r = c->reference + c->reference_rate * (t_s - c->t0_s);
    if (c->mode == PLANT_MODE_SPEED) {
        if (r > p->speed_max_radps)
            r = p->speed_max_radps;
        if (r < -p->speed_max_radps)
            r = -p->speed_max_radps;
    }
    return r;
}

/* Torque window at speed omega: user window inside the peak-torque and peak-power limits. */
static void torque_window(const speed_loop_params_t *p, const plant_drive_cmd_t *c,
                          sunrealtype omega_radps, sunrealtype *lo, sunrealtype *hi)
{
    sunrealtype tmax = p->torque_max_nm;
    sunrealtype w = fabs(omega_radps);
    if (w * tmax > p->power_max_w)
        tmax = p->power_max_w / w;
    *hi = c->torque_max_nm < tmax ? c->torque_max_nm : tmax;
    *lo = c->torque_min_nm > -tmax ? c->torque_min_nm : -tmax;
    if (*lo > *hi)
        *lo = *hi;
}

torque_cmd_t speed_loop_torque(const speed_loop_params_t *p, const plant_drive_cmd_t *c,
                               sunrealtype t_s, sunrealtype omega_radps, sunrealtype x_nm)
{
    torque_cmd_t out = {0};
    sunrealtype lo, hi;
    torque_window(p, c, omega_radps, &lo, &hi);
    sunrealtype u;
    if (c->mode == PLANT_MODE_SPEED) {
        sunrealtype err = speed_loop_reference(p, c, t_s) - omega_radps;
        u = p->speed_kp_nmspr * err + x_nm + p->inertia_ff_kgm2 * c->reference_rate +
            c->torque_ff_nm;
        out.dtorque_domega = -p->speed_kp_nmspr;
        out.dtorque_dx = 1.0;
        out.dx_dt = p->speed_ki_nmpr * err;
        out.dxdot_domega = -p->speed_ki_nmpr;
        /* Conditional integration: the integrator stops when the output is clipped in the
         * direction the error pushes, and is kept inside the torque window. */
        bool high = u > hi, low = u < lo;
        if ((high && out.dx_dt > 0.0) || (low && out.dx_dt < 0.0) ||
            (x_nm > p->torque_max_nm && out.dx_dt > 0.0) ||
            (x_nm < -p->torque_max_nm && out.dx_dt < 0.0)) {
            out.dx_dt = 0.0;
            out.dxdot_domega = 0.0;
        }
    } else {
        u = speed_loop_reference(p, c, t_s);
        /* Over-speed fold-back: beyond the speed limit a P loop pulls the torque down. */
        sunrealtype over = fabs(omega_radps) - p->speed_max_radps;
        if (over > 0.0) {
            sunrealtype cap = p->torque_max_nm - p->speed_kp_nmspr * over * 10.0;
            if (cap < 0.0)
                cap = 0.0;
            if (omega_radps > 0.0 && u > cap)
                u = cap;
            if (omega_radps < 0.0 && u < -cap)
                u = -cap;
        }
    }
    if (u > hi || u < lo) {
        out.limited = true;
        u = u > hi ? hi : lo;
        out.dtorque_domega = 0.0;
        out.dtorque_dx = 0.0;
    }
    out.torque_nm = u;
    return out;
}
