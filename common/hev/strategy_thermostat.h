/* Series thermostat: engine-generator set on below the SOC window, off above it, with minimum
 * times. */
#ifndef STRATEGY_THERMOSTAT_H
#define STRATEGY_THERMOSTAT_H

#include <stdbool.h>
#include <stdint.h>

#include "common/base/core_error.h"
#include "common/hev/hev_drivetrain.h"
#include "common/hev/hev_strategy.h"

typedef struct {
    int32_t soc_low_ppm;    /* engine starts at or below (default 400,000 = 40 %) */
    int32_t soc_high_ppm;   /* engine stops at or above (default 600,000 = 60 %) */
    uint32_t min_on_ms;     /* once started, runs at least this long */
    uint32_t min_off_ms;    /* once stopped, stays off at least this long */
    float engine_speed_rpm; /* optimal operating point: speed held by the generator */
    float charge_current_a; /* generator current at the operating point */
} strategy_thermostat_params_t;

/* Fixed point for the control step (strategy_thermostat_fix()). */
typedef struct {
    int32_t soc_low_ppm;
    int32_t soc_high_ppm;
    uint32_t min_on_ms;
    uint32_t min_off_ms;
    int32_t engine_speed_rpm;
    int32_t charge_current_ma;
    int32_t
        charge_power_mw; /* the operating point: the engine power that reacts charge_current_ma */
} strategy_thermostat_fix_t;

enum { THERMOSTAT_PHASE_OFF = 0, THERMOSTAT_PHASE_CHARGING = 1 };

typedef struct {
    bool engine_on;
    uint32_t time_in_state_ms; /* saturates at UINT32_MAX */
} strategy_thermostat_state_t;

void strategy_thermostat_defaults(strategy_thermostat_params_t *p);
core_err_t strategy_thermostat_validate(const strategy_thermostat_params_t *p);
/* Validates p and derives its fixed-point form with the operating point on the drivetrain d
 * (validated). */
core_err_t strategy_thermostat_fix(const strategy_thermostat_params_t *p, const hev_drivetrain_t *d,
                                   strategy_thermostat_fix_t *k);
void strategy_thermostat_init(strategy_thermostat_state_t *s, const strategy_thermostat_fix_t *k);
void strategy_thermostat_step(strategy_thermostat_state_t *s, const strategy_thermostat_fix_t *p,
                              const hev_strategy_in_t *in, hev_strategy_out_t *out);

#endif
