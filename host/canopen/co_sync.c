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

static int64_t real_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts); /* the clock of the kernel's receive time stamps */
    return (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
}

static void poll_master(co_sync_t *s, uint64_t t_us)
{
    int64_t a = mono_ns();
    co_master_poll(s->m, t_us);
    s->decode_ns += mono_ns() - a;
}

/* The in-process simulated drives: through the master's pump hook when set (one seam for every
 * caller; make bench's callgrind count excludes it by name), else directly. */
static void pump_sim(co_sync_t *s)
{
    if (s->m->pump)
        s->m->pump(s->m->pump_ctx);
    else
        co_sim_drives_pump(s->sim);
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
                co_master_trip(s->m, t_us, CO_SYNC_FAULT_OVERRUNS,
                               "health guard: %llu consecutive overruns (latest %.1f ms late)",
                               (unsigned long long)s->overruns_in_row, (double)late / 1e6);
        } else {
            s->overruns_in_row = 0;
        }
        if (s->trace_dropped && *s->trace_dropped > s->trace_miss_max)
            co_master_trip(s->m, t_us, CO_SYNC_FAULT_TRACE_MISS,
                           "health guard: %llu trace samples lost (the writer fell behind; "
                           "at most %llu allowed)",
                           (unsigned long long)*s->trace_dropped,
                           (unsigned long long)s->trace_miss_max);
    } else if (s->n < s->cap) {
        s->late_us[s->n] = 0;
    }
    if (s->n < s->cap)
        s->n++;
    s->m->stamp_ns = (int64_t)t_us * 1000;
    if (s->sim)
        pump_sim(s); /* the RPDOs of the last tick reach the drives */
    poll_master(s, t_us);
    s->syncs++;
    cia402_drive_on_sync(s->dm, s->syncs, t_us);
    cia402_drive_on_sync(s->dyno, s->syncs, t_us);
    co_source_on_sync(s->src, s->syncs);
    canopen_msg_t sync;
    canopen_sync_encode(&sync, 0);
    co_master_send(s->m, &sync);
    if (s->sim) {
        pump_sim(s);
        if (s->sim->failed) {
            snprintf(err, err_len, "simulated drives: %s", s->sim->err);
            return -1;
        }
        poll_master(s, t_us);
    } else {
        /* the TPDOs of this SYNC: wait for them to the end of the synchronous window; the
         * drives discard what their kernel receive stamp puts after it */
        int64_t window_ns = (int64_t)s->window_us * 1000;
        int64_t until = mono_ns() + window_ns;
        s->dm->window_end_ns = s->dyno->window_end_ns = real_ns() + window_ns;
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
        pump_sim(s); /* the drives take the enable step, answer with TPDO3 */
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
    s->window_us = period_us / 2u;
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

void co_sync_set_limits(co_sync_t *s, const hil_limits_t *l, const bench_plant_params_t *pp)
{
    const speed_loop_params_t *loop[2] = {&pp->pmsm.loop, &pp->dcm.loop};
    cia402_drive_t *d[2] = {s->dm, s->dyno};
    double rate[2] = {l->dm_torque_rate_nmps, l->dyno_torque_rate_nmps};
    for (int i = 0; i < 2; i++) {
        d[i]->torque_limit_nm = (float)loop[i]->torque_max_nm;
        d[i]->torque_trip_nm =
            (float)(loop[i]->torque_max_nm * (1.0 + l->torque_trip_margin_pct / 100.0));
        d[i]->speed_limit_radps =
            (float)(loop[i]->speed_max_radps * (1.0 + l->speed_trip_margin_pct / 100.0));
        d[i]->torque_rate_nmps = (float)rate[i];
        d[i]->tpdo_misses_max = l->tpdo_timeout_syncs;
    }
    s->window_us = (uint32_t)((double)s->period_us * l->sync_window_pct / 100.0);
    s->trace_miss_max = l->trace_miss_max;
}

void co_sync_summary(const co_sync_t *s, json_out_t *j)
{
    json_int(j, "tpdo_outside_window_dm", (long long)s->dm->tpdo_outside_window);
    json_int(j, "tpdo_outside_window_dyno", (long long)s->dyno->tpdo_outside_window);
    json_int(j, "tpdo_misses_in_row_max_dm", (long long)s->dm->misses_in_row_max);
    json_int(j, "tpdo_misses_in_row_max_dyno", (long long)s->dyno->misses_in_row_max);
    json_num(j, "sync_window_ms", s->window_us / 1000.0);
    json_int(j, "tpdo_timeout_syncs", (long long)s->dm->tpdo_misses_max);
    json_num(j, "torque_limit_dm_nm", s->dm->torque_limit_nm);
    json_num(j, "torque_limit_dyno_nm", s->dyno->torque_limit_nm);
    json_num(j, "torque_rate_dm_nm_per_s", s->dm->torque_rate_nmps);
    json_num(j, "torque_rate_dyno_nm_per_s", s->dyno->torque_rate_nmps);
    json_int(j, "torque_clamped_ticks_dm", (long long)s->dm->torque_clamped);
    json_int(j, "torque_clamped_ticks_dyno", (long long)s->dyno->torque_clamped);
    json_int(j, "torque_rate_limited_ticks_dm", (long long)s->dm->torque_rate_limited);
    json_int(j, "torque_rate_limited_ticks_dyno", (long long)s->dyno->torque_rate_limited);
    json_int(j, "trace_samples_lost", s->trace_dropped ? (long long)*s->trace_dropped : 0);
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
