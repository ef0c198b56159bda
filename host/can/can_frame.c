/* A classic CAN frame: validity, the candump/cansend text form (parse and format), equality. */
#include "host/can/can_frame.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static int fail(char *err, size_t n, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int fail(char *err, size_t n, const char *fmt, ...)
{
    if (err && n) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, n, fmt, ap);
        va_end(ap);
    }
    return -1;
}

int can_frame_check(const can_frame_t *f, char *err, size_t errlen)
{
    if (f->dlc > CAN_FRAME_DLC_MAX)
        return fail(err, errlen, "dlc %u is above 8", (unsigned)f->dlc);
    if (f->rtr && f->error)
        return fail(err, errlen, "a frame cannot be a remote request and an error frame");
    uint32_t max = (f->extended || f->error) ? CAN_FRAME_EXT_ID_MAX : CAN_FRAME_STD_ID_MAX;
    if (f->id > max)
        return fail(err, errlen, "%s id 0x%X is above 0x%X",
                    f->error      ? "error-class"
                    : f->extended ? "extended"
                                  : "standard",
                    (unsigned)f->id, (unsigned)max);
    return 0;
}

static int hexval(char c)
{
    if (c >= '0' && c <= '9')
        return c - '0';
    if (c >= 'a' && c <= 'f')
        return c - 'a' + 10;
    if (c >= 'A' && c <= 'F')
        return c - 'A' + 10;
    return -1;
}

/* Printable form of one character for a message. */
static const char *show(char c, char buf[8])
{
    if (c >= 0x21 && c < 0x7F)
        snprintf(buf, 8, "'%c'", c);
    else if (c == ' ')
        snprintf(buf, 8, "a space");
    else
        snprintf(buf, 8, "0x%02X", (unsigned)(unsigned char)c);
    return buf;
}

int can_frame_parse(const char *text, can_frame_t *f, char *err, size_t errlen)
{
    char cb[8];
    memset(f, 0, sizeof *f);
    if (!text || !*text)
        return fail(err, errlen, "empty frame (want ID#DATA, e.g. 123#DEADBEEF)");
    size_t idlen = 0;
    uint32_t id = 0;
    while (text[idlen] && text[idlen] != '#') {
        int v = hexval(text[idlen]);
        if (v < 0)
            return fail(err, errlen, "column %zu: %s is not a hex digit of the id", idlen + 1,
                        show(text[idlen], cb));
        if (idlen == 8)
            return fail(err, errlen, "column 9: id longer than 8 hex digits");
        id = id << 4 | (uint32_t)v;
        idlen++;
    }
    if (text[idlen] != '#')
        return fail(err, errlen, "no '#' after the id (want ID#DATA, e.g. 123#DEADBEEF)");
    if (idlen == 3) {
        f->id = id;
        if (id > CAN_FRAME_STD_ID_MAX)
            return fail(err, errlen, "column 1: standard id %03X is above 7FF", (unsigned)id);
    } else if (idlen == 8) {
        if (id & CAN_FRAME_TEXT_ERR_FLAG) {
            f->error = true;
            f->id = id & CAN_FRAME_EXT_ID_MAX;
            if (id & ~(CAN_FRAME_TEXT_ERR_FLAG | CAN_FRAME_EXT_ID_MAX))
                return fail(err, errlen, "column 1: error-frame id %08X has bits above 3FFFFFFF",
                            (unsigned)id);
        } else {
            f->extended = true;
            f->id = id;
            if (id > CAN_FRAME_EXT_ID_MAX)
                return fail(err, errlen, "column 1: extended id %08X is above 1FFFFFFF",
                            (unsigned)id);
        }
    } else {
        return fail(err, errlen, "column 1: id of %zu hex digits (3 for standard, 8 for extended)",
                    idlen);
    }
    const char *p = text + idlen + 1;
    size_t col = idlen + 2;
    if (*p == 'R' || *p == 'r') {
        if (f->error)
            return fail(err, errlen, "column %zu: an error frame cannot be a remote request", col);
        f->rtr = true;
        p++, col++;
        if (*p) {
            if (*p < '0' || *p > '8')
                return fail(err, errlen, "column %zu: remote-request length %s is not 0..8", col,
                            show(*p, cb));
            f->dlc = (uint8_t)(*p - '0');
            p++, col++;
        }
        if (*p)
            return fail(err, errlen, "column %zu: %s after the remote request", col, show(*p, cb));
        return 0;
    }
    while (*p) {
        if (*p == '.') {
            p++, col++;
            continue;
        }
        int hi = hexval(p[0]);
        if (hi < 0)
            return fail(err, errlen, "column %zu: %s is not a hex digit of the data", col,
                        show(*p, cb));
        if (!p[1])
            return fail(err, errlen, "column %zu: odd number of data digits", col);
        int lo = hexval(p[1]);
        if (lo < 0)
            return fail(err, errlen, "column %zu: %s is not a hex digit of the data", col + 1,
                        show(p[1], cb));
        if (f->dlc == CAN_FRAME_DLC_MAX)
            return fail(err, errlen, "column %zu: more than 8 data bytes", col);
        f->data[f->dlc++] = (uint8_t)(hi << 4 | lo);
        p += 2, col += 2;
    }
    return 0;
}

size_t can_frame_format(const can_frame_t *f, char *buf, size_t n)
{
    static const char hex[] = "0123456789ABCDEF";
    if (n < CAN_FRAME_TEXT_MAX) {
        if (n)
            buf[0] = '\0';
        return 0;
    }
    int k;
    if (f->error)
        k = snprintf(buf, n, "%08X#",
                     (unsigned)((f->id & CAN_FRAME_EXT_ID_MAX) | CAN_FRAME_TEXT_ERR_FLAG));
    else if (f->extended)
        k = snprintf(buf, n, "%08X#", (unsigned)(f->id & CAN_FRAME_EXT_ID_MAX));
    else
        k = snprintf(buf, n, "%03X#", (unsigned)(f->id & CAN_FRAME_STD_ID_MAX));
    size_t len = (size_t)k;
    unsigned dlc = f->dlc > CAN_FRAME_DLC_MAX ? CAN_FRAME_DLC_MAX : f->dlc;
    if (f->rtr) {
        buf[len++] = 'R';
        if (dlc)
            buf[len++] = (char)('0' + dlc);
    } else {
        for (unsigned i = 0; i < dlc; i++) {
            buf[len++] = hex[f->data[i] >> 4];
            buf[len++] = hex[f->data[i] & 15];
        }
    }
    buf[len] = '\0';
    return len;
}

bool can_frame_equal(const can_frame_t *a, const can_frame_t *b)
{
    if (a->id != b->id || a->extended != b->extended || a->rtr != b->rtr || a->error != b->error ||
        a->dlc != b->dlc)
        return false;
    return a->rtr || a->dlc > CAN_FRAME_DLC_MAX || !memcmp(a->data, b->data, a->dlc);
}
