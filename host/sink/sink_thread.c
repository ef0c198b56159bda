/* Consumer thread over a sample ring: pops, feeds the downstream sink, naps when idle. */
#include "host/sink/sink_thread.h"

#include <stdio.h>
#include <string.h>
#include <time.h>

static void *consume(void *arg)
{
    sink_thread_t *t = arg;
    sample_t s;
    for (;;) {
        bool done = __atomic_load_n(&t->done, __ATOMIC_ACQUIRE);
        bool any = false;
        while (sample_ring_pop(&t->ring, &s)) {
            any = true;
            t->downstream->put(t->downstream->ctx, &s);
            t->delivered++;
        }
        if (done)
            break; /* done was read before the last drain: nothing pushed after it is lost */
        if (!any) {
            struct timespec ts = {.tv_sec = 0, .tv_nsec = (long)t->idle_us * 1000};
            nanosleep(&ts, NULL);
        }
    }
    return NULL;
}

int sink_thread_start(sink_thread_t *t, uint32_t capacity, const sample_sink_t *downstream,
                      char *err, size_t err_len)
{
    memset(t, 0, sizeof *t);
    t->downstream = downstream;
    t->idle_us = 1000;
    if (sample_ring_init(&t->ring, capacity)) {
        snprintf(err, err_len, "sample ring: capacity %u is not a power of two or out of memory",
                 capacity);
        return -1;
    }
    int rc = pthread_create(&t->thread, NULL, consume, t);
    if (rc) {
        sample_ring_free(&t->ring);
        snprintf(err, err_len, "sample ring: cannot start its thread (%s)", strerror(rc));
        return -1;
    }
    t->running = true;
    return 0;
}

static int thread_put(void *ctx, const sample_t *s)
{
    sink_thread_t *t = ctx;
    sample_ring_push(&t->ring, s); /* a full ring drops and counts: the tick never waits */
    return 0;
}

static void stop(sink_thread_t *t)
{
    if (!t->running)
        return;
    __atomic_store_n(&t->done, 1, __ATOMIC_RELEASE);
    pthread_join(t->thread, NULL);
    t->running = false;
}

static int thread_close(void *ctx, char *err, size_t err_len)
{
    sink_thread_t *t = ctx;
    stop(t);
    if (t->downstream->close)
        return t->downstream->close(t->downstream->ctx, err, err_len);
    return 0;
}

sample_sink_t sink_thread_bind(sink_thread_t *t)
{
    return (sample_sink_t){.ctx = t, .name = "ring", .put = thread_put, .close = thread_close};
}

uint64_t sink_thread_dropped(const sink_thread_t *t)
{
    return t->ring.dropped;
}

void sink_thread_free(sink_thread_t *t)
{
    stop(t);
    sample_ring_free(&t->ring);
}
