/* Vehicle description: defaults, derivation of the sub-models, efficiencies. */
#include "common/vehicle/vehicle.h"

#include <math.h>

#include "common/vehicle/inertia.h"
#include "common/base/units.h"

void vehicle_defaults(vehicle_params_t *v)
{
    *v = (vehicle_params_t){0};
    v->mass_kg = 1500.0f;
    v->wheel_radius_m = 0.30f;
    v->gear_ratio = 8.0f;
    v->drivetrain_eff = 0.95f;
    v->drivetrain_law = DRIVETRAIN_LAW_PHYSICAL;
    v->inertia_dm_kgm2 = 0.016f;
    v->inertia_dyno_kgm2 = 0.019f;
    v->inertia_coupling_kgm2 = 0.003f;
    v->motor_peak_power_w = 80000.0f;
    v->motor_peak_torque_nm = 250.0f;
    v->motor_rated_power_w = 80000.0f;
    v->motor_eff = 0.90f;
    v->battery_discharge_eff = 1.0f;
    v->battery_charge_eff = 1.0f;
    v->road.model = ROAD_LOAD_PHYSICAL;
    v->road.gravity_mps2 = UNITS_GRAVITY_MPS2;
    v->road.rolling_coeff = 0.01f;
    v->road.air_density_kgpm3 = 1.22f;
    v->road.drag_area_m2 = 0.6f;
    v->road.zero_speed_band_mps = ROAD_LOAD_ZERO_SPEED_BAND_MPS;
    v->brake.policy = BRAKE_POLICY_SPLIT;
    v->brake.gravity_mps2 = UNITS_GRAVITY_MPS2;
    v->brake.wheelbase_m = 2.6f;
    v->brake.cg_height_m = 0.55f;
    v->brake.cg_to_front_m = 1.1f;
    v->brake.regen_limit_nm = -250.0f;
    v->brake.regen_cutoff_radps = radps_from_rpm(200.0f);
    v->brake.regen_fade_band_radps = radps_from_rpm(100.0f);
}

core_err_t vehicle_finalize(vehicle_params_t *v)
{
    if (!v)
        return CORE_ERR_NULL;
    if (!(v->mass_kg > 0.0f) || !(v->wheel_radius_m > 0.0f) || !(v->gear_ratio > 0.0f) ||
        !(v->drivetrain_eff > 0.0f) || !(v->drivetrain_eff <= 1.0f) ||
        (unsigned)v->drivetrain_law > DRIVETRAIN_LAW_PHYSICAL ||
        (unsigned)v->eff_table_axis > VEHICLE_EFF_AXIS_OUTPUT || !(v->motor_eff > 0.0f) ||
        !(v->motor_eff <= 1.0f) || !(v->battery_discharge_eff > 0.0f) ||
        !(v->battery_discharge_eff <= 1.0f) || !(v->battery_charge_eff > 0.0f) ||
        !(v->battery_charge_eff <= 1.0f) || !(v->aux_power_w >= 0.0f) ||
        !(v->motor_peak_power_w > 0.0f) || !(v->motor_peak_torque_nm > 0.0f) ||
        !(v->motor_rated_power_w > 0.0f) || !(v->wheels_inertia_kgm2 >= 0.0f) ||
        !(v->powerplant_inertia_kgm2 >= 0.0f) || !(v->inertia_wheel_override_kgm2 >= 0.0f) ||
        !(v->mass_factor_override >= 0.0f) || !(v->rotor_inertia_override_kgm2 >= 0.0f) ||
        !(v->inertia_dm_kgm2 >= 0.0f) || !(v->inertia_dyno_kgm2 >= 0.0f) ||
        !(v->inertia_coupling_kgm2 >= 0.0f) || v->eff_table_count > VEHICLE_EFF_TABLE_MAX)
        return CORE_ERR_PARAM;
    for (uint8_t i = 0; i < v->eff_table_count; i++) {
        if (!(v->eff_table_eff[i] > 0.0f) || !(v->eff_table_eff[i] <= 1.0f) ||
            !(v->eff_table_power_frac[i] >= 0.0f))
            return CORE_ERR_PARAM;
        if (i > 0 && !(v->eff_table_power_frac[i] > v->eff_table_power_frac[i - 1]))
            return CORE_ERR_ORDER;
        v->eff_table_input_frac[i] = v->eff_table_power_frac[i] / v->eff_table_eff[i];
        /* the output axis looks regeneration up on frac/eff: it must increase too */
        if (v->eff_table_axis == VEHICLE_EFF_AXIS_OUTPUT && i > 0 &&
            !(v->eff_table_input_frac[i] > v->eff_table_input_frac[i - 1]))
            return CORE_ERR_ORDER;
    }
    if (v->motor_map.speed_count > 0) {
        core_err_t me = motor_map_validate(&v->motor_map);
        if (me != CORE_OK)
            return me;
    }
    v->mass_factor =
        v->mass_factor_override > 0.0f ? v->mass_factor_override
        : v->explicit_inertia
            ? inertia_mass_factor_explicit(v->mass_kg, v->wheel_radius_m, v->wheels_inertia_kgm2,
                                           v->powerplant_inertia_kgm2, v->gear_ratio)
            : inertia_mass_factor_empirical(v->gear_ratio);
    v->inertia_wheel_computed_kgm2 =
        inertia_wheel_side_kgm2(v->mass_kg, v->mass_factor, v->wheel_radius_m);
    v->inertia_wheel_kgm2 = v->inertia_wheel_override_kgm2 > 0.0f ? v->inertia_wheel_override_kgm2
                                                                  : v->inertia_wheel_computed_kgm2;
    v->grade_sin = sinf(v->grade_rad);
    v->grade_cos = cosf(v->grade_rad);
    v->road.mass_kg = v->mass_kg;
    v->bench.gear_ratio = v->gear_ratio;
    v->bench.drivetrain_eff = v->drivetrain_eff;
    v->bench.wheel_radius_m = v->wheel_radius_m;
    v->bench.vehicle_inertia_wheel_kgm2 = v->inertia_wheel_kgm2;
    v->bench.rotor_inertia_kgm2 =
        v->rotor_inertia_override_kgm2 > 0.0f
            ? v->rotor_inertia_override_kgm2
            : v->inertia_dm_kgm2 + v->inertia_dyno_kgm2 + v->inertia_coupling_kgm2;
    v->bench.viscous_dm_nmsprad = v->viscous_dm_nmsprad;
    v->bench.viscous_dyno_nmsprad = v->viscous_dyno_nmsprad;
    v->brake.mass_kg = v->mass_kg;
    v->brake.wheel_radius_m = v->wheel_radius_m;
    v->brake.gear_ratio = v->gear_ratio;
    v->brake.drivetrain_eff = v->drivetrain_eff;
    v->brake.law = v->drivetrain_law;
    core_err_t err = road_load_validate(&v->road);
    if (err == CORE_OK)
        err = bench_validate(&v->bench);
    if (err == CORE_OK)
        err = brake_validate(&v->brake);
    return err;
}

