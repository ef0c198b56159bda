/* The SYNC producer as the bench loop's clock (host/bench/bench_clock.h): each wait_until(t)
 * takes the TPDOs of the last SYNC... in this order: sleep to the absolute deadline (real time,
 * CLOCK_MONOTONIC, TIMER_ABSTIME) or run the in-process simulated drives (lockstep on mem:),
 * drain the bus, send the SYNC of t, collect the drives' TPDOs for it; the loop then runs the
 * supervisor and the drives send their RPDOs. Measures wake-up lateness, overruns and compute
 * time per tick (decode + supervisor + encode); consecutive overruns trip the health guard. */
#ifndef CO_SYNC_H
#define CO_SYNC_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "host/bench/bench_clock.h"
#include "host/canopen/cia402_drive.h"
#include "host/canopen/co_master.h"
#include "host/canopen/co_sim_drives.h"
#include "host/canopen/co_source.h"

#define CO_SYNC_OVERRUNS_TRIP 5u /* consecutive overruns that end the run (health guard) */

typedef struct {
    co_master_t *m;
    cia402_drive_t *dm, *dyno;
    co_source_t *src;
    co_sim_drives_t *sim; /* lockstep: the in-process simulated drives, else NULL */
    uint32_t period_us;
    bool realtime;
    int64_t start_ns;
    bool started;
    uint64_t syncs;
    /* measurements, one per tick, preallocated (no allocation in the tick) */
    uint32_t *late_us, *compute_ns;
    size_t cap, n;
    int64_t tick_begin_ns, decode_ns;
    uint64_t overruns, overruns_in_row, overruns_in_row_max, tpdo_late;
} co_sync_t;

/* Binds the clock; ticks = the most ticks to measure. -1 when out of memory (set-up time). */
int co_sync_bind(co_sync_t *s, co_master_t *m, cia402_drive_t *dm, cia402_drive_t *dyno,
                 co_source_t *src, co_sim_drives_t *sim, uint32_t period_us, bool realtime,
                 size_t ticks, bench_clock_t *out);
void co_sync_free(co_sync_t *s);

/* Percentile p (0..100) of the measured lateness (us) or compute time (ns); 0 when none. */
double co_sync_late_percentile_us(const co_sync_t *s, double p);
double co_sync_compute_percentile_ns(const co_sync_t *s, double p);

#endif
