/* A simulated CANopen slave (CiA 301): dictionary, SDO server, NMT slave, heartbeat, PDOs. */
#include "host/canopen/co_slave.h"

#include <stdio.h>
#include <string.h>

#include "common/link/canopen_sdo.h"
#include "host/canopen/co_frame.h"

static int add(co_slave_t *s, uint16_t index, uint8_t sub, co_type_t type, co_access_t access,
               const char *name, uint32_t value)
{
    if (s->od.count >= CO_SLAVE_OD_MAX)
        return -1;
    co_od_entry_t *e = &s->entries[s->od.count++];
    *e = (co_od_entry_t){
        .index = index, .sub = sub, .type = type, .access = access, .name = name, .value = value};
    return 0;
}

/* Checks a PDO communication or mapping write (CiA 301 7.4.8: a map is changed while the PDO
 * is disabled and its count is 0). */
static uint32_t on_write(void *ctx, co_od_entry_t *e, uint32_t v)
{
    co_slave_t *s = ctx;
    uint16_t i = e->index;
    bool rmap = i >= CANOPEN_OBJ_RPDO_MAP && i < CANOPEN_OBJ_RPDO_MAP + CO_SLAVE_PDOS;
    bool tmap = i >= CANOPEN_OBJ_TPDO_MAP && i < CANOPEN_OBJ_TPDO_MAP + CO_SLAVE_PDOS;
    if (rmap || tmap) {
        uint16_t comm = (uint16_t)(i - 0x200u);
        if (!(co_od_get(&s->od, comm, 1) & CANOPEN_PDO_COB_INVALID))
            return CANOPEN_SDO_ABORT_DEVICE_STATE;
        if (e->sub == 0) {
            if (v > CANOPEN_PDO_ENTRIES_MAX)
                return CANOPEN_SDO_ABORT_VALUE_TOO_HIGH;
            canopen_pdo_map_t map = {.count = (uint8_t)v};
            for (unsigned k = 0; k < v; k++) {
                if (canopen_pdo_entry_unpack(co_od_get(&s->od, i, (uint8_t)(k + 1)), &map.entry[k]))
                    return CANOPEN_SDO_ABORT_PDO_LENGTH;
                const co_od_entry_t *t = co_od_find(&s->od, map.entry[k].index, map.entry[k].sub);
                if (!t || !t->mappable || co_type_size(t->type) * 8u != map.entry[k].bits)
                    return CANOPEN_SDO_ABORT_NOT_MAPPABLE;
                if (rmap ? t->access == CO_RO || t->access == CO_CONST : t->access == CO_WO)
                    return CANOPEN_SDO_ABORT_NOT_MAPPABLE;
            }
            if (canopen_pdo_map_bytes(&map) < 0)
                return CANOPEN_SDO_ABORT_PDO_LENGTH;
        } else if (co_od_get(&s->od, i, 0) != 0) {
            return CANOPEN_SDO_ABORT_DEVICE_STATE;
        } else if (v) {
            canopen_pdo_entry_t pe;
            if (canopen_pdo_entry_unpack(v, &pe))
                return CANOPEN_SDO_ABORT_PDO_LENGTH;
            const co_od_entry_t *t = co_od_find(&s->od, pe.index, pe.sub);
            if (!t)
                return CANOPEN_SDO_ABORT_NO_OBJECT;
            if (!t->mappable || co_type_size(t->type) * 8u != pe.bits)
                return CANOPEN_SDO_ABORT_NOT_MAPPABLE;
        }
        return 0;
    }
    bool comm = (i >= CANOPEN_OBJ_RPDO_COMM && i < CANOPEN_OBJ_RPDO_COMM + CO_SLAVE_PDOS) ||
                (i >= CANOPEN_OBJ_TPDO_COMM && i < CANOPEN_OBJ_TPDO_COMM + CO_SLAVE_PDOS);
    if (comm && e->sub == 1) {
        /* the COB-id of a valid PDO cannot change; only the valid bit can be set */
        uint32_t old = e->value;
        if (!(old & CANOPEN_PDO_COB_INVALID) && !(v & CANOPEN_PDO_COB_INVALID) &&
            (old & 0x7FFu) != (v & 0x7FFu))
            return CANOPEN_SDO_ABORT_INVALID_VALUE;
        if ((v & 0x7FFu) == 0u || (v & 0x3FFFF800u) != 0u)
            return CANOPEN_SDO_ABORT_INVALID_VALUE; /* 11-bit COB-ids only */
    }
    if (comm && e->sub == 2 && v > 240u && v < 254u)
        return CANOPEN_SDO_ABORT_INVALID_VALUE;
    if (i == 0x1006 && v != 0 && v < 100u)
        return CANOPEN_SDO_ABORT_VALUE_TOO_LOW; /* a SYNC period below 100 us */
    return 0;
}

