/* Panel source sim:hev: the small car's closed loop (host/hev/hev_run) paced to the wall clock, the
 * dial live. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/base/units.h"
#include "host/files/cycle_file.h"
#include "host/hev/hev_run.h"
#include "host/panel/panel_pace.h"
#include "host/panel/panel_source.h"

#define HEV_DIAL_RUN_S 3600.0f /* a driver-mode run lasts until stopped, at most this long */
#define HEV_CYCLE_MAX_MPH 10.0 /* the source's cycles are scaled to a 10 mph maximum */

static const char *const hev_configs[] = {"electric", "series", "parallel", "split", NULL};
static const char *const hev_modes[] = {"drive-cycle", "driver", NULL};

typedef struct {
    int dial_ppm; /* the live dial, 0 .. 1e6 (atomic: written by the HTTP thread) */
} hev_src_t;

/* The live dial as a "drive cycle" of dial fractions: two samples an hour apart, both read from
 * the atomic, so the VCU's dial input is whatever the page set at that step. */
static float dial_read(const void *ctx, uint32_t index)
{
    (void)index;
    const hev_src_t *h = ctx;
    return (float)__atomic_load_n(&h->dial_ppm, __ATOMIC_RELAXED) * 1e-6f;
}

typedef struct {
    panel_pace_t pace;
    const sample_sink_t *sink;
    volatile sig_atomic_t *stop;
    double last_t_s;
} hev_step_ctx_t;

/* Every 10 ms step, in the simulation thread: wait for its wall-clock instant, hand it on. */
static int on_step(void *ctx, const hev_run_sample_t *x)
{
    hev_step_ctx_t *c = ctx;
    panel_pace_wait(&c->pace, x->t_s);
    sample_t s = {.kind = SAMPLE_HEV};
    s.u.hev = *x;
    c->sink->put(c->sink->ctx, &s);
    c->last_t_s = x->t_s;
    return *c->stop ? 1 : 0;
}

static int hev_check(void *ctx, const panel_settings_t *s, char *err, size_t err_len)
{
    (void)ctx;
    if (panel_name_index(hev_configs, s->config) < 0)
        return snprintf(err, err_len,
                        "configuration '%s' is unknown (electric, series, parallel, split)",
                        s->config),
               -1;
    if (panel_name_index(hev_modes, s->mode) < 0)
        return snprintf(err, err_len, "mode '%s' is unknown (drive-cycle, driver)", s->mode), -1;
    if (panel_name_index(cycle_builtin_names, s->cycle) < 0)
        return snprintf(err, err_len, "cycle '%s' is not a built-in cycle", s->cycle), -1;
    return 0;
}

static int hev_src_run(void *ctx, const panel_settings_t *s, const sample_sink_t *sink,
                       volatile sig_atomic_t *stop, panel_run_end_t *end, char *err, size_t err_len)
{
    hev_src_t *h = ctx;
    snprintf(end->firmware, sizeof end->firmware, "host simulation (common/hev/vcu)");
    hev_run_config_t cfg;
    hev_run_defaults(&cfg, (vcu_config_t)panel_name_index(hev_configs, s->config));
    hev_run_sync_drivetrain(&cfg);
    cfg.vcu.mode = strcmp(s->mode, "driver") ? VCU_MODE_DRIVE_CYCLE : VCU_MODE_DRIVER;
    cfg.vcu.thermostat.soc_low_ppm = (int32_t)lround(s->soc_low_frac * 1e6);
    cfg.vcu.thermostat.soc_high_ppm = (int32_t)lround(s->soc_high_frac * 1e6);
    cfg.vcu.split.cs_soc_ppm = (int32_t)lround(s->cs_soc_frac * 1e6);
    cycle_data_t cyc;
    drive_cycle_t dial;
    bool have_cycle = false;
    if (cfg.vcu.mode == VCU_MODE_DRIVE_CYCLE) {
        if (cycle_load(s->cycle, &cyc, err, err_len))
            return -1;
        have_cycle = true;
        drive_cycle_scale_to_max(&cyc.cycle, mps_from_mph((float)HEV_CYCLE_MAX_MPH));
        cfg.cycle = &cyc.cycle;
    } else {
        __atomic_store_n(&h->dial_ppm, 0, __ATOMIC_RELAXED);
        drive_cycle_init_reader(&dial, dial_read, h, 2, HEV_DIAL_RUN_S);
        cfg.dial = &dial;
    }
    int rc = 0;
    if (vcu_validate(&cfg.vcu) != CORE_OK) {
        snprintf(err, err_len,
                 "the VCU parameters are inconsistent (check the SOC window and CS level)");
        rc = -1;
    } else {
        hev_step_ctx_t c = {.sink = sink, .stop = stop};
        panel_pace_init(&c.pace, s->time_scale);
        hev_run_summary_t sum;
        rc = hev_run(&cfg, on_step, &c, &sum, err, err_len);
        snprintf(end->end, sizeof end->end, "%s", rc ? "error" : *stop ? "stopped" : "done");
        if (rc == 0)
            snprintf(end->detail, sizeof end->detail,
                     "t = %.2f s, SOC %.3f -> %.3f, fuel %.2f g; %llu of %llu "
                     "steps woke 10 ms late or more",
                     c.last_t_s, sum.soc_start, sum.soc_end, sum.fuel_g,
                     (unsigned long long)c.pace.late, (unsigned long long)c.pace.waits);
    }
    if (have_cycle)
        cycle_free(&cyc);
    return rc;
}

static void hev_dial(void *ctx, double value)
{
    hev_src_t *h = ctx;
    double v = value < 0.0 ? 0.0 : value > 1.0 ? 1.0 : value;
    __atomic_store_n(&h->dial_ppm, (int)lround(v * 1e6), __ATOMIC_RELAXED);
}

static void hev_destroy(void *ctx)
{
    free(ctx);
}

int panel_src_hev_open(panel_source_t *out, char *err, size_t err_len)
{
    hev_src_t *h = calloc(1, sizeof *h);
    if (!h)
        return snprintf(err, err_len, "sim:hev: out of memory"), -1;
    vcu_params_t v;
    vcu_defaults(&v, VCU_CONFIG_SERIES);
    *out = (panel_source_t){.ctx = h,
                            .kind = SAMPLE_HEV,
                            .caps = {.configs = hev_configs,
                                     .modes = hev_modes,
                                     .cycles = cycle_builtin_names,
                                     .soc_window = true,
                                     .cs_level = true,
                                     .time_scale = true,
                                     .dial_label = "dial (speed)",
                                     .dial_min = 0.0,
                                     .dial_max = 1.0,
                                     .dial_full_scale = v.dial_max_speed_mps,
                                     .dial_unit = "m/s"},
                            .check = hev_check,
                            .run = hev_src_run,
                            .dial = hev_dial,
                            .destroy = hev_destroy};
    panel_settings_t *d = &out->defaults;
    snprintf(d->config, sizeof d->config, "series");
    snprintf(d->mode, sizeof d->mode, "drive-cycle");
    snprintf(d->cycle, sizeof d->cycle, "udds");
    d->soc_low_frac = v.thermostat.soc_low_ppm * 1e-6;
    d->soc_high_frac = v.thermostat.soc_high_ppm * 1e-6;
    d->cs_soc_frac = v.split.cs_soc_ppm * 1e-6;
    d->time_scale = 1.0;
    return 0;
}
