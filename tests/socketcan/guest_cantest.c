/* Guest test program of the qemu SocketCAN suite: hevlab's SocketCAN backend against vcan/vxcan,
 * beside can-utils. */
/*
 * Linked statically (gcc -static) by tests/socketcan/run-in-qemu.sh and run by guest-init.sh
 * inside a stock Debian kernel. Subcommands (each exits 0 when its check holds, 1 with the reason
 * on stderr otherwise):
 *   cantest mklink A B                  make the vxcan pair A/B through rtnetlink
 *   cantest send IFACE FRAME...         send frames written as cansend takes them (123#DEADBEEF)
 *   cantest recv IFACE N [--errors] [--capture FILE] [--ready FILE]
 *                                       receive N frames (30 s at most), print them as candump -L
 *                                       does; --capture writes hevlab's .log capture
 *   cantest overflow IFACE N            flood a reader that does not read; the overflow count
 *   cantest errors IFACE                injected error frames decoded; none without the error mask
 *   cantest stamps IFACE N              kernel receive timestamps present and monotonic
 *   cantest idle IFACE                  a non-blocking receive on an idle bus returns at once
 * HEVLAB_CAN_BACKEND=1 (the runner sets it when host/can/ has the backend): the bus, frame
 * parser/printer and capture are hevlab's; 0: a raw CAN_RAW stand-in of the same shape.
 */
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <net/if.h>
#include <poll.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <linux/can/vxcan.h>
#include <linux/if_link.h>
#include <linux/netlink.h>
#include <linux/rtnetlink.h>

#ifndef HEVLAB_CAN_BACKEND
#define HEVLAB_CAN_BACKEND 0
#endif
#ifndef HEVLAB_CAN_CAPTURE
#define HEVLAB_CAN_CAPTURE 0
#endif

#if HEVLAB_CAN_BACKEND
#include "host/can/can_frame.h"
#endif

/* ---- the seam the checks use: tb_* (bus), tf_* (frame text), tc_* (capture) ----------------- */

/* One received or sent frame, as the checks see it. */
typedef struct {
    struct can_frame cf; /* id with CAN_EFF/RTR/ERR flags, len, data */
    int64_t ts_ns;       /* kernel receive time, CLOCK_REALTIME ns since the epoch; 0 = none */
#if HEVLAB_CAN_BACKEND
    can_frame_t hevlab; /* as hevlab's can_bus_recv returned it */
#endif
} tf_t;

#if HEVLAB_CAN_BACKEND
/* hevlab's CAN seam (host/can/can_bus.h) opened as socketcan:IFACE; frames converted to and from
 * the kernel's struct can_frame only here, so the checks below see exactly what went on the wire.
 */
#include "host/can/can_bus.h"
#include "host/can/can_error.h"
#include "host/can/can_frame.h"

typedef struct {
    can_bus_t *bus;
    char ifname[IFNAMSIZ];
} tb_t;

static int tb_open(tb_t *b, const char *ifname, bool errors, int rcvbuf_bytes)
{
    memset(b, 0, sizeof *b);
    snprintf(b->ifname, sizeof b->ifname, "%s", ifname);
    char uri[64], err[256];
    snprintf(uri, sizeof uri, "socketcan:%s", ifname);
    can_bus_options_t opt = can_bus_options_default();
    opt.error_mask = errors ? CAN_ERR_MASK : 0;
    opt.rcvbuf_bytes = rcvbuf_bytes;
    int rc = can_bus_open(&b->bus, uri, &opt, err, sizeof err);
    if (rc != CAN_BUS_OK) {
        fprintf(stderr, "can_bus_open(%s): %s (%s)\n", uri, err, can_bus_strerror(rc));
        errno = EINVAL;
        return -1;
    }
    return 0;
}

static void tb_close(tb_t *b)
{
    can_bus_close(b->bus);
}

