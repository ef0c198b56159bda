/* Start-up configuration of the bench's nodes by SDO: PDO maps, heartbeats, SYNC period. */
#include "host/canopen/co_config.h"

#include <stdio.h>
#include <string.h>

#include "host/canopen/co_pdo_layout.h"
#include "host/canopen/co_sim_cia402.h"

int co_config_pdo_off(co_sdo_client_t *c, uint8_t node, bool tpdo, uint8_t n, char *err,
                      size_t err_len)
{
    uint16_t comm = (uint16_t)((tpdo ? CANOPEN_OBJ_TPDO_COMM : CANOPEN_OBJ_RPDO_COMM) + n - 1u);
    uint32_t cob;
    if (co_sdo_read_u32(c, node, comm, 1, &cob, err, err_len))
        return -1;
    if (cob & CANOPEN_PDO_COB_INVALID)
        return 0;
    return co_sdo_write_u32(c, node, comm, 1, cob | CANOPEN_PDO_COB_INVALID, 4, err, err_len);
}

int co_config_pdo(co_sdo_client_t *c, uint8_t node, bool tpdo, uint8_t n, uint16_t cob,
                  const canopen_pdo_map_t *map, uint8_t tt, char *err, size_t err_len)
{
    uint16_t comm = (uint16_t)((tpdo ? CANOPEN_OBJ_TPDO_COMM : CANOPEN_OBJ_RPDO_COMM) + n - 1u);
    uint16_t mapi = (uint16_t)((tpdo ? CANOPEN_OBJ_TPDO_MAP : CANOPEN_OBJ_RPDO_MAP) + n - 1u);
    if (co_config_pdo_off(c, node, tpdo, n, err, err_len) ||
        co_sdo_write_u32(c, node, mapi, 0, 0, 1, err, err_len))
        return -1;
    for (uint8_t k = 0; k < map->count; k++)
        if (co_sdo_write_u32(c, node, mapi, (uint8_t)(k + 1),
                             canopen_pdo_entry_pack(&map->entry[k]), 4, err, err_len))
            return -1;
    if (co_sdo_write_u32(c, node, mapi, 0, map->count, 1, err, err_len) ||
        co_sdo_write_u32(c, node, comm, 2, tt, 1, err, err_len) ||
        co_sdo_write_u32(c, node, comm, 1, cob | (tpdo ? CANOPEN_PDO_COB_NO_RTR : 0u), 4, err,
                         err_len))
        return -1;
    return 0;
}

static int config_comm(co_sdo_client_t *c, uint8_t node, const co_config_comm_t *comm, char *err,
                       size_t err_len)
{
    return co_sdo_write_u32(c, node, 0x1006, 0, comm->period_us, 4, err, err_len) ||
                   co_sdo_write_u32(c, node, 0x1017, 0, comm->heartbeat_ms, 2, err, err_len) ||
                   co_sdo_write_u32(c, node, 0x1016, 1,
                                    ((uint32_t)comm->master_id << 16) | comm->master_timeout_ms, 4,
                                    err, err_len)
               ? -1
               : 0;
}

/* 0x1000 of the node against its EDS/DCF's (when one is named). */
static int check_device_type(const co_net_node_t *n, uint32_t type, char *err, size_t err_len)
{
    if (n->has_device_type && type != n->device_type) {
        snprintf(err, err_len, "node %u: device type 0x1000 = 0x%08X, but %s says 0x%08X", n->id,
                 type, n->eds, n->device_type);
        return -1;
    }
    return 0;
}

/* One scaling object: the bench file's (or EDS's) value if set, else the node's by SDO. */
static int scale_of(co_sdo_client_t *c, const co_net_node_t *n, uint16_t index, double given,
                    double per_count, const char *key, double *out, char *err, size_t err_len)
{
    if (given > 0.0) {
        *out = given;
        return 0;
    }
    uint32_t v;
    if (co_sdo_read_u32(c, n->id, index, 0, &v, err, err_len)) {
        size_t len = strlen(err);
        snprintf(err + len, err_len - len, " (or set %s in the node's [canopen.*] section)", key);
        return -1;
    }
    if (v == 0) {
        snprintf(err, err_len, "node %u: 0x%04X is 0 (set %s in the bench file)", n->id, index,
                 key);
        return -1;
    }
    *out = (double)v * per_count;
    return 0;
}

