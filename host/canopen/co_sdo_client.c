/* SDO client of the master (CiA 301): expedited and segmented transfers, timeout, abort words. */
#include "host/canopen/co_sdo_client.h"

#include <poll.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "common/link/canopen_sdo.h"
#include "host/can/can_mem.h"
#include "host/canopen/co_frame.h"
#include "host/canopen/co_sdo_abort.h"

void co_sdo_client_init(co_sdo_client_t *c, can_bus_t *bus)
{
    memset(c, 0, sizeof *c);
    c->bus = bus;
    c->timeout_ms = CO_SDO_TIMEOUT_MS_DEFAULT;
}

static int64_t mono_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000 + ts.tv_nsec / 1000000;
}

typedef struct {
    const char *what; /* "write" / "read" */
    uint8_t node;
    uint16_t index;
    uint8_t sub;
} xfer_t;

static int fail(co_sdo_client_t *c, const xfer_t *x, char *err, size_t err_len, const char *fmt,
                uint32_t code)
{
    (void)c;
    char why[160];
    snprintf(why, sizeof why, fmt, (unsigned long)code, co_sdo_abort_text(code));
    snprintf(err, err_len, "SDO %s 0x%04X:%02X of node %u: %s", x->what, x->index, x->sub, x->node,
             why);
    return -1;
}

static int send_abort(co_sdo_client_t *c, const xfer_t *x, uint32_t code)
{
    canopen_sdo_t a = {
        .kind = CANOPEN_SDO_ABORT, .index = x->index, .sub = x->sub, .abort_code = code};
    canopen_msg_t m;
    canopen_sdo_encode(&m, x->node, &a);
    return co_send(c->bus, &m, 0);
}

/* Sends q and waits for the server's answer into *r. 0, or -1 with the message. */
static int exchange(co_sdo_client_t *c, const xfer_t *x, const canopen_sdo_t *q, canopen_sdo_t *r,
                    char *err, size_t err_len)
{
    canopen_msg_t m;
    canopen_sdo_encode(&m, x->node, q);
    if (co_send(c->bus, &m, 0)) {
        snprintf(err, err_len, "SDO %s 0x%04X:%02X of node %u: cannot send (%s)", x->what, x->index,
                 x->sub, x->node, "bus refused the frame");
        return -1;
    }
    int64_t deadline = mono_ms() + c->timeout_ms;
    uint16_t want = (uint16_t)(CANOPEN_COB_SDO_TX + x->node);
    unsigned idle_pumps = 0;
    for (;;) {
        can_frame_t f;
        int rc = can_bus_recv(c->bus, &f);
        if (rc == CAN_BUS_OK) {
            canopen_msg_t in;
            if (co_msg_from_frame(&f, &in))
                continue;
            if (in.cob_id != want) {
                if (c->other)
                    c->other(c->other_ctx, &in);
                continue;
            }
            int d = canopen_sdo_decode(&in, true, r);
            if (d) {
                send_abort(c, x, CANOPEN_SDO_ABORT_COMMAND);
                return fail(c, x, err, err_len, "malformed answer (abort 0x%08lX sent: %s)",
                            CANOPEN_SDO_ABORT_COMMAND);
            }
            if (r->kind == CANOPEN_SDO_ABORT) {
                c->aborts++;
                return fail(c, x, err, err_len, "abort 0x%08lX (%s)", r->abort_code);
            }
            return 0;
        }
        if (rc != CAN_BUS_AGAIN) {
            snprintf(err, err_len, "SDO %s 0x%04X:%02X of node %u: %s", x->what, x->index, x->sub,
                     x->node, can_bus_strerror(rc));
            return -1;
        }
        int64_t left = deadline - mono_ms();
        /* in-process: the simulated nodes answer when pumped; an absent node never does */
        if (c->pump) {
            c->pump(c->pump_ctx);
            if (can_mem_pending(c->bus))
                idle_pumps = 0;
            else if (++idle_pumps > 3)
                left = 0;
        }
        if (left <= 0) {
            c->timeouts++;
            send_abort(c, x, CANOPEN_SDO_ABORT_TIMEOUT);
            snprintf(err, err_len,
                     "SDO %s 0x%04X:%02X of node %u: no answer in %u ms (abort "
                     "0x%08X sent: %s)",
                     x->what, x->index, x->sub, x->node, c->timeout_ms, CANOPEN_SDO_ABORT_TIMEOUT,
                     co_sdo_abort_text(CANOPEN_SDO_ABORT_TIMEOUT));
            return -1;
        }
        if (!c->pump) {
            struct pollfd p = {.fd = can_bus_fd(c->bus), .events = POLLIN};
            poll(&p, 1, (int)(left > 50 ? 50 : left));
        }
    }
}

static int expect(co_sdo_client_t *c, const xfer_t *x, const canopen_sdo_t *r,
                  canopen_sdo_kind_t kind, char *err, size_t err_len)
{
    if (r->kind == kind)
        return 0;
    send_abort(c, x, CANOPEN_SDO_ABORT_COMMAND);
    return fail(c, x, err, err_len, "unexpected answer (abort 0x%08lX sent: %s)",
                CANOPEN_SDO_ABORT_COMMAND);
}