static can_frame_t to_hevlab(const tf_t *t)
{
    can_frame_t f = {0};
    canid_t id = t->cf.can_id;
    f.error = id & CAN_ERR_FLAG;
    f.extended = !f.error && (id & CAN_EFF_FLAG);
    f.rtr = !f.error && (id & CAN_RTR_FLAG);
    f.id = f.error ? id & CAN_ERR_MASK : f.extended ? id & CAN_EFF_MASK : id & CAN_SFF_MASK;
    f.dlc = t->cf.len;
    memcpy(f.data, t->cf.data, sizeof f.data);
    f.timestamp_ns = t->ts_ns;
    return f;
}

static tf_t from_hevlab(const can_frame_t *f)
{
    tf_t t = {.ts_ns = f->timestamp_ns};
    t.cf.can_id = f->id | (f->error ? CAN_ERR_FLAG : 0) | (f->extended ? CAN_EFF_FLAG : 0) |
                  (f->rtr ? CAN_RTR_FLAG : 0);
    t.cf.len = f->dlc;
    if (!f->rtr)
        memcpy(t.cf.data, f->data, sizeof t.cf.data);
    return t;
}

static int tb_send(tb_t *b, const tf_t *t)
{
    can_frame_t f = to_hevlab(t);
    int rc = can_bus_send(b->bus, &f);
    if (rc == CAN_BUS_OK)
        return 0;
    errno = rc == CAN_BUS_AGAIN ? ENOBUFS : rc == CAN_BUS_SYSTEM ? can_bus_errno(b->bus) : EINVAL;
    return -1;
}

/* 1: a frame in *t; 0: none within timeout_ms; -1: error. Polls can_bus_fd as a program would. */
static int tb_recv(tb_t *b, tf_t *t, int timeout_ms)
{
    struct timespec t0;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (;;) {
        can_frame_t f;
        int rc = can_bus_recv(b->bus, &f);
        if (rc == CAN_BUS_OK) {
            *t = from_hevlab(&f);
            t->hevlab = f;
            return 1;
        }
        if (rc != CAN_BUS_AGAIN) {
            errno = can_bus_errno(b->bus);
            return -1;
        }
        struct timespec now;
        clock_gettime(CLOCK_MONOTONIC, &now);
        long spent_ms = (now.tv_sec - t0.tv_sec) * 1000 + (now.tv_nsec - t0.tv_nsec) / 1000000;
        if (spent_ms >= timeout_ms)
            return 0;
        struct pollfd p = {.fd = can_bus_fd(b->bus), .events = POLLIN};
        if (poll(&p, 1, (int)(timeout_ms - spent_ms)) < 0)
            return -1;
    }
}

static uint64_t tb_overflows(const tb_t *b)
{
    can_stats_t s;
    can_bus_stats(b->bus, &s);
    return s.drops;
}

static int tf_parse(const char *text, tf_t *t)
{
    can_frame_t f;
    char err[128];
    if (can_frame_parse(text, &f, err, sizeof err)) {
        fprintf(stderr, "can_frame_parse(%s): %s\n", text, err);
        return -1;
    }
    *t = from_hevlab(&f);
    return 0;
}

static void tf_format(const tf_t *t, char *buf, size_t size)
{
    can_frame_t f = to_hevlab(t);
    if (can_frame_format(&f, buf, size) == 0)
        snprintf(buf, size, "(can_frame_format failed)");
}