int co_slave_init(co_slave_t *s, can_bus_t *bus, uint8_t node_id, uint32_t device_type,
                  const char *name, const co_od_entry_t *app_entries, unsigned app_count,
                  const co_slave_app_t *app)
{
    memset(s, 0, sizeof *s);
    s->node_id = node_id;
    s->bus = bus;
    s->app = *app;
    s->od = (co_od_t){.entry = s->entries, .count = 0, .on_write = on_write, .ctx = s};
    int rc = 0;
    rc |= add(s, 0x1000, 0, CO_T_U32, CO_RO, "Device type", device_type);
    rc |= add(s, 0x1001, 0, CO_T_U8, CO_RO, "Error register", 0);
    rc |= add(s, 0x1006, 0, CO_T_U32, CO_RW, "Communication cycle period", 0);
    rc |= add(s, 0x1008, 0, CO_T_STRING, CO_CONST, "Manufacturer device name", 0);
    rc |= add(s, 0x1016, 0, CO_T_U8, CO_RO, "Consumer heartbeat time: entries", 1);
    rc |= add(s, 0x1016, 1, CO_T_U32, CO_RW, "Consumer heartbeat time", 0);
    rc |= add(s, 0x1017, 0, CO_T_U16, CO_RW, "Producer heartbeat time", 0);
    rc |= add(s, 0x1018, 0, CO_T_U8, CO_RO, "Identity object: entries", 4);
    rc |= add(s, 0x1018, 1, CO_T_U32, CO_RO, "Vendor-ID", 0);
    rc |= add(s, 0x1018, 2, CO_T_U32, CO_RO, "Product code", device_type & 0xFFFFu);
    rc |= add(s, 0x1018, 3, CO_T_U32, CO_RO, "Revision number", 0x00010000u);
    rc |= add(s, 0x1018, 4, CO_T_U32, CO_RO, "Serial number", node_id);
    for (uint8_t n = 0; n < CO_SLAVE_PDOS; n++) {
        uint16_t rc_i = (uint16_t)(CANOPEN_OBJ_RPDO_COMM + n),
                 rm_i = (uint16_t)(CANOPEN_OBJ_RPDO_MAP + n);
        uint16_t tc_i = (uint16_t)(CANOPEN_OBJ_TPDO_COMM + n),
                 tm_i = (uint16_t)(CANOPEN_OBJ_TPDO_MAP + n);
        rc |= add(s, rc_i, 0, CO_T_U8, CO_RO, "RPDO communication: entries", 2);
        rc |= add(s, rc_i, 1, CO_T_U32, CO_RW, "RPDO COB-ID",
                  CANOPEN_PDO_COB_INVALID | canopen_cob_rpdo((uint8_t)(n + 1), node_id));
        rc |= add(s, rc_i, 2, CO_T_U8, CO_RW, "RPDO transmission type", CANOPEN_PDO_TT_EVENT);
        rc |= add(s, tc_i, 0, CO_T_U8, CO_RO, "TPDO communication: entries", 2);
        rc |= add(s, tc_i, 1, CO_T_U32, CO_RW, "TPDO COB-ID",
                  CANOPEN_PDO_COB_INVALID | CANOPEN_PDO_COB_NO_RTR |
                      canopen_cob_tpdo((uint8_t)(n + 1), node_id));
        rc |= add(s, tc_i, 2, CO_T_U8, CO_RW, "TPDO transmission type", CANOPEN_PDO_TT_SYNC);
        rc |= add(s, rm_i, 0, CO_T_U8, CO_RW, "RPDO mapping: entries", 0);
        rc |= add(s, tm_i, 0, CO_T_U8, CO_RW, "TPDO mapping: entries", 0);
        for (uint8_t k = 1; k <= CANOPEN_PDO_ENTRIES_MAX; k++) {
            rc |= add(s, rm_i, k, CO_T_U32, CO_RW, "RPDO mapped object", 0);
            rc |= add(s, tm_i, k, CO_T_U32, CO_RW, "TPDO mapped object", 0);
        }
    }
    for (unsigned i = 0; i < app_count && rc == 0; i++) {
        if (s->od.count >= CO_SLAVE_OD_MAX)
            return -1;
        s->entries[s->od.count++] = app_entries[i];
    }
    if (rc)
        return -1;
    co_od_entry_t *nm = co_od_find(&s->od, 0x1008, 0);
    snprintf(nm->str, sizeof nm->str, "%s", name);
    co_sdo_server_init(&s->sdo, &s->od, node_id);
    s->nmt = CANOPEN_NMT_STATE_BOOT_UP;
    return 0;
}

