/* The live feed of a run: the consumer-side sink that writes the log, keeps the latest sample and
 * publishes SSE samples. */
#ifndef PANEL_FEED_H
#define PANEL_FEED_H

#include <pthread.h>
#include <stdbool.h>
#include <stdint.h>

#include "host/panel/panel_log.h"
#include "host/panel/panel_sse.h"
#include "host/sink/sample_sink.h"

#define PANEL_FEED_PERIOD_NS                                                                       \
    40000000LL /* SSE samples at 25 Hz (wall clock), the log gets every sample */

typedef struct {
    panel_sse_t *hub;
    sample_sink_t log; /* downstream: the run's CSV */
    unsigned run_id;
    const uint64_t *dropped; /* the ring's drop counter (read for the events), or NULL */
    int64_t last_pub_ns;
    /* consumer-thread state */
    uint64_t samples;
    double out_wh, in_wh; /* battery energy out of / into the pack (or DC source), from battery_w */
    double last_t_s;
    bool have_t;
    sample_t last;
    int log_failed;
} panel_feed_t;

/* Binds a feed for run run_id over the log sink; events go to hub. */
void panel_feed_init(panel_feed_t *f, panel_sse_t *hub, sample_sink_t log, unsigned run_id,
                     const uint64_t *dropped);
/* put(): log the sample, count energy, publish at most every PANEL_FEED_PERIOD_NS; close():
 * publish the last sample, close the log. */
sample_sink_t panel_feed_bind(panel_feed_t *f);

#endif
