/* Series thermostat: engine-generator set on below the SOC window, off above it, with minimum times. */
#ifndef STRATEGY_THERMOSTAT_H
#define STRATEGY_THERMOSTAT_H

#include <stdbool.h>
#include <stdint.h>

#include "core_error.h"
#include "hev_drivetrain.h"
#include "hev_strategy.h"

typedef struct {
    int32_t soc_low_ppm;          /* engine starts at or below (default 400,000 = 40 %) */
    int32_t soc_high_ppm;         /* engine stops at or above (default 600,000 = 60 %) */
    uint32_t min_on_ms;           /* once started, runs at least this long */
    uint32_t min_off_ms;          /* once stopped, stays off at least this long */
    float engine_speed_rpm;       /* optimal operating point: speed held by the generator */
    float charge_current_a;       /* generator current at the operating point */
} strategy_thermostat_params_t;

enum { THERMOSTAT_PHASE_OFF = 0, THERMOSTAT_PHASE_CHARGING = 1 };

typedef struct {
    bool engine_on;
    uint32_t time_in_state_ms; /* saturates at UINT32_MAX */
    float throttle_frac;       /* throttle of the operating point, computed when the engine is switched
                                * on (it depends on parameters only: not re-derived every step) */
} strategy_thermostat_state_t;

void strategy_thermostat_defaults(strategy_thermostat_params_t *p);
core_err_t strategy_thermostat_validate(const strategy_thermostat_params_t *p);
void strategy_thermostat_init(strategy_thermostat_state_t *s, const strategy_thermostat_params_t *p);
void strategy_thermostat_step(strategy_thermostat_state_t *s, const strategy_thermostat_params_t *p,
                              const hev_drivetrain_t *d, const hev_strategy_in_t *in,
                              hev_strategy_out_t *out);

#endif