/* Checks can_error_decode on injected frame i of the table below: NULL or what is wrong. */
static const char *decoded_wrong(int i, const can_frame_t *f)
{
    can_error_info_t e;
    if (can_error_decode(f, &e))
        return "can_error_decode refused it";
    switch (i) {
    case 0:
        return e.controller && e.rx_passive && e.tx_passive && e.error_passive
                   ? NULL
                   : "not rx+tx passive";
    case 1:
        return e.controller && e.rx_overflow && !e.error_passive ? NULL : "not rx overflow";
    case 2:
        return e.bus_off && !e.controller ? NULL : "not bus-off";
    case 3:
        return e.lost_arbitration && e.lost_arbitration_bit == 7 ? NULL
                                                                 : "not lost arbitration at bit 7";
    case 4:
        return e.protocol && e.protocol_type == CAN_ERR_PROT_STUFF &&
                       e.protocol_location == CAN_ERR_PROT_LOC_ACK
                   ? NULL
                   : "not a stuff error at the ACK slot";
    case 5:
        return e.no_ack ? NULL : "not no-ACK";
    case 6:
        return e.restarted && !e.bus_off ? NULL : "not restarted";
    case 7:
        return e.controller && e.tx_warning && e.counters_valid && e.tx_errors == 96 &&
                       e.rx_errors == 128
                   ? NULL
                   : "not tx warning with counters 96/128";
    default:
        return "no expectation";
    }
}
#define TB_NAME "hevlab socketcan backend"
#else
/* Raw CAN_RAW stand-in until host/can/ exists: one non-blocking socket per bus. */
typedef struct {
    int fd;
    char ifname[IFNAMSIZ];
    uint32_t kernel_drops; /* last SO_RXQ_OVFL value seen (cumulative per socket) */
    uint64_t overflows;    /* frames the kernel dropped for this socket's full queue */
} tb_t;

static int tb_open(tb_t *b, const char *ifname, bool errors, int rcvbuf_bytes)
{
    memset(b, 0, sizeof *b);
    snprintf(b->ifname, sizeof b->ifname, "%s", ifname);
    b->fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK, CAN_RAW);
    if (b->fd < 0)
        return -1;
    int one = 1;
    can_err_mask_t mask = errors ? CAN_ERR_MASK : 0;
    struct sockaddr_can a = {.can_family = AF_CAN, .can_ifindex = (int)if_nametoindex(ifname)};
    if (a.can_ifindex == 0 || setsockopt(b->fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one) ||
        setsockopt(b->fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one) ||
        setsockopt(b->fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof mask) ||
        (rcvbuf_bytes > 0 &&
         setsockopt(b->fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf_bytes, sizeof rcvbuf_bytes)) ||
        bind(b->fd, (struct sockaddr *)&a, sizeof a)) {
        close(b->fd);
        return -1;
    }
    return 0;
}

static void tb_close(tb_t *b)
{
    close(b->fd);
}

static int tb_send(tb_t *b, const tf_t *f)
{
    return write(b->fd, &f->cf, sizeof f->cf) == (ssize_t)sizeof f->cf ? 0 : -1;
}

