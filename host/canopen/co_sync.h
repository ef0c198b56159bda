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
#include "host/files/hil_limits_file.h"
#include "host/util/json_out.h"
#include "sim/bench/bench_plant.h"

#define CO_SYNC_OVERRUNS_TRIP 5u /* consecutive overruns that end the run (health guard) */
/* Error codes of the health guard's own trips (CiA 301: 0x6000 device software, 0x6100
 * internal software). */
#define CO_SYNC_FAULT_OVERRUNS 0x6000u
#define CO_SYNC_FAULT_TRACE_MISS 0x6100u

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
    /* real time: the synchronous window after each SYNC (bind: half a period): the loop waits
     * for the TPDOs this long, and the drives discard TPDOs received after it */
    uint32_t window_us;
    /* health guard on the trace: the sample ring's drop count (written by the tick itself, so
     * read there without a race), or NULL; more samples lost than trace_miss_max trips */
    const uint64_t *trace_dropped;
    uint64_t trace_miss_max;
} co_sync_t;

/* Binds the clock; ticks = the most ticks to measure. -1 when out of memory (set-up time). */
int co_sync_bind(co_sync_t *s, co_master_t *m, cia402_drive_t *dm, cia402_drive_t *dyno,
                 co_source_t *src, co_sim_drives_t *sim, uint32_t period_us, bool realtime,
                 size_t ticks, bench_clock_t *out);
void co_sync_free(co_sync_t *s);

/* The bench file's limits on both drives and the guard (docs/hil.md "Safety"): each drive's
 * commanded torque clamped to its [pmsm] / [dcm] torque_max_nm, its torque actual tripping beyond
 * that plus torque_trip_margin_pct, its velocity actual beyond speed_max_rpm plus
 * speed_trip_margin_pct; the torque-rate limits; the TPDO timeout in SYNCs; the synchronous
 * window in % of the period; the trace samples that may be lost. */
void co_sync_set_limits(co_sync_t *s, const hil_limits_t *l, const bench_plant_params_t *pp);

/* summary.json's keys of the limits and the guard (inside the "hil" object): the TPDOs received
 * outside the SYNC window, the ticks the torque and torque-rate limits acted, trace samples
 * lost, the limits in force. */
void co_sync_summary(const co_sync_t *s, json_out_t *j);

/* Percentile p (0..100) of the measured lateness (us) or compute time (ns); 0 when none. */
double co_sync_late_percentile_us(const co_sync_t *s, double p);
double co_sync_compute_percentile_ns(const co_sync_t *s, double p);

#endif
