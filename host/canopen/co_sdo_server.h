/* SDO server of a simulated node: expedited and segmented transfers over its object dictionary. */
#ifndef CO_SDO_SERVER_H
#define CO_SDO_SERVER_H

#include <stdbool.h>
#include <stdint.h>

#include "common/link/canopen.h"
#include "host/canopen/co_od.h"

typedef struct {
    const co_od_t *od;
    uint8_t node_id;
    enum { CO_SDO_SRV_IDLE, CO_SDO_SRV_DOWNLOAD, CO_SDO_SRV_UPLOAD } phase;
    uint16_t index;
    uint8_t sub;
    bool toggle;
    uint8_t buf[CO_OD_STRING_MAX];
    uint32_t len, pos, size;
    uint64_t aborts_sent; /* requests answered with an abort (malformed ones included) */
} co_sdo_server_t;

void co_sdo_server_init(co_sdo_server_t *s, const co_od_t *od, uint8_t node_id);

/* Handles a message sent to 0x600 + node: true and *reply (always one) when it answers.
 * Malformed requests are answered with an abort naming why (length, command, toggle). */
bool co_sdo_server_handle(co_sdo_server_t *s, const canopen_msg_t *req, canopen_msg_t *reply);

#endif
