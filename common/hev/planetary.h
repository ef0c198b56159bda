/* Ideal planetary gear set (ring 46 / sun 14): Willis speed relation, torque ratios, locks. */
#ifndef PLANETARY_H
#define PLANETARY_H

#include <stdint.h>

#include "common/base/core_error.h"

/* Willis: Z_s w_s + Z_r w_r = (Z_s + Z_r) w_c. Ideal torques T_s : T_r : T_c = Z_s : Z_r :
 * -(Z_s+Z_r) (the carrier torque balances sun and ring; power is conserved). */
typedef struct {
    uint8_t sun_teeth;  /* 14 */
    uint8_t ring_teeth; /* 46 */
} planetary_params_t;

typedef enum {
    PLANETARY_FREE = 0,    /* nothing locked (power split) */
    PLANETARY_SUN_LOCKED,  /* w_s = 0: ring and carrier at a fixed ratio (parallel) */
    PLANETARY_RING_LOCKED, /* w_r = 0: sun and carrier at a fixed ratio (series) */
} planetary_lock_t;

core_err_t planetary_validate(const planetary_params_t *p);
/* Carrier speed from sun and ring (any unit of angular speed). */
float planetary_carrier_speed(const planetary_params_t *p, float sun, float ring);
/* Sun speed from carrier and ring. */
float planetary_sun_speed(const planetary_params_t *p, float carrier, float ring);
/* Ring speed from carrier and sun. */
float planetary_ring_speed(const planetary_params_t *p, float carrier, float sun);
/* Ideal torques on sun and ring that balance a carrier torque (sign: all torques act on the gear
 * set from outside; T_s + T_r + T_c = 0). */
void planetary_torques_from_carrier(const planetary_params_t *p, float carrier_torque_nm,
                                    float *sun_torque_nm, float *ring_torque_nm);
/* Speed ratio carrier/sun with the ring locked (1 / (1 + Z_r/Z_s) = 14/60) and carrier/ring with
 * the sun locked (Z_r / (Z_s+Z_r) = 46/60). */
float planetary_carrier_per_sun_ring_locked(const planetary_params_t *p);
float planetary_carrier_per_ring_sun_locked(const planetary_params_t *p);

#endif
