/* UDP-multicast virtual CAN bus: python-can's group/port/socket options, own frames filtered. */
#include "host/can/can_udp.h"

#include <arpa/inet.h>
#include <errno.h>
#include <netinet/in.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "host/can/can_backend.h"
#include "host/can/can_udp_codec.h"

typedef struct {
    int tx_fd;
    struct sockaddr_storage self; /* the send socket's source address and port */
    socklen_t self_len;
    uint32_t last_drop_count;
    can_udp_decoder_t *dec;
    uint8_t rx[CAN_UDP_RECV_MAX];
} udp_impl_t;

static int udp_send(can_bus_t *b, const can_frame_t *f)
{
    udp_impl_t *u = b->impl;
    uint8_t buf[CAN_UDP_DATAGRAM_MAX];
    struct timespec now;
    clock_gettime(CLOCK_REALTIME, &now);
    size_t n = can_udp_encode(f, (double)now.tv_sec + 1e-9 * (double)now.tv_nsec, buf, sizeof buf);
    if (n == 0)
        return CAN_BUS_INVALID;
    ssize_t w = send(u->tx_fd, buf, n, MSG_DONTWAIT);
    if (w == (ssize_t)n)
        return CAN_BUS_OK;
    if (w < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS))
        return CAN_BUS_AGAIN;
    b->last_errno = w < 0 ? errno : EIO;
    return CAN_BUS_SYSTEM;
}

static bool same_endpoint(const struct sockaddr_storage *a, const struct sockaddr_storage *b)
{
    if (a->ss_family != b->ss_family)
        return false;
    if (a->ss_family == AF_INET) {
        const struct sockaddr_in *x = (const void *)a, *y = (const void *)b;
        return x->sin_port == y->sin_port && x->sin_addr.s_addr == y->sin_addr.s_addr;
    }
    const struct sockaddr_in6 *x = (const void *)a, *y = (const void *)b;
    return x->sin6_port == y->sin6_port &&
           !memcmp(&x->sin6_addr, &y->sin6_addr, sizeof x->sin6_addr);
}

static int udp_recv(can_bus_t *b, can_frame_t *f)
{
    udp_impl_t *u = b->impl;
    struct iovec iov = {u->rx, sizeof u->rx};
    can_backend_cmsg_t ctl;
    for (;;) {
        struct sockaddr_storage from;
        struct msghdr m = {.msg_name = &from,
                           .msg_namelen = sizeof from,
                           .msg_iov = &iov,
                           .msg_iovlen = 1,
                           .msg_control = ctl.buf,
                           .msg_controllen = sizeof ctl.buf};
        ssize_t n = can_backend_recvmsg(b, &m, MSG_TRUNC);
        if (n < 0)
            return (int)n;
        int64_t ts = can_backend_rx_meta(b, &m, &u->last_drop_count);
        if (!b->opt.receive_own && same_endpoint(&from, &u->self)) {
            b->stats.own_filtered++;
            continue;
        }
        if ((size_t)n > sizeof u->rx || (m.msg_flags & MSG_TRUNC)) {
            snprintf(b->problem, sizeof b->problem, "datagram of %zd bytes, more than %u", n,
                     CAN_UDP_RECV_MAX);
            b->stats.malformed++;
            continue;
        }
        char why[CAN_BUS_PROBLEM_MAX - 32];
        int rc = can_udp_decode(u->dec, u->rx, (size_t)n, f, why, sizeof why);
        if (rc == CAN_BUS_UNSUPPORTED) {
            b->stats.unsupported++;
            continue;
        }
        if (rc != 0) {
            snprintf(b->problem, sizeof b->problem, "datagram of %zd bytes: %s", n, why);
            b->stats.malformed++;
            continue;
        }
        f->timestamp_ns = ts;
        return CAN_BUS_OK;
    }
}

static void udp_close(can_bus_t *b)
{
    udp_impl_t *u = b->impl;
    if (b->fd >= 0)
        close(b->fd);
    if (u) {
        if (u->tx_fd >= 0)
            close(u->tx_fd);
        can_udp_decoder_free(u->dec);
        free(u);
    }
    b->fd = -1;
    b->impl = NULL;
}

static const can_backend_ops_t udp_ops = {udp_send, udp_recv, udp_close};