void co_slave_default_pdo(co_slave_t *s, bool tpdo, uint8_t n, uint8_t transmission,
                          const canopen_pdo_map_t *map)
{
    uint16_t comm = (uint16_t)((tpdo ? CANOPEN_OBJ_TPDO_COMM : CANOPEN_OBJ_RPDO_COMM) + n - 1u);
    uint16_t mapi = (uint16_t)((tpdo ? CANOPEN_OBJ_TPDO_MAP : CANOPEN_OBJ_RPDO_MAP) + n - 1u);
    for (uint8_t k = 0; k < map->count; k++)
        co_od_set(&s->od, mapi, (uint8_t)(k + 1), canopen_pdo_entry_pack(&map->entry[k]));
    co_od_set(&s->od, mapi, 0, map->count);
    uint32_t cob = co_od_get(&s->od, comm, 1) & ~CANOPEN_PDO_COB_INVALID;
    co_od_set(&s->od, comm, 1, map->count ? cob : cob | CANOPEN_PDO_COB_INVALID);
    co_od_set(&s->od, comm, 2, transmission);
}

static void send(co_slave_t *s, const canopen_msg_t *m)
{
    co_send(s->bus, m, s->stamp_ns);
}

void co_slave_boot(co_slave_t *s, uint64_t now_us)
{
    canopen_msg_t m;
    s->nmt = CANOPEN_NMT_STATE_PRE_OPERATIONAL;
    s->comm_lost = false;
    s->master_seen = false;
    s->last_heartbeat_tx_us = now_us;
    canopen_heartbeat_encode(&m, s->node_id, CANOPEN_NMT_STATE_BOOT_UP);
    send(s, &m);
}

void co_slave_emcy(co_slave_t *s, uint16_t code, uint64_t now_us)
{
    (void)now_us;
    uint8_t reg = code ? CANOPEN_ERR_REG_GENERIC : 0u;
    if ((code & 0xFF00u) == 0x8100u || (code & 0xFF00u) == 0x8200u)
        reg |= CANOPEN_ERR_REG_COMMUNICATION;
    co_slave_set(s, 0x1001, 0, reg);
    canopen_emcy_t e = {.node_id = s->node_id, .error_code = code, .error_register = reg};
    canopen_msg_t m;
    if (canopen_emcy_encode(&m, &e) != CANOPEN_OK)
        return; /* an invalid node id: nothing to send */
    send(s, &m);
}

static bool pdo_map(const co_slave_t *s, uint16_t map_index, canopen_pdo_map_t *map)
{
    map->count = (uint8_t)co_od_get(&s->od, map_index, 0);
    if (map->count > CANOPEN_PDO_ENTRIES_MAX)
        return false;
    for (uint8_t k = 0; k < map->count; k++)
        if (canopen_pdo_entry_unpack(co_od_get(&s->od, map_index, (uint8_t)(k + 1)),
                                     &map->entry[k]))
            return false;
    return canopen_pdo_map_bytes(map) >= 0;
}

