/* Linux SocketCAN backend: CAN_RAW socket, error mask, SO_TIMESTAMPNS, SO_RXQ_OVFL, non-blocking.
 */
#include "host/can/can_socketcan.h"

#include <errno.h>
#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include "host/can/can_backend.h"

typedef struct {
    uint32_t last_drop_count; /* the kernel's cumulative SO_RXQ_OVFL count */
} sc_impl_t;

static int sc_send(can_bus_t *b, const can_frame_t *f)
{
    struct can_frame cf;
    memset(&cf, 0, sizeof cf);
    cf.can_id = f->id;
    if (f->error)
        cf.can_id = (f->id & CAN_ERR_MASK) | CAN_ERR_FLAG;
    else if (f->extended)
        cf.can_id |= CAN_EFF_FLAG;
    if (f->rtr)
        cf.can_id |= CAN_RTR_FLAG;
    cf.can_dlc = f->dlc;
    if (!f->rtr)
        memcpy(cf.data, f->data, f->dlc);
    ssize_t n = write(b->fd, &cf, sizeof cf);
    if (n == (ssize_t)sizeof cf)
        return CAN_BUS_OK;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS))
        return CAN_BUS_AGAIN; /* ENOBUFS: the interface's tx queue is full */
    b->last_errno = n < 0 ? errno : EIO;
    return CAN_BUS_SYSTEM;
}

static int sc_recv(can_bus_t *b, can_frame_t *f)
{
    sc_impl_t *s = b->impl;
    struct can_frame cf;
    struct iovec iov = {&cf, sizeof cf};
    can_backend_cmsg_t ctl;
    for (;;) {
        struct msghdr m = {.msg_iov = &iov,
                           .msg_iovlen = 1,
                           .msg_control = ctl.buf,
                           .msg_controllen = sizeof ctl.buf};
        ssize_t n = can_backend_recvmsg(b, &m, 0);
        if (n < 0)
            return (int)n;
        memset(f, 0, sizeof *f);
        f->timestamp_ns = can_backend_rx_meta(b, &m, &s->last_drop_count);
        if (n != (ssize_t)sizeof cf) { /* a CAN FD frame cannot arrive: FD is not enabled */
            snprintf(b->problem, sizeof b->problem, "read of %zd bytes, not one classic frame", n);
            b->stats.malformed++;
            continue;
        }
        if (cf.can_id & CAN_ERR_FLAG) {
            f->error = true;
            f->id = cf.can_id & CAN_ERR_MASK;
        } else if (cf.can_id & CAN_EFF_FLAG) {
            f->extended = true;
            f->id = cf.can_id & CAN_EFF_MASK;
        } else {
            f->id = cf.can_id & CAN_SFF_MASK;
        }
        f->rtr = !f->error && (cf.can_id & CAN_RTR_FLAG);
        f->dlc = cf.can_dlc > CAN_MAX_DLEN ? CAN_MAX_DLEN : cf.can_dlc;
        if (!f->rtr)
            memcpy(f->data, cf.data, f->dlc);
        return CAN_BUS_OK;
    }
}

static void sc_close(can_bus_t *b)
{
    if (b->fd >= 0)
        close(b->fd);
    b->fd = -1;
    free(b->impl);
    b->impl = NULL;
}

static const can_backend_ops_t sc_ops = {sc_send, sc_recv, sc_close};

static int sys_fail(can_bus_t *b, int fd, char *err, size_t errlen, const char *what)
{
    int e = errno;
    snprintf(err, errlen, "socketcan:%s: %s: %s", b->channel, what, strerror(e));
    b->last_errno = e;
    if (fd >= 0)
        close(fd);
    return CAN_BUS_SYSTEM;
}

