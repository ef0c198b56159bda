/* Start-up configuration of the bench's nodes by SDO (CiA 301 7.4.8: disable a PDO, clear its
 * map, write the entries, set the count, the transmission type, enable it), heartbeats, SYNC
 * period, CiA 402 reactions; reads back the scaling the drives report. Not for the tick. */
#ifndef CO_CONFIG_H
#define CO_CONFIG_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "common/link/canopen_pdo.h"
#include "common/link/cia402.h"
#include "host/canopen/co_net.h"
#include "host/canopen/co_sdo_client.h"

typedef struct {
    uint32_t period_us;         /* 0x1006 */
    uint16_t heartbeat_ms;      /* the node's producer time 0x1017 */
    uint8_t master_id;          /* consumed by the node (0x1016:01) */
    uint16_t master_timeout_ms; /* its consumer time */
} co_config_comm_t;

/* Maps one PDO (tpdo or rpdo n = 1..4 of node) and enables it on COB-id cob with transmission
 * type tt. */
int co_config_pdo(co_sdo_client_t *c, uint8_t node, bool tpdo, uint8_t n, uint16_t cob,
                  const canopen_pdo_map_t *map, uint8_t tt, char *err, size_t err_len);
/* Disables PDO n (COB-id bit 31). */
int co_config_pdo_off(co_sdo_client_t *c, uint8_t node, bool tpdo, uint8_t n, char *err,
                      size_t err_len);

/* A CiA 402 drive n (its id, PDO maps, scaling, device type of its EDS/DCF): device type
 * profile 402 checked (and equal to its EDS/DCF's), communication objects, abort connection
 * option 0x6007 = 1 (fault), quick-stop option 0x605A = 2, the PDO maps; *scale is the bench
 * file's (or EDS/DCF's) where given, else read back from 0x6076 (rated torque), 0x2101
 * (velocity unit) and 0x2102 (increments); name from 0x1008 into name. */
int co_config_drive(co_sdo_client_t *c, const co_net_node_t *n, const co_config_comm_t *comm,
                    cia402_scale_t *scale, char *name, size_t name_len, char *err, size_t err_len);
/* The DC source n: device type checked against its EDS/DCF's if one is named, communication
 * objects, its two TPDOs. */
int co_config_source(co_sdo_client_t *c, const co_net_node_t *n, const co_config_comm_t *comm,
                     char *err, size_t err_len);

#endif
