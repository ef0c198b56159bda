/* Backward (quasi-static) drive-cycle calculation (SPEC 3.1, 3.3). */
#include "common/vehicle/backward.h"

#include "common/vehicle/bench_laws.h"
#include "common/base/units.h"

float backward_kinetic_j(const vehicle_params_t *v, float speed_mps)
{
    float w_wheel = speed_mps / v->wheel_radius_m;
    return 0.5f * v->inertia_wheel_kgm2 * w_wheel * w_wheel;
}

void backward_step(const vehicle_params_t *v, float t0_s, float v0_mps, float v1_mps, float dt_s,
                   backward_step_t *out)
{
    const bench_params_t *b = &v->bench;
    float speed = 0.5f * (v0_mps + v1_mps);
    float accel = (v1_mps - v0_mps) / dt_s;
    out->t_s = t0_s;
    out->speed_mps = speed;
    out->accel_mps2 = accel;
    float omega = bench_motor_radps_from_vehicle_mps(b, speed);
    float domega = b->gear_ratio * accel / b->wheel_radius_m;
    out->omega_motor_radps = omega;

    road_load_forces_t f =
        road_load_forces_sc(&v->road, speed, v->grade_sin, v->grade_cos, v->headwind_mps);
    /* Zero-speed rule: standing still (mean speed 0, no acceleration) needs no torque at all. */
    if (speed <= 0.0f && accel == 0.0f)
        f = (road_load_forces_t){0};
    out->road_force_n = f.total_n;
    float road_torque_wheel = f.total_n * v->wheel_radius_m;
    out->wheel_torque_nm = v->inertia_wheel_kgm2 / v->wheel_radius_m * accel + road_torque_wheel;
    out->wheel_force_n = out->wheel_torque_nm / v->wheel_radius_m;
    /* The source's law is the bench's (SPEC 3.1, bit for bit); the physical law refers the
     * wheel torque by eta G while motoring and by G / eta while braking. */
    float needed = v->drivetrain_law == DRIVETRAIN_LAW_SOURCE
                       ? bench_dm_torque_expected_nm(b, road_torque_wheel, domega)
                       : vehicle_dm_torque_from_wheel_nm(v, out->wheel_torque_nm);
    out->dm_torque_needed_nm = needed;

    out->brake = brake_split(&v->brake, needed, omega);
    float dm = out->brake.active ? out->brake.regen_torque_nm : needed;
    out->dm_torque_nm = dm;
    out->dm_power_w = dm * omega;
    out->dyno_torque_nm =
        bench_dyno_torque_drive_cycle_nm(b, road_torque_wheel, omega, domega, speed) +
        out->brake.friction_motor_nm;
    out->torque_limited =
        absf(dm) > v->motor_peak_torque_nm || absf(out->dm_power_w) > v->motor_peak_power_w;
    float motor_elec_w = vehicle_motor_elec_power_at_w(v, omega, dm);
    float bus_w = motor_elec_w + v->aux_power_w;
    out->battery_power_w = vehicle_battery_from_bus_w(v, bus_w);

    float w_wheel = speed / v->wheel_radius_m;
    float friction_w =
        (out->brake.friction_front_wheel_nm + out->brake.friction_rear_wheel_nm) * w_wheel;
    out->powers.battery_power_w = out->battery_power_w;
    out->powers.friction_power_w = friction_w;
    out->powers.rolling_power_w = f.rolling_n * speed;
    out->powers.aero_power_w = f.aero_n * speed;
    out->powers.grade_power_w = f.grade_n * speed;
    out->powers.aux_power_w = v->aux_power_w;
    /* Losses stage by stage along the efficiency chain, each from its own law, so the ledger's
     * closure checks the chain against the road work and kinetic energy (not an identity):
     * battery (terminal vs bus), motor+inverter (bus vs shaft), driveline (shaft vs wheels:
     * (1 - eta) P_m under the source's constant-eta law, negative while regenerating; under
     * the physical law (1 - eta) P_m motoring and (1/eta - 1) |P_m| regenerating, never < 0). */
    float battery_loss_w = out->battery_power_w - bus_w;
    float motor_loss_w = motor_elec_w - out->dm_power_w;
    float driveline_loss_w = v->drivetrain_law == DRIVETRAIN_LAW_PHYSICAL && out->dm_power_w < 0.0f
                                 ? (1.0f - 1.0f / v->drivetrain_eff) * out->dm_power_w
                                 : (1.0f - v->drivetrain_eff) * out->dm_power_w;
    out->powers.loss_power_w = battery_loss_w + motor_loss_w + driveline_loss_w;
    out->powers.battery_loss_w = battery_loss_w;
    out->powers.motor_loss_w = motor_loss_w;
    out->powers.driveline_loss_w = driveline_loss_w;
}