int can_socketcan_open_bus(can_bus_t *b, const char *ifname, char *err, size_t errlen)
{
    size_t len = strlen(ifname);
    if (len == 0 || len >= IFNAMSIZ || strpbrk(ifname, "/: \t")) {
        snprintf(err, errlen,
                 "socketcan:%.40s: an interface name has 1..%d characters without '/', ':' "
                 "or spaces",
                 ifname, IFNAMSIZ - 1);
        return CAN_BUS_INVALID;
    }
    snprintf(b->channel, sizeof b->channel, "%s", ifname);
    snprintf(b->uri, sizeof b->uri, "socketcan:%s", ifname);
    int fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
    if (fd < 0) {
        int e = errno;
        b->last_errno = e;
        if (e == EAFNOSUPPORT || e == EPROTONOSUPPORT) {
            snprintf(err, errlen,
                     "socketcan:%s: this kernel has no SocketCAN (%s): load can and "
                     "can-raw (modprobe can-raw), or use udp: or mem:",
                     ifname, strerror(e));
            return CAN_BUS_UNSUPPORTED;
        }
        return sys_fail(b, -1, err, errlen, "socket(PF_CAN)");
    }
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    memcpy(ifr.ifr_name, ifname, len);
    if (ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
        if (errno == ENODEV) {
            snprintf(err, errlen,
                     "socketcan:%s: no such interface (ip link add dev %s type vcan, "
                     "or plug in the adapter)",
                     ifname, ifname);
            close(fd);
            return CAN_BUS_INVALID;
        }
        return sys_fail(b, fd, err, errlen, "SIOCGIFINDEX");
    }
    int ifindex = ifr.ifr_ifindex;
    if (ioctl(fd, SIOCGIFFLAGS, &ifr) == 0 && !(ifr.ifr_flags & IFF_UP)) {
        snprintf(err, errlen,
                 "socketcan:%s: interface is down (as root: ip link set %s up type can "
                 "bitrate 500000; for vcan: ip link set %s up)",
                 ifname, ifname, ifname);
        close(fd);
        return CAN_BUS_INVALID;
    }
    can_err_mask_t mask = b->opt.error_mask & CAN_ERR_MASK;
    int own = b->opt.receive_own ? 1 : 0;
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof mask) < 0)
        return sys_fail(b, fd, err, errlen, "CAN_RAW_ERR_FILTER");
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof own) < 0)
        return sys_fail(b, fd, err, errlen, "CAN_RAW_RECV_OWN_MSGS");
    const char *opt_failed = can_backend_rx_options(b, fd);
    if (opt_failed)
        return sys_fail(b, fd, err, errlen, opt_failed);
    struct sockaddr_can addr;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifindex;
    if (bind(fd, (struct sockaddr *)&addr, sizeof addr) < 0)
        return sys_fail(b, fd, err, errlen, "bind");
    sc_impl_t *s = calloc(1, sizeof *s);
    if (!s) {
        close(fd);
        snprintf(err, errlen, "socketcan:%s: out of memory", ifname);
        return CAN_BUS_NO_MEMORY;
    }
    b->impl = s;
    b->fd = fd;
    b->ops = &sc_ops;
    return CAN_BUS_OK;
}

int can_socketcan_open(can_bus_t **out, const char *ifname, const can_bus_options_t *opt, char *err,
                       size_t errlen)
{
    return can_bus_open_kind(out, "socketcan:", ifname, opt, err, errlen);
}

int can_socketcan_set_filters(can_bus_t *b, const can_socketcan_filter_t *filters, size_t n)
{
    if (b->ops != &sc_ops)
        return CAN_BUS_UNSUPPORTED;
    if (n > 64)
        return CAN_BUS_INVALID;
    struct can_filter cf[64];
    for (size_t i = 0; i < n; i++) {
        uint32_t flag = filters[i].extended ? CAN_EFF_FLAG : 0;
        cf[i].can_id = (filters[i].id & (filters[i].extended ? CAN_EFF_MASK : CAN_SFF_MASK)) | flag;
        cf[i].can_mask = (filters[i].mask & CAN_EFF_MASK) | CAN_EFF_FLAG;
    }
    if (setsockopt(b->fd, SOL_CAN_RAW, CAN_RAW_FILTER, n ? cf : NULL,
                   (socklen_t)(n * sizeof cf[0])) < 0) {
        b->last_errno = errno;
        return CAN_BUS_SYSTEM;
    }
    return CAN_BUS_OK;
}
