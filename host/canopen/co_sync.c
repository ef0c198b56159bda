/* The SYNC producer as the bench loop's clock: deadline or lockstep, SYNC, TPDO collection. */
#include "host/canopen/co_sync.h"

#include <errno.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static int64_t mono_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
}

static void poll_master(co_sync_t *s, uint64_t t_us)
{
    int64_t a = mono_ns();
    co_master_poll(s->m, t_us);
    s->decode_ns += mono_ns() - a;
}

static bool all_fresh(const co_sync_t *s)
{
    return cia402_drive_fresh(s->dm) && cia402_drive_fresh(s->dyno) && co_source_fresh(s->src);
}

static int sync_wait_until(void *ctx, uint64_t t_us, char *err, size_t err_len)
{
    co_sync_t *s = ctx;
    int64_t now = mono_ns();
    if (s->started && s->n < s->cap) {
        /* the tick that just ended: decode (bus polls) + supervisor + encode */
        int64_t c = s->decode_ns + (now - s->tick_begin_ns);
        s->compute_ns[s->n] = (uint32_t)(c > 0xFFFFFFFFll ? 0xFFFFFFFFll : c);
    }
    s->decode_ns = 0;
    if (!s->started) {
        s->start_ns = now - (int64_t)t_us * 1000;
        s->started = true;
    }
    int64_t deadline = s->start_ns + (int64_t)t_us * 1000;
    if (s->realtime) {
        struct timespec ts = {.tv_sec = deadline / 1000000000, .tv_nsec = deadline % 1000000000};
        int rc;
        while ((rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL)) == EINTR)
            ;
        if (rc) {
            snprintf(err, err_len, "clock_nanosleep: %s", strerror(rc));
            return -1;
        }
        int64_t late = mono_ns() - deadline;
        if (s->n < s->cap)
            s->late_us[s->n] = (uint32_t)(late > 0 ? late / 1000 : 0);
        if (late >= (int64_t)s->period_us * 1000) {
            s->overruns++;
            if (++s->overruns_in_row > s->overruns_in_row_max)
                s->overruns_in_row_max = s->overruns_in_row;
            if (s->overruns_in_row >= CO_SYNC_OVERRUNS_TRIP)
                co_master_trip(s->m, t_us, 0x6000u /* device software */,
                               "health guard: %llu consecutive overruns (latest %.1f ms late)",
                               (unsigned long long)s->overruns_in_row, (double)late / 1e6);
        } else {
            s->overruns_in_row = 0;
        }
    } else if (s->n < s->cap) {
        s->late_us[s->n] = 0;
    }
    if (s->n < s->cap)
        s->n++;
    s->m->stamp_ns = (int64_t)t_us * 1000;
    if (s->sim)
        co_sim_drives_pump(s->sim); /* the RPDOs of the last tick reach the drives */
    poll_master(s, t_us);
    s->syncs++;
    cia402_drive_on_sync(s->dm, s->syncs, t_us);
    cia402_drive_on_sync(s->dyno, s->syncs, t_us);
    co_source_on_sync(s->src, s->syncs);
    canopen_msg_t sync;
    canopen_sync_encode(&sync, 0);
    co_master_send(s->m, &sync);
    if (s->sim) {
        co_sim_drives_pump(s->sim);
        if (s->sim->failed) {
            snprintf(err, err_len, "simulated drives: %s", s->sim->err);
            return -1;
        }
        poll_master(s, t_us);
    } else {
        /* the TPDOs of this SYNC: wait for them up to half a period */
        int64_t until = mono_ns() + (int64_t)s->period_us * 500;
        for (;;) {
            poll_master(s, t_us);
            if (all_fresh(s))
                break;
            int64_t left = until - mono_ns();
            if (left <= 0) {
                s->tpdo_late++;
                break;
            }
            struct pollfd p = {.fd = can_bus_fd(s->m->bus), .events = POLLIN};
            int ms = (int)(left / 1000000);
            poll(&p, 1, ms > 0 ? ms : 1);
        }
    }
    s->tick_begin_ns = mono_ns();
    return 0;
}

static int sync_idle(void *ctx, char *err, size_t err_len)
{
    co_sync_t *s = ctx;
    (void)err;
    (void)err_len;
    if (s->sim) {
        co_sim_drives_pump(s->sim); /* the drives take the enable step, answer with TPDO3 */
    } else {
        struct timespec ts = {.tv_sec = 0, .tv_nsec = (long)s->period_us * 1000};
        nanosleep(&ts, NULL);
    }
    co_master_poll(s->m, 0);
    return 0;
}

int co_sync_bind(co_sync_t *s, co_master_t *m, cia402_drive_t *dm, cia402_drive_t *dyno,
                 co_source_t *src, co_sim_drives_t *sim, uint32_t period_us, bool realtime,
                 size_t ticks, bench_clock_t *out)
{
    memset(s, 0, sizeof *s);
    s->m = m;
    s->dm = dm;
    s->dyno = dyno;
    s->src = src;
    s->sim = sim;
    s->period_us = period_us;
    s->realtime = realtime;
    s->cap = ticks;
    s->late_us = calloc(ticks ? ticks : 1, sizeof *s->late_us);
    s->compute_ns = calloc(ticks ? ticks : 1, sizeof *s->compute_ns);
    if (!s->late_us || !s->compute_ns) {
        co_sync_free(s);
        return -1;
    }
    *out = (bench_clock_t){.ctx = s,
                           .name = realtime ? "SYNC (real time)" : "SYNC (lockstep)",
                           .wait_until = sync_wait_until,
                           .idle = sync_idle};
    return 0;
}

void co_sync_free(co_sync_t *s)
{
    free(s->late_us);
    free(s->compute_ns);
    s->late_us = NULL;
    s->compute_ns = NULL;
}

static int cmp_u32(const void *a, const void *b)
{
    uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return x < y ? -1 : x > y;
}

static double percentile(const uint32_t *v, size_t n, double p)
{
    if (n == 0)
        return 0.0;
    uint32_t *c = malloc(n * sizeof *c);
    if (!c)
        return 0.0;
    memcpy(c, v, n * sizeof *c);
    qsort(c, n, sizeof *c, cmp_u32);
    size_t i = (size_t)(p / 100.0 * (double)(n - 1) + 0.5);
    double r = c[i < n ? i : n - 1];
    free(c);
    return r;
}

double co_sync_late_percentile_us(const co_sync_t *s, double p)
{
    return percentile(s->late_us, s->n, p);
}

double co_sync_compute_percentile_ns(const co_sync_t *s, double p)
{
    /* the first entry is the enable sequence's tail, not a tick */
    return s->n > 1 ? percentile(s->compute_ns + 1, s->n - 1, p) : 0.0;
}
