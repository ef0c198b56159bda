/* Vehicle description: the parameters of one emulated vehicle (bench A/B or an ordinary EV). */
#ifndef VEHICLE_H
#define VEHICLE_H

#include <stdbool.h>
#include <stdint.h>

#include "common/vehicle/bench_laws.h"
#include "common/vehicle/brake_split.h"
#include "common/base/core_error.h"
#include "common/vehicle/motor_map.h"
#include "common/vehicle/road_load.h"

#define VEHICLE_EFF_TABLE_MAX 16

/* What the x axis of the motor efficiency table is (docs/physics.md, motor efficiency). */
typedef enum {
    VEHICLE_EFF_AXIS_SHAFT = 0,  /* |shaft power| both ways (hevlab's form before [fidelity]) */
    VEHICLE_EFF_AXIS_OUTPUT = 1, /* output power: shaft when motoring, electrical when generating */
} vehicle_eff_axis_t;

typedef struct {
    /* body and driveline */
    float mass_kg;
    float wheel_radius_m;
    float gear_ratio;
    float drivetrain_eff;
    drivetrain_law_t drivetrain_law; /* physical (default) or the source's symmetric law */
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
    float motor_rated_power_w; /* x axis of the efficiency table is |P| / rated */
    float motor_eff;           /* used when eff_table_count == 0 */
    uint8_t eff_table_count;
    float eff_table_power_frac[VEHICLE_EFF_TABLE_MAX];
    float eff_table_eff[VEHICLE_EFF_TABLE_MAX];
    vehicle_eff_axis_t eff_table_axis;
    float eff_table_input_frac[VEHICLE_EFF_TABLE_MAX]; /* output axis: frac / eff (finalize) */
    motor_map_t motor_map; /* speed_count > 0: the map is used instead of the table */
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

/* DM torque for a wheel torque T_w (N m) under the vehicle's drivetrain law: T_w / (eta G)
 * (source law, both ways; physical law while motoring) or T_w eta / G (physical, T_w < 0). */
float vehicle_dm_torque_from_wheel_nm(const vehicle_params_t *v, float wheel_torque_nm);

/* Motor efficiency at mechanical (shaft) power P (W, negative = generating) from the constant
 * or the table: against |P|/rated (shaft axis), or against output power (output axis: |P| when
 * motoring; when generating the table's input-power axis frac/eff, i.e. the efficiency whose
 * electrical output P_e satisfies |P| = P_e / eff(P_e)). The map is not used here. */
float vehicle_motor_eff(const vehicle_params_t *v, float mech_power_w);

/* Motor efficiency at speed omega and shaft torque T: the map if there is one, else as above. */
float vehicle_motor_eff_at(const vehicle_params_t *v, float omega_radps, float torque_nm);

/* The efficiency chain from the DM shaft to the battery, each stage on its own so a ledger can
 * account for every loss. Motor terminals: P/eta_m motoring, P eta_m generating. */
float vehicle_motor_elec_power_w(const vehicle_params_t *v, float mech_power_w);
/* The same at speed and torque (P = T omega), with the map if there is one. */
float vehicle_motor_elec_power_at_w(const vehicle_params_t *v, float omega_radps, float torque_nm);
/* Battery terminals for an electrical demand (motor terminals + aux): /eta_dis or x eta_chg. */
float vehicle_battery_from_bus_w(const vehicle_params_t *v, float bus_power_w);
/* Electrical power at the battery terminals for DM mechanical power P (W), aux included. */
float vehicle_battery_power_w(const vehicle_params_t *v, float mech_power_w);

#endif
