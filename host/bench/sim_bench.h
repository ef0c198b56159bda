/* The simulated full-scale bench as the loop sees it: two CiA 402 drives, a clock, a meter. */
#ifndef SIM_BENCH_H
#define SIM_BENCH_H

#include <stddef.h>
#include <stdint.h>

#include "host/bench/bench_clock.h"
#include "host/bench/bench_sample.h"
#include "host/bench/drive_if.h"
#include "host/bench/sim_drive.h"
#include "sim/bench/bench_plant.h"

/* The simulated clock advances the plant to each tick's instant (a CVODE stop time) and then
 * runs the drives' own timers; the meter reads the plant's instruments into a sample. */
typedef struct {
    bench_plant_t plant;
    sim_drive_t dm_sim, dyno_sim;
    drive_if_t dm, dyno;
    bench_clock_t clock;
    bench_meter_t meter;
    uint32_t period_us; /* the loop's period: tick k is at k x period_s */
    sunrealtype period_s;
} sim_bench_t;

/* Builds the plant at rest (t = 0) for a loop of the given period and binds the drives, clock and
 * meter over it; sb must not move afterwards. 0, or -1 with a message. */
int sim_bench_create(sim_bench_t *sb, const bench_plant_params_t *p, uint32_t period_us, char *err,
                     size_t err_len);
void sim_bench_destroy(sim_bench_t *sb);

#endif
