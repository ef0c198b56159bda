/* The bench loop: the supervisor against two drives, paced by a clock, samples to a sink. */
#ifndef BENCH_LOOP_H
#define BENCH_LOOP_H

#include <signal.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "host/bench/bench_clock.h"
#include "host/bench/bench_sample.h"
#include "host/bench/drive_if.h"
#include "host/bench/supervisor.h"
#include "host/sink/sample_sink.h"

/* Called every 256 ticks (may be NULL): progress reporting, never I/O-heavy. */
typedef void (*bench_progress_fn)(void *user, uint64_t t_us, uint64_t duration_us);

/* Enable sequence budget: periods the drives may take to reach operation enabled. */
#define BENCH_ENABLE_TIMEOUT_TICKS 100u

typedef struct {
    const supervisor_params_t *sup;
    const drive_if_t *dm, *dyno;
    const bench_clock_t *clock;
    const bench_meter_t *meter; /* may be NULL: samples then carry no meter readings */
    const sample_sink_t *sink;  /* may be NULL */
    uint64_t duration_us;       /* the run: ticks at 0, period, ..., the last at duration */
    uint32_t record_every;      /* ticks between samples (>= 1); the last tick is always one */
    bench_progress_fn progress;
    void *progress_user;
    volatile sig_atomic_t *stop; /* may be NULL: set (by a signal handler) to end the run early */
} bench_loop_config_t;

typedef enum {
    BENCH_END_DONE = 0,    /* the whole duration ran */
    BENCH_END_FAULT = 1,   /* the supervisor latched a fault (the sample of that tick is kept) */
    BENCH_END_ERROR = 2,   /* a drive call, the clock or the enable sequence failed */
    BENCH_END_STOPPED = 3, /* *stop was set */
} bench_end_t;

typedef struct {
    bench_end_t end;
    sup_status_t status;    /* the supervisor's last status (which drive / step, which fault) */
    uint64_t ticks;         /* control instants the plant was advanced over */
    uint64_t samples;       /* samples handed to the sink */
    uint64_t sink_failures; /* put() calls that failed */
    uint64_t end_t_us;      /* bench time of the last tick */
    uint32_t enable_ticks;  /* periods the enable sequence took */
    double friction_j;
    double wall_s;            /* wall time of the loop (CLOCK_MONOTONIC) */
    supervisor_state_t state; /* the supervisor's final state (fault details) */
    bench_sample_t last;      /* the last sample (the final meter readings) */
} bench_loop_result_t;

/* Runs the loop from the drives' enable sequence to the end of the duration, then puts the
 * drives in the safe state (0 N m, disabled). 0 for BENCH_END_DONE or BENCH_END_STOPPED, -1
 * otherwise with a one-line message in err naming the drive, the step and the time. */
int bench_loop_run(const bench_loop_config_t *cfg, bench_loop_result_t *res, char *err,
                   size_t err_len);

#endif
