/* Backward (quasi-static) drive-cycle calculation: what the DM, dyno and brakes must do so that
 * the vehicle follows a known speed trace (SPEC 3.1, 3.3). */
#ifndef BACKWARD_H
#define BACKWARD_H

#include <stdbool.h>

#include "common/vehicle/brake_split.h"
#include "common/vehicle/energy_ledger.h"
#include "common/vehicle/vehicle.h"

/* One interval [t0, t1] of the trace, evaluated at its mean speed and constant acceleration. */
typedef struct {
    float t_s;                 /* interval start */
    float speed_mps;           /* mean speed over the interval */
    float accel_mps2;          /* (v1 - v0) / dt */
    float omega_motor_radps;   /* G v / r */
    float road_force_n;        /* F_R (SPEC 2.1) */
    float wheel_force_n;       /* tractive force the wheels need: m_e a + F_R */
    float wheel_torque_nm;     /* wheel_force * r */
    float dm_torque_needed_nm; /* SPEC 3.1 T_DM_expected */
    float dm_torque_nm;        /* what the DM delivers: needed, or the regen share when braking */
    float dm_power_w;          /* dm_torque * omega */
    float dyno_torque_nm;      /* SPEC 3.1 law + friction brake torque referred to the motor */
    float battery_power_w;     /* at the battery terminals, aux included */
    bool torque_limited;       /* the DM torque or power exceeds the motor's peak */
    brake_split_t brake;
    ledger_powers_t powers;
} backward_step_t;

/* Evaluates one interval from speed v0 at t0 to v1 at t1 (dt = t1 - t0 > 0). */
void backward_step(const vehicle_params_t *v, float t0_s, float v0_mps, float v1_mps, float dt_s,
                   backward_step_t *out);

/* Kinetic energy of the equivalent flywheel at vehicle speed v: 0.5 J_ew (v/r)^2. */
float backward_kinetic_j(const vehicle_params_t *v, float speed_mps);

#endif
