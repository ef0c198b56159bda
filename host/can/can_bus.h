/* The CAN bus seam: one API over SocketCAN, the UDP-multicast virtual bus and the in-process bus.
 */
#ifndef CAN_BUS_H
#define CAN_BUS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "host/can/can_frame.h"

/* Call errors of the CAN layer: 0 = OK, negative = what went wrong. */
typedef enum {
    CAN_BUS_OK = 0,
    CAN_BUS_AGAIN = -1,   /* nothing to receive / the send queue is full: poll the fd, retry */
    CAN_BUS_INVALID = -2, /* bad argument: a frame that fails can_frame_check, a bad URI */
    CAN_BUS_SYSTEM = -3,  /* a system call failed: can_bus_errno() has errno */
    CAN_BUS_NO_MEMORY = -4,
    CAN_BUS_UNSUPPORTED = -5, /* the backend cannot do this (e.g. an interface without CAN) */
} can_bus_err_t;

/* Counters of one open bus, since it was opened. */
typedef struct {
    uint64_t frames_in;  /* frames received and returned by can_bus_recv (error frames included) */
    uint64_t frames_out; /* frames sent */
    uint64_t error_frames; /* error frames among frames_in */
    uint64_t drops;        /* frames lost before we read them: kernel receive-queue overflow
                              (SO_RXQ_OVFL) on socketcan/udp, a full node queue on mem:.
                              The kernel reports a loss with the next frame it queues after it,
                              so on socketcan/udp the count shows once that frame is read */
    uint64_t malformed;    /* udp: datagrams that were not one valid frame (counted, dropped) */
    uint64_t unsupported;  /* udp: valid CAN FD frames, which hevlab does not carry (dropped) */
    uint64_t own_filtered; /* udp: our own frames that multicast loopback returned (dropped) */
    uint64_t send_errors;  /* sends refused by the system (not counting CAN_BUS_AGAIN) */
} can_stats_t;

/* Options of can_bus_open; can_bus_options_default() gives the defaults noted here. */
typedef struct {
    bool receive_own;          /* false: a node does not receive the frames it sent itself */
    uint32_t error_mask;       /* socketcan: error classes to receive (CAN_ERR_* bits); default all
                                  (0x1FFFFFFF); 0 = none */
    int hop_limit;             /* udp: IP_MULTICAST_TTL / IPV6_MULTICAST_HOPS; default 0 = this
                                  machine only (multicast loopback); 1 = the local network segment */
    int rcvbuf_bytes;          /* socketcan/udp: SO_RCVBUF; 0 = the kernel's default */
    unsigned mem_queue_frames; /* mem: frames each node can hold unread; default 1024 */
} can_bus_options_t;

typedef struct can_bus can_bus_t;

can_bus_options_t can_bus_options_default(void);

/* Opens a bus named by a URI:
 *   socketcan:IFACE      Linux SocketCAN, CAN_RAW (can0, vcan0, vxcan1)
 *   udp:GROUP[:PORT]     UDP multicast in python-can's udp_multicast format; GROUP an IPv4
 *                        multicast address or an IPv6 one in brackets (udp:[ff15::1]:43113);
 *                        udp:ipv4 / udp:ipv6 are python-can's default groups 239.74.163.2 /
 *                        ff15:7079:7468:6f6e:6465:6d6f:6d63:6173; PORT defaults to 43113
 *   mem:NAME             in-process bus: every node opened with the same NAME in this process
 * opt may be NULL (defaults). Returns 0 and *out, or a can_bus_err_t with a message in err naming
 * the URI and the problem ("socketcan:can9: no such interface"). Not for a real-time tick. */
int can_bus_open(can_bus_t **out, const char *uri, const can_bus_options_t *opt, char *err,
                 size_t errlen);

/* Sends one frame without blocking: 0, CAN_BUS_AGAIN (queue full: wait for POLLOUT), or an
 * error. No allocation; real-time safe for socketcan and mem; udp encodes into a fixed buffer. */
int can_bus_send(can_bus_t *b, const can_frame_t *f);

/* Receives one frame without blocking: 0 with *f, or CAN_BUS_AGAIN when none is pending (malformed
 * udp datagrams are counted and skipped, never returned). No allocation after the first call. */
int can_bus_recv(can_bus_t *b, can_frame_t *f);

/* The descriptor to poll for POLLIN (a frame may be pending) and POLLOUT. mem: an eventfd. */
int can_bus_fd(const can_bus_t *b);

/* The counters since open. */
void can_bus_stats(const can_bus_t *b, can_stats_t *out);

/* The URI the bus was opened with, normalised ("udp:239.74.163.2:43113"). */
const char *can_bus_uri(const can_bus_t *b);

/* The channel name for logs and captures: the interface (vcan0), "udp" or the mem: NAME. */
const char *can_bus_channel(const can_bus_t *b);

/* errno of the last CAN_BUS_SYSTEM error, and a short text of the last receive problem
 * (the last malformed datagram's reason, for `hevlab can stats`); "" when none. */
int can_bus_errno(const can_bus_t *b);
const char *can_bus_last_problem(const can_bus_t *b);

/* A tap sees every frame this handle sends (out = true, after the send succeeded) or receives
 * (out = false), from the thread that sent or received it: a capture hooks in here. It runs
 * inside can_bus_send/can_bus_recv, so in a real-time tick it must not block or do I/O. NULL
 * removes it. */
typedef void (*can_bus_tap_fn)(void *ctx, const can_frame_t *f, bool out);
void can_bus_set_tap(can_bus_t *b, can_bus_tap_fn tap, void *ctx);

/* Closes the bus and frees it (NULL is fine). */
void can_bus_close(can_bus_t *b);

/* Text of a can_bus_err_t. */
const char *can_bus_strerror(int err);

#endif
