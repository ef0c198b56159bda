/* The CANopen master of the bench (CiA 301): owns the bus; NMT master, heartbeat producer and
 * consumer, EMCY consumer, boot-up handling, SDO client; dispatches the PDOs to the drives; the
 * health guard that trips the run (EMCY, bus-off, heartbeat loss, boot-up, NMT state). */
#ifndef CO_MASTER_H
#define CO_MASTER_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "common/link/canopen.h"
#include "host/can/can_bus.h"
#include "host/canopen/co_sdo_client.h"

#define CO_MASTER_NODES 4u
#define CO_MASTER_TPDOS 4u /* TPDO1-4 of a node */

/* A node the master watches (a drive, the DC source). */
typedef struct {
    uint8_t id;
    const char *name;
    /* its TPDOs: pdo = 1..CO_MASTER_TPDOS, the one whose COB-id the frame has */
    void (*on_pdo)(void *ctx, unsigned pdo, const canopen_msg_t *m, uint64_t now_us);
    uint16_t tpdo_cob[CO_MASTER_TPDOS]; /* predefined (0x180 + 0x100 (n - 1) + id) unless set */
    void *ctx;
    canopen_nmt_state_t nmt;       /* from its heartbeat */
    bool seen, booted;             /* a heartbeat / a boot-up was received */
    bool operational;              /* its heartbeat said operational since the NMT start */
    uint64_t heartbeat_us;         /* last heartbeat (master time) */
    uint32_t heartbeat_timeout_ms; /* 0 = not consumed */
    uint64_t emcys;
    canopen_emcy_t last_emcy;
} co_master_node_t;

typedef struct {
    can_bus_t *bus;
    uint8_t master_id;            /* its own heartbeat id */
    uint32_t heartbeat_period_ms; /* its own heartbeat (the drives consume it) */
    uint64_t last_heartbeat_us;
    co_sdo_client_t sdo;
    co_master_node_t node[CO_MASTER_NODES];
    unsigned nodes;
    bool running;      /* NMT start sent: the guard is armed */
    uint64_t start_us; /* when the NMT start was sent */
    /* the health guard: the first trip latches (cause in words, an error code for 0x603F) */
    bool tripped;
    uint16_t trip_code;
    uint64_t trip_us;
    char trip_cause[160];
    uint64_t frames_in, frames_out, malformed, error_frames, unknown, send_failures;
    uint64_t bits;   /* nominal bits of every frame seen or sent (bus load) */
    uint64_t now_us; /* the latest time given to poll (SDO waits use it) */
    /* receive time stamp of the frame being dispatched (kernel, CLOCK_REALTIME ns; mem: bench
     * time; 0 = none): the drives' SYNC window */
    int64_t rx_ns;
    int64_t stamp_ns;        /* on sent frames (mem: lockstep: bench time) */
    void (*pump)(void *ctx); /* in-process simulated nodes (lockstep), or NULL */
    void *pump_ctx;
} co_master_t;

void co_master_init(co_master_t *m, can_bus_t *bus, uint8_t master_id);
/* Registers a node, its TPDOs on the predefined COB-ids (cia402_drive_bind and co_source_bind
 * set the bench file's in the slot's tpdo_cob); returns its slot or NULL when full. */
co_master_node_t *
co_master_add_node(co_master_t *m, uint8_t id, const char *name,
                   void (*on_pdo)(void *, unsigned, const canopen_msg_t *, uint64_t), void *ctx);

/* Sends one message (counts failures; never blocks). */
int co_master_send(co_master_t *m, const canopen_msg_t *msg);

/* Start-up: waits up to timeout_ms for every node's boot-up or heartbeat (resetting them with
 * NMT reset communication first), then the caller configures them by SDO. -1 with the missing
 * nodes named. Not for the tick. */
int co_master_boot(co_master_t *m, uint32_t timeout_ms, char *err, size_t err_len);
/* NMT start of every node; arms the guard (heartbeat consumers start at now_us). */
int co_master_start(co_master_t *m, uint64_t now_us);
/* NMT command to one node (0 = all). */
int co_master_nmt(co_master_t *m, canopen_nmt_cmd_t cmd, uint8_t node);

/* Drains the bus: heartbeats, boot-ups, EMCYs, error frames to the guard; PDOs to their nodes.
 * Also sends the master's heartbeat when due and checks the consumer timeouts. Real-time safe. */
void co_master_poll(co_master_t *m, uint64_t now_us);

/* Latches a trip (the first one wins): every drive then reports fault with `code`. */
void co_master_trip(co_master_t *m, uint64_t now_us, uint16_t code, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

#endif
