/* The live feed: one sample in, one CSV row out, one SSE "sample" event every 40 ms of wall time.
 */
#include "host/panel/panel_feed.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "host/panel/panel_signals.h"

static int64_t mono_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

void panel_feed_init(panel_feed_t *f, panel_sse_t *hub, sample_sink_t log, unsigned run_id,
                     const uint64_t *dropped)
{
    memset(f, 0, sizeof *f);
    f->hub = hub;
    f->log = log;
    f->run_id = run_id;
    f->dropped = dropped;
}

static double battery_w(const sample_t *s)
{
    size_t n;
    const panel_signal_t *t = panel_signals(s->kind, &n);
    for (size_t i = 0; i < n; i++)
        if (!strcmp(t[i].name, "battery_w"))
            return t[i].get(s);
    return NAN;
}

static double sample_t_s(const sample_t *s)
{
    return s->kind == SAMPLE_HEV ? s->u.hev.t_s : (double)s->u.bench.sup.t_s;
}

static void publish(panel_feed_t *f, int64_t now)
{
    char signals[PANEL_SSE_EVENT_MAX - 320], data[PANEL_SSE_EVENT_MAX - 64];
    if (!panel_signals_json(&f->last, signals, sizeof signals))
        return;
    unsigned long long dropped = f->dropped ? __atomic_load_n(f->dropped, __ATOMIC_RELAXED) : 0;
    snprintf(data, sizeof data,
             "{\"run\":%u,\"n\":%llu,\"dropped\":%llu,\"wall_ms\":%lld,"
             "\"energy_out_wh\":%.4f,\"energy_in_wh\":%.4f,\"s\":%s}",
             f->run_id, (unsigned long long)f->samples, dropped, (long long)(now / 1000000),
             f->out_wh, f->in_wh, signals);
    panel_sse_publish(f->hub, "sample", data);
    f->last_pub_ns = now;
}

static int feed_put(void *ctx, const sample_t *s)
{
    panel_feed_t *f = ctx;
    if (!f->log_failed && f->log.put(f->log.ctx, s))
        f->log_failed = 1;
    double t = sample_t_s(s), p = battery_w(s);
    if (f->have_t && isfinite(p) && t > f->last_t_s) {
        double wh = p * (t - f->last_t_s) / 3600.0;
        if (wh > 0)
            f->in_wh += wh;
        else
            f->out_wh -= wh;
    }
    f->last_t_s = t;
    f->have_t = true;
    f->last = *s;
    f->samples++;
    int64_t now = mono_ns();
    if (now - f->last_pub_ns >= PANEL_FEED_PERIOD_NS)
        publish(f, now);
    return 0;
}

static int feed_close(void *ctx, char *err, size_t err_len)
{
    panel_feed_t *f = ctx;
    if (f->samples)
        publish(f, mono_ns());
    return f->log.close(f->log.ctx, err, err_len);
}

sample_sink_t panel_feed_bind(panel_feed_t *f)
{
    return (sample_sink_t){.ctx = f, .name = "panel feed", .put = feed_put, .close = feed_close};
}
