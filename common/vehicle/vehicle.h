/* Vehicle description: the parameters of one emulated vehicle (bench A/B or an ordinary EV). */
#ifndef VEHICLE_H
#define VEHICLE_H

#include <stdbool.h>
#include <stdint.h>

#include "common/vehicle/bench_laws.h"
#include "common/vehicle/brake_split.h"
#include "common/base/core_error.h"
#include "common/vehicle/road_load.h"

#define VEHICLE_EFF_TABLE_MAX 16

typedef struct {
    /* body and driveline */
    float mass_kg;
    float wheel_radius_m;
    float gear_ratio;
    float drivetrain_eff;
    /* mass factor: empirical (SPEC 2.2) unless wheel/power-plant inertias are given */
    bool explicit_inertia;
    float wheels_inertia_kgm2;
    float powerplant_inertia_kgm2;
    float mass_factor_override;        /* > 0 sets delta directly (e.g. 1.05) */
    float inertia_wheel_override_kgm2; /* > 0 overrides J_ew (bench B, SPEC 3.4) */
    /* bench (SPEC 2.3) */
    float inertia_dm_kgm2, inertia_dyno_kgm2, inertia_coupling_kgm2;
    float rotor_inertia_override_kgm2; /* > 0 sets J_rot directly (bench B lists only J_rot) */
    float viscous_dm_nmsprad, viscous_dyno_nmsprad;
    /* traction motor */
    float motor_peak_power_w;
    float motor_peak_torque_nm;
    float motor_rated_power_w;   /* x axis of the efficiency table is |P| / rated */
    float motor_eff;             /* used when eff_table_count == 0 */
    uint8_t eff_table_count;
    float eff_table_power_frac[VEHICLE_EFF_TABLE_MAX];
    float eff_table_eff[VEHICLE_EFF_TABLE_MAX];
    /* battery and auxiliaries */
    float battery_discharge_eff;
    float battery_charge_eff;
    float aux_power_w;
    /* environment */
    float grade_rad;
    float headwind_mps;
    /* sub-models, filled by vehicle_finalize() */
    road_load_params_t road;
    bench_params_t bench;
    brake_params_t brake;
    float grade_sin, grade_cos;        /* of grade_rad, so steps need no trigonometry */
    float mass_factor;                 /* delta in effect */
    float inertia_wheel_computed_kgm2; /* J_ew from SPEC 2.2 */
    float inertia_wheel_kgm2;          /* J_ew in effect (override or computed) */
} vehicle_params_t;

/* Fills the project defaults (a 1,500 kg compact EV; docs/parameters.md). Road-load and brake
 * sub-structures keep their own fields (drag, rolling, brake geometry) set by the caller. */
void vehicle_defaults(vehicle_params_t *v);

/* Derives the sub-models (road, bench, brake) and J_ew, then validates everything. */
core_err_t vehicle_finalize(vehicle_params_t *v);

/* Road-load force F_R (N) of this vehicle at speed v on its own grade and wind (SPEC 2.1). */
float vehicle_road_force_n(const vehicle_params_t *v, float speed_mps);

/* Motor efficiency at mechanical power P (W): the constant, or the table against |P|/rated. */
float vehicle_motor_eff(const vehicle_params_t *v, float mech_power_w);

/* The efficiency chain from the DM shaft to the battery, each stage on its own so a ledger can
 * account for every loss. Motor terminals: P/eta_m motoring, P eta_m generating. */
float vehicle_motor_elec_power_w(const vehicle_params_t *v, float mech_power_w);
/* Battery terminals for an electrical demand (motor terminals + aux): /eta_dis or x eta_chg. */
float vehicle_battery_from_bus_w(const vehicle_params_t *v, float bus_power_w);
/* Electrical power at the battery terminals for DM mechanical power P (W), aux included. */
float vehicle_battery_power_w(const vehicle_params_t *v, float mech_power_w);

#endif
