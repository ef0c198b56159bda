/* The supervisory controller of the bench (SPEC 3.1-3.3): one tick = read drives, command them. */
#ifndef SUPERVISOR_H
#define SUPERVISOR_H

#include <stdbool.h>
#include <stdint.h>

#include "common/vehicle/brake_split.h"
#include "common/vehicle/drive_cycle.h"
#include "host/bench/drive_if.h"
#include "host/bench/driver_if.h"
#include "common/vehicle/vehicle.h"

typedef enum {
    SUP_MODE_DRIVE_CYCLE = 0, /* DM speed-controlled on the cycle, dyno torque law (SPEC 3.1) */
    SUP_MODE_DRIVER = 1,      /* DM torque from the pedal, dyno speed from the vehicle (SPEC 3.2) */
} sup_mode_t;

typedef struct {
    sup_mode_t mode;
    bool braking_model;        /* true: the vehicle's brake policy (I curve, regen limit, fade);
                                  false: the DM does all braking (BRAKE_POLICY_ALL_REGEN) */
    float period_s;            /* control period (10 ms default; 1 ms works) */
    const vehicle_params_t *vehicle;
    const drive_cycle_t *cycle; /* drive-cycle mode: the reference; driver mode: for the record */
    driver_if_t driver;         /* driver mode only */
    float dm_torque_max_nm;     /* DM peak torque the commands are clipped to */
    bool torque_feedforward;    /* send the speed-controlled drive the torque the model expects
                                   as feed-forward (its PI then only corrects the residual) */
} supervisor_params_t;

/* What one tick saw and commanded (one trace row). Torques at the motor shaft unless named
 * wheel; dyno torques in the bench-law convention (positive = resisting the DM). */
typedef struct {
    float t_s;
    float speed_ref_mps, omega_ref_radps;
    float vehicle_speed_mps;   /* drive-cycle: the DM speed as vehicle speed; driver: integrator */
    float omega_dm_radps, omega_dyno_radps;
    float demand_nm;           /* T_DM_expected (drive-cycle) or the pedal demand (driver) */
    float dm_torque_ref_nm;    /* what the DM should produce: expected/regen share or command */
    float dm_torque_nm;        /* measured */
    float dyno_torque_ref_nm, dyno_torque_nm;
    float road_torque_wheel_nm;
    float regen_torque_nm;
    float friction_front_wheel_nm, friction_rear_wheel_nm, friction_motor_nm;
} supervisor_sample_t;

/* Safety monitor: the bench must never run backwards (the vehicle has no reverse here). If the
 * DM speed, as vehicle speed, falls below -SUP_REVERSE_TRIP_MPS the supervisor latches a fault
 * and commands both drives to torque mode, 0 N m (they coast to rest). Happens when a cycle needs
 * more torque than the DM has: the dyno law assumes the trace is met (SPEC 3.1). */
#define SUP_REVERSE_TRIP_MPS 1.0f
#define SUP_FAULT -2 /* supervisor_tick: the safety monitor tripped (latched) */

typedef struct {
    brake_params_t brake;           /* policy in effect */
    bool faulted;                   /* latched by the safety monitor */
    float fault_t_s;                /* when it tripped */
    float fault_speed_mps;          /* the speed that tripped it */
    bench_vehicle_state_t vehicle;  /* driver-mode integrator */
    float last_dyno_cmd_nm;         /* for the torque rate (first-order hold) */
    float last_dm_cmd_nm;
    uint32_t ticks;
    bool first;
} supervisor_state_t;

/* Validates, puts the drives into their modes and zero references. 0, or -1 (bad parameters or a
 * drive refused). */
int supervisor_init(supervisor_state_t *s, const supervisor_params_t *p, const drive_if_t *dm,
                    const drive_if_t *dyno);

/* The real-time tick at time t: reads both drives, computes and sends the commands for
 * [t, t + period]. No allocation, no I/O. Worst case measured: see docs/bench-sim.md.
 * 0; -1 if a drive call failed; SUP_FAULT once the safety monitor has tripped (the drives
 * are then held at zero torque on every further tick). */
int supervisor_tick(supervisor_state_t *s, const supervisor_params_t *p, const drive_if_t *dm,
                    const drive_if_t *dyno, float t_s, supervisor_sample_t *out);

#endif
