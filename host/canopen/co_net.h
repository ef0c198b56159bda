/* The bench's CANopen network as the bench file sets it: node ids, the master's heartbeat id,
 * the PDO maps of each node, the drives' scaling, and what a node's EDS/DCF says (device type).
 * Both the master (hevlab bench run) and the simulated nodes (hevlab drives sim) are built from
 * it, so they match. Defaults: docs/hil.md "Nodes, PDOs, scaling". */
#ifndef CO_NET_H
#define CO_NET_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "common/link/canopen_pdo.h"
#include "host/canopen/co_eds_read.h"
#include "host/canopen/co_pdo_layout.h"

/* Roles of the PDO numbers (fixed; what they carry is the bench file's):
 *   drive RPDO1 carries the controlword and is sent last (it commits the tick's command),
 *   RPDO2 every tick, RPDO3 on a change of its values and every 10th tick;
 *   drive TPDO1 and TPDO2 every SYNC (TPDO1 marks the SYNC's sample as arrived), TPDO3 on a
 *   change (event-driven); source TPDO1 and TPDO2 every SYNC. A map of 0 entries: PDO off. */
#define CO_NET_PDOS 3u
#define CO_NET_PATH_MAX 512u

typedef enum { CO_NET_DM = 0, CO_NET_DYNO = 1, CO_NET_SOURCE = 2, CO_NET_NODES = 3 } co_net_role_t;

typedef struct {
    uint8_t id;
    canopen_pdo_map_t rpdo[CO_NET_PDOS], tpdo[CO_NET_PDOS];
    /* 11-bit COB-ids of the PDOs; 0 = CiA 301's predefined set for the node id (co_net_cob) */
    uint16_t rpdo_cob[CO_NET_PDOS], tpdo_cob[CO_NET_PDOS];
    /* Drives' scaling; 0 = not set: taken from the EDS/DCF, else read from the node by SDO
     * (0x6076 rated torque in mN m, 0x2101 velocity unit in micro-rad/s, 0x2102 increments). */
    double rated_torque_nm;
    double velocity_unit_radps;
    double increments_per_rev;
    char eds[CO_NET_PATH_MAX]; /* the EDS or DCF named for the node ("" = none) */
    bool dcf;                  /* named by dcf = (its ParameterValues and NodeID apply) */
    bool has_device_type;      /* the EDS/DCF gives 0x1000: the node's must equal it */
    uint32_t device_type;
} co_net_node_t;

typedef struct {
    uint8_t master_id; /* the master's heartbeat id (the nodes consume it) */
    co_net_node_t node[CO_NET_NODES];
} co_net_t;

/* Today's defaults: nodes 1, 2, 3, master 127, the maps of co_pdo_layout, scaling read by SDO. */
void co_net_defaults(co_net_t *n);

/* What a map check needs to know of one object. */
typedef struct {
    bool found;
    unsigned bits; /* numeric size, 0 for strings */
    bool readable, writable, mappable;
} co_net_obj_t;

/* The object as the node's EDS/DCF describes it (e != NULL) or, without a file, as hevlab's
 * simulated node of that role has it (its dictionary is CiA 402's types). */
co_net_obj_t co_net_lookup(const co_eds_t *e, co_net_role_t role, uint16_t index, uint8_t sub);

/* Checks one PDO map of a node: every object exists, is PDO-mappable, readable (TPDO) or
 * writable (RPDO), mapped with its own size, 8 bytes at most; then the objects the role needs
 * are where the roles above want them (co_net_check_roles). 0, or -1 with why (no prefix):
 * "object 0x6071 is not PDO-mappable". */
int co_net_check_map(const co_eds_t *e, co_net_role_t role, bool tpdo, const canopen_pdo_map_t *map,
                     char *why, size_t why_len);
/* The drive needs 0x6040 in RPDO1, 0x6071 and 0x60FF in an RPDO, 0x6041 in TPDO1 and TPDO3
 * (the enable sequence runs between SYNCs on TPDO3), only objects the master fills in its
 * RPDOs (0x6040, 0x6071, 0x60FF, 0x60B2, 0x2100, 0x6060, 0x60E0, 0x60E1), 0x6077 and
 * 0x606C in TPDO1 or TPDO2; an RPDO object at most once; the source 0x2000-0x2004 in its TPDOs.
 * 0, or -1 with why. */
int co_net_check_roles(const co_net_node_t *n, co_net_role_t role, char *why, size_t why_len);

/* The COB-id PDO p (1..CO_NET_PDOS) of the node uses: the bench file's, else the predefined
 * connection set's (RPDO1-3 0x200/0x300/0x400 + id, TPDO1-3 0x180/0x280/0x380 + id). */
uint16_t co_net_cob(const co_net_node_t *n, bool tpdo, unsigned p);

/* A COB-id a bench file may give a PDO: 0x181-0x57F or 0x680-0x6DF (CiA 301 restricts the
 * rest: NMT, SYNC, EMCY, TIME, SDO, heartbeat, LSS). */
bool co_net_cob_allowed(uint32_t cob);

/* No two PDOs in use (mapped) on the network share a COB-id. 0, or -1 with why ("dyno TPDO1
 * 0x182 is also dm RPDO2's"). */
int co_net_check_cobs(const co_net_t *n, char *why, size_t why_len);

/* "dm", "dyno", "source". */
const char *co_net_role_name(co_net_role_t role);

#endif
