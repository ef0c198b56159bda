/* A simulated CANopen slave (CiA 301): object dictionary, SDO server, NMT slave, heartbeat
 * producer and consumer, PDOs as mapped in its dictionary. The application (a CiA 402 drive, the
 * DC source) fills the dictionary on SYNC and acts on received PDOs. */
#ifndef CO_SLAVE_H
#define CO_SLAVE_H

#include <stdbool.h>
#include <stdint.h>

#include "common/link/canopen.h"
#include "common/link/canopen_pdo.h"
#include "host/can/can_bus.h"
#include "host/canopen/co_od.h"
#include "host/canopen/co_sdo_server.h"

#define CO_SLAVE_OD_MAX 160u
#define CO_SLAVE_PDOS 4u /* RPDO1..4, TPDO1..4 */

typedef struct co_slave co_slave_t;

typedef struct {
    void *ctx;
    void (*on_sync)(void *ctx, co_slave_t *s, uint64_t now_us); /* fill the TPDO objects */
    void (*on_rpdo)(void *ctx, co_slave_t *s, uint8_t n, uint64_t now_us); /* RPDO n written */
    /* the master is gone (heartbeat consumer timeout, NMT out of operational): the application
     * applies its abort connection option (CiA 402 0x6007) and sends the EMCY if it reacted */
    void (*on_comm_lost)(void *ctx, co_slave_t *s, uint16_t emcy_code, uint64_t now_us);
} co_slave_app_t;

struct co_slave {
    uint8_t node_id;
    can_bus_t *bus;
    co_od_entry_t entries[CO_SLAVE_OD_MAX];
    co_od_t od;
    co_sdo_server_t sdo;
    canopen_nmt_state_t nmt;
    co_slave_app_t app;
    uint64_t last_heartbeat_tx_us;
    uint64_t master_seen_us; /* last heartbeat of the consumed node */
    bool master_seen;
    bool comm_lost; /* latched until NMT start after a reset */
    uint64_t frames_in, pdos_in, pdos_out, bad_pdos, sdo_requests, syncs;
    int64_t stamp_ns; /* timestamp put on sent frames (mem: lockstep: the plant time) */
};

/* Builds the node's dictionary: the communication objects of CiA 301 (0x1000 device type,
 * 0x1001, 0x1006, 0x1008 name, 0x1016:01 consumer, 0x1017 producer, 0x1018 identity,
 * 0x1400-0x1403/0x1600-0x1603 RPDOs, 0x1800-0x1803/0x1A00-0x1A03 TPDOs, all PDOs disabled,
 * maps empty) then the application's entries. 0, or -1 when they do not fit. */
int co_slave_init(co_slave_t *s, can_bus_t *bus, uint8_t node_id, uint32_t device_type,
                  const char *name, const co_od_entry_t *app_entries, unsigned app_count,
                  const co_slave_app_t *app);

/* Sets a default PDO (enabled, the node's default COB-id, a transmission type, a map; a map of
 * no entries leaves the PDO disabled). */
void co_slave_default_pdo(co_slave_t *s, bool tpdo, uint8_t n, uint8_t transmission,
                          const canopen_pdo_map_t *map);

/* Boot-up: NMT pre-operational and the boot-up message. */
void co_slave_boot(co_slave_t *s, uint64_t now_us);

/* One received message (NMT, SYNC, SDO, RPDO, the consumed heartbeat). */
void co_slave_handle(co_slave_t *s, const canopen_msg_t *m, uint64_t now_us);

/* Timers: heartbeat production (0x1017) and consumption (0x1016). */
void co_slave_tick(co_slave_t *s, uint64_t now_us);

/* Sends an EMCY with the error register 0x1001 (communication bit for 0x81xx codes). */
void co_slave_emcy(co_slave_t *s, uint16_t code, uint64_t now_us);

/* Sends the event-driven TPDOs (transmission type 254/255) now, in operational only: the
 * application calls it when their mapped values changed (a new statusword). */
void co_slave_send_event_tpdos(co_slave_t *s);

/* Numeric object access for the application. */
uint32_t co_slave_get(const co_slave_t *s, uint16_t index, uint8_t sub);
void co_slave_set(co_slave_t *s, uint16_t index, uint8_t sub, uint32_t v);

#endif
