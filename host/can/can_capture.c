/* CAN captures: candump -L .log lines and .pcap records (LINKTYPE_CAN_SOCKETCAN), one write each.
 */
#include "host/can/can_capture.h"

#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

struct can_capture {
    int fd;
    can_capture_format_t format;
    unsigned long count;
    char channel[64];
};

static bool ends_with(const char *s, const char *suffix)
{
    size_t a = strlen(s), b = strlen(suffix);
    return a > b && !strcmp(s + a - b, suffix);
}

int can_capture_format_for(const char *path)
{
    if (ends_with(path, ".pcap"))
        return CAN_CAPTURE_PCAP;
    if (ends_with(path, ".log"))
        return CAN_CAPTURE_LOG;
    return -1;
}

static int write_all(int fd, const void *buf, size_t n)
{
    const char *p = buf;
    while (n) {
        ssize_t w = write(fd, p, n);
        if (w < 0) {
            if (errno == EINTR)
                continue;
            return -1;
        }
        p += w;
        n -= (size_t)w;
    }
    return 0;
}

static void put_le32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v, p[1] = (uint8_t)(v >> 8), p[2] = (uint8_t)(v >> 16),
    p[3] = (uint8_t)(v >> 24);
}

static void put_be32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v >> 24), p[1] = (uint8_t)(v >> 16), p[2] = (uint8_t)(v >> 8),
    p[3] = (uint8_t)v;
}

