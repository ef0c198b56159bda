/* The CANopen master of the bench: NMT, heartbeat, EMCY, boot-up, dispatch, health guard. */
#include "host/canopen/co_master.h"

#include <poll.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "host/can/can_error.h"
#include "host/canopen/co_emcy.h"
#include "host/canopen/co_frame.h"

static void other_frame(void *ctx, const canopen_msg_t *msg);

void co_master_init(co_master_t *m, can_bus_t *bus, uint8_t master_id)
{
    memset(m, 0, sizeof *m);
    m->bus = bus;
    m->master_id = master_id;
    m->heartbeat_period_ms = 20;
    co_sdo_client_init(&m->sdo, bus);
    m->sdo.other = other_frame;
    m->sdo.other_ctx = m;
}

co_master_node_t *
co_master_add_node(co_master_t *m, uint8_t id, const char *name,
                   void (*on_pdo)(void *, unsigned, const canopen_msg_t *, uint64_t), void *ctx)
{
    if (m->nodes >= CO_MASTER_NODES)
        return NULL;
    co_master_node_t *n = &m->node[m->nodes++];
    *n = (co_master_node_t){.id = id, .name = name, .on_pdo = on_pdo, .ctx = ctx};
    for (unsigned p = 1; p <= CO_MASTER_TPDOS; p++)
        n->tpdo_cob[p - 1] = canopen_cob_tpdo((uint8_t)p, id);
    return n;
}

int co_master_send(co_master_t *m, const canopen_msg_t *msg)
{
    int rc = co_send(m->bus, msg, m->stamp_ns);
    if (rc) {
        m->send_failures++;
    } else {
        m->frames_out++;
        m->bits += 47u + 8u * msg->dlc; /* nominal, before stuffing */
    }
    return rc;
}

void co_master_trip(co_master_t *m, uint64_t now_us, uint16_t code, const char *fmt, ...)
{
    if (m->tripped)
        return;
    m->tripped = true;
    m->trip_code = code;
    m->trip_us = now_us;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(m->trip_cause, sizeof m->trip_cause, fmt, ap);
    va_end(ap);
}

int co_master_nmt(co_master_t *m, canopen_nmt_cmd_t cmd, uint8_t node)
{
    canopen_msg_t msg;
    if (canopen_nmt_encode(&msg, cmd, node))
        return -1;
    return co_master_send(m, &msg);
}

static co_master_node_t *find(co_master_t *m, uint8_t id)
{
    for (unsigned i = 0; i < m->nodes; i++)
        if (m->node[i].id == id)
            return &m->node[i];
    return NULL;
}

static void dispatch(co_master_t *m, const canopen_msg_t *msg, uint64_t now_us)
{
    /* the nodes' TPDOs first, by the COB-ids they were configured with (the bench file's) */
    for (unsigned i = 0; i < m->nodes; i++)
        for (unsigned p = 1; p <= CO_MASTER_TPDOS; p++)
            if (m->node[i].tpdo_cob[p - 1] == msg->cob_id) {
                if (m->node[i].on_pdo)
                    m->node[i].on_pdo(m->node[i].ctx, p, msg, now_us);
                return;
            }
    canopen_cob_t c = canopen_cob_classify(msg->cob_id);
    co_master_node_t *n = c.node_id ? find(m, c.node_id) : NULL;
    switch (c.fn) {
    case CANOPEN_FN_HEARTBEAT: {
        uint8_t id;
        canopen_nmt_state_t st;
        if (!n)
            return;
        if (canopen_heartbeat_decode(msg, &id, &st)) {
            m->malformed++;
            return;
        }
        n->seen = true;
        n->heartbeat_us = now_us;
        if (st == CANOPEN_NMT_STATE_BOOT_UP) {
            n->booted = true;
            if (m->running)
                co_master_trip(m, now_us, CANOPEN_EMCY_COMMUNICATION,
                               "%s (node %u) booted again during the run (reset or power loss)",
                               n->name, n->id);
        } else if (st == CANOPEN_NMT_STATE_OPERATIONAL) {
            n->operational = true;
        } else if (m->running && n->operational) {
            /* before its first operational heartbeat a node's pre-operational ones may still be
             * in flight after the NMT start (a delaying link): the poll's start window covers it */
            co_master_trip(m, now_us, CANOPEN_EMCY_COMMUNICATION,
                           "%s (node %u) left operational (NMT state 0x%02X)", n->name, n->id, st);
        }
        n->nmt = st;
        return;
    }
    case CANOPEN_FN_EMCY: {
        canopen_emcy_t e;
        if (!n)
            return;
        if (canopen_emcy_decode(msg, &e)) {
            m->malformed++;
            return;
        }
        n->emcys++;
        n->last_emcy = e;
        if (m->running && e.error_code != CANOPEN_EMCY_NO_ERROR) {
            char words[96];
            co_emcy_text(e.error_code, words, sizeof words);
            co_master_trip(m, now_us, e.error_code,
                           "EMCY from %s (node %u): 0x%04X %s, error register 0x%02X", n->name,
                           n->id, e.error_code, words, e.error_register);
        }
        return;
    }
    case CANOPEN_FN_TPDO: /* not on any node's TPDO COB-id: another device's, or moved */
        m->unknown++;
        return;
    case CANOPEN_FN_NMT: {
        /* another NMT master on the bus (or a tool): a stop/reset of our nodes trips the run */
        canopen_nmt_cmd_t cmd;
        uint8_t id;
        if (canopen_nmt_decode(msg, &cmd, &id)) {
            m->malformed++;
            return;
        }
        if (m->running && cmd != CANOPEN_NMT_START)
            co_master_trip(m, now_us, CANOPEN_EMCY_COMMUNICATION,
                           "NMT command 0x%02X to node %u seen on the bus (another master?)",
                           (unsigned)cmd, id);
        return;
    }
    default:
        m->unknown++;
        return;
    }
}