int co_sdo_download(co_sdo_client_t *c, uint8_t node, uint16_t index, uint8_t sub, const void *data,
                    size_t len, char *err, size_t err_len)
{
    xfer_t x = {"write", node, index, sub};
    const uint8_t *d = data;
    c->transfers++;
    canopen_sdo_t q = {.kind = CANOPEN_SDO_INIT_DOWNLOAD,
                       .index = index,
                       .sub = sub,
                       .size_indicated = true},
                  r;
    if (len >= 1u && len <= 4u) {
        q.expedited = true;
        q.len = (uint8_t)len;
        memcpy(q.data, d, len);
    } else {
        q.size = (uint32_t)len;
    }
    if (exchange(c, &x, &q, &r, err, err_len) ||
        expect(c, &x, &r, CANOPEN_SDO_INIT_DOWNLOAD, err, err_len))
        return -1;
    if (q.expedited)
        return 0;
    bool toggle = false;
    size_t pos = 0;
    do {
        size_t n = len - pos > 7u ? 7u : len - pos;
        canopen_sdo_t s = {.kind = CANOPEN_SDO_DOWNLOAD_SEGMENT,
                           .toggle = toggle,
                           .len = (uint8_t)n,
                           .last = pos + n >= len};
        memcpy(s.data, d + pos, n);
        if (exchange(c, &x, &s, &r, err, err_len) ||
            expect(c, &x, &r, CANOPEN_SDO_DOWNLOAD_SEGMENT, err, err_len))
            return -1;
        if (r.toggle != toggle) {
            send_abort(c, &x, CANOPEN_SDO_ABORT_TOGGLE);
            return fail(c, &x, err, err_len, "abort 0x%08lX sent (%s)", CANOPEN_SDO_ABORT_TOGGLE);
        }
        pos += n;
        toggle = !toggle;
    } while (pos < len);
    return 0;
}

int co_sdo_upload(co_sdo_client_t *c, uint8_t node, uint16_t index, uint8_t sub, void *buf,
                  size_t cap, size_t *len, char *err, size_t err_len)
{
    xfer_t x = {"read", node, index, sub};
    uint8_t *d = buf;
    c->transfers++;
    canopen_sdo_t q = {.kind = CANOPEN_SDO_INIT_UPLOAD, .index = index, .sub = sub}, r;
    if (exchange(c, &x, &q, &r, err, err_len) ||
        expect(c, &x, &r, CANOPEN_SDO_INIT_UPLOAD, err, err_len))
        return -1;
    if (r.expedited) {
        if (r.len > cap) {
            send_abort(c, &x, CANOPEN_SDO_ABORT_OUT_OF_MEMORY);
            return fail(c, &x, err, err_len,
                        "answer too long for the buffer (abort 0x%08lX sent: %s)",
                        CANOPEN_SDO_ABORT_OUT_OF_MEMORY);
        }
        memcpy(d, r.data, r.len);
        *len = r.len;
        return 0;
    }
    if (r.size_indicated && r.size > cap) {
        send_abort(c, &x, CANOPEN_SDO_ABORT_OUT_OF_MEMORY);
        return fail(c, &x, err, err_len, "too long for the buffer (abort 0x%08lX sent: %s)",
                    CANOPEN_SDO_ABORT_OUT_OF_MEMORY);
    }
    bool toggle = false;
    size_t pos = 0;
    for (;;) {
        canopen_sdo_t s = {.kind = CANOPEN_SDO_UPLOAD_SEGMENT, .toggle = toggle};
        if (exchange(c, &x, &s, &r, err, err_len) ||
            expect(c, &x, &r, CANOPEN_SDO_UPLOAD_SEGMENT, err, err_len))
            return -1;
        if (r.toggle != toggle) {
            send_abort(c, &x, CANOPEN_SDO_ABORT_TOGGLE);
            return fail(c, &x, err, err_len, "abort 0x%08lX sent (%s)", CANOPEN_SDO_ABORT_TOGGLE);
        }
        if (pos + r.len > cap) {
            send_abort(c, &x, CANOPEN_SDO_ABORT_OUT_OF_MEMORY);
            return fail(c, &x, err, err_len, "too long for the buffer (abort 0x%08lX sent: %s)",
                        CANOPEN_SDO_ABORT_OUT_OF_MEMORY);
        }
        memcpy(d + pos, r.data, r.len);
        pos += r.len;
        toggle = !toggle;
        if (r.last)
            break;
    }
    *len = pos;
    return 0;
}

int co_sdo_write_u32(co_sdo_client_t *c, uint8_t node, uint16_t index, uint8_t sub, uint32_t v,
                     unsigned size, char *err, size_t err_len)
{
    uint8_t b[4];
    canopen_put_u32(b, v);
    return co_sdo_download(c, node, index, sub, b, size, err, err_len);
}

int co_sdo_read_u32(co_sdo_client_t *c, uint8_t node, uint16_t index, uint8_t sub, uint32_t *v,
                    char *err, size_t err_len)
{
    uint8_t b[4] = {0};
    size_t n = 0;
    if (co_sdo_upload(c, node, index, sub, b, sizeof b, &n, err, err_len))
        return -1;
    *v = canopen_get_u32(b);
    return 0;
}
