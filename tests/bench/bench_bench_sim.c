/* Benchmark of the simulated bench: whole UDDS, full plant (torsional shaft), 10 ms control
 * period; speed ratio to real time, CVODE steps and RHS evaluations per UDDS. Figures go to
 * docs/performance.md by hand. Wall time is reported, never gated; it exits 1 only if a run
 * fails or the deterministic step count per tick regresses beyond 4. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "host/files/cycle_file.h"
#include "host/bench/driver_model.h"
#include "host/files/plant_file.h"
#include "host/bench/bench_loop.h"
#include "host/bench/sim_bench.h"
#include "host/files/vehicle_file.h"

#define REPEATS 3

static double cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int bench_case(const char *name, const char *bench, sup_mode_t mode, bool brake, bool rigid,
                      double period_s)
{
    char err[512];
    vehicle_params_t v;
    bench_plant_params_t pp;
    cycle_data_t c;
    if (vehicle_load(bench, &v, err, sizeof err) ||
        plant_file_load(bench, &v, &pp, err, sizeof err) ||
        cycle_load("udds", &c, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    pp.shaft.rigid = rigid;
    double dur = drive_cycle_duration_s(&c.cycle);
    uint32_t every = period_s >= 0.01 ? 1u : (uint32_t)lround(0.01 / period_s);
    uint32_t period_us = (uint32_t)lround(period_s * 1e6);
    driver_model_t dm;
    driver_if_t drv = {0};
    if (mode == SUP_MODE_DRIVER) {
        driver_model_init(&dm, &v, &c.cycle, 2.0f, v.motor_peak_torque_nm);
        driver_model_bind(&dm, &drv);
    }
    double best_wall = 1e30, best_cpu = 1e30;
    bench_loop_result_t r = {0};
    bench_plant_counts_t counts = {0};
    static sim_bench_t sb;
    for (int k = 0; k < REPEATS; k++) {
        supervisor_params_t sp = {.mode = mode,
                                  .braking_model = brake,
                                  .period_us = period_us,
                                  .period_s = (float)period_s,
                                  .vehicle = &v,
                                  .cycle = &c.cycle,
                                  .driver = drv,
                                  .dm_torque_max_nm = v.motor_peak_torque_nm,
                                  .torque_feedforward = true};
        if (mode == SUP_MODE_DRIVER)
            driver_model_init(&dm, &v, &c.cycle, 2.0f, v.motor_peak_torque_nm);
        if (sim_bench_create(&sb, &pp, period_us, err, sizeof err)) {
            fprintf(stderr, "%s: %s\n", name, err);
            return 1;
        }
        /* the samples go to the statistics only, as in `bench sim --no-plots` without files */
        bench_loop_config_t lc = {.sup = &sp,
                                  .dm = &sb.dm,
                                  .dyno = &sb.dyno,
                                  .clock = &sb.clock,
                                  .meter = &sb.meter,
                                  .duration_us = (uint64_t)llround(dur * 1e6),
                                  .record_every = every};
        double c0 = cpu_s();
        if (bench_loop_run(&lc, &r, err, sizeof err)) {
            fprintf(stderr, "%s: %s\n", name, err);
            return 1;
        }
        double cpu = cpu_s() - c0;
        bench_plant_counts(&sb.plant, &counts);
        sim_bench_destroy(&sb);
        best_wall = fmin(best_wall, r.wall_s);
        best_cpu = fmin(best_cpu, cpu);
    }
    double per_tick = (double)counts.steps / (double)r.ticks;
    printf("%-44s %7.0fx real time (best of %d: wall %.3f s, CPU %.3f s) | CVODE %ld steps, "
           "%ld RHS, %ld Jac, %ld setups, %ld reinit | %.2f steps/tick\n",
           name, dur / best_wall, REPEATS, best_wall, best_cpu, counts.steps, counts.rhs_evals,
           counts.jac_evals, counts.lin_setups, counts.reinits, per_tick);
    cycle_free(&c);
    return per_tick > 4.0 ? 1 : 0;
}

