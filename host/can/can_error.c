/* CAN error frames decoded per linux/can/error.h: classes from the id, details from the data. */
#include "host/can/can_error.h"

#include <linux/can/error.h>
#include <stdio.h>
#include <string.h>

int can_error_decode(const can_frame_t *f, can_error_info_t *e)
{
    memset(e, 0, sizeof *e);
    if (!f->error)
        return -1;
    uint32_t c = f->id;
    const uint8_t *d = f->data;
    uint8_t n = f->dlc > CAN_FRAME_DLC_MAX ? CAN_FRAME_DLC_MAX : f->dlc;
    uint8_t b[CAN_FRAME_DLC_MAX] = {0};
    memcpy(b, d, n); /* bytes beyond dlc read as 0 ("unspecified") */
    e->tx_timeout = c & CAN_ERR_TX_TIMEOUT;
    e->lost_arbitration = c & CAN_ERR_LOSTARB;
    if (e->lost_arbitration)
        e->lost_arbitration_bit = b[0];
    e->controller = c & CAN_ERR_CRTL;
    if (e->controller) {
        e->rx_overflow = b[1] & CAN_ERR_CRTL_RX_OVERFLOW;
        e->tx_overflow = b[1] & CAN_ERR_CRTL_TX_OVERFLOW;
        e->rx_warning = b[1] & CAN_ERR_CRTL_RX_WARNING;
        e->tx_warning = b[1] & CAN_ERR_CRTL_TX_WARNING;
        e->rx_passive = b[1] & CAN_ERR_CRTL_RX_PASSIVE;
        e->tx_passive = b[1] & CAN_ERR_CRTL_TX_PASSIVE;
        e->back_to_active = b[1] & CAN_ERR_CRTL_ACTIVE;
    }
    e->protocol = c & CAN_ERR_PROT;
    if (e->protocol) {
        e->protocol_type = b[2];
        e->protocol_location = b[3];
    }
    e->transceiver = c & CAN_ERR_TRX;
    if (e->transceiver)
        e->transceiver_status = b[4];
    e->no_ack = c & CAN_ERR_ACK;
    e->bus_off = c & CAN_ERR_BUSOFF;
    e->bus_error = c & CAN_ERR_BUSERROR;
    e->restarted = c & CAN_ERR_RESTARTED;
    e->counters_valid = c & CAN_ERR_CNT;
    if (e->counters_valid) {
        e->tx_errors = b[6];
        e->rx_errors = b[7];
    }
    e->error_passive = e->rx_passive || e->tx_passive;
    return 0;
}

typedef struct {
    char *buf;
    size_t n, len;
    int items;
} text_t;

/* Appends like snprintf: len counts every character, the buffer keeps what fits and a NUL. */
static void put_char(text_t *t, char c)
{
    if (t->len + 1 < t->n) {
        t->buf[t->len] = c;
        t->buf[t->len + 1] = '\0';
    }
    t->len++;
}

static void put(text_t *t, const char *s)
{
    if (t->items++)
        put_char(t, ';'), put_char(t, ' ');
    for (; *s; s++)
        put_char(t, *s);
}

static const char *const prot_types[8] = {"single-bit",   "form",          "stuff",
                                          "dominant-bit", "recessive-bit", "overload",
                                          "active-error", "on-tx"};

size_t can_error_text(const can_frame_t *f, char *buf, size_t n)
{
    if (!n)
        return 0;
    buf[0] = '\0';
    can_error_info_t e;
    if (can_error_decode(f, &e) != 0)
        return (size_t)snprintf(buf, n, "not an error frame");
    text_t t = {buf, n, 0, 0};
    char s[160];
    if (e.bus_off)
        put(&t, "bus-off");
    if (e.error_passive)
        put(&t, "error passive");
    if (e.controller) {
        snprintf(s, sizeof s, "controller:%s%s%s%s%s%s%s%s", e.rx_overflow ? " rx-overflow" : "",
                 e.tx_overflow ? " tx-overflow" : "", e.rx_warning ? " rx-warning" : "",
                 e.tx_warning ? " tx-warning" : "", e.rx_passive ? " rx-error-passive" : "",
                 e.tx_passive ? " tx-error-passive" : "",
                 e.back_to_active ? " back-to-error-active" : "",
                 f->dlc > 1 && f->data[1] ? "" : " unspecified");
        put(&t, s);
    }
    if (e.lost_arbitration) {
        if (e.lost_arbitration_bit)
            snprintf(s, sizeof s, "lost arbitration at bit %u", (unsigned)e.lost_arbitration_bit);
        else
            snprintf(s, sizeof s, "lost arbitration");
        put(&t, s);
    }
    if (e.protocol) {
        int k = snprintf(s, sizeof s, "protocol violation:");
        for (int i = 0; i < 8; i++)
            if (e.protocol_type & (1u << i))
                k += snprintf(s + k, sizeof s - (size_t)k, " %s", prot_types[i]);
        if (!e.protocol_type)
            k += snprintf(s + k, sizeof s - (size_t)k, " unspecified");
        snprintf(s + k, sizeof s - (size_t)k, " (location 0x%02X)", (unsigned)e.protocol_location);
        put(&t, s);
    }
    if (e.transceiver) {
        snprintf(s, sizeof s, "transceiver status 0x%02X", (unsigned)e.transceiver_status);
        put(&t, s);
    }
    if (e.no_ack)
        put(&t, "no ACK on transmission");
    if (e.tx_timeout)
        put(&t, "tx timeout");
    if (e.bus_error)
        put(&t, "bus error");
    if (e.restarted)
        put(&t, "controller restarted");
    if (e.counters_valid) {
        snprintf(s, sizeof s, "tx errors %u, rx errors %u", (unsigned)e.tx_errors,
                 (unsigned)e.rx_errors);
        put(&t, s);
    }
    if (!t.items)
        put(&t, "error frame without a known class");
    return t.len < n ? t.len : n - 1;
}
