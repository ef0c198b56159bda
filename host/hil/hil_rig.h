/* The CANopen bench of `hevlab bench run` as a bench provider of the session (bench_rig_t):
 * bus, master, the two CiA 402 drives, the DC source as meter, the SYNC clock; optionally the
 * simulated drives in-process (lockstep on mem:). Set-up and teardown only; the tick is theirs. */
#ifndef HIL_RIG_H
#define HIL_RIG_H

#include <signal.h>
#include <stdbool.h>
#include <stdint.h>

#include "host/bench/bench_estop.h"
#include "host/bench/bench_session.h"
#include "host/can/can_bus.h"
#include "host/canopen/cia402_drive.h"
#include "host/canopen/co_master.h"
#include "host/canopen/co_net.h"
#include "host/canopen/co_sim_drives.h"
#include "host/canopen/co_source.h"
#include "host/canopen/co_sync.h"
#include "host/hil/hil_capture.h"

/* The error code of an E-stop trip (CiA 301 EMCY class FFxx: device specific). */
#define HIL_ESTOP_CODE 0xFF00u

typedef struct {
    const char *bus_uri;
    bool sim_drives;              /* --drives sim: the simulated drives in this process (mem:) */
    bool realtime;                /* absolute deadlines; false: lockstep (needs --drives sim) */
    co_sim_drives_opts_t sim;     /* fault injection of the in-process simulated drives */
    uint32_t boot_timeout_ms;     /* how long to wait for the nodes' boot-up (default 3000) */
    uint16_t master_heartbeat_ms; /* the master's heartbeat (default 20) */
    uint16_t master_timeout_ms;   /* the drives' consumer time for it (default 100) */
    uint16_t node_heartbeat_ms;   /* the nodes' heartbeats (default 50) */
    const co_net_t *net; /* node ids, PDO maps, scaling: the bench file's [canopen*] (NULL: the
                          * defaults); the in-process simulated drives get the same */
    hil_limits_t limits; /* the bench file's [hil] section (co_sync_set_limits) */
    const char *capture; /* --capture FILE (.log or .pcap), or NULL */
    /* E-stops, taken at each tick: a signal number set by a handler, the live input's latch */
    volatile sig_atomic_t *signal;
    const bench_estop_t *estop;
} hil_opts_t;

typedef struct {
    hil_opts_t o;
    can_bus_t *bus, *sim_bus;
    co_master_t m;
    cia402_drive_t dm, dyno;
    co_source_t src;
    co_sim_drives_t sim;
    bool have_sim, have_sync;
    co_sync_t sync;
    drive_if_t dm_if, dyno_if;
    bench_meter_t meter;
    bench_clock_t clock, sync_clock; /* the loop's: co_sync's with the E-stops taken */
    hil_capture_t cap;
    bool have_cap;
    bool estopped, finished;
    uint32_t period_us;
    co_net_t net; /* the network the rig was opened with */
    bool sched_fifo, mlocked;
    char names[3][33];
} hil_rig_t;

hil_opts_t hil_opts_default(void);
/* The provider over r (r must outlive the session). */
bench_rig_t hil_rig_bind(hil_rig_t *r, const hil_opts_t *o);

#endif
