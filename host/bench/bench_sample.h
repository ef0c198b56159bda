/* One recorded instant of a bench run, and the bench's meter seam (what instruments measure). */
#ifndef BENCH_SAMPLE_H
#define BENCH_SAMPLE_H

#include <stdbool.h>
#include <stdint.h>

#include "host/bench/supervisor.h"
#include "sim/bench/bench_plant.h"

typedef struct {
    uint64_t tick;
    supervisor_sample_t sup;     /* what the tick saw (both drives' feedback) and commanded */
    double friction_j;           /* friction-brake energy so far (<= 0 into the brakes: -W) */
    double speed_mps;            /* the bench's actual speed as vehicle speed: DM speed x r / G */
    bool has_meter;              /* meter below filled by the bench's instruments */
    bench_plant_outputs_t meter; /* DC source meter, currents, energy integrals (sim: the plant) */
} bench_sample_t;

/* The bench's instruments (a power analyser on the DC link, current probes). The simulated
 * bench reads its plant; a bench without instruments passes none. Called from the tick. */
typedef struct {
    void *ctx;
    void (*read)(void *ctx, bench_sample_t *s);
} bench_meter_t;

#endif
