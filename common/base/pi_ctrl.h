/* PI controller with feed-forward, output limits, anti-windup and bumpless enable/reset. */
#ifndef PI_CTRL_H
#define PI_CTRL_H

#include <stdbool.h>

#include "common/base/core_error.h"

typedef struct {
    float kp;      /* output units per error unit */
    float ki_ps;   /* integral gain, output units per (error unit x s) */
    float out_min; /* output limits; out_min < out_max */
    float out_max;
} pi_params_t;

typedef struct {
    float integral; /* integrator contribution to the output (output units) */
    float output;   /* last output */
    bool saturated; /* last output was clipped */
} pi_state_t;

core_err_t pi_validate(const pi_params_t *p);

/* Sets the integrator so that the next output with zero error equals output_now - feedforward:
 * call it when (re-)enabling the loop so the actuator does not jump (bumpless transfer). */
void pi_reset(pi_state_t *s, const pi_params_t *p, float output_now, float feedforward);

/* One step: u = ff + kp e + I, clipped to the limits. The integrator only moves when the output
 * is not saturated in the direction of the error (conditional integration), and is itself kept
 * inside the limits, so it never winds up. */
float pi_step(pi_state_t *s, const pi_params_t *p, float error, float feedforward, float dt_s);

#endif
