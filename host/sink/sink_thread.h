/* A sink that hands samples to another thread through a sample_ring: the tick never blocks. */
#ifndef SINK_THREAD_H
#define SINK_THREAD_H

#include <pthread.h>
#include <stdbool.h>
#include <stdint.h>

#include "host/sink/sample_ring.h"
#include "host/sink/sample_sink.h"

/* put() pushes into the ring or, when the consumer has fallen behind and the ring is full,
 * drops the sample and counts it. A consumer thread pops and feeds `downstream`; close()
 * lets it drain the ring, joins it and closes downstream. */
typedef struct {
    sample_ring_t ring;
    const sample_sink_t *downstream;
    pthread_t thread;
    bool running;
    int done;           /* set by close (atomic) */
    uint64_t delivered; /* consumer-owned */
    uint32_t idle_us;   /* consumer's nap when the ring is empty */
} sink_thread_t;

/* capacity: samples the ring holds (a power of two). 0, or -1 with a message. */
int sink_thread_start(sink_thread_t *t, uint32_t capacity, const sample_sink_t *downstream,
                      char *err, size_t err_len);
sample_sink_t sink_thread_bind(sink_thread_t *t);
/* Samples dropped because the consumer was behind (read after close). */
uint64_t sink_thread_dropped(const sink_thread_t *t);
/* Stops the thread if close() was not called, frees the ring. */
void sink_thread_free(sink_thread_t *t);

#endif
