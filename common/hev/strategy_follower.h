/* Parallel power follower: motor alone below a base speed (engine idles), engine power from speed
 * above. */
#ifndef STRATEGY_FOLLOWER_H
#define STRATEGY_FOLLOWER_H

#include <stdbool.h>
#include <stdint.h>

#include "common/base/core_error.h"
#include "common/hev/hev_drivetrain.h"
#include "common/hev/hev_strategy.h"

typedef struct {
    float base_motor_speed_rpm;   /* source: 5,000 rpm of the motor */
    float engine_power_w_per_mps; /* engine power above base speed: P = k * v_ref */
    float engine_power_max_w;
    int32_t soc_min_ppm;         /* below: charging power added (motor generates) */
    int32_t soc_charge_stop_ppm; /* charging stops at or above (hysteresis) */
    float charge_power_w;
} strategy_follower_params_t;

/* Fixed point for the control step (strategy_follower_fix()). */
typedef struct {
    int32_t base_motor_speed_rpm;
    fix_q16_t power_mw_per_mmps;
    int32_t engine_power_max_mw;
    int32_t soc_min_ppm;
    int32_t soc_charge_stop_ppm;
    int32_t charge_power_mw;
} strategy_follower_fix_t;

enum { FOLLOWER_PHASE_IDLE = 0, FOLLOWER_PHASE_ASSIST = 1, FOLLOWER_PHASE_CHARGE = 2 };

typedef struct {
    bool charging;
} strategy_follower_state_t;

void strategy_follower_defaults(strategy_follower_params_t *p);
core_err_t strategy_follower_validate(const strategy_follower_params_t *p);
/* Validates p and derives its fixed-point form. */
core_err_t strategy_follower_fix(const strategy_follower_params_t *p, strategy_follower_fix_t *k);
void strategy_follower_init(strategy_follower_state_t *s);
void strategy_follower_step(strategy_follower_state_t *s, const strategy_follower_fix_t *p,
                            const hev_drivetrain_fix_t *d, const hev_strategy_in_t *in,
                            hev_strategy_out_t *out);

#endif
