/* Small-scale HEV plant equations (see docs/hev-sim.md, "Models and equations"). */
#include "sim/hev/hev_car_model.h"

#include <math.h>
#include <stdio.h>

#define RPM_TO_RADPS (M_PI / 30.0)

static sunrealtype clampd(sunrealtype x, sunrealtype lo, sunrealtype hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

int hev_car_derive(const hev_car_params_t *p, sunrealtype soc0, hev_car_derived_t *d, char *err,
                   size_t err_len)
{
    const char *bad = NULL;
    if (!(p->wheel_radius_m > 0 && p->motor_per_wheel > 0 && p->roller_radius_m > 0))
        bad = "wheel_radius_m, motor_per_wheel and roller_radius_m must be > 0";
    else if (!(p->motor_kt_nm_per_a > 0 && p->motor_resistance_ohm > 0 &&
               p->motor_inertia_kgm2 > 0 && p->motor_max_current_a > 0 && p->motor_max_power_w > 0))
        bad = "motor constants must be > 0";
    else if (!(p->engine_peak_torque_nm > 0 && p->engine_inertia_kgm2 > 0 &&
               p->engine_top_rpm > p->engine_idle_rpm && p->engine_idle_rpm > p->engine_fire_rpm))
        bad = "engine: need peak torque > 0, inertia > 0, top > idle > fire speed";
    else if (!(p->sun_teeth >= 1 && p->ring_teeth > p->sun_teeth && p->engine_per_carrier > 0))
        bad = "gear: need ring_teeth > sun_teeth >= 1 and engine_per_carrier > 0";
    else if (!(p->sun_inertia_kgm2 > 0 && p->carrier_inertia_kgm2 > 0 && p->ring_inertia_kgm2 > 0))
        bad = "gear inertias must be > 0";
    else if (!(p->gen_k_vs_per_rad > 0 && p->gen_resistance_ohm > 0 && p->converter_eff > 0 &&
               p->converter_eff <= 1))
        bad = "generator: k and resistance > 0, converter_eff in (0, 1]";
    else if (!(p->battery.cells >= 1 && p->battery.capacity_mah > 0 && p->battery.charge_eff > 0 &&
               p->battery.charge_eff <= 1 && p->battery.resistance_scale > 0))
        bad = "battery: cells >= 1, capacity > 0, charge_eff in (0, 1], resistance_scale > 0";
    else if (!(p->clutch_slip_radps > 0 && p->clutch_max_nm > 0 && p->rtol > 0 &&
               p->atol_radps > 0))
        bad = "clutch slip band, clutch max torque and solver tolerances must be > 0";
    else if (!(soc0 >= 0 && soc0 <= 1))
        bad = "initial SOC must be within [0, 1]";
    if (bad) {
        snprintf(err, (size_t)err_len, "%s", bad);
        return -1;
    }
    sunrealtype g = p->motor_per_wheel;
    sunrealtype roller_at_wheel =
        p->roller_inertia_kgm2 * pow(p->wheel_radius_m / p->roller_radius_m, 2);
    d->vehicle_inertia_at_motor_kgm2 =
        (p->wheel_inertia_kgm2 + roller_at_wheel) / (g * g) + p->motor_inertia_kgm2;
    sunrealtype w_top = p->engine_top_rpm * RPM_TO_RADPS,
                w_idle = p->engine_idle_rpm * RPM_TO_RADPS;
    sunrealtype f_top = p->engine_friction_nm + p->engine_friction_nms_per_rad * w_top;
    if (!(f_top < p->engine_peak_torque_nm)) {
        snprintf(err, (size_t)err_len, "engine friction at top speed exceeds the peak torque");
        return -1;
    }
    d->engine_top_omega_radps = w_top / sqrt(1.0 - f_top / p->engine_peak_torque_nm);
    sunrealtype r = w_idle / d->engine_top_omega_radps;
    d->engine_idle_frac = (p->engine_friction_nm + p->engine_friction_nms_per_rad * w_idle) /
                          (p->engine_peak_torque_nm * (1.0 - r * r));
    d->a_sun = p->sun_teeth / (p->sun_teeth + p->ring_teeth);
    d->b_ring = p->ring_teeth / (p->sun_teeth + p->ring_teeth);
    d->capacity_c = p->battery.capacity_mah * 3.6;
    d->soc0_frac = soc0;
    return 0;
}

/* Engine: indicated torque x combustion factor - friction + starter. Returns net torque before the
 * clutch. */
static sunrealtype engine_torque(const hev_car_params_t *p, const hev_car_derived_t *d,
                                 const hev_car_inputs_t *u, sunrealtype w, hev_car_aux_t *a)
{
    sunrealtype thr = clampd(u->throttle_frac, 0.0, 1.0);
    sunrealtype eff = d->engine_idle_frac + (1.0 - d->engine_idle_frac) * thr;
    sunrealtype rr = w / d->engine_top_omega_radps;
    sunrealtype curve = p->engine_peak_torque_nm * (1.0 - rr * rr);
    curve = curve > 0 ? curve : 0;
    sunrealtype w_fire = p->engine_fire_rpm * RPM_TO_RADPS,
                band = p->engine_fire_band_rpm * RPM_TO_RADPS;
    sunrealtype fire = u->ignition ? clampd((w - w_fire) / (band > 0 ? band : 1.0), 0.0, 1.0) : 0.0;
    sunrealtype friction =
        p->engine_friction_nm * tanh(w / 5.0) + p->engine_friction_nms_per_rad * w;
    sunrealtype starter = 0.0;
    a->starter_current_a = 0.0;
    if (u->starter) {
        sunrealtype w_free = p->starter_free_rpm * RPM_TO_RADPS;
        starter = w < w_free ? p->starter_torque_nm * (1.0 - w / w_free) : 0.0;
        a->starter_current_a = p->starter_current_a;
    }
    a->firing = fire > 0.5;
    a->fuel_gps = p->fuel_g_per_rad * eff * (w > 0 ? w : 0) * fire;
    a->engine_torque_nm = fire * eff * curve - friction;
    return a->engine_torque_nm + starter;
}

/* Centrifugal clutch: capacity k (w_e - w_engage)^2 (capped), smooth slip characteristic. */
static sunrealtype clutch_torque(const hev_car_params_t *p, sunrealtype w_e, sunrealtype w_in)
{
    sunrealtype over = w_e - p->clutch_engage_rpm * RPM_TO_RADPS;
    sunrealtype cap = over > 0 ? p->clutch_k_nms2_per_rad2 * over * over : 0.0;
    cap = cap < p->clutch_max_nm ? cap : p->clutch_max_nm;
    return cap * tanh((w_e - w_in) / p->clutch_slip_radps);
}

/* Motor drive: PI speed loop on the shaft, limited by current, power and the pack voltage. */
static sunrealtype drive_torque(const hev_car_params_t *p, const hev_car_inputs_t *u, sunrealtype w,
                                sunrealtype x_int, sunrealtype bus_v, sunrealtype *dx, int *sat)
{
    sunrealtype e = u->motor_speed_cmd_rpm * RPM_TO_RADPS - w;
    sunrealtype t = p->drive_kp_nms_per_rad * e + x_int;
    sunrealtype t_max = p->motor_kt_nm_per_a * p->motor_max_current_a;
    sunrealtype aw = fabs(w) > 1.0 ? fabs(w) : 1.0;
    sunrealtype t_pow = p->motor_max_power_w / aw;
    t_max = t_pow < t_max ? t_pow : t_max;
    /* voltage limit when motoring forward: i <= (V - k w) / R */
    sunrealtype t_volt =
        p->motor_kt_nm_per_a * (0.95 * bus_v - p->motor_kt_nm_per_a * w) / p->motor_resistance_ohm;
    sunrealtype hi = t_volt < t_max ? t_volt : t_max;
    hi = hi > 0 ? hi : 0;
    sunrealtype lo = -t_max;
    *sat = 0;
    *dx = p->drive_ki_nm_per_rad * e;
    if (!u->drive_enable) {
        *dx = -x_int / 0.01; /* disabled: integrator bleeds to zero, no torque */
        return 0.0;
    }
    if (t > hi) {
        t = hi;
        *sat = 1;
        if (*dx > 0)
            *dx = 0;
    } else if (t < lo) {
        t = lo;
        *sat = 1;
        if (*dx < 0)
            *dx = 0;
    }
    return t;
}

/* Generator on the averaged buck-boost converter: terminal V_t = V_b (1 - D)/D, diode (i >= 0). */
static sunrealtype generator_current(const hev_car_params_t *p, const hev_car_inputs_t *u,
                                     sunrealtype w_s, sunrealtype bus_v, sunrealtype *bus_ratio)
{
    sunrealtype duty = u->generator_duty;
    *bus_ratio = 0;
    if (!(duty > 1e-3))
        return 0.0;
    duty = duty < 0.98 ? duty : 0.98;
    *bus_ratio = (1.0 - duty) / duty;
    sunrealtype v_t = bus_v * *bus_ratio;
    sunrealtype i = (p->gen_k_vs_per_rad * w_s - v_t) / p->gen_resistance_ohm;
    return i > 0 ? i : 0.0;
}

/* Electrical balance at the pack: fixed-point on V = OCV + R(I) I with the loads' currents. */
static void electrical(const hev_car_params_t *p, const hev_car_inputs_t *u, sunrealtype w_m,
                       sunrealtype x_int, sunrealtype w_s, hev_car_aux_t *a, sunrealtype *dx_drive,
                       sunrealtype *i_gen)
{
    sunrealtype v = a->ocv_v;
    sunrealtype r_dis = hev_battery_resistance_ohm(&p->battery, a->soc_frac, 0);
    sunrealtype r_chg = hev_battery_resistance_ohm(&p->battery, a->soc_frac, 1);
    for (int it = 0; it < 5; it++) {
        a->motor_torque_nm =
            drive_torque(p, u, w_m, x_int, a->ocv_v, dx_drive, &a->motor_saturated);
        sunrealtype iq = a->motor_torque_nm / p->motor_kt_nm_per_a;
        sunrealtype mech = a->motor_torque_nm * w_m;
        a->motor_power_w = mech + iq * iq * p->motor_resistance_ohm +
                           p->drive_loss_frac * fabs(mech) +
                           (u->drive_enable ? p->drive_standby_w : 0.0);
        sunrealtype ratio;
        *i_gen = generator_current(p, u, w_s, v, &ratio);
        a->gen_bus_current_a = -(*i_gen) * ratio * p->converter_eff; /* generating: negative */
        a->motor_current_a = a->motor_power_w / v;
        a->battery_current_a =
            -(a->motor_current_a + a->gen_bus_current_a + a->starter_current_a + p->aux_current_a);
        sunrealtype r = a->battery_current_a > 0 ? r_chg : r_dis;
        sunrealtype v_new = a->ocv_v + r * a->battery_current_a;
        v = v_new > 0.3 * a->ocv_v ? v_new : 0.3 * a->ocv_v;
    }
    a->pack_v = v;
    a->gen_bus_power_w = a->gen_bus_current_a * v;
    a->starter_power_w = a->starter_current_a * v;
}

/* Planetary dynamics in (w_s, w_r) with w_c = a w_s + b w_r; locks remove a coordinate. */
static void planetary_accel(const hev_car_params_t *p, const hev_car_derived_t *d,
                            const hev_car_inputs_t *u, sunrealtype t_s, sunrealtype t_r,
                            sunrealtype t_c, sunrealtype j_r, sunrealtype *dw_s, sunrealtype *dw_r)
{
    sunrealtype a = d->a_sun, b = d->b_ring, jc = p->carrier_inertia_kgm2;
    sunrealtype m11 = p->sun_inertia_kgm2 + jc * a * a, m12 = jc * a * b, m22 = j_r + jc * b * b;
    sunrealtype q1 = t_s + a * t_c, q2 = t_r + b * t_c;
    *dw_s = 0;
    *dw_r = 0;
    if (u->locks.sun_locked && u->locks.ring_locked)
        return;
    if (u->locks.sun_locked) {
        *dw_r = q2 / m22;
    } else if (u->locks.ring_locked) {
        *dw_s = q1 / m11;
    } else {
        sunrealtype det = m11 * m22 - m12 * m12;
        *dw_s = (m22 * q1 - m12 * q2) / det;
        *dw_r = (m11 * q2 - m12 * q1) / det;
    }
}

/* Road load seen at the motor shaft from the rollers: rolling (smooth through zero) + dyno
 * resistor. */
static sunrealtype load_torque(const hev_car_params_t *p, sunrealtype v, hev_car_aux_t *a)
{
    sunrealtype band = p->rolling_band_mps > 0 ? p->rolling_band_mps : 0.01;
    a->rolling_force_n = p->rolling_force_n * tanh(v / band);
    sunrealtype w_roll = v / p->roller_radius_m;
    sunrealtype i_d = p->dyno_k_vs_per_rad * w_roll / (p->dyno_armature_ohm + p->dyno_load_ohm);
    a->dyno_force_n = p->dyno_k_vs_per_rad * i_d / p->roller_radius_m;
    a->dyno_load_power_w = i_d * i_d * p->dyno_load_ohm;
    a->rolling_power_w = a->rolling_force_n * v;
    return (a->rolling_force_n + a->dyno_force_n) * p->wheel_radius_m / p->motor_per_wheel;
}

void hev_car_rhs(const hev_car_params_t *p, const hev_car_derived_t *d, const hev_car_inputs_t *u,
                 const sunrealtype *y, sunrealtype *dy, hev_car_aux_t *a)
{
    int coupled = u->locks.ring_coupled;
    sunrealtype w_m = coupled ? y[HEV_Y_RING] : y[HEV_Y_MOTOR];
    sunrealtype w_r = y[HEV_Y_RING], w_s = y[HEV_Y_SUN], w_e = y[HEV_Y_ENGINE];
    a->motor_radps = w_m;
    a->vehicle_mps = w_m / p->motor_per_wheel * p->wheel_radius_m;
    a->carrier_radps = d->a_sun * w_s + d->b_ring * w_r;
    sunrealtype soc_raw = d->soc0_frac + y[HEV_Y_CHARGE] / d->capacity_c;
    a->soc_frac = clampd(soc_raw, 0.0, 1.0);
    a->ocv_v = hev_battery_ocv_v(&p->battery, a->soc_frac);
    if (soc_raw <
        0.0) /* exhausted: the voltage collapses (about 1 V per cell per 5 % over-discharge) */
        a->ocv_v = clampd(a->ocv_v * (1.0 + 16.0 * soc_raw), 0.2 * a->ocv_v, a->ocv_v);
    sunrealtype t_eng = engine_torque(p, d, u, w_e, a);
    sunrealtype dx = 0, i_gen = 0;
    electrical(p, u, w_m, y[HEV_Y_DRIVE], w_s, a, &dx, &i_gen);
    a->clutch_torque_nm = clutch_torque(p, w_e, p->engine_per_carrier * a->carrier_radps);
    a->gen_torque_nm = p->gen_k_vs_per_rad * i_gen;
    a->engine_power_w = a->engine_torque_nm * w_e;
    sunrealtype t_load = load_torque(p, a->vehicle_mps, a);
    sunrealtype t_motor_net = a->motor_torque_nm - t_load - p->motor_viscous_nms_per_rad * w_m;
    sunrealtype t_s = -a->gen_torque_nm - p->gen_viscous_nms_per_rad * w_s;
    sunrealtype t_c = p->engine_per_carrier * a->clutch_torque_nm;
    sunrealtype t_r = coupled ? t_motor_net : 0.0;
    sunrealtype j_r = p->ring_inertia_kgm2 + (coupled ? d->vehicle_inertia_at_motor_kgm2 : 0.0);
    sunrealtype dw_s, dw_r;
    planetary_accel(p, d, u, t_s, t_r, t_c, j_r, &dw_s, &dw_r);
    dy[HEV_Y_SUN] = dw_s;
    dy[HEV_Y_RING] = dw_r;
    dy[HEV_Y_MOTOR] = coupled ? dw_r : t_motor_net / d->vehicle_inertia_at_motor_kgm2;
    dy[HEV_Y_ENGINE] = (t_eng - a->clutch_torque_nm) / p->engine_inertia_kgm2;
    dy[HEV_Y_DRIVE] = dx;
    sunrealtype i_b = a->battery_current_a;
    dy[HEV_Y_CHARGE] = i_b > 0 ? i_b * p->battery.charge_eff : i_b;
}
