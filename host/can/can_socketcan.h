/* Linux SocketCAN backend of the CAN seam: CAN_RAW, error frames, kernel timestamps, drop counts.
 */
#ifndef CAN_SOCKETCAN_H
#define CAN_SOCKETCAN_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "host/can/can_bus.h"

/* Opens IFACE (can0, vcan0, vxcan1) as can_bus_open("socketcan:IFACE") does: a CAN_RAW socket,
 * non-blocking, bound to the interface, receiving every id and the error classes of
 * opt->error_mask (error frames arrive with f->error set, see can_error.h), SO_TIMESTAMPNS receive
 * times, SO_RXQ_OVFL drop counts (stats.drops), own frames only with opt->receive_own (other
 * sockets on this host see them: CAN_RAW loopback stays on). Classic frames only: the socket does
 * not enable CAN FD. hevlab does not set the bit rate (see docs/can.md: `ip link set can0 up type
 * can bitrate 500000`, needs CAP_NET_ADMIN); an interface that is down is refused with that
 * command in the message. */
int can_socketcan_open(can_bus_t **out, const char *ifname, const can_bus_options_t *opt, char *err,
                       size_t errlen);

/* One acceptance filter of CAN_RAW: a received frame passes when (frame id & mask) == (id & mask)
 * and its format matches (extended). */
typedef struct {
    uint32_t id;
    uint32_t mask;
    bool extended;
} can_socketcan_filter_t;

/* Replaces the receive filters of a socketcan bus (n = 0: receive nothing but error frames).
 * Returns 0, CAN_BUS_UNSUPPORTED on another kind of bus, CAN_BUS_INVALID for n > 64, or
 * CAN_BUS_SYSTEM. Not for a real-time tick. */
int can_socketcan_set_filters(can_bus_t *b, const can_socketcan_filter_t *filters, size_t n);

#endif