/* 1: a frame in *f; 0: none within timeout_ms; -1: error. */
static int tb_recv(tb_t *b, tf_t *f, int timeout_ms)
{
    struct pollfd p = {.fd = b->fd, .events = POLLIN};
    int n = poll(&p, 1, timeout_ms);
    if (n <= 0)
        return n;
    char ctl[CMSG_SPACE(sizeof(struct timespec)) + CMSG_SPACE(sizeof(uint32_t))];
    struct iovec iov = {.iov_base = &f->cf, .iov_len = sizeof f->cf};
    struct msghdr m = {
        .msg_iov = &iov, .msg_iovlen = 1, .msg_control = ctl, .msg_controllen = sizeof ctl};
    ssize_t got = recvmsg(b->fd, &m, 0);
    if (got < 0)
        return errno == EAGAIN ? 0 : -1;
    if (got != (ssize_t)sizeof f->cf)
        return -1;
    f->ts_ns = 0;
    for (struct cmsghdr *c = CMSG_FIRSTHDR(&m); c; c = CMSG_NXTHDR(&m, c)) {
        if (c->cmsg_level != SOL_SOCKET)
            continue;
        if (c->cmsg_type == SO_TIMESTAMPNS) {
            struct timespec ts;
            memcpy(&ts, CMSG_DATA(c), sizeof ts);
            f->ts_ns = (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
        } else if (c->cmsg_type == SO_RXQ_OVFL) {
            uint32_t d;
            memcpy(&d, CMSG_DATA(c), sizeof d);
            b->overflows += (uint32_t)(d - b->kernel_drops);
            b->kernel_drops = d;
        }
    }
    return 1;
}

static uint64_t tb_overflows(const tb_t *b)
{
    return b->overflows;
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

/* cansend syntax: 3 hex digits = 11-bit id, 8 = 29-bit (or an error frame when bit 29 is set). */
static int tf_parse(const char *s, tf_t *f)
{
    memset(f, 0, sizeof *f);
    const char *hash = strchr(s, '#');
    if (!hash || (hash - s != 3 && hash - s != 8))
        return -1;
    uint32_t id = 0;
    for (const char *p = s; p < hash; p++) {
        if (hexval(*p) < 0)
            return -1;
        id = id << 4 | (uint32_t)hexval(*p);
    }
    if (hash - s == 8 && !(id & CAN_ERR_FLAG))
        id |= CAN_EFF_FLAG;
    f->cf.can_id = id;
    const char *d = hash + 1;
    if (*d == 'R') {
        f->cf.can_id |= CAN_RTR_FLAG;
        return d[1] ? -1 : 0;
    }
    while (*d) {
        if (*d == '.') {
            d++;
            continue;
        }
        if (hexval(d[0]) < 0 || hexval(d[1]) < 0 || f->cf.len == CAN_MAX_DLEN)
            return -1;
        f->cf.data[f->cf.len++] = (uint8_t)(hexval(d[0]) << 4 | hexval(d[1]));
        d += 2;
    }
    return 0;
}

/* candump syntax, as candump -L prints it. */
static void tf_format(const tf_t *f, char *buf, size_t size)
{
    int n;
    canid_t id = f->cf.can_id;
    if (id & CAN_ERR_FLAG)
        n = snprintf(buf, size, "%08X#", id & (CAN_ERR_MASK | CAN_ERR_FLAG));
    else if (id & CAN_EFF_FLAG)
        n = snprintf(buf, size, "%08X#", id & CAN_EFF_MASK);
    else
        n = snprintf(buf, size, "%03X#", id & CAN_SFF_MASK);
    if (id & CAN_RTR_FLAG) {
        snprintf(buf + n, size - (size_t)n, "R");
        return;
    }
    for (int i = 0; i < f->cf.len && n + 3 < (int)size; i++)
        n += snprintf(buf + n, size - (size_t)n, "%02X", f->cf.data[i]);
}

#define TB_NAME "raw CAN_RAW stand-in"
#endif

/* The capture (.log, candump -L format). HEVLAB_CAN_CAPTURE=1: hevlab's host/can/can_capture;
 * until that exists, a writer in this file over the frame text above (the check then proves the
 * timestamps and text hevlab hands out, not hevlab's writer). */
#if HEVLAB_CAN_CAPTURE
#include "host/can/can_capture.h"

typedef struct {
    can_capture_t *c;
} tc_t;

static int tc_open(tc_t *c, const char *path, const char *ifname)
{
    char err[256];
    c->c = can_capture_open(path, ifname, err, sizeof err);
    if (!c->c)
        fprintf(stderr, "can_capture_open: %s\n", err);
    return c->c ? 0 : -1;
}

/* The frame exactly as can_bus_recv returned it, as a program that captures would pass it. */
static int tc_write(tc_t *c, const char *ifname, const tf_t *f)
{
    (void)ifname;
    return can_capture_write(c->c, &f->hevlab);
}

static int tc_close(tc_t *c)
{
    return can_capture_close(c->c);
}
#define TC_NAME "hevlab can_capture"
#else
typedef struct {
    FILE *f;
} tc_t;

static int tc_open(tc_t *c, const char *path, const char *ifname)
{
    (void)ifname;
    c->f = fopen(path, "w");
    return c->f ? 0 : -1;
}

static int tc_write(tc_t *c, const char *ifname, const tf_t *f)
{
    char text[64];
    tf_format(f, text, sizeof text);
    fprintf(c->f, "(%010lld.%06lld) %s %s\n", (long long)(f->ts_ns / 1000000000),
            (long long)(f->ts_ns % 1000000000 / 1000), ifname, text);
    return fflush(c->f) ? -1 : 0;
}

static int tc_close(tc_t *c)
{
    return fclose(c->f) ? -1 : 0;
}
#define TC_NAME "test-side writer"
#endif

/* ---- helpers
 * ------------------------------------------------------------------------------------- */

static int64_t now_ns(clockid_t clk)
{
    struct timespec t;
    clock_gettime(clk, &t);
    return (int64_t)t.tv_sec * 1000000000 + t.tv_nsec;
}

static int fail(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
#include <stdarg.h>
static int fail(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    return 1;
}

static int open_or_say(tb_t *b, const char *ifname, bool errors, int rcvbuf)
{
    if (tb_open(b, ifname, errors, rcvbuf) == 0)
        return 0;
    fprintf(stderr, "cannot open %s: %s\n", ifname, strerror(errno));
    return -1;
}

/* A frame numbered i (for floods): 11-bit id 0x100, the number in the first 4 bytes. */
static tf_t numbered(uint32_t i)
{
    tf_t f = {.cf = {.can_id = 0x100, .len = 4}};
    memcpy(f.cf.data, &i, 4);
    return f;
}

/* ---- subcommands
 * ----------------------------------------------------------------------------------- */

static size_t nl_put(char *buf, size_t at, unsigned short type, const void *data, size_t len)
{
    struct nlattr *a = (struct nlattr *)(buf + at);
    a->nla_type = type;
    a->nla_len = (unsigned short)(NLA_HDRLEN + len);
    if (len)
        memcpy(buf + at + NLA_HDRLEN, data, len);
    return at + NLA_ALIGN(a->nla_len);
}

static int cmd_mklink(const char *a, const char *b)
{
    char buf[512] __attribute__((aligned(4))) = {0};
    struct nlmsghdr *n = (struct nlmsghdr *)buf;
    n->nlmsg_type = RTM_NEWLINK;
    n->nlmsg_flags = NLM_F_REQUEST | NLM_F_CREATE | NLM_F_EXCL | NLM_F_ACK;
    n->nlmsg_seq = 1;
    size_t at = NLMSG_LENGTH(sizeof(struct ifinfomsg));
    at = nl_put(buf, at, IFLA_IFNAME, a, strlen(a) + 1);
    size_t info = at;
    at = nl_put(buf, at, IFLA_LINKINFO, NULL, 0);
    at = nl_put(buf, at, IFLA_INFO_KIND, "vxcan", 6);
    size_t data = at;
    at = nl_put(buf, at, IFLA_INFO_DATA, NULL, 0);
    size_t peer = at;
    at = nl_put(buf, at, VXCAN_INFO_PEER, NULL, 0);
    at += sizeof(struct ifinfomsg); /* the peer's ifinfomsg (zero), then its attributes */
    at = nl_put(buf, at, IFLA_IFNAME, b, strlen(b) + 1);
    ((struct nlattr *)(buf + peer))->nla_len = (unsigned short)(at - peer);
    ((struct nlattr *)(buf + data))->nla_len = (unsigned short)(at - data);
    ((struct nlattr *)(buf + info))->nla_len = (unsigned short)(at - info);
    n->nlmsg_len = (unsigned)at;
    int fd = socket(AF_NETLINK, SOCK_RAW, NETLINK_ROUTE);
    struct sockaddr_nl k = {.nl_family = AF_NETLINK};
    if (fd < 0 || sendto(fd, buf, at, 0, (struct sockaddr *)&k, sizeof k) < 0)
        return fail("rtnetlink send: %s", strerror(errno));
    char ack[1024] __attribute__((aligned(4)));
    ssize_t got = recv(fd, ack, sizeof ack, 0);
    close(fd);
    struct nlmsghdr *r = (struct nlmsghdr *)ack;
    if (got < (ssize_t)NLMSG_LENGTH(sizeof(struct nlmsgerr)) || r->nlmsg_type != NLMSG_ERROR)
        return fail("rtnetlink: no ack");
    int err = ((struct nlmsgerr *)NLMSG_DATA(r))->error;
    return err ? fail("RTM_NEWLINK vxcan %s peer %s: %s", a, b, strerror(-err)) : 0;
}

static int cmd_send(const char *ifname, int n, char **frames)
{
    tb_t b;
    if (open_or_say(&b, ifname, false, 0))
        return 1;
    for (int i = 0; i < n; i++) {
        tf_t f;
        if (tf_parse(frames[i], &f))
            return fail("cannot parse frame '%s'", frames[i]);
        if (tb_send(&b, &f))
            return fail("send %s on %s: %s", frames[i], ifname, strerror(errno));
    }
    tb_close(&b);
    return 0;
}

static int cmd_recv(const char *ifname, int want, bool errors, const char *capture,
                    const char *ready)
{
    tb_t b;
    tc_t c = {0};
    if (open_or_say(&b, ifname, errors, 0))
        return 1;
    if (capture && tc_open(&c, capture, ifname))
        return fail("cannot open capture %s", capture);
    if (ready) {
        FILE *r = fopen(ready, "w");
        if (!r || fclose(r))
            return fail("cannot write %s", ready);
    }
    int got = 0;
    int64_t deadline = now_ns(CLOCK_MONOTONIC) + 30000000000LL; /* generous: TCG under load */
    while (got < want) {
        int left_ms = (int)((deadline - now_ns(CLOCK_MONOTONIC)) / 1000000);
        tf_t f;
        int r = left_ms > 0 ? tb_recv(&b, &f, left_ms) : 0;
        if (r < 0)
            return fail("receive on %s: %s", ifname, strerror(errno));
        if (r == 0)
            return fail("%d of %d frames within 30 s", got, want);
        char text[64];
        tf_format(&f, text, sizeof text);
        printf("(%010lld.%06lld) %s %s\n", (long long)(f.ts_ns / 1000000000),
               (long long)(f.ts_ns % 1000000000 / 1000), ifname, text);
        if (capture && tc_write(&c, ifname, &f))
            return fail("capture write failed");
        got++;
    }
    if (capture && tc_close(&c))
        return fail("capture close failed");
    tb_close(&b);
    return fflush(stdout) ? 1 : 0;
}

/* Drain b until the bus is quiet for 100 ms; checks the numbers come in order. Returns frames read.
 */
static long drain(tb_t *b, uint32_t *next, int *order_errors)
{
    long n = 0;
    tf_t f;
    while (tb_recv(b, &f, 100) == 1) {
        uint32_t i;
        memcpy(&i, f.cf.data, 4);
        if (i < *next)
            (*order_errors)++;
        *next = i + 1;
        n++;
    }
    return n;
}

static int cmd_overflow(const char *ifname, int flood)
{
    tb_t rx, tx;
    /* A small queue (the kernel doubles SO_RCVBUF; at least ~2 KiB): a few dozen frames fit. */
    if (open_or_say(&rx, ifname, false, 4096) || open_or_say(&tx, ifname, false, 0))
        return 1;
    uint32_t seq = 0, next = 0;
    long read_total = 0;
    int order_errors = 0;
    for (int round = 1; round <= 2; round++) {
        for (int i = 0; i < flood; i++) {
            tf_t f = numbered(seq++);
            while (tb_send(&tx, &f)) {
                if (errno != ENOBUFS && errno != EAGAIN)
                    return fail("flood send: %s", strerror(errno));
                usleep(100);
            }
        }
        long n = drain(&rx, &next, &order_errors);
        /* The kernel tells the count with the next frame queued after the drops: send one. */
        tf_t mark = numbered(seq++);
        if (tb_send(&tx, &mark))
            return fail("marker send: %s", strerror(errno));
        n += drain(&rx, &next, &order_errors);
        read_total += n;
        uint64_t lost = (uint64_t)seq - (uint64_t)read_total;
        printf("round %d: sent %" PRIu32 ", read %ld, overflows counted %" PRIu64 ", lost %" PRIu64
               "\n",
               round, seq, read_total, tb_overflows(&rx), lost);
        if (n == 0 || tb_overflows(&rx) == 0)
            return fail("round %d: read %ld, counted %" PRIu64 ": no overflow provoked", round, n,
                        tb_overflows(&rx));
        if (tb_overflows(&rx) != lost)
            return fail("round %d: %" PRIu64 " frames lost but %" PRIu64 " overflows counted",
                        round, lost, tb_overflows(&rx));
    }
    if (order_errors)
        return fail("%d frames out of order", order_errors);
    tb_close(&rx);
    tb_close(&tx);
    return 0;
}

/* Injected error frames, each with what a decoder must find in it. */
static const struct {
    const char *frame;
    canid_t cls;
    const char *what;
} injected[] = {
    {"20000004#0030000000000000", CAN_ERR_CRTL, "controller: rx+tx error passive"},
    {"20000004#0001000000000000", CAN_ERR_CRTL, "controller: rx buffer overflow"},
    {"20000040#0000000000000000", CAN_ERR_BUSOFF, "bus-off"},
    {"20000002#0700000000000000", CAN_ERR_LOSTARB, "lost arbitration at bit 7"},
    {"20000008#0000041900000000", CAN_ERR_PROT, "protocol: stuff error at the ACK slot"},
    {"20000020#0000000000000000", CAN_ERR_ACK, "no ACK"},
    {"20000100#0000000000000000", CAN_ERR_RESTARTED, "restarted"},
    {"20000204#0008000000006080", CAN_ERR_CRTL | CAN_ERR_CNT, "tx warning, counters tx 96 rx 128"},
};

static int cmd_errors(const char *ifname)
{
    tb_t with, without, tx;
    if (open_or_say(&with, ifname, true, 0) || open_or_say(&without, ifname, false, 0) ||
        open_or_say(&tx, ifname, false, 0))
        return 1;
    int n = (int)(sizeof injected / sizeof injected[0]);
    for (int i = 0; i < n; i++) {
        tf_t f, got;
        if (tf_parse(injected[i].frame, &f))
            return fail("cannot parse %s", injected[i].frame);
        if (tb_send(&tx, &f))
            return fail("inject %s: %s", injected[i].frame, strerror(errno));
        if (tb_recv(&with, &got, 1000) != 1)
            return fail("%s (%s): not received", injected[i].frame, injected[i].what);
        if (!(got.cf.can_id & CAN_ERR_FLAG) || (got.cf.can_id & CAN_ERR_MASK) != injected[i].cls ||
            memcmp(got.cf.data, f.cf.data, 8))
            return fail("%s (%s): received as id %08X", injected[i].frame, injected[i].what,
                        got.cf.can_id);
#if HEVLAB_CAN_BACKEND
        const char *wrong = decoded_wrong(i, &got.hevlab);
        char text[160];
        can_error_text(&got.hevlab, text, sizeof text);
        if (wrong)
            return fail("%s (%s): can_error_decode: %s; can_error_text: %s", injected[i].frame,
                        injected[i].what, wrong, text);
        printf("%s -> %s (can_error_text: %s)\n", injected[i].frame, injected[i].what, text);
#else
        printf("%s -> %s\n", injected[i].frame, injected[i].what);
#endif
    }
    tf_t stray;
    if (tb_recv(&without, &stray, 50) != 0)
        return fail("a socket without the error mask received an error frame");
#if HEVLAB_CAN_BACKEND
    can_stats_t st;
    can_bus_stats(with.bus, &st);
    if (st.error_frames != (uint64_t)n || st.frames_in != (uint64_t)n)
        return fail("stats: %" PRIu64 " error frames of %" PRIu64 " in, want %d of %d",
                    st.error_frames, st.frames_in, n, n);
#endif
    tb_close(&with);
    tb_close(&without);
    tb_close(&tx);
    return 0;
}

static int cmd_stamps(const char *ifname, int n)
{
    tb_t rx, tx;
    if (open_or_say(&rx, ifname, false, 0) || open_or_say(&tx, ifname, false, 0))
        return 1;
    int64_t prev = 0, first = 0;
    for (int i = 0; i < n; i += 25) { /* bursts of 25, drained in between: nothing is lost */
        int64_t before = now_ns(CLOCK_REALTIME);
        for (int k = i; k < i + 25 && k < n; k++) {
            tf_t f = numbered((uint32_t)k);
            if (tb_send(&tx, &f))
                return fail("send: %s", strerror(errno));
        }
        for (int k = i; k < i + 25 && k < n; k++) {
            tf_t f;
            if (tb_recv(&rx, &f, 1000) != 1)
                return fail("frame %d not received", k);
            int64_t after = now_ns(CLOCK_REALTIME);
            uint32_t num;
            memcpy(&num, f.cf.data, 4);
            if (num != (uint32_t)k)
                return fail("frame %d arrived as %" PRIu32, k, num);
            if (f.ts_ns == 0)
                return fail("frame %d has no kernel timestamp", k);
            if (f.ts_ns < prev)
                return fail("frame %d: timestamp %lld ns before the previous one", k,
                            (long long)(prev - f.ts_ns));
            if (f.ts_ns < before || f.ts_ns > after)
                return fail("frame %d: timestamp outside [send, receive] by %lld ns", k,
                            (long long)(f.ts_ns < before ? before - f.ts_ns : f.ts_ns - after));
            prev = f.ts_ns;
            if (!first)
                first = f.ts_ns;
        }
    }
    printf("%d frames, kernel timestamps non-decreasing over %.3f ms\n", n,
           (double)(prev - first) / 1e6);
    tb_close(&rx);
    tb_close(&tx);
    return 0;
}

static int cmd_idle(const char *ifname)
{
    tb_t b;
    if (open_or_say(&b, ifname, true, 0))
        return 1;
    tf_t f;
    int64_t t0 = now_ns(CLOCK_MONOTONIC);
    int r = tb_recv(&b, &f, 0);
    int64_t dt = now_ns(CLOCK_MONOTONIC) - t0;
    tb_close(&b);
    if (r != 0)
        return fail("receive on an idle bus returned %d", r);
    if (dt > 50000000)
        return fail("non-blocking receive took %lld ms", (long long)(dt / 1000000));
    return 0;
}

int main(int argc, char **argv)
{
    if (argc >= 4 && !strcmp(argv[1], "mklink"))
        return cmd_mklink(argv[2], argv[3]);
    if (argc >= 4 && !strcmp(argv[1], "send"))
        return cmd_send(argv[2], argc - 3, argv + 3);
    if (argc >= 4 && !strcmp(argv[1], "recv")) {
        bool errors = false;
        const char *capture = NULL, *ready = NULL;
        for (int i = 4; i < argc; i++) {
            if (!strcmp(argv[i], "--errors"))
                errors = true;
            else if (!strcmp(argv[i], "--capture") && i + 1 < argc)
                capture = argv[++i];
            else if (!strcmp(argv[i], "--ready") && i + 1 < argc)
                ready = argv[++i];
            else
                return fail("recv: unknown option %s", argv[i]);
        }
        return cmd_recv(argv[2], atoi(argv[3]), errors, capture, ready);
    }
    if (argc >= 4 && !strcmp(argv[1], "overflow"))
        return cmd_overflow(argv[2], atoi(argv[3]));
    if (argc >= 3 && !strcmp(argv[1], "errors"))
        return cmd_errors(argv[2]);
    if (argc >= 4 && !strcmp(argv[1], "stamps"))
        return cmd_stamps(argv[2], atoi(argv[3]));
    if (argc >= 3 && !strcmp(argv[1], "idle"))
        return cmd_idle(argv[2]);
    return fail("usage: cantest mklink|send|recv|overflow|errors|stamps|idle ... (see the source)");
}
