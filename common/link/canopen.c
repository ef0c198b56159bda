/* CANopen (CiA 301) frame layouts: COB-ids, NMT, SYNC, heartbeat/boot-up and EMCY. */
#include "common/link/canopen.h"

#include <string.h>

void canopen_put_u16(uint8_t *p, uint16_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)(v >> 8);
}

void canopen_put_u32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)((v >> 8) & 0xFFu);
    p[2] = (uint8_t)((v >> 16) & 0xFFu);
    p[3] = (uint8_t)(v >> 24);
}

uint16_t canopen_get_u16(const uint8_t *p)
{
    return (uint16_t)(p[0] | ((uint16_t)p[1] << 8));
}

uint32_t canopen_get_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

static bool node_ok(uint8_t node_id)
{
    return node_id >= 1u && node_id <= CANOPEN_NODE_ID_MAX;
}

uint16_t canopen_cob_tpdo(uint8_t n, uint8_t node_id)
{
    return (uint16_t)(CANOPEN_COB_TPDO1 + 0x100u * (uint16_t)(n - 1u) + node_id);
}

uint16_t canopen_cob_rpdo(uint8_t n, uint8_t node_id)
{
    return (uint16_t)(CANOPEN_COB_RPDO1 + 0x100u * (uint16_t)(n - 1u) + node_id);
}

canopen_cob_t canopen_cob_classify(uint16_t cob_id)
{
    canopen_cob_t c = {.fn = CANOPEN_FN_OTHER, .node_id = 0, .pdo_number = 0};
    uint16_t base = cob_id & 0x780u;
    uint8_t node = (uint8_t)(cob_id & 0x7Fu);
    if (cob_id == CANOPEN_COB_NMT) {
        c.fn = CANOPEN_FN_NMT;
        return c;
    }
    if (cob_id == CANOPEN_COB_SYNC) {
        c.fn = CANOPEN_FN_SYNC;
        return c;
    }
    if (node == 0u || cob_id > 0x77Fu)
        return c;
    c.node_id = node;
    switch (base) {
    case 0x080u:
        c.fn = CANOPEN_FN_EMCY;
        break;
    case 0x180u:
    case 0x280u:
    case 0x380u:
    case 0x480u:
        c.fn = CANOPEN_FN_TPDO;
        c.pdo_number = (uint8_t)((base - 0x180u) / 0x100u + 1u);
        break;
    case 0x200u:
    case 0x300u:
    case 0x400u:
    case 0x500u:
        c.fn = CANOPEN_FN_RPDO;
        c.pdo_number = (uint8_t)((base - 0x200u) / 0x100u + 1u);
        break;
    case 0x580u:
        c.fn = CANOPEN_FN_SDO_TX;
        break;
    case 0x600u:
        c.fn = CANOPEN_FN_SDO_RX;
        break;
    case 0x700u:
        c.fn = CANOPEN_FN_HEARTBEAT;
        break;
    default:
        c.node_id = 0;
        break;
    }
    return c;
}

static bool nmt_cmd_ok(unsigned cs)
{
    return cs == CANOPEN_NMT_START || cs == CANOPEN_NMT_STOP || cs == CANOPEN_NMT_PRE_OPERATIONAL ||
           cs == CANOPEN_NMT_RESET_NODE || cs == CANOPEN_NMT_RESET_COMMUNICATION;
}

int canopen_nmt_encode(canopen_msg_t *m, canopen_nmt_cmd_t cmd, uint8_t node_id)
{
    if (!m || !nmt_cmd_ok((unsigned)cmd) || node_id > CANOPEN_NODE_ID_MAX)
        return CANOPEN_ERR_ARG;
    memset(m, 0, sizeof *m);
    m->cob_id = CANOPEN_COB_NMT;
    m->dlc = 2;
    m->data[0] = (uint8_t)cmd;
    m->data[1] = node_id;
    return CANOPEN_OK;
}

