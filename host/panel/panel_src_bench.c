/* Panel source sim:bench: the bench loop against the simulated full-scale bench, paced, the pedal
 * live. */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/bench/bench_loop.h"
#include "host/bench/sim_bench.h"
#include "host/files/cycle_file.h"
#include "host/files/plant_file.h"
#include "host/files/vehicle_file.h"
#include "host/panel/panel_pace.h"
#include "host/panel/panel_source.h"

#define BENCH_PERIOD_US 10000u /* the supervisor's period (10 ms, as bench sim's default) */

static const char *const bench_files[] = {"bench_a", "bench_b", NULL};
static const char *const bench_modes[] = {"drive-cycle", "driver", NULL};

typedef struct {
    int pedal_ppm;       /* the live pedal, -1e6 .. 1e6 (atomic: written by the HTTP thread) */
    float torque_max_nm; /* the pedal at 1 (the DM's peak torque of the run's bench) */
} bench_src_t;

/* Driver seam of driver mode: the pedal from the page, as a torque at the motor shaft. */
static float pedal_demand_nm(void *ctx, float t_s, float dt_s, float speed_mps)
{
    (void)t_s, (void)dt_s, (void)speed_mps;
    const bench_src_t *b = ctx;
    return (float)__atomic_load_n(&b->pedal_ppm, __ATOMIC_RELAXED) * 1e-6f * b->torque_max_nm;
}

static int bench_check(void *ctx, const panel_settings_t *s, char *err, size_t err_len)
{
    (void)ctx;
    if (panel_name_index(bench_files, s->config) < 0)
        return snprintf(err, err_len, "bench '%s' is unknown (bench_a, bench_b)", s->config), -1;
    if (panel_name_index(bench_modes, s->mode) < 0)
        return snprintf(err, err_len, "mode '%s' is unknown (drive-cycle, driver)", s->mode), -1;
    if (panel_name_index(cycle_builtin_names, s->cycle) < 0)
        return snprintf(err, err_len, "cycle '%s' is not a built-in cycle", s->cycle), -1;
    return 0;
}

typedef struct {
    vehicle_params_t v;
    bench_plant_params_t pp;
    cycle_data_t cyc;
    sim_bench_t sb;
    bool have_cycle, have_bench;
} bench_run_t;

static int load(const panel_settings_t *s, bench_run_t *r, char *err, size_t err_len)
{
    char path[PATH_MAX];
    snprintf(path, sizeof path, "%s/vehicles/%s.ini", hevlab_data_dir(), s->config);
    if (vehicle_load(path, &r->v, err, err_len) ||
        plant_file_load(path, &r->v, &r->pp, err, err_len))
        return -1;
    if (cycle_load(s->cycle, &r->cyc, err, err_len))
        return -1;
    r->have_cycle = true;
    if (sim_bench_create(&r->sb, &r->pp, BENCH_PERIOD_US, err, err_len))
        return -1;
    r->have_bench = true;
    return 0;
}