/* Parses GROUP[:PORT] into a socket address (group, port). */
static int parse_group(const char *rest, struct sockaddr_storage *ss, socklen_t *len, char *err,
                       size_t errlen)
{
    char host[64];
    const char *port_s = NULL;
    if (!strcmp(rest, "ipv4") || !strcmp(rest, "ipv6")) {
        snprintf(host, sizeof host, "%s",
                 rest[3] == '4' ? CAN_UDP_DEFAULT_GROUP_V4 : CAN_UDP_DEFAULT_GROUP_V6);
    } else if (rest[0] == '[') {
        const char *close_b = strchr(rest, ']');
        if (!close_b || (size_t)(close_b - rest - 1) >= sizeof host) {
            snprintf(err, errlen, "udp:%.60s: an IPv6 group in brackets wants a closing ']'", rest);
            return CAN_BUS_INVALID;
        }
        memcpy(host, rest + 1, (size_t)(close_b - rest - 1));
        host[close_b - rest - 1] = '\0';
        if (close_b[1] == ':')
            port_s = close_b + 2;
        else if (close_b[1]) {
            snprintf(err, errlen, "udp:%.60s: after ']' only ':PORT' may follow", rest);
            return CAN_BUS_INVALID;
        }
    } else {
        const char *c1 = strchr(rest, ':');
        const char *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
        size_t hl = (c1 && !c2) ? (size_t)(c1 - rest) : strlen(rest); /* 2+ colons: bare IPv6 */
        if (hl >= sizeof host) {
            snprintf(err, errlen, "udp:%.60s: group address too long", rest);
            return CAN_BUS_INVALID;
        }
        memcpy(host, rest, hl);
        host[hl] = '\0';
        if (c1 && !c2)
            port_s = c1 + 1;
    }
    long port = CAN_UDP_DEFAULT_PORT;
    if (port_s) {
        char *end;
        errno = 0;
        port = strtol(port_s, &end, 10);
        if (!*port_s || *end || errno || port < 1 || port > 65535 || port_s[0] == '+' ||
            port_s[0] == '-' || port_s[0] == ' ') {
            snprintf(err, errlen, "udp:%.60s: port '%.20s' is not a number 1..65535", rest, port_s);
            return CAN_BUS_INVALID;
        }
    }
    memset(ss, 0, sizeof *ss);
    struct sockaddr_in *v4 = (struct sockaddr_in *)ss;
    struct sockaddr_in6 *v6 = (struct sockaddr_in6 *)ss;
    if (inet_pton(AF_INET, host, &v4->sin_addr) == 1) {
        if (!IN_MULTICAST(ntohl(v4->sin_addr.s_addr))) {
            snprintf(err, errlen,
                     "udp:%.60s: %s is not a multicast group (224.0.0.0/4; python-can's "
                     "is 239.74.163.2)",
                     rest, host);
            return CAN_BUS_INVALID;
        }
        v4->sin_family = AF_INET;
        v4->sin_port = htons((uint16_t)port);
        *len = sizeof *v4;
        return 0;
    }
    if (inet_pton(AF_INET6, host, &v6->sin6_addr) == 1) {
        if (!IN6_IS_ADDR_MULTICAST(&v6->sin6_addr)) {
            snprintf(err, errlen, "udp:%.60s: %s is not an IPv6 multicast group (ff00::/8)", rest,
                     host);
            return CAN_BUS_INVALID;
        }
        v6->sin6_family = AF_INET6;
        v6->sin6_port = htons((uint16_t)port);
        *len = sizeof *v6;
        return 0;
    }
    snprintf(err, errlen,
             "udp:%.60s: '%s' is not an IPv4 or IPv6 address (udp:239.74.163.2, "
             "udp:[ff15::1]:43113, udp:ipv4, udp:ipv6)",
             rest, host);
    return CAN_BUS_INVALID;
}

static int udp_fail(udp_impl_t *u, int rx, const char *uri, const char *what, char *err,
                    size_t errlen)
{
    int e = errno;
    snprintf(
        err, errlen, "%s: %s: %s%s", uri, what, strerror(e),
        e == ENODEV || e == ENETUNREACH || e == EADDRNOTAVAIL
            ? " (no multicast route: see docs/can.md, e.g. ip route add 224.0.0.0/4 dev lo; IPv6: "
              "ip -6 route add ff00::/8 dev IFACE table local)"
            : "");
    if (rx >= 0)
        close(rx);
    if (u) {
        if (u->tx_fd >= 0)
            close(u->tx_fd);
        can_udp_decoder_free(u->dec);
        free(u);
    }
    return CAN_BUS_SYSTEM;
}

