/* Absolute-deadline pacing with a time scale (the small car's loop has no clock seam; the bench's
 * has). */
#include "host/panel/panel_pace.h"

#include <errno.h>
#include <time.h>

static int64_t mono_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

void panel_pace_init(panel_pace_t *p, double time_scale)
{
    *p = (panel_pace_t){.time_scale = time_scale > 0.0 ? time_scale : 1.0};
}

void panel_pace_wait(panel_pace_t *p, double t_s)
{
    if (!p->started) {
        p->started = true;
        p->start_ns = mono_ns();
        p->t0_s = t_s;
        return;
    }
    int64_t due = p->start_ns + (int64_t)((t_s - p->t0_s) / p->time_scale * 1e9);
    struct timespec ts = {.tv_sec = (time_t)(due / 1000000000LL),
                          .tv_nsec = (long)(due % 1000000000LL)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR) {
    }
    int64_t late = mono_ns() - due;
    p->waits++;
    if (late > p->late_max_ns)
        p->late_max_ns = late;
    if (late >= 10000000LL)
        p->late++;
}

static int pace_wait_until(void *ctx, uint64_t t_us, char *err, size_t err_len)
{
    panel_pace_t *p = ctx;
    if (p->inner && p->inner->wait_until(p->inner->ctx, t_us, err, err_len))
        return -1;
    panel_pace_wait(p, (double)t_us * 1e-6);
    return 0;
}

static int pace_idle(void *ctx, char *err, size_t err_len)
{
    panel_pace_t *p = ctx;
    return p->inner ? p->inner->idle(p->inner->ctx, err, err_len) : 0;
}

bench_clock_t panel_pace_bench_clock(panel_pace_t *p, const bench_clock_t *inner)
{
    p->inner = inner;
    return (bench_clock_t){
        .ctx = p, .name = "panel pace", .wait_until = pace_wait_until, .idle = pace_idle};
}
