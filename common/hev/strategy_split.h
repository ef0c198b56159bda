/* Series-parallel: charge depleting (electric) until the CS level, then charge sustaining. */
#ifndef STRATEGY_SPLIT_H
#define STRATEGY_SPLIT_H

#include <stdbool.h>
#include <stdint.h>

#include "common/base/core_error.h"
#include "common/hev/hev_drivetrain.h"
#include "common/hev/hev_strategy.h"

typedef struct {
    int32_t cs_soc_ppm;         /* charge-sustaining level (default 500,000) */
    float engine_speed_min_rpm; /* optimal engine speed at rest / low speed */
    /* the engine speed is the larger of the one that turns the generator at this speed for the
     * reference ring speed (Willis) and the floor: so the generator turns at it only where that
     * engine speed is above the floor (ring above 5,043 rpm with the defaults), faster below */
    float generator_speed_rpm;
    float engine_speed_max_rpm;
    float engine_speed_per_soc_rpm; /* the speed floor rises by this per unit SOC below the level */
    float engine_power_base_w;      /* engine power at the CS level */
    float engine_power_per_soc_w;   /* extra power per unit SOC below the level (W per 1.0 SOC) */
    float engine_power_max_w;
    float engine_on_speed_mps; /* in CS the engine runs while the reference is above this ... */
    int32_t soc_force_on_ppm;  /* ... or while SOC is this far below the level */
    uint32_t min_on_ms;
    uint32_t min_off_ms;
} strategy_split_params_t;

/* Fixed point for the control step (strategy_split_fix()). */
typedef struct {
    int32_t cs_soc_ppm;
    int32_t engine_speed_min_rpm;
    int32_t engine_speed_max_rpm;
    int32_t generator_speed_rpm;
    fix_q16_t
        engine_rpm_per_soc_16ppm; /* SOC in units of 16 ppm keeps the product in 16 x 32 bits */
    int32_t engine_power_base_mw;
    fix_q16_t engine_mw_per_soc_16ppm;
    int32_t engine_power_max_mw;
    int32_t engine_on_speed_mmps;
    int32_t soc_force_on_ppm;
    uint32_t min_on_ms;
    uint32_t min_off_ms;
} strategy_split_fix_t;

enum { SPLIT_PHASE_CD = 0, SPLIT_PHASE_CS_ELECTRIC = 1, SPLIT_PHASE_CS_ENGINE = 2 };

typedef struct {
    bool sustaining; /* latched once SOC has reached the CS level */
    bool engine_on;
    uint32_t time_in_state_ms;
} strategy_split_state_t;

void strategy_split_defaults(strategy_split_params_t *p);
core_err_t strategy_split_validate(const strategy_split_params_t *p);
/* Validates p and derives its fixed-point form. */
core_err_t strategy_split_fix(const strategy_split_params_t *p, strategy_split_fix_t *k);
void strategy_split_init(strategy_split_state_t *s);
void strategy_split_step(strategy_split_state_t *s, const strategy_split_fix_t *p,
                         const hev_drivetrain_fix_t *d, const hev_strategy_in_t *in,
                         hev_strategy_out_t *out);

#endif
