/* The capture tap of bench run: date, ring, writer thread (file I/O outside the tick). */
#include "host/hil/hil_capture.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static int64_t realtime_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
}

static void nap_us(long us)
{
    struct timespec ts = {.tv_sec = 0, .tv_nsec = us * 1000};
    nanosleep(&ts, NULL);
}

/* In the tick: no I/O, no allocation; in lockstep it may wait for room (not real time). */
static void tap(void *ctx, const can_frame_t *f, bool out)
{
    hil_capture_t *c = ctx;
    (void)out;
    c->taken++;
    uint32_t head = c->head;
    for (;;) {
        uint32_t tail = __atomic_load_n(&c->tail, __ATOMIC_ACQUIRE);
        if (head - tail <= c->mask)
            break;
        if (!c->lossless) {
            c->dropped++;
            return;
        }
        nap_us(100);
    }
    can_frame_t *s = &c->slots[head & c->mask];
    *s = *f;
    s->timestamp_ns = c->bench_us ? c->epoch_ns + (int64_t)*c->bench_us * 1000 : realtime_ns();
    __atomic_store_n(&c->head, head + 1, __ATOMIC_RELEASE);
}

static void *writer(void *arg)
{
    hil_capture_t *c = arg;
    for (;;) {
        bool done = __atomic_load_n(&c->done, __ATOMIC_ACQUIRE);
        uint32_t tail = c->tail;
        uint32_t head = __atomic_load_n(&c->head, __ATOMIC_ACQUIRE);
        for (; tail != head; tail++) {
            /* after a failed write the file ends there: close() reports it */
            if (!c->write_errno) {
                if (can_capture_write(c->cap, &c->slots[tail & c->mask]))
                    c->write_errno = errno ? errno : EIO;
                else
                    c->written++;
            }
            __atomic_store_n(&c->tail, tail + 1, __ATOMIC_RELEASE);
        }
        if (done)
            break; /* done was read before the last drain: nothing taken before it is lost */
        nap_us(1000);
    }
    return NULL;
}

int hil_capture_open(hil_capture_t *c, const char *path, can_bus_t *bus, const uint64_t *bench_us,
                     char *err, size_t err_len)
{
    memset(c, 0, sizeof *c);
    snprintf(c->path, sizeof c->path, "%s", path);
    c->cap = can_capture_open(path, can_bus_channel(bus), err, err_len);
    if (!c->cap)
        return -1;
    c->slots = malloc(HIL_CAPTURE_RING_FRAMES * sizeof *c->slots);
    if (!c->slots) {
        snprintf(err, err_len, "%s: out of memory for the capture ring", path);
        can_capture_close(c->cap);
        c->cap = NULL;
        return -1;
    }
    c->mask = HIL_CAPTURE_RING_FRAMES - 1;
    c->bench_us = bench_us;
    c->lossless = bench_us != NULL;
    c->epoch_ns = realtime_ns();
    int rc = pthread_create(&c->thread, NULL, writer, c);
    if (rc) {
        snprintf(err, err_len, "%s: cannot start the capture thread (%s)", path, strerror(rc));
        free(c->slots);
        c->slots = NULL;
        can_capture_close(c->cap);
        c->cap = NULL;
        return -1;
    }
    c->running = true;
    c->bus = bus;
    can_bus_set_tap(bus, tap, c);
    return 0;
}

int hil_capture_close(hil_capture_t *c, char *err, size_t err_len)
{
    if (c->bus)
        can_bus_set_tap(c->bus, NULL, NULL);
    c->bus = NULL;
    if (c->running) {
        __atomic_store_n(&c->done, 1, __ATOMIC_RELEASE);
        pthread_join(c->thread, NULL);
        c->running = false;
    }
    int rc = 0;
    if (c->cap) {
        if (c->write_errno) {
            snprintf(err, err_len, "%s: write failed (%s)", c->path, strerror(c->write_errno));
            rc = -1;
        }
        if (can_capture_close(c->cap) && !rc) {
            snprintf(err, err_len, "%s: write failed (%s)", c->path, strerror(errno));
            rc = -1;
        }
    }
    c->cap = NULL;
    free(c->slots);
    c->slots = NULL;
    return rc;
}

unsigned long hil_capture_written(const hil_capture_t *c)
{
    return c->running ? 0 : c->written;
}
