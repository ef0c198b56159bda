/* Brake controller (SPEC 3.3). */
#include "common/vehicle/brake_split.h"

#include <math.h>

#include "common/base/units.h"

static core_err_t regen_share_validate(const regen_share_t *s)
{
    switch (s->mode) {
    case REGEN_SHARE_NONE:
        return CORE_OK;
    case REGEN_SHARE_TABLE:
        if (s->count < 1 || s->count > BRAKE_SHARE_TABLE_MAX)
            return CORE_ERR_PARAM;
        for (unsigned i = 0; i < s->count; i++) {
            if (!(s->share[i] >= 0.0f) || !(s->share[i] <= 1.0f) || !(s->speed_mps[i] >= 0.0f))
                return CORE_ERR_PARAM;
            if (i > 0 && !(s->speed_mps[i] > s->speed_mps[i - 1]))
                return CORE_ERR_ORDER;
        }
        return CORE_OK;
    case REGEN_SHARE_LOGISTIC:
        if (!(s->max_regen >= 0.0f) || !(s->max_regen <= 1.0f) || !(s->regen_a >= 0.0f) ||
            !(s->regen_b_per_mph >= 0.0f) || !(s->regen_a <= 1e6f) ||
            !(s->regen_b_per_mph <= 100.0f))
            return CORE_ERR_PARAM;
        return CORE_OK;
    }
    return CORE_ERR_PARAM;
}

core_err_t brake_validate(const brake_params_t *p)
{
    if (!p)
        return CORE_ERR_NULL;
    if ((unsigned)p->policy > BRAKE_POLICY_REGEN_SHARE ||
        (unsigned)p->law > DRIVETRAIN_LAW_PHYSICAL)
        return CORE_ERR_PARAM;
    if (!(p->mass_kg > 0.0f) || !(p->gravity_mps2 > 0.0f) || !(p->wheel_radius_m > 0.0f) ||
        !(p->gear_ratio > 0.0f) || !(p->drivetrain_eff > 0.0f) || !(p->drivetrain_eff <= 1.0f))
        return CORE_ERR_PARAM;
    if (p->policy == BRAKE_POLICY_SPLIT) {
        if (!(p->wheelbase_m > 0.0f) || !(p->cg_height_m >= 0.0f) || !(p->cg_to_front_m > 0.0f) ||
            !(p->cg_to_front_m < p->wheelbase_m) || !(p->regen_limit_nm <= 0.0f) ||
            !(p->regen_cutoff_radps >= 0.0f) || !(p->regen_fade_band_radps >= 0.0f))
            return CORE_ERR_PARAM;
    }
    if (p->policy == BRAKE_POLICY_REGEN_SHARE &&
        (!(p->regen_limit_nm <= 0.0f) || !(p->regen_cutoff_radps >= 0.0f) ||
         !(p->regen_fade_band_radps >= 0.0f)))
        return CORE_ERR_PARAM;
    return regen_share_validate(&p->share);
}

void brake_ideal_split(const brake_params_t *p, float decel_g, float *front_force_n,
                       float *rear_force_n)
{
    float weight_n = p->mass_kg * p->gravity_mps2;
    float lb_m = p->wheelbase_m - p->cg_to_front_m;
    float front = decel_g * weight_n * (lb_m + p->cg_height_m * decel_g) / p->wheelbase_m;
    float total = decel_g * weight_n;
    /* At decelerations beyond L_a/h_g the I curve would give a negative rear share: clamp. */
    if (front > total)
        front = total;
    *front_force_n = front;
    *rear_force_n = total - front;
}

float brake_regen_fade(const brake_params_t *p, float omega_motor_radps)
{
    float w = absf(omega_motor_radps);
    if (w <= p->regen_cutoff_radps)
        return 0.0f;
    if (p->regen_fade_band_radps <= 0.0f)
        return 1.0f;
    return clampf((w - p->regen_cutoff_radps) / p->regen_fade_band_radps, 0.0f, 1.0f);
}

