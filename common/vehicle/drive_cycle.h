/* Drive cycle (speed vs time): interpolation, reference acceleration, scaling, repetition. */
#ifndef DRIVE_CYCLE_H
#define DRIVE_CYCLE_H

#include <stdint.h>

#include "common/base/core_error.h"

/* Reads raw sample `index` (m/s). Lets firmware keep the trace in flash (PROGMEM) while the
 * host keeps it in a float array: the core never knows where samples live. */
typedef float (*drive_cycle_read_fn)(const void *ctx, uint32_t index);

typedef struct {
    drive_cycle_read_fn read_speed;
    const void *ctx;
    const float *time_s;   /* sample times, strictly increasing from time_s[0]; NULL = uniform */
    uint32_t sample_count; /* >= 2 */
    float sample_period_s; /* uniform spacing when time_s is NULL */
    float speed_scale;     /* multiplies every raw sample (1 = as published) */
    uint16_t repeat_count; /* the trace is driven this many times back to back (>= 1) */
} drive_cycle_t;

/* Host form: times and speeds in arrays (time_s may be NULL with period_s > 0). */
core_err_t drive_cycle_init_array(drive_cycle_t *c, const float *time_s, const float *speed_mps,
                                  uint32_t sample_count, float period_s);
/* Generic form: samples through a reader, uniform spacing. */
core_err_t drive_cycle_init_reader(drive_cycle_t *c, drive_cycle_read_fn read, const void *ctx,
                                   uint32_t sample_count, float period_s);

/* One pass, unscaled (s). */
float drive_cycle_pass_s(const drive_cycle_t *c);
/* All repetitions (s). */
float drive_cycle_duration_s(const drive_cycle_t *c);
/* Highest raw sample speed (m/s), before scaling. */
float drive_cycle_raw_max_mps(const drive_cycle_t *c);
/* Sets speed_scale so that the scaled maximum equals max_mps (e.g. UDDS to 10 mph). */
core_err_t drive_cycle_scale_to_max(drive_cycle_t *c, float max_mps);

/* Scaled, linearly interpolated speed at time t (clamped to [0, duration]). */
float drive_cycle_speed_mps(const drive_cycle_t *c, float t_s);

/* Reference acceleration at t: the slope of the interpolation segment that contains t (the exact
 * derivative of the interpolated trace; at a sample instant the segment starting there). It is
 * piecewise constant, so a speed loop fed with it meets the trace exactly. 0 beyond the end. */
float drive_cycle_accel_mps2(const drive_cycle_t *c, float t_s);

/* Total samples over all repetitions (shared end/start samples counted once) and sample i. */
uint32_t drive_cycle_total_samples(const drive_cycle_t *c);
void drive_cycle_sample(const drive_cycle_t *c, uint32_t i, float *t_s, float *speed_mps);

#endif
