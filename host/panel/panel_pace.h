/* Pacing a simulation to the wall clock for the panel: absolute deadlines, a time scale, lateness
 * kept. */
#ifndef PANEL_PACE_H
#define PANEL_PACE_H

#include <stdbool.h>
#include <stdint.h>

#include "host/bench/bench_clock.h"

typedef struct {
    double time_scale; /* simulated seconds per wall second (> 0) */
    int64_t start_ns;  /* CLOCK_MONOTONIC at simulated t0 (set by the first wait) */
    double t0_s;
    bool started;
    const bench_clock_t *inner; /* bench: the simulated clock run before each wait (or NULL) */
    /* measured, never hidden */
    uint64_t waits, late; /* deadlines, and those woken a whole 10 ms or more late */
    int64_t late_max_ns;
} panel_pace_t;

void panel_pace_init(panel_pace_t *p, double time_scale);
/* Sleeps (clock_nanosleep, TIMER_ABSTIME) until simulated time t_s is due on the wall clock;
 * the first call fixes t0. Called from the simulation thread only. */
void panel_pace_wait(panel_pace_t *p, double t_s);
/* The pacer as the bench loop's clock: inner (the simulated bench) first, then the deadline. */
bench_clock_t panel_pace_bench_clock(panel_pace_t *p, const bench_clock_t *inner);

#endif
