/* Bench laws (SPEC 3.1, 3.2). */
#include "common/vehicle/bench_laws.h"

core_err_t bench_validate(const bench_params_t *p)
{
    if (!p)
        return CORE_ERR_NULL;
    if (!(p->gear_ratio > 0.0f) || !(p->drivetrain_eff > 0.0f) || !(p->drivetrain_eff <= 1.0f) ||
        !(p->wheel_radius_m > 0.0f) || !(p->vehicle_inertia_wheel_kgm2 > 0.0f) ||
        !(p->rotor_inertia_kgm2 > 0.0f) || !(p->viscous_dm_nmsprad >= 0.0f) ||
        !(p->viscous_dyno_nmsprad >= 0.0f))
        return CORE_ERR_PARAM;
    return CORE_OK;
}

float bench_motor_radps_from_vehicle_mps(const bench_params_t *p, float speed_mps)
{
    return p->gear_ratio * speed_mps / p->wheel_radius_m;
}

float bench_vehicle_mps_from_motor_radps(const bench_params_t *p, float omega_radps)
{
    return omega_radps * p->wheel_radius_m / p->gear_ratio;
}

float bench_dyno_torque_drive_cycle_nm(const bench_params_t *p, float road_torque_wheel_nm,
                                       float omega_motor_radps, float domega_ref_radps2,
                                       float speed_ref_mps)
{
    if (speed_ref_mps <= 0.0f && domega_ref_radps2 <= 0.0f)
        return 0.0f;
    float eta_g = p->drivetrain_eff * p->gear_ratio;
    float inertia_term =
        p->vehicle_inertia_wheel_kgm2 / (eta_g * p->gear_ratio) - p->rotor_inertia_kgm2;
    return road_torque_wheel_nm / eta_g -
           (p->viscous_dm_nmsprad + p->viscous_dyno_nmsprad) * omega_motor_radps +
           inertia_term * domega_ref_radps2;
}

float bench_dm_torque_expected_nm(const bench_params_t *p, float road_torque_wheel_nm,
                                  float domega_motor_radps2)
{
    float eta_g = p->drivetrain_eff * p->gear_ratio;
    return p->vehicle_inertia_wheel_kgm2 / (eta_g * p->gear_ratio) * domega_motor_radps2 +
           road_torque_wheel_nm / eta_g;
}

float bench_vehicle_step(bench_vehicle_state_t *s, const bench_params_t *p, float dm_torque_nm,
                         float road_torque_wheel_nm, float friction_torque_wheel_nm, float dt_s)
{
    float wheel_drive_nm = p->drivetrain_eff * p->gear_ratio * dm_torque_nm;
    float net_nm = wheel_drive_nm - road_torque_wheel_nm - friction_torque_wheel_nm;
    float domega = p->gear_ratio / p->vehicle_inertia_wheel_kgm2 * net_nm;
    float next = s->omega_motor_radps + domega * dt_s;
    if (next < 0.0f) {
        /* At or crossing rest: the brakes/static friction hold the car; no reverse driving. */
        domega = s->omega_motor_radps > 0.0f ? -s->omega_motor_radps / dt_s : 0.0f;
        next = 0.0f;
    }
    s->omega_motor_radps = next;
    return domega;
}