static void send_tpdo(co_slave_t *s, uint8_t n)
{
    uint32_t cob = co_od_get(&s->od, (uint16_t)(CANOPEN_OBJ_TPDO_COMM + n), 1);
    canopen_pdo_map_t map;
    if ((cob & CANOPEN_PDO_COB_INVALID) ||
        !pdo_map(s, (uint16_t)(CANOPEN_OBJ_TPDO_MAP + n), &map) || map.count == 0)
        return;
    uint32_t v[CANOPEN_PDO_ENTRIES_MAX];
    for (uint8_t k = 0; k < map.count; k++)
        v[k] = co_slave_get(s, map.entry[k].index, map.entry[k].sub);
    canopen_msg_t m = {.cob_id = (uint16_t)(cob & 0x7FFu)};
    canopen_pdo_pack(&map, v, &m);
    send(s, &m);
    s->pdos_out++;
}

static void send_tpdos(co_slave_t *s)
{
    for (uint8_t n = 0; n < CO_SLAVE_PDOS; n++) {
        uint32_t tt = co_od_get(&s->od, (uint16_t)(CANOPEN_OBJ_TPDO_COMM + n), 2);
        if (tt >= 1u && tt <= 240u && (s->syncs % tt) == 0u)
            send_tpdo(s, n);
    }
}

void co_slave_send_event_tpdos(co_slave_t *s)
{
    if (s->nmt != CANOPEN_NMT_STATE_OPERATIONAL)
        return;
    for (uint8_t n = 0; n < CO_SLAVE_PDOS; n++) {
        uint32_t tt = co_od_get(&s->od, (uint16_t)(CANOPEN_OBJ_TPDO_COMM + n), 2);
        if (tt == 254u || tt == 255u)
            send_tpdo(s, n);
    }
}

static void on_rpdo(co_slave_t *s, const canopen_msg_t *m, uint64_t now_us)
{
    for (uint8_t n = 0; n < CO_SLAVE_PDOS; n++) {
        uint32_t cob = co_od_get(&s->od, (uint16_t)(CANOPEN_OBJ_RPDO_COMM + n), 1);
        if ((cob & CANOPEN_PDO_COB_INVALID) || (cob & 0x7FFu) != m->cob_id)
            continue;
        canopen_pdo_map_t map;
        uint32_t v[CANOPEN_PDO_ENTRIES_MAX];
        if (!pdo_map(s, (uint16_t)(CANOPEN_OBJ_RPDO_MAP + n), &map) ||
            canopen_pdo_unpack(&map, m, v)) {
            /* CiA 301: a PDO shorter than its mapping is not processed; EMCY 0x8210 */
            s->bad_pdos++;
            co_slave_emcy(s, CANOPEN_EMCY_PDO_LENGTH, now_us);
            return;
        }
        for (uint8_t k = 0; k < map.count; k++)
            co_slave_set(s, map.entry[k].index, map.entry[k].sub, v[k]);
        s->pdos_in++;
        if (s->app.on_rpdo)
            s->app.on_rpdo(s->app.ctx, s, (uint8_t)(n + 1), now_us);
        return;
    }
}

static void comm_lost(co_slave_t *s, uint16_t code, uint64_t now_us)
{
    if (s->comm_lost)
        return;
    s->comm_lost = true; /* the application sends the EMCY when it reacts */
    if (s->app.on_comm_lost)
        s->app.on_comm_lost(s->app.ctx, s, code, now_us);
}