float brake_wheel_per_motor(const brake_params_t *p)
{
    return p->law == DRIVETRAIN_LAW_PHYSICAL ? p->gear_ratio / p->drivetrain_eff
                                             : p->drivetrain_eff * p->gear_ratio;
}

float brake_regen_share(const brake_params_t *p, float speed_mps)
{
    const regen_share_t *s = &p->share;
    float v = absf(speed_mps);
    if (s->mode == REGEN_SHARE_LOGISTIC) {
        float mph = v / UNITS_MPS_PER_MPH;
        float decay =
            (float)expf(-s->regen_b_per_mph * (mph + 1.0f)); /* avr-libc: double = float */
        return s->max_regen / (1.0f + s->regen_a * decay);
    }
    if (s->mode != REGEN_SHARE_TABLE || s->count == 0)
        return 1.0f;
    if (v <= s->speed_mps[0])
        return s->share[0];
    for (unsigned i = 1; i < s->count; i++) {
        if (v <= s->speed_mps[i]) {
            float x0 = s->speed_mps[i - 1], x1 = s->speed_mps[i];
            return s->share[i - 1] + (s->share[i] - s->share[i - 1]) * (v - x0) / (x1 - x0);
        }
    }
    return s->share[s->count - 1];
}

brake_split_t brake_split(const brake_params_t *p, float dm_torque_needed_nm,
                          float omega_motor_radps)
{
    brake_split_t out = {0};
    if (!(dm_torque_needed_nm < 0.0f))
        return out;
    out.active = true;
    /* Wheel torque per motor torque while braking: eta G (source) or G / eta (physical). */
    float eta_g = brake_wheel_per_motor(p);
    /* Wheel torque the trace needs (T_w = eta_g T_DM) as a braking force at the contact. */
    float brake_force_n = -dm_torque_needed_nm * eta_g / p->wheel_radius_m;
    out.decel_g = brake_force_n / (p->mass_kg * p->gravity_mps2);

    if (p->policy == BRAKE_POLICY_ALL_REGEN) {
        out.front_force_n = brake_force_n;
        out.regen_torque_nm = dm_torque_needed_nm;
        return out;
    }
    if (p->policy == BRAKE_POLICY_NONE) {
        out.front_force_n = brake_force_n;
        out.friction_front_wheel_nm = brake_force_n * p->wheel_radius_m;
        out.friction_motor_nm = out.friction_front_wheel_nm / eta_g;
        return out;
    }
    if (p->policy == BRAKE_POLICY_REGEN_SHARE) {
        out.front_force_n = brake_force_n; /* no axle split: the driven axle takes it all */
    } else {
        brake_ideal_split(p, out.decel_g, &out.front_force_n, &out.rear_force_n);
    }
    float front_motor_nm = -out.front_force_n * p->wheel_radius_m / eta_g; /* <= 0 */
    float regen_nm = front_motor_nm < p->regen_limit_nm ? p->regen_limit_nm : front_motor_nm;
    if (p->share.mode != REGEN_SHARE_NONE) {
        /* at most the share of the whole braking demand (vehicle speed from the motor's) */
        float speed_mps = omega_motor_radps * p->wheel_radius_m / p->gear_ratio;
        float cap_nm = dm_torque_needed_nm * brake_regen_share(p, speed_mps); /* <= 0 */
        if (regen_nm < cap_nm)
            regen_nm = cap_nm;
    }
    regen_nm *= brake_regen_fade(p, omega_motor_radps);
    out.regen_torque_nm = regen_nm;
    /* What regen does not cover on the front axle goes to the front friction brakes. */
    out.friction_front_wheel_nm = (regen_nm - front_motor_nm) * eta_g;
    out.friction_rear_wheel_nm = out.rear_force_n * p->wheel_radius_m;
    out.friction_motor_nm = (out.friction_front_wheel_nm + out.friction_rear_wheel_nm) / eta_g;
    return out;
}
