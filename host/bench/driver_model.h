/* Driver model for driver mode: follows a drive cycle with pedal demands (PI + feed-forward). */
#ifndef DRIVER_MODEL_H
#define DRIVER_MODEL_H

#include "common/vehicle/drive_cycle.h"
#include "host/bench/driver_if.h"
#include "common/base/pi_ctrl.h"
#include "common/vehicle/vehicle.h"

typedef struct {
    const vehicle_params_t *vehicle;
    const drive_cycle_t *cycle;
    pi_params_t pi; /* on the speed error (m/s) -> motor-shaft torque (N m) */
    pi_state_t state;
} driver_model_t;

/* bandwidth_radps: how quickly the driver corrects a speed error (about 1-3 rad/s is human);
 * torque_max_nm: the accelerator's full travel at the motor shaft (the brake pedal reaches
 * 4x as far). 0, or -1 on invalid parameters. */
int driver_model_init(driver_model_t *d, const vehicle_params_t *v, const drive_cycle_t *c,
                      float bandwidth_radps, float torque_max_nm);
void driver_model_bind(driver_model_t *d, driver_if_t *out);

/* The demand (see driver_if.h): feed-forward from the vehicle's inverse model on the interval's
 * reference acceleration and road load, plus PI on (v_ref(t) - v). */
float driver_model_demand_nm(void *ctx, float t_s, float dt_s, float speed_mps);

#endif
