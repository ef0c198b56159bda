/* Brake controller (SPEC 3.3). */
#include "common/vehicle/brake_split.h"

#include <math.h>

#include "common/base/units.h"

core_err_t brake_validate(const brake_params_t *p)
{
    if (!p)
        return CORE_ERR_NULL;
    if ((unsigned)p->policy > BRAKE_POLICY_NONE)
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
    return CORE_OK;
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

brake_split_t brake_split(const brake_params_t *p, float dm_torque_needed_nm,
                          float omega_motor_radps)
{
    brake_split_t out = {0};
    if (!(dm_torque_needed_nm < 0.0f))
        return out;
    out.active = true;
    float eta_g = p->drivetrain_eff * p->gear_ratio;
    /* Wheel torque the trace needs (T_w = eta G T_DM) as a braking force at the contact. */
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
    brake_ideal_split(p, out.decel_g, &out.front_force_n, &out.rear_force_n);
    float front_motor_nm = -out.front_force_n * p->wheel_radius_m / eta_g; /* <= 0 */
    float regen_nm = front_motor_nm < p->regen_limit_nm ? p->regen_limit_nm : front_motor_nm;
    regen_nm *= brake_regen_fade(p, omega_motor_radps);
    out.regen_torque_nm = regen_nm;
    /* What regen does not cover on the front axle goes to the front friction brakes. */
    out.friction_front_wheel_nm = (regen_nm - front_motor_nm) * eta_g;
    out.friction_rear_wheel_nm = out.rear_force_n * p->wheel_radius_m;
    out.friction_motor_nm = (out.friction_front_wheel_nm + out.friction_rear_wheel_nm) / eta_g;
    return out;
}
