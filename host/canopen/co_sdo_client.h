/* SDO client of the master (CiA 301): expedited and segmented transfers, timeout, abort words. */
#ifndef CO_SDO_CLIENT_H
#define CO_SDO_CLIENT_H

#include <stddef.h>
#include <stdint.h>

#include "common/link/canopen.h"
#include "host/can/can_bus.h"

/* Not for the real-time tick: a transfer waits for each answer (start-up configuration). */
typedef struct {
    can_bus_t *bus;
    uint32_t timeout_ms; /* per answer; CiA 301 leaves it to the client: 500 ms default */
    /* In-process lockstep (mem: with the simulated drives in this thread): lets them answer.
     * May be NULL. */
    void (*pump)(void *ctx);
    void *pump_ctx;
    /* Frames received while waiting that are not the awaited answer (boot-ups, heartbeats,
     * EMCYs): handed on, never dropped. May be NULL. */
    void (*other)(void *ctx, const canopen_msg_t *m);
    void *other_ctx;
    uint64_t transfers, aborts, timeouts;
} co_sdo_client_t;

#define CO_SDO_TIMEOUT_MS_DEFAULT 500u

void co_sdo_client_init(co_sdo_client_t *c, can_bus_t *bus);

/* Writes len bytes to node:index:sub (expedited up to 4 bytes, segmented beyond). 0, or -1 with
 * "SDO write 0x6060:00 of node 1: abort 0x06090030 (invalid value for parameter)" or "... no
 * answer in 500 ms" in err. */
int co_sdo_download(co_sdo_client_t *c, uint8_t node, uint16_t index, uint8_t sub, const void *data,
                    size_t len, char *err, size_t err_len);
/* Reads node:index:sub into buf (cap bytes): 0 and *len, or -1 with the message. */
int co_sdo_upload(co_sdo_client_t *c, uint8_t node, uint16_t index, uint8_t sub, void *buf,
                  size_t cap, size_t *len, char *err, size_t err_len);

int co_sdo_write_u32(co_sdo_client_t *c, uint8_t node, uint16_t index, uint8_t sub, uint32_t v,
                     unsigned size, char *err, size_t err_len); /* size 1, 2 or 4 */
int co_sdo_read_u32(co_sdo_client_t *c, uint8_t node, uint16_t index, uint8_t sub, uint32_t *v,
                    char *err, size_t err_len);

#endif