static uint64_t wall_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

static void other_frame(void *ctx, const canopen_msg_t *msg)
{
    co_master_t *m = ctx;
    m->frames_in++;
    m->bits += 47u + 8u * msg->dlc;
    m->rx_ns = 0;
    dispatch(m, msg, m->now_us);
}

int co_master_start(co_master_t *m, uint64_t now_us)
{
    for (unsigned i = 0; i < m->nodes; i++) {
        m->node[i].heartbeat_us = now_us;
        m->node[i].operational = false;
    }
    m->now_us = now_us;
    m->start_us = now_us;
    m->running = true;
    return co_master_nmt(m, CANOPEN_NMT_START, 0);
}

void co_master_poll(co_master_t *m, uint64_t now_us)
{
    can_frame_t f;
    m->now_us = now_us;
    while (can_bus_recv(m->bus, &f) == CAN_BUS_OK) {
        m->frames_in++;
        m->bits += 47u + 8u * f.dlc;
        if (f.error) {
            m->error_frames++;
            can_error_info_t info;
            if (!can_error_decode(&f, &info) && info.bus_off && m->running)
                co_master_trip(m, now_us, CANOPEN_EMCY_BUS_OFF, "CAN bus-off (%s)",
                               can_bus_channel(m->bus));
            continue;
        }
        canopen_msg_t msg;
        if (co_msg_from_frame(&f, &msg)) {
            m->malformed++;
            continue;
        }
        m->rx_ns = f.timestamp_ns;
        dispatch(m, &msg, now_us);
    }
    if (m->heartbeat_period_ms &&
        now_us - m->last_heartbeat_us >= (uint64_t)m->heartbeat_period_ms * 1000u) {
        canopen_msg_t hb;
        canopen_heartbeat_encode(&hb, m->master_id, CANOPEN_NMT_STATE_OPERATIONAL);
        co_master_send(m, &hb);
        m->last_heartbeat_us = now_us;
    }
    if (!m->running)
        return;
    for (unsigned i = 0; i < m->nodes; i++) {
        co_master_node_t *n = &m->node[i];
        if (n->heartbeat_timeout_ms &&
            now_us - n->heartbeat_us > (uint64_t)n->heartbeat_timeout_ms * 1000u)
            co_master_trip(m, now_us, CANOPEN_EMCY_HEARTBEAT,
                           "no heartbeat from %s (node %u) for %u ms", n->name, n->id,
                           n->heartbeat_timeout_ms);
        else if (n->heartbeat_timeout_ms && !n->operational &&
                 now_us - m->start_us > (uint64_t)n->heartbeat_timeout_ms * 1000u)
            co_master_trip(m, now_us, CANOPEN_EMCY_COMMUNICATION,
                           "%s (node %u) not operational %u ms after the NMT start (NMT state "
                           "0x%02X)",
                           n->name, n->id, n->heartbeat_timeout_ms, (unsigned)n->nmt);
    }
}

int co_master_boot(co_master_t *m, uint32_t timeout_ms, char *err, size_t err_len)
{
    for (unsigned i = 0; i < m->nodes; i++)
        m->node[i].seen = m->node[i].booted = false;
    co_master_nmt(m, CANOPEN_NMT_RESET_COMMUNICATION, 0);
    uint64_t t0 = wall_us();
    for (;;) {
        if (m->pump)
            m->pump(m->pump_ctx);
        co_master_poll(m, m->now_us);
        bool all = true;
        for (unsigned i = 0; i < m->nodes; i++)
            all = all && m->node[i].seen;
        if (all)
            return 0;
        if (wall_us() - t0 > (uint64_t)timeout_ms * 1000u || (m->pump && wall_us() - t0 > 200000u))
            break;
        struct pollfd p = {.fd = can_bus_fd(m->bus), .events = POLLIN};
        poll(&p, 1, m->pump ? 1 : 20);
    }
    char missing[160] = "";
    for (unsigned i = 0; i < m->nodes; i++)
        if (!m->node[i].seen) {
            size_t l = strlen(missing);
            snprintf(missing + l, sizeof missing - l, "%s%s (node %u)", l ? ", " : "",
                     m->node[i].name, m->node[i].id);
        }
    snprintf(err, err_len, "no boot-up or heartbeat in %u ms from %s on %s", timeout_ms, missing,
             can_bus_uri(m->bus));
    return -1;
}
