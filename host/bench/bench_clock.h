/* The clock seam of the bench loop: how the loop gets to the next tick's instant. */
#ifndef BENCH_CLOCK_H
#define BENCH_CLOCK_H

#include <stddef.h>
#include <stdint.h>

/* wait_until() returns when the bench is at t_us (bench time since the run's start): the
 * simulated clock integrates the plant to t_us; the real-time clock sleeps to the absolute
 * deadline start + t_us (later: waits for the SYNC of that instant). 0, or -1 with a one-line
 * message (a solver failure, a clock error). idle() waits one period before the run's time
 * starts (the drives' enable sequence): the simulated clock returns at once. */
typedef struct {
    void *ctx;
    const char *name;
    int (*wait_until)(void *ctx, uint64_t t_us, char *err, size_t err_len);
    int (*idle)(void *ctx, char *err, size_t err_len);
} bench_clock_t;

#endif
