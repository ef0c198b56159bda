/* UDP-multicast virtual CAN bus of the seam (udp:GROUP[:PORT]), joinable by python-can
 * udp_multicast. */
#ifndef CAN_UDP_H
#define CAN_UDP_H

#include <stddef.h>

#include "host/can/can_bus.h"

#define CAN_UDP_DEFAULT_GROUP_V4 "239.74.163.2"
#define CAN_UDP_DEFAULT_GROUP_V6 "ff15:7079:7468:6f6e:6465:6d6f:6d63:6173"
#define CAN_UDP_DEFAULT_PORT 43113

/* Opens the virtual bus GROUP[:PORT] as can_bus_open("udp:...") does (see can_bus.h for the forms).
 * Receives on a socket bound to the port on every address (SO_REUSEADDR, as python-can does) that
 * joined the group on the default interface; sends from a second socket connected to the group
 * (hop limit opt->hop_limit, default 0: the datagrams never leave this machine; multicast loopback
 * on), whose source address and port identify our own frames when they come back: they are
 * dropped (stats.own_filtered) unless opt->receive_own. Each datagram is one python-can
 * message (can_udp_codec.h); a datagram that is not exactly one valid classic frame is counted in
 * stats.malformed (the reason in can_bus_last_problem) and skipped, a CAN FD one in
 * stats.unsupported. */
int can_udp_open(can_bus_t **out, const char *group_port, const can_bus_options_t *opt, char *err,
                 size_t errlen);

#endif