static int bench_src_run(void *ctx, const panel_settings_t *s, const sample_sink_t *sink,
                         volatile sig_atomic_t *stop, panel_run_end_t *end, char *err,
                         size_t err_len)
{
    bench_src_t *b = ctx;
    snprintf(end->firmware, sizeof end->firmware, "host simulation (simulated CiA 402 drives)");
    bench_run_t *r = calloc(1, sizeof *r);
    if (!r)
        return snprintf(err, err_len, "sim:bench: out of memory"), -1;
    int rc = load(s, r, err, err_len);
    if (rc == 0) {
        __atomic_store_n(&b->pedal_ppm, 0, __ATOMIC_RELAXED);
        b->torque_max_nm = r->v.motor_peak_torque_nm;
        driver_if_t pedal = {.ctx = b, .name = "panel pedal", .demand_nm = pedal_demand_nm};
        bool driver = !strcmp(s->mode, "driver");
        supervisor_params_t sp = {.mode = driver ? SUP_MODE_DRIVER : SUP_MODE_DRIVE_CYCLE,
                                  .braking_model = s->braking_model,
                                  .period_us = BENCH_PERIOD_US,
                                  .period_s = BENCH_PERIOD_US * 1e-6f,
                                  .vehicle = &r->v,
                                  .cycle = &r->cyc.cycle,
                                  .driver = pedal,
                                  .dm_torque_max_nm = r->v.motor_peak_torque_nm,
                                  .torque_feedforward = true};
        panel_pace_t pace;
        panel_pace_init(&pace, s->time_scale);
        bench_clock_t clock = panel_pace_bench_clock(&pace, &r->sb.clock);
        bench_loop_config_t lc = {
            .sup = &sp,
            .dm = &r->sb.dm,
            .dyno = &r->sb.dyno,
            .clock = &clock,
            .meter = &r->sb.meter,
            .sink = sink,
            .duration_us = (uint64_t)llround(drive_cycle_duration_s(&r->cyc.cycle) * 1e6),
            .record_every = 1,
            .stop = stop};
        bench_loop_result_t res;
        memset(&res, 0, sizeof res);
        rc = bench_loop_run(&lc, &res, err, err_len);
        const char *names[] = {"done", "fault", "error", "stopped"};
        snprintf(end->end, sizeof end->end, "%s",
                 rc && res.end != BENCH_END_FAULT ? "error" : names[res.end]);
        if (res.end == BENCH_END_FAULT)
            snprintf(end->detail, sizeof end->detail,
                     "%s at t = %.2f s (%s, error code 0x%04x); both drives "
                     "held at 0 N m",
                     sup_status_name(res.status), (double)res.last.sup.t_s,
                     drive_state_name(res.state.fault_drive_state), res.state.fault_code);
        else if (rc == 0)
            snprintf(end->detail, sizeof end->detail,
                     "%.1f s, %llu ticks; %llu woke 10 ms late or more "
                     "(latest %.1f ms)",
                     (double)res.end_t_us * 1e-6, (unsigned long long)res.ticks,
                     (unsigned long long)pace.late, (double)pace.late_max_ns * 1e-6);
        if (res.end == BENCH_END_FAULT)
            rc = 0; /* a fault is a result: its log is kept and the page shows the trip */
    }
    if (r->have_bench)
        sim_bench_destroy(&r->sb);
    if (r->have_cycle)
        cycle_free(&r->cyc);
    free(r);
    return rc;
}

static void bench_pedal(void *ctx, double value)
{
    bench_src_t *b = ctx;
    double v = value < -1.0 ? -1.0 : value > 1.0 ? 1.0 : value;
    __atomic_store_n(&b->pedal_ppm, (int)lround(v * 1e6), __ATOMIC_RELAXED);
}

static void bench_destroy(void *ctx)
{
    free(ctx);
}

int panel_src_bench_open(panel_source_t *out, char *err, size_t err_len)
{
    bench_src_t *b = calloc(1, sizeof *b);
    if (!b)
        return snprintf(err, err_len, "sim:bench: out of memory"), -1;
    *out = (panel_source_t){.ctx = b,
                            .kind = SAMPLE_BENCH,
                            .caps = {.configs = bench_files,
                                     .modes = bench_modes,
                                     .cycles = cycle_builtin_names,
                                     .braking_model = true,
                                     .time_scale = true,
                                     .dial_label = "pedal (DM torque)",
                                     .dial_min = -1.0,
                                     .dial_max = 1.0,
                                     .dial_full_scale = 1.0,
                                     .dial_unit = "of peak torque"},
                            .check = bench_check,
                            .run = bench_src_run,
                            .dial = bench_pedal,
                            .destroy = bench_destroy};
    panel_settings_t *d = &out->defaults;
    snprintf(d->config, sizeof d->config, "bench_a");
    snprintf(d->mode, sizeof d->mode, "drive-cycle");
    snprintf(d->cycle, sizeof d->cycle, "udds");
    d->braking_model = true;
    d->time_scale = 1.0;
    return 0;
}
