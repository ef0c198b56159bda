/* The simulated bench on the bus: the PMSM drive and the DC dynamometer drive (CiA 402 nodes)
 * and the DC source node over one shaft plant (host/bench/sim_bench), driven by the bus's SYNC. */
#ifndef CO_SIM_DRIVES_H
#define CO_SIM_DRIVES_H

#include <signal.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "host/bench/sim_bench.h"
#include "host/can/can_bus.h"
#include "host/canopen/co_net.h"
#include "host/canopen/co_delay.h"
#include "host/canopen/co_sim_cia402.h"
#include "host/canopen/co_sim_source.h"

/* Node ids of the bench (project defaults; docs/hil.md; the bench file's [canopen.*] sections
 * may set others: host/canopen/co_net.h). */
#define CO_NODE_DM 1u
#define CO_NODE_DYNO 2u
#define CO_NODE_SOURCE 3u
#define CO_NODE_MASTER 127u /* the master's heartbeat id */
/* Velocity unit of the simulated drives: 0.1 rpm per count; position: 4096 increments/rev. */
#define CO_SIM_VELOCITY_UNIT_RADPS 0.0104719755f
#define CO_SIM_INCREMENTS_PER_REV 4096.0f

typedef struct {
    double drop_fraction; /* fault injection: frames lost on their way in (0..1) */
    uint64_t fault_at_us; /* fault injection: the DM faults at this plant time (0 = never) */
    const co_net_t *net;  /* node ids, PDO maps, scaling of the bench file (NULL = defaults) */
    /* fault injection: every frame held this long (+ a uniform 0..jitter draw) on its way in,
     * in order (host/canopen/co_delay; real time only) */
    uint32_t delay_us, jitter_us;
} co_sim_drives_opts_t;

typedef struct {
    sim_bench_t sb;
    can_bus_t *bus;
    co_sim_cia402_t dm, dyno;
    co_sim_source_t src;
    uint32_t period_us;
    uint64_t t_us; /* plant time */
    co_sim_drives_opts_t opt;
    uint32_t rng;
    co_delay_t delay; /* the frames held by --delay-ms / --jitter-ms */
    bool stamped;     /* mem: frames carry the sender's bench time (lockstep) */
    bool failed;      /* the plant failed: err holds why */
    char err[256];
    uint64_t frames_in, frames_dropped, frames_ignored, syncs;
} co_sim_drives_t;

/* Builds plant, drives and nodes on an open bus (the period is the plant's control grid: one
 * SYNC advances the plant by one period). h must not move. 0, or -1 with a message. */
int co_sim_drives_create(co_sim_drives_t *h, const bench_plant_params_t *pp, uint32_t period_us,
                         can_bus_t *bus, const co_sim_drives_opts_t *opt, char *err,
                         size_t err_len);
void co_sim_drives_destroy(co_sim_drives_t *h);

/* The three boot-up messages (NMT pre-operational). */
void co_sim_drives_boot(co_sim_drives_t *h);

/* Handles every frame waiting on the bus, in order; a SYNC first advances the plant by one
 * period. Lockstep: the master calls it after each frame it sends (in-process, mem:). */
void co_sim_drives_pump(co_sim_drives_t *h);

/* Runs as a process of its own, paced by the bus: frames as they come; when the SYNCs stop for
 * two periods the plant keeps running on the wall clock (the drives' own timeouts then bring
 * them to quick stop). Until *stop. 0, or -1 with a message (the plant failed). */
int co_sim_drives_serve(co_sim_drives_t *h, volatile sig_atomic_t *stop, bool verbose, char *err,
                        size_t err_len);

#endif
