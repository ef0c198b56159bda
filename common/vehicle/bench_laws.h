/* Bench laws (SPEC 3.1, 3.2): dyno torque for drive-cycle mode, expected DM torque, the
 * driver-mode vehicle integrator. Torques at the motor shaft unless a name says wheel. */
#ifndef BENCH_LAWS_H
#define BENCH_LAWS_H

#include "common/base/core_error.h"

typedef struct {
    float gear_ratio;                 /* G: w_m = G w_w */
    float drivetrain_eff;             /* eta, 0 < eta <= 1 (the source applies it both ways) */
    float wheel_radius_m;             /* r_d */
    float vehicle_inertia_wheel_kgm2; /* J_ew in effect (computed or overridden) */
    float rotor_inertia_kgm2;         /* J_rot = J_DM + J_coupling + J_Dyno */
    float viscous_dm_nmsprad;         /* B_DM, N m / (rad/s) */
    float viscous_dyno_nmsprad;       /* B_Dyno */
} bench_params_t;

typedef struct {
    float omega_motor_radps; /* vehicle speed seen at the motor shaft */
} bench_vehicle_state_t;

core_err_t bench_validate(const bench_params_t *p);

float bench_motor_radps_from_vehicle_mps(const bench_params_t *p, float speed_mps);
float bench_vehicle_mps_from_motor_radps(const bench_params_t *p, float omega_radps);

/* SPEC 3.1: T_Dyno = T_R/(eta G) - (B_DM + B_Dyno) w_m + (J_ew/(eta G^2) - J_rot) dw_m_ref/dt.
 * Zero-speed rule: when the reference is at rest and not accelerating (speed_ref_mps <= 0 and
 * domega_ref <= 0) the command is exactly 0. Positive = resisting the DM. */
float bench_dyno_torque_drive_cycle_nm(const bench_params_t *p, float road_torque_wheel_nm,
                                       float omega_motor_radps, float domega_ref_radps2,
                                       float speed_ref_mps);

/* SPEC 3.1: T_DM_expected = J_ew/(eta G^2) dw_m/dt + T_R/(eta G). */
float bench_dm_torque_expected_nm(const bench_params_t *p, float road_torque_wheel_nm,
                                  float domega_motor_radps2);

/* SPEC 3.2: one explicit step of J_ew dw_w/dt = eta G T_DM - T_R - T_friction_wheel, held at
 * rest (never rolls backwards) when the net drive torque cannot move it. Returns dw_m/dt used. */
float bench_vehicle_step(bench_vehicle_state_t *s, const bench_params_t *p, float dm_torque_nm,
                         float road_torque_wheel_nm, float friction_torque_wheel_nm, float dt_s);

#endif
