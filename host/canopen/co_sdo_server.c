/* SDO server of a simulated node: expedited and segmented transfers over its object dictionary. */
#include "host/canopen/co_sdo_server.h"

#include <string.h>

#include "common/link/canopen_sdo.h"

void co_sdo_server_init(co_sdo_server_t *s, const co_od_t *od, uint8_t node_id)
{
    memset(s, 0, sizeof *s);
    s->od = od;
    s->node_id = node_id;
}

static bool reply_abort(co_sdo_server_t *s, uint16_t index, uint8_t sub, uint32_t code,
                        canopen_msg_t *reply)
{
    canopen_sdo_t a = {.kind = CANOPEN_SDO_ABORT,
                       .from_server = true,
                       .index = index,
                       .sub = sub,
                       .abort_code = code};
    s->phase = CO_SDO_SRV_IDLE;
    s->aborts_sent++;
    canopen_sdo_encode(reply, s->node_id, &a);
    return true;
}

static bool initiate_download(co_sdo_server_t *s, const canopen_sdo_t *q, canopen_msg_t *reply)
{
    if (q->expedited) {
        uint32_t code = co_od_write(s->od, q->index, q->sub, q->data, q->len);
        if (code)
            return reply_abort(s, q->index, q->sub, code, reply);
    } else {
        if (!co_od_find(s->od, q->index, q->sub))
            return reply_abort(s, q->index, q->sub,
                               co_od_has_index(s->od, q->index) ? CANOPEN_SDO_ABORT_NO_SUB
                                                                : CANOPEN_SDO_ABORT_NO_OBJECT,
                               reply);
        if (q->size_indicated && q->size > sizeof s->buf)
            return reply_abort(s, q->index, q->sub, CANOPEN_SDO_ABORT_TYPE_TOO_HIGH, reply);
        s->phase = CO_SDO_SRV_DOWNLOAD;
        s->index = q->index;
        s->sub = q->sub;
        s->toggle = false;
        s->len = 0;
        s->size = q->size_indicated ? q->size : 0u;
    }
    canopen_sdo_t r = {
        .kind = CANOPEN_SDO_INIT_DOWNLOAD, .from_server = true, .index = q->index, .sub = q->sub};
    canopen_sdo_encode(reply, s->node_id, &r);
    return true;
}

static bool download_segment(co_sdo_server_t *s, const canopen_sdo_t *q, canopen_msg_t *reply)
{
    if (s->phase != CO_SDO_SRV_DOWNLOAD)
        return reply_abort(s, 0, 0, CANOPEN_SDO_ABORT_COMMAND, reply);
    if (q->toggle != s->toggle)
        return reply_abort(s, s->index, s->sub, CANOPEN_SDO_ABORT_TOGGLE, reply);
    if (s->len + q->len > sizeof s->buf)
        return reply_abort(s, s->index, s->sub, CANOPEN_SDO_ABORT_TYPE_TOO_HIGH, reply);
    memcpy(s->buf + s->len, q->data, q->len);
    s->len += q->len;
    canopen_sdo_t r = {
        .kind = CANOPEN_SDO_DOWNLOAD_SEGMENT, .from_server = true, .toggle = s->toggle};
    s->toggle = !s->toggle;
    if (q->last) {
        if (s->size && s->size != s->len)
            return reply_abort(s, s->index, s->sub, CANOPEN_SDO_ABORT_TYPE_LENGTH, reply);
        uint32_t code = co_od_write(s->od, s->index, s->sub, s->buf, s->len);
        if (code)
            return reply_abort(s, s->index, s->sub, code, reply);
        s->phase = CO_SDO_SRV_IDLE;
    }
    canopen_sdo_encode(reply, s->node_id, &r);
    return true;
}

static bool initiate_upload(co_sdo_server_t *s, const canopen_sdo_t *q, canopen_msg_t *reply)
{
    size_t len = 0;
    uint32_t code = co_od_read(s->od, q->index, q->sub, s->buf, sizeof s->buf, &len);
    if (code)
        return reply_abort(s, q->index, q->sub, code, reply);
    canopen_sdo_t r = {.kind = CANOPEN_SDO_INIT_UPLOAD,
                       .from_server = true,
                       .index = q->index,
                       .sub = q->sub,
                       .size_indicated = true};
    if (len >= 1u && len <= 4u) {
        r.expedited = true;
        r.len = (uint8_t)len;
        memcpy(r.data, s->buf, len);
        s->phase = CO_SDO_SRV_IDLE;
    } else {
        r.size = (uint32_t)len;
        s->phase = CO_SDO_SRV_UPLOAD;
        s->index = q->index;
        s->sub = q->sub;
        s->len = (uint32_t)len;
        s->pos = 0;
        s->toggle = false;
    }
    canopen_sdo_encode(reply, s->node_id, &r);
    return true;
}

static bool upload_segment(co_sdo_server_t *s, const canopen_sdo_t *q, canopen_msg_t *reply)
{
    if (s->phase != CO_SDO_SRV_UPLOAD)
        return reply_abort(s, 0, 0, CANOPEN_SDO_ABORT_COMMAND, reply);
    if (q->toggle != s->toggle)
        return reply_abort(s, s->index, s->sub, CANOPEN_SDO_ABORT_TOGGLE, reply);
    uint32_t n = s->len - s->pos > 7u ? 7u : s->len - s->pos;
    canopen_sdo_t r = {.kind = CANOPEN_SDO_UPLOAD_SEGMENT,
                       .from_server = true,
                       .toggle = s->toggle,
                       .len = (uint8_t)n,
                       .last = s->pos + n >= s->len};
    memcpy(r.data, s->buf + s->pos, n);
    s->pos += n;
    s->toggle = !s->toggle;
    if (r.last)
        s->phase = CO_SDO_SRV_IDLE;
    canopen_sdo_encode(reply, s->node_id, &r);
    return true;
}

bool co_sdo_server_handle(co_sdo_server_t *s, const canopen_msg_t *req, canopen_msg_t *reply)
{
    canopen_sdo_t q;
    int rc = canopen_sdo_decode(req, false, &q);
    if (rc == CANOPEN_ERR_COB_ID)
        return false;
    if (rc == CANOPEN_ERR_LENGTH)
        return reply_abort(s, 0, 0, CANOPEN_SDO_ABORT_TYPE_LENGTH, reply);
    if (rc)
        return reply_abort(s, canopen_get_u16(req->data + 1), req->data[3],
                           CANOPEN_SDO_ABORT_COMMAND, reply);
    switch (q.kind) {
    case CANOPEN_SDO_INIT_DOWNLOAD:
        return initiate_download(s, &q, reply);
    case CANOPEN_SDO_DOWNLOAD_SEGMENT:
        return download_segment(s, &q, reply);
    case CANOPEN_SDO_INIT_UPLOAD:
        return initiate_upload(s, &q, reply);
    case CANOPEN_SDO_UPLOAD_SEGMENT:
        return upload_segment(s, &q, reply);
    case CANOPEN_SDO_ABORT:
        s->phase = CO_SDO_SRV_IDLE; /* the client gave up: no answer */
        return false;
    }
    return false;
}
