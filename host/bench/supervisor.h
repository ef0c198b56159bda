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
    bool braking_model; /* true: the vehicle's brake policy (I curve, regen limit, fade);
                           false: the DM does all braking (BRAKE_POLICY_ALL_REGEN) */
    uint32_t period_us; /* control period (10 ms default; 1 ms works) */
    float period_s;     /* the same in seconds, for the laws (period_us / 1e6) */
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
    uint64_t t_us;             /* bench time of the tick */
    float t_s;                 /* the same in seconds, as the laws and the cycle take it */
    drive_feedback_t dm, dyno; /* what the drives reported for this tick */
    float speed_ref_mps, omega_ref_radps;
    float vehicle_speed_mps; /* drive-cycle: the DM speed as vehicle speed; driver: integrator */
    float omega_dm_radps, omega_dyno_radps;
    float demand_nm;        /* T_DM_expected (drive-cycle) or the pedal demand (driver) */
    float dm_torque_ref_nm; /* what the DM should produce: expected/regen share or command */
    float dm_torque_nm;     /* measured */
    float dyno_torque_ref_nm, dyno_torque_nm;
    float road_torque_wheel_nm;
    float regen_torque_nm;
    float friction_front_wheel_nm, friction_rear_wheel_nm, friction_motor_nm;
} supervisor_sample_t;

/* Safety monitor: the bench must never run backwards (the vehicle has no reverse here). If the
 * DM speed, as vehicle speed, falls below -SUP_REVERSE_TRIP_MPS the supervisor latches a fault
 * and commands both drives to torque mode, 0 N m (they coast to rest). Happens when a cycle needs
 * more torque than the DM has: the dyno law assumes the trace is met (SPEC 3.1). A drive that
 * leaves operation enabled (dead-man, its own fault) latches a fault too: the other drive is held
 * at 0 N m, the faulted one is disabled; nothing re-enables a drive without a new run. */
#define SUP_REVERSE_TRIP_MPS 1.0f

/* Status of the supervisor's calls: which drive and which step failed, or which fault latched. */
typedef enum {
    SUP_OK = 0,
    SUP_ENABLING = 1,     /* supervisor_enable: not both drives enabled yet (not an error) */
    SUP_ERR_PARAMS = -1,  /* invalid parameters (period, vehicle, brake geometry, driver) */
    SUP_ERR_DM_READ = -2, /* reading the DM's feedback failed (drive_err in the state) */
    SUP_ERR_DYNO_READ = -3,
    SUP_ERR_DM_COMMAND = -4, /* the DM refused or could not take the command */
    SUP_ERR_DYNO_COMMAND = -5,
    SUP_FAULT_REVERSE = -6, /* latched: the bench ran backwards */
    SUP_FAULT_DM = -7,      /* latched: the DM left operation enabled (state, fault code kept) */
    SUP_FAULT_DYNO = -8,
} sup_status_t;

const char *sup_status_name(sup_status_t s);

typedef struct {
    brake_params_t brake;            /* policy in effect */
    sup_status_t fault;              /* SUP_OK, or the latched fault */
    uint64_t fault_t_us;             /* when it latched */
    float fault_speed_mps;           /* the speed that tripped the reverse monitor */
    drive_state_t fault_drive_state; /* the faulted drive's state and error code when it latched */
    uint16_t fault_code;
    drive_err_t drive_err;         /* the last drive call error (with an SUP_ERR_* status) */
    bench_vehicle_state_t vehicle; /* driver-mode integrator */
    float last_dyno_cmd_nm;        /* for the torque rate (first-order hold) */
    float last_dm_cmd_nm;
    uint32_t ticks;
    bool first;
} supervisor_state_t;

/* Validates the parameters (no drive is touched). SUP_OK or SUP_ERR_PARAMS. */
sup_status_t supervisor_init(supervisor_state_t *s, const supervisor_params_t *p);

/* One step of the enable sequence (CiA 402: shutdown, switch on, enable operation; fault reset
 * first for a drive in fault) with the drives in their modes at zero reference. SUP_OK once both
 * are enabled, SUP_ENABLING before, or an SUP_ERR_* naming the drive and step. */
sup_status_t supervisor_enable(supervisor_state_t *s, const supervisor_params_t *p,
                               const drive_if_t *dm, const drive_if_t *dyno, uint64_t t_us);

/* The real-time tick at t_us: reads both drives, computes and sends the commands for
 * [t, t + period]. No allocation, no I/O. Worst case measured: see docs/bench-sim.md.
 * SUP_OK; SUP_ERR_* if a drive call failed; SUP_FAULT_* once a fault has latched (the drives are
 * then held in the safe state on every further tick). */
sup_status_t supervisor_tick(supervisor_state_t *s, const supervisor_params_t *p,
                             const drive_if_t *dm, const drive_if_t *dyno, uint64_t t_us,
                             supervisor_sample_t *out);

/* End of a run: both drives to 0 N m and disable voltage. SUP_OK or the first SUP_ERR_*. */
sup_status_t supervisor_stop(supervisor_state_t *s, const drive_if_t *dm, const drive_if_t *dyno,
                             uint64_t t_us);

#endif
