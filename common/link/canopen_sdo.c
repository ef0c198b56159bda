/* CANopen SDO frame layouts (CiA 301 7.2.4.3): expedited and segmented download/upload, abort. */
#include "common/link/canopen_sdo.h"

#include <string.h>

static void put_mux(uint8_t *d, const canopen_sdo_t *s)
{
    canopen_put_u16(d + 1, s->index);
    d[3] = s->sub;
}

/* A segment with data (download request ccs 0 or upload response scs 0): t, n, c, 7 bytes. */
static int put_segment(uint8_t *d, const canopen_sdo_t *s)
{
    if (s->len > 7u)
        return CANOPEN_ERR_ARG;
    d[0] = (uint8_t)((s->toggle ? 0x10u : 0x00u) | ((7u - s->len) << 1) | (s->last ? 1u : 0u));
    memcpy(d + 1, s->data, s->len);
    return CANOPEN_OK;
}

int canopen_sdo_encode(canopen_msg_t *m, uint8_t node_id, const canopen_sdo_t *s)
{
    if (!m || !s || node_id < 1u || node_id > CANOPEN_NODE_ID_MAX)
        return CANOPEN_ERR_ARG;
    memset(m, 0, sizeof *m);
    m->cob_id = (uint16_t)((s->from_server ? CANOPEN_COB_SDO_TX : CANOPEN_COB_SDO_RX) + node_id);
    m->dlc = 8;
    uint8_t *d = m->data;
    uint8_t t = s->toggle ? 0x10u : 0x00u;
    switch (s->kind) {
    case CANOPEN_SDO_INIT_DOWNLOAD:
        if (s->from_server) {
            d[0] = 0x60u;
            put_mux(d, s);
            return CANOPEN_OK;
        }
        break; /* the shared initiate layout below (download request / upload response) */
    case CANOPEN_SDO_INIT_UPLOAD:
        if (!s->from_server) {
            d[0] = 0x40u;
            put_mux(d, s);
            return CANOPEN_OK;
        }
        break;
    case CANOPEN_SDO_DOWNLOAD_SEGMENT:
        if (s->from_server) {
            d[0] = (uint8_t)(0x20u | t); /* scs 1: download segment response */
            return CANOPEN_OK;
        }
        return put_segment(d, s); /* ccs 0 */
    case CANOPEN_SDO_UPLOAD_SEGMENT:
        if (!s->from_server) {
            d[0] = (uint8_t)(0x60u | t); /* ccs 3: upload segment request */
            return CANOPEN_OK;
        }
        return put_segment(d, s); /* scs 0 */
    case CANOPEN_SDO_ABORT:
        d[0] = 0x80u;
        put_mux(d, s);
        canopen_put_u32(d + 4, s->abort_code);
        return CANOPEN_OK;
    default:
        return CANOPEN_ERR_ARG;
    }
    /* initiate download request (ccs 1, 0x20) or initiate upload response (scs 2, 0x40) */
    uint8_t cs = s->kind == CANOPEN_SDO_INIT_DOWNLOAD ? 0x20u : 0x40u;
    put_mux(d, s);
    if (s->expedited) {
        if (s->len < 1u || s->len > 4u)
            return CANOPEN_ERR_ARG;
        d[0] = (uint8_t)(cs | ((4u - s->len) << 2) | 0x02u | 0x01u);
        memcpy(d + 4, s->data, s->len);
    } else {
        d[0] = (uint8_t)(cs | (s->size_indicated ? 0x01u : 0x00u));
        if (s->size_indicated)
            canopen_put_u32(d + 4, s->size);
    }
    return CANOPEN_OK;
}

static void get_mux(const uint8_t *d, canopen_sdo_t *s)
{
    s->index = canopen_get_u16(d + 1);
    s->sub = d[3];
}

static void get_segment(const uint8_t *d, canopen_sdo_t *s)
{
    s->toggle = (d[0] & 0x10u) != 0u;
    s->last = (d[0] & 0x01u) != 0u;
    s->len = (uint8_t)(7u - ((d[0] >> 1) & 0x07u));
    memcpy(s->data, d + 1, s->len);
}

static void get_initiate(const uint8_t *d, canopen_sdo_t *s)
{
    get_mux(d, s);
    s->expedited = (d[0] & 0x02u) != 0u;
    s->size_indicated = (d[0] & 0x01u) != 0u;
    if (s->expedited) {
        s->len = s->size_indicated ? (uint8_t)(4u - ((d[0] >> 2) & 0x03u)) : 4u;
        memcpy(s->data, d + 4, s->len);
    } else if (s->size_indicated) {
        s->size = canopen_get_u32(d + 4);
    }
}

int canopen_sdo_decode(const canopen_msg_t *m, bool from_server, canopen_sdo_t *s)
{
    memset(s, 0, sizeof *s);
    canopen_cob_t c = canopen_cob_classify(m->cob_id);
    if (c.fn != (from_server ? CANOPEN_FN_SDO_TX : CANOPEN_FN_SDO_RX))
        return CANOPEN_ERR_COB_ID;
    if (m->dlc != 8)
        return CANOPEN_ERR_LENGTH;
    const uint8_t *d = m->data;
    unsigned cs = d[0] >> 5;
    s->from_server = from_server;
    if (cs == 4u) {
        s->kind = CANOPEN_SDO_ABORT;
        get_mux(d, s);
        s->abort_code = canopen_get_u32(d + 4);
        return CANOPEN_OK;
    }
    if (!from_server) {
        switch (cs) {
        case 0u:
            s->kind = CANOPEN_SDO_DOWNLOAD_SEGMENT;
            get_segment(d, s);
            return CANOPEN_OK;
        case 1u:
            s->kind = CANOPEN_SDO_INIT_DOWNLOAD;
            get_initiate(d, s);
            return CANOPEN_OK;
        case 2u:
            s->kind = CANOPEN_SDO_INIT_UPLOAD;
            get_mux(d, s);
            return CANOPEN_OK;
        case 3u:
            s->kind = CANOPEN_SDO_UPLOAD_SEGMENT;
            s->toggle = (d[0] & 0x10u) != 0u;
            return CANOPEN_OK;
        default:
            return CANOPEN_ERR_VALUE; /* 5, 6: block transfer; 7: undefined */
        }
    }
    switch (cs) {
    case 0u:
        s->kind = CANOPEN_SDO_UPLOAD_SEGMENT;
        get_segment(d, s);
        return CANOPEN_OK;
    case 1u:
        s->kind = CANOPEN_SDO_DOWNLOAD_SEGMENT;
        s->toggle = (d[0] & 0x10u) != 0u;
        return CANOPEN_OK;
    case 2u:
        s->kind = CANOPEN_SDO_INIT_UPLOAD;
        get_initiate(d, s);
        return CANOPEN_OK;
    case 3u:
        s->kind = CANOPEN_SDO_INIT_DOWNLOAD;
        get_mux(d, s);
        return CANOPEN_OK;
    default:
        return CANOPEN_ERR_VALUE;
    }
}