static void on_nmt(co_slave_t *s, const canopen_msg_t *m, uint64_t now_us)
{
    canopen_nmt_cmd_t cmd;
    uint8_t node;
    if (canopen_nmt_decode(m, &cmd, &node) || (node != 0 && node != s->node_id))
        return;
    canopen_nmt_state_t was = s->nmt;
    switch (cmd) {
    case CANOPEN_NMT_START:
        s->nmt = CANOPEN_NMT_STATE_OPERATIONAL;
        s->comm_lost = false;
        break;
    case CANOPEN_NMT_STOP:
        s->nmt = CANOPEN_NMT_STATE_STOPPED;
        break;
    case CANOPEN_NMT_PRE_OPERATIONAL:
        s->nmt = CANOPEN_NMT_STATE_PRE_OPERATIONAL;
        break;
    case CANOPEN_NMT_RESET_NODE:
    case CANOPEN_NMT_RESET_COMMUNICATION:
        /* the application's reaction first (leaving operational), then boot again */
        if (was == CANOPEN_NMT_STATE_OPERATIONAL)
            comm_lost(s, CANOPEN_EMCY_COMMUNICATION, now_us);
        co_slave_boot(s, now_us);
        return;
    }
    if (s->nmt == CANOPEN_NMT_STATE_OPERATIONAL && was != CANOPEN_NMT_STATE_OPERATIONAL) {
        /* entering operational: the event-driven TPDOs go out once with the present values */
        if (s->app.on_sync)
            s->app.on_sync(s->app.ctx, s, now_us);
        co_slave_send_event_tpdos(s);
    }
    /* CiA 402: leaving operational while the power stage is on is a connection loss (0x6007) */
    if (was == CANOPEN_NMT_STATE_OPERATIONAL && s->nmt != CANOPEN_NMT_STATE_OPERATIONAL)
        comm_lost(s, CANOPEN_EMCY_COMMUNICATION, now_us);
}

void co_slave_handle(co_slave_t *s, const canopen_msg_t *m, uint64_t now_us)
{
    s->frames_in++;
    canopen_cob_t c = canopen_cob_classify(m->cob_id);
    switch (c.fn) {
    case CANOPEN_FN_NMT:
        on_nmt(s, m, now_us);
        return;
    case CANOPEN_FN_SYNC: {
        uint8_t ctr;
        if (canopen_sync_decode(m, &ctr) || s->nmt != CANOPEN_NMT_STATE_OPERATIONAL)
            return;
        s->syncs++;
        if (s->app.on_sync)
            s->app.on_sync(s->app.ctx, s, now_us);
        send_tpdos(s);
        return;
    }
    case CANOPEN_FN_SDO_RX: {
        if (c.node_id != s->node_id || s->nmt == CANOPEN_NMT_STATE_STOPPED)
            return;
        canopen_msg_t r;
        s->sdo_requests++;
        if (co_sdo_server_handle(&s->sdo, m, &r))
            send(s, &r);
        return;
    }
    case CANOPEN_FN_HEARTBEAT: {
        uint32_t consumer = co_od_get(&s->od, 0x1016, 1);
        uint8_t node;
        canopen_nmt_state_t st;
        if (consumer && c.node_id == ((consumer >> 16) & 0x7Fu) &&
            !canopen_heartbeat_decode(m, &node, &st)) {
            s->master_seen = true;
            s->master_seen_us = now_us;
        }
        return;
    }
    default:
        break;
    }
    if (s->nmt == CANOPEN_NMT_STATE_OPERATIONAL)
        on_rpdo(s, m, now_us);
}

void co_slave_tick(co_slave_t *s, uint64_t now_us)
{
    uint32_t producer_ms = co_slave_get(s, 0x1017, 0);
    if (producer_ms && s->nmt != CANOPEN_NMT_STATE_BOOT_UP &&
        now_us - s->last_heartbeat_tx_us >= (uint64_t)producer_ms * 1000u) {
        canopen_msg_t m;
        canopen_heartbeat_encode(&m, s->node_id, s->nmt);
        send(s, &m);
        s->last_heartbeat_tx_us = now_us;
    }
    uint32_t consumer = co_slave_get(s, 0x1016, 1);
    uint32_t consumer_ms = consumer & 0xFFFFu;
    /* the consumer starts with the first heartbeat received (CiA 301 7.2.8.3.2.1) */
    if (consumer_ms && s->master_seen && s->nmt == CANOPEN_NMT_STATE_OPERATIONAL &&
        now_us - s->master_seen_us > (uint64_t)consumer_ms * 1000u)
        comm_lost(s, CANOPEN_EMCY_HEARTBEAT, now_us);
}

uint32_t co_slave_get(const co_slave_t *s, uint16_t index, uint8_t sub)
{
    return co_od_get(&s->od, index, sub);
}

void co_slave_set(co_slave_t *s, uint16_t index, uint8_t sub, uint32_t v)
{
    co_od_set(&s->od, index, sub, v);
}
