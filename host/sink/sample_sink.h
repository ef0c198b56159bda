/* The sample-sink seam: where a run hands its samples (files, plots, a ring to another thread). */
#ifndef SAMPLE_SINK_H
#define SAMPLE_SINK_H

#include <stddef.h>
#include <stdint.h>

#include "host/sink/sample.h"

/* put() is called from the run's tick: it must not block. A file sink may write (the simulated
 * runs are not real time); a consumer in another thread is reached through sample_ring. put()
 * returns 0, or -1 once the sink has failed (it then ignores further samples and close() says
 * why). close() ends the run for the sink (flush, write the files that need the whole run). */
typedef struct sample_sink {
    void *ctx;
    const char *name;
    int (*put)(void *ctx, const sample_t *s);
    int (*close)(void *ctx, char *err, size_t err_len);
} sample_sink_t;

/* Fan-out: one sink over up to SINK_FAN_MAX sinks, in order. */
#define SINK_FAN_MAX 8
typedef struct {
    const sample_sink_t *sinks[SINK_FAN_MAX];
    int count;
    int failed[SINK_FAN_MAX]; /* put() failed: no further samples go to that sink */
} sink_fan_t;

void sink_fan_init(sink_fan_t *f);
/* 0, or -1 when full. */
int sink_fan_add(sink_fan_t *f, const sample_sink_t *s);
sample_sink_t sink_fan_bind(sink_fan_t *f);

/* The hev side's per-step callback (hev_run_sample_fn) over a sink: ctx = const sample_sink_t *. */
int sink_put_hev(void *ctx, const hev_run_sample_t *s);

#endif