/* A drive that answers instantly: isolates the supervisor's own cost per tick. */
typedef struct {
    float w;
} stub_drive_t;

static drive_err_t st_read(void *ctx, uint64_t now_us, drive_feedback_t *f)
{
    const stub_drive_t *d = ctx;
    *f = (drive_feedback_t){.speed_radps = d->w,
                            .torque_nm = 0.5f * d->w,
                            .state = DRIVE_STATE_ENABLED,
                            .sample_us = now_us};
    return DRIVE_OK;
}

static drive_err_t st_command(void *ctx, uint64_t now_us, const drive_command_t *c)
{
    (void)ctx;
    (void)now_us;
    (void)c;
    return DRIVE_OK;
}

static double mono_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return 1e9 * (double)ts.tv_sec + (double)ts.tv_nsec;
}

static int bench_tick(const char *bench, sup_mode_t mode)
{
    char err[512];
    vehicle_params_t v;
    cycle_data_t c;
    if (vehicle_load(bench, &v, err, sizeof err) || cycle_load("udds", &c, err, sizeof err))
        return 1;
    stub_drive_t stub = {0};
    drive_if_t d = {.ctx = &stub, .name = "stub", .read = st_read, .command = st_command};
    driver_model_t dm;
    driver_model_init(&dm, &v, &c.cycle, 2.0f, v.motor_peak_torque_nm);
    driver_if_t drv;
    driver_model_bind(&dm, &drv);
    supervisor_params_t sp = {.mode = mode,
                              .braking_model = true,
                              .period_us = 10000,
                              .period_s = 0.01f,
                              .vehicle = &v,
                              .cycle = &c.cycle,
                              .driver = drv,
                              .dm_torque_max_nm = 120.0f,
                              .torque_feedforward = true};
    supervisor_state_t st;
    supervisor_init(&st, &sp);
    double worst = 0.0, total = 0.0;
    uint32_t n = 136900;
    for (uint32_t k = 0; k < n; k++) {
        float t = 0.01f * (float)k;
        stub.w = 8.2f * drive_cycle_speed_mps(&c.cycle, t);
        supervisor_sample_t s;
        double t0 = mono_ns();
        supervisor_tick(&st, &sp, &d, &d, (uint64_t)k * 10000u, &s);
        double dt = mono_ns() - t0;
        total += dt;
        worst = dt > worst ? dt : worst;
    }
    printf("supervisor_tick (%s, %s, braking model on): mean %.0f ns, worst %.0f ns over %u "
           "ticks (stub drives)\n",
           bench, mode == SUP_MODE_DRIVER ? "driver mode" : "drive-cycle mode", total / n, worst,
           n);
    cycle_free(&c);
    return 0;
}

int main(void)
{
    int rc = 0;
    printf("simulated bench, whole UDDS (1369 s), one core:\n");
    rc |= bench_case("bench A, drive-cycle, 10 ms, torsional", "bench_a", SUP_MODE_DRIVE_CYCLE,
                     false, false, 0.01);
    rc |= bench_case("bench B, drive-cycle, brake on, 10 ms", "bench_b", SUP_MODE_DRIVE_CYCLE, true,
                     false, 0.01);
    rc |= bench_case("bench B, driver model, brake on, 10 ms", "bench_b", SUP_MODE_DRIVER, true,
                     false, 0.01);
    rc |= bench_case("bench A, drive-cycle, 10 ms, rigid shaft", "bench_a", SUP_MODE_DRIVE_CYCLE,
                     false, true, 0.01);
    rc |= bench_case("bench A, drive-cycle, 1 ms, torsional", "bench_a", SUP_MODE_DRIVE_CYCLE,
                     false, false, 0.001);
    rc |= bench_tick("bench_b", SUP_MODE_DRIVE_CYCLE);
    rc |= bench_tick("bench_b", SUP_MODE_DRIVER);
    return rc;
}
