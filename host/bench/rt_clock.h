/* Real-time clock of the bench loop: absolute monotonic deadlines, lateness and overruns kept. */
#ifndef RT_CLOCK_H
#define RT_CLOCK_H

#include <stdbool.h>
#include <stdint.h>

#include "host/bench/bench_clock.h"

typedef struct {
    const bench_clock_t *inner; /* a clock run before each wait (the simulated plant), or NULL */
    uint32_t period_us;
    int64_t start_ns; /* CLOCK_MONOTONIC at the run's t = 0 (set by the first wait) */
    bool started;
    /* measured, never hidden: how late each tick woke against its deadline */
    uint64_t ticks;
    uint64_t overruns; /* ticks that woke a whole period or more after their deadline */
    int64_t late_max_ns;
    double late_sum_ns;
} rt_clock_t;

/* Binds a real-time clock of the given period over an optional inner clock. */
bench_clock_t rt_clock_bind(rt_clock_t *c, uint32_t period_us, const bench_clock_t *inner);

#endif