int co_config_drive(co_sdo_client_t *c, const co_net_node_t *n, const co_config_comm_t *comm,
                    cia402_scale_t *scale, char *name, size_t name_len, char *err, size_t err_len)
{
    uint8_t node = n->id;
    uint32_t type;
    if (co_sdo_read_u32(c, node, 0x1000, 0, &type, err, err_len))
        return -1;
    if ((type & 0xFFFFu) != 402u) {
        snprintf(err, err_len, "node %u: device type 0x1000 = 0x%08X is not a CiA 402 drive", node,
                 type);
        return -1;
    }
    if (check_device_type(n, type, err, err_len))
        return -1;
    size_t len = 0;
    if (co_sdo_upload(c, node, 0x1008, 0, name, name_len - 1, &len, err, err_len))
        return -1; /* a segmented upload: the name is longer than 4 bytes */
    name[len] = '\0';
    double rated, unit, inc;
    if (scale_of(c, n, 0x6076, n->rated_torque_nm, 1e-3, "rated_torque_nm", &rated, err, err_len) ||
        scale_of(c, n, CO_SIM_OBJ_VELOCITY_UNIT, n->velocity_unit_radps, 1e-6, "velocity_unit_rpm",
                 &unit, err, err_len) ||
        scale_of(c, n, CO_SIM_OBJ_INCREMENTS, n->increments_per_rev, 1.0, "increments_per_rev",
                 &inc, err, err_len))
        return -1;
    scale->rated_torque_nm = (float)rated;
    scale->velocity_unit_radps = (float)unit;
    scale->increments_per_rev = (float)inc;
    if (config_comm(c, node, comm, err, err_len) ||
        co_sdo_write_u32(c, node, 0x6007, 0, CIA402_ABORT_FAULT, 2, err, err_len) ||
        co_sdo_write_u32(c, node, 0x605A, 0, CIA402_QUICK_STOP_RAMP_DISABLE, 2, err, err_len) ||
        co_sdo_write_u32(c, node, 0x6060, 0, CIA402_MODE_CST, 1, err, err_len))
        return -1;
    for (uint8_t k = 1; k <= CO_PDO_DRIVE_RPDOS; k++)
        if (n->rpdo[k - 1].count
                ? co_config_pdo(c, node, false, k, co_net_cob(n, false, k), &n->rpdo[k - 1],
                                CANOPEN_PDO_TT_EVENT, err, err_len)
                : co_config_pdo_off(c, node, false, k, err, err_len))
            return -1;
    for (uint8_t k = 1; k <= CO_PDO_DRIVE_TPDOS; k++)
        if (n->tpdo[k - 1].count
                ? co_config_pdo(c, node, true, k, co_net_cob(n, true, k), &n->tpdo[k - 1],
                                k == CO_PDO_EVENT_TPDO ? CANOPEN_PDO_TT_EVENT : CANOPEN_PDO_TT_SYNC,
                                err, err_len)
                : co_config_pdo_off(c, node, true, k, err, err_len))
            return -1;
    if (co_config_pdo_off(c, node, false, 4, err, err_len) ||
        co_config_pdo_off(c, node, true, 4, err, err_len))
        return -1;
    return 0;
}

int co_config_source(co_sdo_client_t *c, const co_net_node_t *n, const co_config_comm_t *comm,
                     char *err, size_t err_len)
{
    uint32_t type;
    if (n->has_device_type && (co_sdo_read_u32(c, n->id, 0x1000, 0, &type, err, err_len) ||
                               check_device_type(n, type, err, err_len)))
        return -1;
    if (config_comm(c, n->id, comm, err, err_len))
        return -1;
    for (uint8_t k = 1; k <= CO_PDO_SOURCE_TPDOS; k++)
        if (n->tpdo[k - 1].count ? co_config_pdo(c, n->id, true, k, co_net_cob(n, true, k),
                                                 &n->tpdo[k - 1], CANOPEN_PDO_TT_SYNC, err, err_len)
                                 : co_config_pdo_off(c, n->id, true, k, err, err_len))
            return -1;
    return 0;
}
