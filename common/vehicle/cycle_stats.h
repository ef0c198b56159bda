/* Statistics of a drive cycle: duration, distance, speeds, accelerations, idle fraction. */
#ifndef CYCLE_STATS_H
#define CYCLE_STATS_H

#include "common/vehicle/drive_cycle.h"

typedef struct {
    float duration_s; /* last sample time - first, all repetitions */
    float distance_m; /* trapezoidal integral of speed */
    float max_speed_mps;
    float mean_speed_mps; /* distance / duration, idle included (as the EPA quotes it) */
    float max_accel_mps2; /* largest sample-to-sample speed rise per second */
    float max_decel_mps2; /* most negative one (<= 0) */
    float idle_fraction;  /* share of the duration spent in intervals at rest at both ends */
    uint32_t samples;
} cycle_stats_t;

cycle_stats_t cycle_stats_compute(const drive_cycle_t *c);

#endif
