/* What a CAN backend provides behind the can_bus seam (private to host/can/). */
#ifndef CAN_BACKEND_H
#define CAN_BACKEND_H

#include <sys/socket.h>
#include <time.h>

#include "host/can/can_bus.h"

typedef struct {
    int (*send)(can_bus_t *b, const can_frame_t *f); /* frame already checked */
    int (*recv)(can_bus_t *b, can_frame_t *f);
    void (*close)(can_bus_t *b); /* frees impl and closes fd */
} can_backend_ops_t;

#define CAN_BUS_URI_MAX 96
#define CAN_BUS_PROBLEM_MAX 160

struct can_bus {
    const can_backend_ops_t *ops;
    void *impl;
    int fd;
    int last_errno;
    can_bus_options_t opt;
    can_stats_t stats;
    char uri[CAN_BUS_URI_MAX];
    char channel[CAN_BUS_URI_MAX];
    char problem[CAN_BUS_PROBLEM_MAX];
    can_bus_tap_fn tap; /* can_bus_set_tap, or NULL */
    void *tap_ctx;
};

/* Control-message space for one SO_TIMESTAMPNS and one SO_RXQ_OVFL. */
typedef union {
    char buf[CMSG_SPACE(sizeof(struct timespec)) + CMSG_SPACE(sizeof(uint32_t))];
    struct cmsghdr align;
} can_backend_cmsg_t;

/* Turns on SO_TIMESTAMPNS and SO_RXQ_OVFL and sets SO_RCVBUF (opt.rcvbuf_bytes > 0) on a receive
 * socket. Returns NULL, or the name of the option that failed (errno set). */
const char *can_backend_rx_options(const can_bus_t *b, int fd);

/* recvmsg on b->fd without blocking (flags added to MSG_DONTWAIT), retried on EINTR: the byte
 * count, or CAN_BUS_AGAIN / CAN_BUS_SYSTEM (errno kept in b->last_errno). */
ssize_t can_backend_recvmsg(can_bus_t *b, struct msghdr *m, int flags);

/* Reads the receive time (CLOCK_REALTIME ns, 0 if absent) from a received message's control data
 * and adds the frames the kernel dropped since *last_drop_count to b->stats.drops. */
int64_t can_backend_rx_meta(can_bus_t *b, struct msghdr *m, uint32_t *last_drop_count);

/* can_bus_open of "scheme" + rest (the backends' own openers: can_mem_open, ...). */
int can_bus_open_kind(can_bus_t **out, const char *scheme, const char *rest,
                      const can_bus_options_t *opt, char *err, size_t errlen);

/* Each backend's opener: fills b->ops, impl, fd, uri and channel from the part after "scheme:". */
int can_socketcan_open_bus(can_bus_t *b, const char *rest, char *err, size_t errlen);
int can_udp_open_bus(can_bus_t *b, const char *rest, char *err, size_t errlen);
int can_mem_open_bus(can_bus_t *b, const char *rest, char *err, size_t errlen);

#endif