can_capture_t *can_capture_open(const char *path, const char *channel, char *err, size_t errlen)
{
    int format = can_capture_format_for(path);
    if (format < 0) {
        snprintf(err, errlen, "%s: a capture file ends in .log (candump -L) or .pcap", path);
        return NULL;
    }
    size_t cl = strlen(channel);
    if (cl == 0 || cl >= sizeof((can_capture_t *)0)->channel || strpbrk(channel, " \t\n")) {
        snprintf(err, errlen, "%s: channel name '%.40s' is empty, too long or has spaces", path,
                 channel);
        return NULL;
    }
    can_capture_t *c = calloc(1, sizeof *c);
    if (!c) {
        snprintf(err, errlen, "%s: out of memory", path);
        return NULL;
    }
    c->format = (can_capture_format_t)format;
    memcpy(c->channel, channel, cl + 1);
    c->fd = open(path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (c->fd < 0) {
        snprintf(err, errlen, "%s: cannot write: %s", path, strerror(errno));
        free(c);
        return NULL;
    }
    if (c->format == CAN_CAPTURE_PCAP) {
        uint8_t h[24];
        put_le32(h, 0xa1b2c3d4u);               /* microsecond timestamps, little-endian file */
        h[4] = 2, h[5] = 0, h[6] = 4, h[7] = 0; /* version 2.4 */
        put_le32(h + 8, 0);                     /* thiszone */
        put_le32(h + 12, 0);                    /* sigfigs */
        put_le32(h + 16, 16);                   /* snaplen: one struct can_frame */
        put_le32(h + 20, CAN_PCAP_LINKTYPE_CAN_SOCKETCAN);
        if (write_all(c->fd, h, sizeof h) != 0) {
            snprintf(err, errlen, "%s: cannot write: %s", path, strerror(errno));
            close(c->fd);
            free(c);
            return NULL;
        }
    }
    return c;
}

static int64_t stamp_ns(const can_frame_t *f)
{
    if (f->timestamp_ns > 0)
        return f->timestamp_ns;
    struct timespec now;
    clock_gettime(CLOCK_REALTIME, &now);
    return (int64_t)now.tv_sec * 1000000000 + now.tv_nsec;
}

size_t can_capture_log_line(const can_frame_t *f, const char *channel, char *buf, size_t n)
{
    char text[CAN_FRAME_TEXT_MAX];
    can_frame_format(f, text, sizeof text);
    int64_t ns = stamp_ns(f);
    int k = snprintf(buf, n, "(%lld.%06lld) %s %s", (long long)(ns / 1000000000),
                     (long long)(ns % 1000000000 / 1000), channel, text);
    return k < 0 ? 0 : (size_t)k < n ? (size_t)k : n - 1;
}

int can_capture_write(can_capture_t *c, const can_frame_t *f)
{
    int rc;
    if (c->format == CAN_CAPTURE_LOG) {
        char line[160];
        size_t n = can_capture_log_line(f, c->channel, line, sizeof line - 1);
        line[n++] = '\n';
        rc = write_all(c->fd, line, n);
    } else {
        /* Record header (16 bytes) + struct can_frame with can_id big-endian
         * (LINKTYPE_CAN_SOCKETCAN). */
        uint8_t r[16 + 16] = {0};
        int64_t ns = stamp_ns(f);
        put_le32(r, (uint32_t)(ns / 1000000000));
        put_le32(r + 4, (uint32_t)(ns % 1000000000 / 1000));
        put_le32(r + 8, 16);
        put_le32(r + 12, 16);
        uint32_t id = f->id;
        if (f->error)
            id = (f->id & CAN_FRAME_EXT_ID_MAX) | CAN_FRAME_TEXT_ERR_FLAG;
        else if (f->extended)
            id |= 0x80000000u; /* CAN_EFF_FLAG */
        if (f->rtr)
            id |= 0x40000000u; /* CAN_RTR_FLAG */
        put_be32(r + 16, id);
        unsigned dlc = f->dlc > CAN_FRAME_DLC_MAX ? CAN_FRAME_DLC_MAX : f->dlc;
        r[20] = (uint8_t)dlc;
        if (!f->rtr)
            memcpy(r + 24, f->data, dlc);
        rc = write_all(c->fd, r, sizeof r);
    }
    if (rc == 0)
        c->count++;
    return rc;
}

unsigned long can_capture_count(const can_capture_t *c)
{
    return c->count;
}

int can_capture_close(can_capture_t *c)
{
    if (!c)
        return 0;
    int rc = close(c->fd);
    free(c);
    return rc;
}

int can_capture_parse_log_line(const char *line, can_frame_t *f, char *channel, size_t channel_n,
                               char *err, size_t errlen)
{
    if (line[0] != '(') {
        snprintf(err, errlen, "column 1: a candump -L line starts with '(' and the time");
        return -1;
    }
    const char *p = line + 1;
    long long sec = 0, usec = 0;
    int digits = 0;
    while (*p >= '0' && *p <= '9' && digits < 12)
        sec = sec * 10 + (*p++ - '0'), digits++;
    int frac = 0;
    if (!digits || *p != '.') {
        snprintf(err, errlen, "column %d: want seconds.microseconds", (int)(p - line) + 1);
        return -1;
    }
    p++;
    while (*p >= '0' && *p <= '9' && frac < 6)
        usec = usec * 10 + (*p++ - '0'), frac++;
    if (frac != 6 || *p != ')' || p[1] != ' ') {
        snprintf(err, errlen, "column %d: want six digits of microseconds, ')' and a space",
                 (int)(p - line) + 1);
        return -1;
    }
    p += 2;
    const char *sp = strchr(p, ' ');
    if (!sp || sp == p || (size_t)(sp - p) >= channel_n) {
        snprintf(err, errlen, "column %d: want a channel name and a space", (int)(p - line) + 1);
        return -1;
    }
    memcpy(channel, p, (size_t)(sp - p));
    channel[sp - p] = '\0';
    char ferr[128];
    size_t col = (size_t)(sp + 1 - line);
    char text[64];
    size_t tl = strcspn(sp + 1, "\r\n");
    const char *rest = sp + 1 + tl; /* only a line end may follow the frame */
    if (tl >= sizeof text || (*rest && strcmp(rest, "\n") && strcmp(rest, "\r\n"))) {
        snprintf(err, errlen, "column %zu: frame too long or text after it", col + 1);
        return -1;
    }
    memcpy(text, sp + 1, tl);
    text[tl] = '\0';
    if (can_frame_parse(text, f, ferr, sizeof ferr) != 0) {
        snprintf(err, errlen, "frame at column %zu: %s", col + 1, ferr);
        return -1;
    }
    f->timestamp_ns = (int64_t)(sec * 1000000000LL + usec * 1000LL);
    return 0;
}
