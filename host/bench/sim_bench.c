/* The simulated bench: plant, drives, the simulated clock and the plant's meter. */
#include "host/bench/sim_bench.h"

#include <stdio.h>
#include <string.h>

static int sim_wait_until(void *ctx, uint64_t t_us, char *err, size_t err_len)
{
    sim_bench_t *sb = ctx;
    /* tick k is at k x period (double), as the plant has always been stepped: t_us / 1e6 moves
     * CVODE's stop times by an ulp, which moves a UDDS run's energies by up to 3e-5 (relative)
     * and its step count by 0.8 % (docs/bench-sim.md) */
    /* NOLINTNEXTLINE(bugprone-integer-division): exact, t_us is a multiple of the period there */
    sunrealtype t_s = t_us % sb->period_us == 0 ? (sunrealtype)(t_us / sb->period_us) * sb->period_s
                                                : (sunrealtype)t_us / 1e6;
    if (t_s > sb->plant.t_s && bench_plant_advance(&sb->plant, t_s, err, err_len))
        return -1;
    sim_drive_watch(&sb->dm_sim, t_us);
    sim_drive_watch(&sb->dyno_sim, t_us);
    return 0;
}

static int sim_idle(void *ctx, char *err, size_t err_len)
{
    (void)ctx;
    (void)err;
    (void)err_len;
    return 0; /* before the run's time starts the plant is at rest: nothing to integrate */
}

static void sim_meter_read(void *ctx, bench_sample_t *s)
{
    sim_bench_t *sb = ctx;
    bench_plant_outputs(&sb->plant, &s->meter);
    s->has_meter = true;
}

int sim_bench_create(sim_bench_t *sb, const bench_plant_params_t *p, uint32_t period_us, char *err,
                     size_t err_len)
{
    memset(sb, 0, sizeof *sb);
    if (period_us == 0) {
        snprintf(err, err_len, "simulated bench: the period must be positive");
        return -1;
    }
    sb->period_us = period_us;
    sb->period_s = (sunrealtype)period_us / 1e6;
    if (bench_plant_create(&sb->plant, p, 0.0, 0.0, err, err_len))
        return -1;
    sim_drive_bind(&sb->dm_sim, &sb->plant, PLANT_DRIVE_DM, &sb->dm);
    sim_drive_bind(&sb->dyno_sim, &sb->plant, PLANT_DRIVE_DYNO, &sb->dyno);
    sb->clock = (bench_clock_t){
        .ctx = sb, .name = "simulated", .wait_until = sim_wait_until, .idle = sim_idle};
    sb->meter = (bench_meter_t){.ctx = sb, .read = sim_meter_read};
    return 0;
}

void sim_bench_destroy(sim_bench_t *sb)
{
    bench_plant_destroy(&sb->plant);
}
