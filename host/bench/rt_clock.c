/* Real-time pacing with clock_nanosleep(TIMER_ABSTIME) on CLOCK_MONOTONIC. */
#include "host/bench/rt_clock.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

static int64_t mono_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
}

static int sleep_until_ns(int64_t t_ns, char *err, size_t err_len)
{
    struct timespec ts = {.tv_sec = (time_t)(t_ns / 1000000000),
                          .tv_nsec = (long)(t_ns % 1000000000)};
    int rc;
    while ((rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL)) == EINTR)
        ;
    if (rc) {
        snprintf(err, err_len, "real-time clock: clock_nanosleep failed (%s)", strerror(rc));
        return -1;
    }
    return 0;
}

static int rt_wait_until(void *ctx, uint64_t t_us, char *err, size_t err_len)
{
    rt_clock_t *c = ctx;
    if (c->inner && c->inner->wait_until(c->inner->ctx, t_us, err, err_len))
        return -1;
    if (!c->started) {
        c->start_ns = mono_ns() - (int64_t)t_us * 1000;
        c->started = true;
        return 0;
    }
    int64_t deadline = c->start_ns + (int64_t)t_us * 1000;
    if (sleep_until_ns(deadline, err, err_len))
        return -1;
    int64_t late = mono_ns() - deadline;
    c->ticks++;
    c->late_sum_ns += (double)late;
    if (late > c->late_max_ns)
        c->late_max_ns = late;
    if (late >= (int64_t)c->period_us * 1000)
        c->overruns++;
    return 0;
}

static int rt_idle(void *ctx, char *err, size_t err_len)
{
    rt_clock_t *c = ctx;
    if (c->inner && c->inner->idle && c->inner->idle(c->inner->ctx, err, err_len))
        return -1;
    return sleep_until_ns(mono_ns() + (int64_t)c->period_us * 1000, err, err_len);
}

bench_clock_t rt_clock_bind(rt_clock_t *c, uint32_t period_us, const bench_clock_t *inner)
{
    *c = (rt_clock_t){.inner = inner, .period_us = period_us};
    return (bench_clock_t){
        .ctx = c, .name = "real-time", .wait_until = rt_wait_until, .idle = rt_idle};
}