int can_udp_open_bus(can_bus_t *b, const char *rest, char *err, size_t errlen)
{
    struct sockaddr_storage group;
    socklen_t glen;
    int rc = parse_group(rest, &group, &glen, err, errlen);
    if (rc)
        return rc;
    bool v6 = group.ss_family == AF_INET6;
    char host[INET6_ADDRSTRLEN];
    uint16_t port;
    if (v6) {
        inet_ntop(AF_INET6, &((struct sockaddr_in6 *)&group)->sin6_addr, host, sizeof host);
        port = ntohs(((struct sockaddr_in6 *)&group)->sin6_port);
        snprintf(b->uri, sizeof b->uri, "udp:[%s]:%u", host, (unsigned)port);
    } else {
        inet_ntop(AF_INET, &((struct sockaddr_in *)&group)->sin_addr, host, sizeof host);
        port = ntohs(((struct sockaddr_in *)&group)->sin_port);
        snprintf(b->uri, sizeof b->uri, "udp:%s:%u", host, (unsigned)port);
    }
    snprintf(b->channel, sizeof b->channel, "udp");
    udp_impl_t *u = calloc(1, sizeof *u);
    if (!u || !(u->dec = can_udp_decoder_new())) {
        free(u);
        snprintf(err, errlen, "%s: out of memory", b->uri);
        return CAN_BUS_NO_MEMORY;
    }
    u->tx_fd = -1;
    int fam = v6 ? AF_INET6 : AF_INET;
    int rx = socket(fam, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (rx < 0)
        return udp_fail(u, rx, b->uri, "socket", err, errlen);
    int one = 1;
    if (setsockopt(rx, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) < 0)
        return udp_fail(u, rx, b->uri, "SO_REUSEADDR", err, errlen);
    const char *opt_failed = can_backend_rx_options(b, rx);
    if (opt_failed)
        return udp_fail(u, rx, b->uri, opt_failed, err, errlen);
    struct sockaddr_storage any;
    memset(&any, 0, sizeof any);
    if (v6) {
        struct sockaddr_in6 *a = (struct sockaddr_in6 *)&any;
        a->sin6_family = AF_INET6;
        a->sin6_addr = in6addr_any;
        a->sin6_port = htons(port);
    } else {
        struct sockaddr_in *a = (struct sockaddr_in *)&any;
        a->sin_family = AF_INET;
        a->sin_addr.s_addr = htonl(INADDR_ANY);
        a->sin_port = htons(port);
    }
    if (bind(rx, (struct sockaddr *)&any, glen) < 0)
        return udp_fail(u, rx, b->uri, "bind", err, errlen);
    if (v6) {
        struct ipv6_mreq mr = {((struct sockaddr_in6 *)&group)->sin6_addr, 0};
        if (setsockopt(rx, IPPROTO_IPV6, IPV6_JOIN_GROUP, &mr, sizeof mr) < 0)
            return udp_fail(u, rx, b->uri, "IPV6_JOIN_GROUP", err, errlen);
    } else {
        struct ip_mreq mr = {((struct sockaddr_in *)&group)->sin_addr, {htonl(INADDR_ANY)}};
        if (setsockopt(rx, IPPROTO_IP, IP_ADD_MEMBERSHIP, &mr, sizeof mr) < 0)
            return udp_fail(u, rx, b->uri, "IP_ADD_MEMBERSHIP", err, errlen);
    }
    u->tx_fd = socket(fam, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (u->tx_fd < 0)
        return udp_fail(u, rx, b->uri, "socket", err, errlen);
    int hops = b->opt.hop_limit;
    if (v6) {
        if (setsockopt(u->tx_fd, IPPROTO_IPV6, IPV6_MULTICAST_HOPS, &hops, sizeof hops) < 0 ||
            setsockopt(u->tx_fd, IPPROTO_IPV6, IPV6_MULTICAST_LOOP, &one, sizeof one) < 0)
            return udp_fail(u, rx, b->uri, "IPV6_MULTICAST_HOPS/LOOP", err, errlen);
    } else {
        unsigned char ttl = (unsigned char)hops, loop = 1;
        if (setsockopt(u->tx_fd, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl) < 0 ||
            setsockopt(u->tx_fd, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof loop) < 0)
            return udp_fail(u, rx, b->uri, "IP_MULTICAST_TTL/LOOP", err, errlen);
    }
    if (connect(u->tx_fd, (struct sockaddr *)&group, glen) < 0)
        return udp_fail(u, rx, b->uri, "connect to the group", err, errlen);
    u->self_len = sizeof u->self;
    if (getsockname(u->tx_fd, (struct sockaddr *)&u->self, &u->self_len) < 0)
        return udp_fail(u, rx, b->uri, "getsockname", err, errlen);
    b->impl = u;
    b->fd = rx;
    b->ops = &udp_ops;
    return CAN_BUS_OK;
}

int can_udp_open(can_bus_t **out, const char *group_port, const can_bus_options_t *opt, char *err,
                 size_t errlen)
{
    return can_bus_open_kind(out, "udp:", group_port, opt, err, errlen);
}
