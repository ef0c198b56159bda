/* Fan-out of samples to several sinks, and the hev callback adapter. */
#include "host/sink/sample_sink.h"

#include <stdio.h>
#include <string.h>

void sink_fan_init(sink_fan_t *f)
{
    memset(f, 0, sizeof *f);
}

int sink_fan_add(sink_fan_t *f, const sample_sink_t *s)
{
    if (f->count >= SINK_FAN_MAX)
        return -1;
    f->sinks[f->count++] = s;
    return 0;
}

static int fan_put(void *ctx, const sample_t *s)
{
    sink_fan_t *f = ctx;
    int rc = 0;
    for (int i = 0; i < f->count; i++) {
        if (f->failed[i])
            continue;
        if (f->sinks[i]->put(f->sinks[i]->ctx, s)) {
            f->failed[i] = 1;
            rc = -1;
        }
    }
    return rc;
}

/* Closes every sink (even after one failed); the first error is reported. */
static int fan_close(void *ctx, char *err, size_t err_len)
{
    sink_fan_t *f = ctx;
    int rc = 0;
    for (int i = 0; i < f->count; i++) {
        char e[512] = "";
        if (f->sinks[i]->close && f->sinks[i]->close(f->sinks[i]->ctx, e, sizeof e) && rc == 0) {
            snprintf(err, err_len, "%s", e);
            rc = -1;
        }
    }
    return rc;
}

sample_sink_t sink_fan_bind(sink_fan_t *f)
{
    return (sample_sink_t){.ctx = f, .name = "fan-out", .put = fan_put, .close = fan_close};
}

int sink_put_hev(void *ctx, const hev_run_sample_t *s)
{
    const sample_sink_t *sink = ctx;
    sample_t x = {.kind = SAMPLE_HEV};
    x.u.hev = *s;
    return sink->put(sink->ctx, &x);
}