int canopen_nmt_decode(const canopen_msg_t *m, canopen_nmt_cmd_t *cmd, uint8_t *node_id)
{
    if (m->cob_id != CANOPEN_COB_NMT)
        return CANOPEN_ERR_COB_ID;
    if (m->dlc != 2)
        return CANOPEN_ERR_LENGTH;
    if (!nmt_cmd_ok(m->data[0]) || m->data[1] > CANOPEN_NODE_ID_MAX)
        return CANOPEN_ERR_VALUE;
    *cmd = (canopen_nmt_cmd_t)m->data[0];
    *node_id = m->data[1];
    return CANOPEN_OK;
}

static bool nmt_state_ok(unsigned s)
{
    return s == CANOPEN_NMT_STATE_BOOT_UP || s == CANOPEN_NMT_STATE_STOPPED ||
           s == CANOPEN_NMT_STATE_OPERATIONAL || s == CANOPEN_NMT_STATE_PRE_OPERATIONAL;
}

int canopen_heartbeat_encode(canopen_msg_t *m, uint8_t node_id, canopen_nmt_state_t state)
{
    if (!m || !node_ok(node_id) || !nmt_state_ok((unsigned)state))
        return CANOPEN_ERR_ARG;
    memset(m, 0, sizeof *m);
    m->cob_id = (uint16_t)(CANOPEN_COB_HEARTBEAT + node_id);
    m->dlc = 1;
    m->data[0] = (uint8_t)state;
    return CANOPEN_OK;
}

int canopen_heartbeat_decode(const canopen_msg_t *m, uint8_t *node_id, canopen_nmt_state_t *state)
{
    canopen_cob_t c = canopen_cob_classify(m->cob_id);
    if (c.fn != CANOPEN_FN_HEARTBEAT)
        return CANOPEN_ERR_COB_ID;
    if (m->dlc != 1)
        return CANOPEN_ERR_LENGTH;
    if (!nmt_state_ok(m->data[0]))
        return CANOPEN_ERR_VALUE;
    *node_id = c.node_id;
    *state = (canopen_nmt_state_t)m->data[0];
    return CANOPEN_OK;
}

int canopen_sync_encode(canopen_msg_t *m, uint8_t counter)
{
    if (!m || counter > CANOPEN_SYNC_COUNTER_MAX)
        return CANOPEN_ERR_ARG;
    memset(m, 0, sizeof *m);
    m->cob_id = CANOPEN_COB_SYNC;
    m->dlc = counter ? 1u : 0u;
    m->data[0] = counter;
    return CANOPEN_OK;
}

int canopen_sync_decode(const canopen_msg_t *m, uint8_t *counter)
{
    if (m->cob_id != CANOPEN_COB_SYNC)
        return CANOPEN_ERR_COB_ID;
    if (m->dlc > 1)
        return CANOPEN_ERR_LENGTH;
    if (m->dlc == 1 && (m->data[0] == 0u || m->data[0] > CANOPEN_SYNC_COUNTER_MAX))
        return CANOPEN_ERR_VALUE;
    *counter = m->dlc ? m->data[0] : 0u;
    return CANOPEN_OK;
}

int canopen_emcy_encode(canopen_msg_t *m, const canopen_emcy_t *e)
{
    if (!m || !e || !node_ok(e->node_id))
        return CANOPEN_ERR_ARG;
    memset(m, 0, sizeof *m);
    m->cob_id = (uint16_t)(CANOPEN_COB_EMCY + e->node_id);
    m->dlc = 8;
    canopen_put_u16(m->data, e->error_code);
    m->data[2] = e->error_register;
    memcpy(m->data + 3, e->manufacturer, 5);
    return CANOPEN_OK;
}

int canopen_emcy_decode(const canopen_msg_t *m, canopen_emcy_t *e)
{
    canopen_cob_t c = canopen_cob_classify(m->cob_id);
    if (c.fn != CANOPEN_FN_EMCY)
        return CANOPEN_ERR_COB_ID;
    if (m->dlc != 8)
        return CANOPEN_ERR_LENGTH;
    e->node_id = c.node_id;
    e->error_code = canopen_get_u16(m->data);
    e->error_register = m->data[2];
    memcpy(e->manufacturer, m->data + 3, 5);
    return CANOPEN_OK;
}
