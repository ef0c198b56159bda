/* The CAN bus seam: URI dispatch to a backend, frame checks and counters common to all backends. */
#include "host/can/can_bus.h"

#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/can/can_backend.h"

can_bus_options_t can_bus_options_default(void)
{
    can_bus_options_t o = {
        .receive_own = false,
        .error_mask = CAN_FRAME_EXT_ID_MAX,
        .hop_limit = 0,
        .rcvbuf_bytes = 0,
        .mem_queue_frames = 1024,
    };
    return o;
}

typedef struct {
    const char *scheme; /* with its colon */
    int (*open)(can_bus_t *b, const char *rest, char *err, size_t errlen);
} scheme_t;

static const scheme_t schemes[] = {
    {"socketcan:", can_socketcan_open_bus},
    {"udp:", can_udp_open_bus},
    {"mem:", can_mem_open_bus},
};

int can_bus_open(can_bus_t **out, const char *uri, const can_bus_options_t *opt, char *err,
                 size_t errlen)
{
    *out = NULL;
    if (err && errlen)
        err[0] = '\0';
    if (!uri || !*uri) {
        snprintf(err, errlen, "no bus named (socketcan:IFACE, udp:GROUP[:PORT] or mem:NAME)");
        return CAN_BUS_INVALID;
    }
    const scheme_t *s = NULL;
    for (size_t i = 0; i < sizeof schemes / sizeof schemes[0]; i++)
        if (!strncmp(uri, schemes[i].scheme, strlen(schemes[i].scheme)))
            s = &schemes[i];
    if (!s) {
        snprintf(err, errlen,
                 "bus '%.60s': unknown kind (socketcan:IFACE, udp:GROUP[:PORT] or mem:NAME)", uri);
        return CAN_BUS_INVALID;
    }
    can_bus_options_t o = opt ? *opt : can_bus_options_default();
    if (o.hop_limit < 0 || o.hop_limit > 255) {
        snprintf(err, errlen, "%.60s: hop limit %d is outside 0..255", uri, o.hop_limit);
        return CAN_BUS_INVALID;
    }
    if (o.mem_queue_frames == 0 || o.mem_queue_frames > (1u << 20)) {
        snprintf(err, errlen, "%.60s: mem queue of %u frames is outside 1..1048576", uri,
                 o.mem_queue_frames);
        return CAN_BUS_INVALID;
    }
    can_bus_t *b = calloc(1, sizeof *b);
    if (!b) {
        snprintf(err, errlen, "%.60s: out of memory", uri);
        return CAN_BUS_NO_MEMORY;
    }
    b->fd = -1;
    b->opt = o;
    int rc = s->open(b, uri + strlen(s->scheme), err, errlen);
    if (rc != 0) {
        free(b);
        return rc;
    }
    *out = b;
    return CAN_BUS_OK;
}

int can_bus_open_kind(can_bus_t **out, const char *scheme, const char *rest,
                      const can_bus_options_t *opt, char *err, size_t errlen)
{
    char uri[CAN_BUS_URI_MAX];
    snprintf(uri, sizeof uri, "%s%s", scheme, rest ? rest : "");
    return can_bus_open(out, uri, opt, err, errlen);
}

#ifndef SO_RXQ_OVFL
#define SO_RXQ_OVFL 40
#endif

const char *can_backend_rx_options(const can_bus_t *b, int fd)
{
    int one = 1;
    if (setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one) < 0)
        return "SO_TIMESTAMPNS";
    if (setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one) < 0)
        return "SO_RXQ_OVFL";
    if (b->opt.rcvbuf_bytes > 0 &&
        setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &b->opt.rcvbuf_bytes, sizeof b->opt.rcvbuf_bytes) < 0)
        return "SO_RCVBUF";
    return NULL;
}

ssize_t can_backend_recvmsg(can_bus_t *b, struct msghdr *m, int flags)
{
    for (;;) {
        ssize_t n = recvmsg(b->fd, m, MSG_DONTWAIT | flags);
        if (n >= 0)
            return n;
        if (errno == EAGAIN || errno == EWOULDBLOCK)
            return CAN_BUS_AGAIN;
        if (errno != EINTR) {
            b->last_errno = errno;
            return CAN_BUS_SYSTEM;
        }
    }
}

int64_t can_backend_rx_meta(can_bus_t *b, struct msghdr *m, uint32_t *last_drop_count)
{
    int64_t ts = 0;
    for (struct cmsghdr *c = CMSG_FIRSTHDR(m); c; c = CMSG_NXTHDR(m, c)) {
        if (c->cmsg_level != SOL_SOCKET)
            continue;
        if (c->cmsg_type == SO_TIMESTAMPNS) {
            struct timespec t;
            memcpy(&t, CMSG_DATA(c), sizeof t);
            ts = (int64_t)t.tv_sec * 1000000000 + t.tv_nsec;
        } else if (c->cmsg_type == SO_RXQ_OVFL) {
            uint32_t drops; /* the kernel's cumulative count for this socket; wraps */
            memcpy(&drops, CMSG_DATA(c), sizeof drops);
            b->stats.drops += (uint32_t)(drops - *last_drop_count);
            *last_drop_count = drops;
        }
    }
    return ts;
}

int can_bus_send(can_bus_t *b, const can_frame_t *f)
{
    if (can_frame_check(f, NULL, 0) != 0)
        return CAN_BUS_INVALID;
    int rc = b->ops->send(b, f);
    if (rc == CAN_BUS_OK) {
        b->stats.frames_out++;
        if (b->tap)
            b->tap(b->tap_ctx, f, true);
    } else if (rc != CAN_BUS_AGAIN)
        b->stats.send_errors++;
    return rc;
}

int can_bus_recv(can_bus_t *b, can_frame_t *f)
{
    int rc = b->ops->recv(b, f);
    if (rc == CAN_BUS_OK) {
        b->stats.frames_in++;
        if (f->error)
            b->stats.error_frames++;
        if (b->tap)
            b->tap(b->tap_ctx, f, false);
    }
    return rc;
}

void can_bus_set_tap(can_bus_t *b, can_bus_tap_fn tap, void *ctx)
{
    b->tap = tap;
    b->tap_ctx = ctx;
}

int can_bus_fd(const can_bus_t *b)
{
    return b->fd;
}

void can_bus_stats(const can_bus_t *b, can_stats_t *out)
{
    *out = b->stats;
}

const char *can_bus_uri(const can_bus_t *b)
{
    return b->uri;
}

const char *can_bus_channel(const can_bus_t *b)
{
    return b->channel;
}

int can_bus_errno(const can_bus_t *b)
{
    return b->last_errno;
}

const char *can_bus_last_problem(const can_bus_t *b)
{
    return b->problem;
}

void can_bus_close(can_bus_t *b)
{
    if (!b)
        return;
    b->ops->close(b);
    free(b);
}

const char *can_bus_strerror(int err)
{
    switch (err) {
    case CAN_BUS_OK:
        return "ok";
    case CAN_BUS_AGAIN:
        return "would block (try again when the bus is ready)";
    case CAN_BUS_INVALID:
        return "invalid frame or argument";
    case CAN_BUS_SYSTEM:
        return "system call failed";
    case CAN_BUS_NO_MEMORY:
        return "out of memory";
    case CAN_BUS_UNSUPPORTED:
        return "not supported by this bus";
    default:
        return "unknown CAN bus error";
    }
}