float vehicle_road_force_n(const vehicle_params_t *v, float speed_mps)
{
    return road_load_force_n(&v->road, speed_mps, v->grade_sin, v->grade_cos, v->headwind_mps);
}

float vehicle_dm_torque_from_wheel_nm(const vehicle_params_t *v, float wheel_torque_nm)
{
    if (v->drivetrain_law == DRIVETRAIN_LAW_PHYSICAL && wheel_torque_nm < 0.0f)
        return wheel_torque_nm * v->drivetrain_eff / v->gear_ratio;
    return wheel_torque_nm / (v->drivetrain_eff * v->gear_ratio);
}

/* Linear in x on axis[0..n), held at the ends. */
static float table_lookup(const float *axis, const float *eff, uint8_t n, float x)
{
    if (x <= axis[0])
        return eff[0];
    for (uint8_t i = 1; i < n; i++) {
        if (x <= axis[i]) {
            float x0 = axis[i - 1], x1 = axis[i];
            float e0 = eff[i - 1], e1 = eff[i];
            return e0 + (e1 - e0) * (x - x0) / (x1 - x0);
        }
    }
    return eff[n - 1];
}

float vehicle_motor_eff(const vehicle_params_t *v, float mech_power_w)
{
    uint8_t n = v->eff_table_count;
    if (n == 0)
        return v->motor_eff;
    float x = absf(mech_power_w) / v->motor_rated_power_w;
    if (v->eff_table_axis == VEHICLE_EFF_AXIS_OUTPUT && mech_power_w < 0.0f)
        return table_lookup(v->eff_table_input_frac, v->eff_table_eff, n, x);
    return table_lookup(v->eff_table_power_frac, v->eff_table_eff, n, x);
}

float vehicle_motor_eff_at(const vehicle_params_t *v, float omega_radps, float torque_nm)
{
    if (v->motor_map.speed_count > 0)
        return motor_map_eff(&v->motor_map, omega_radps, torque_nm);
    return vehicle_motor_eff(v, torque_nm * omega_radps);
}

float vehicle_motor_elec_power_w(const vehicle_params_t *v, float mech_power_w)
{
    float eff = vehicle_motor_eff(v, mech_power_w);
    return mech_power_w >= 0.0f ? mech_power_w / eff : mech_power_w * eff;
}

float vehicle_motor_elec_power_at_w(const vehicle_params_t *v, float omega_radps, float torque_nm)
{
    float p = torque_nm * omega_radps;
    float eff = vehicle_motor_eff_at(v, omega_radps, torque_nm);
    return p >= 0.0f ? p / eff : p * eff;
}

float vehicle_battery_from_bus_w(const vehicle_params_t *v, float bus_power_w)
{
    return bus_power_w >= 0.0f ? bus_power_w / v->battery_discharge_eff
                               : bus_power_w * v->battery_charge_eff;
}

float vehicle_battery_power_w(const vehicle_params_t *v, float mech_power_w)
{
    return vehicle_battery_from_bus_w(v,
                                      vehicle_motor_elec_power_w(v, mech_power_w) + v->aux_power_w);
}
