/* In-process CAN bus of the seam (mem:NAME): several nodes, deterministic, for lockstep simulation.
 */
#ifndef CAN_MEM_H
#define CAN_MEM_H

#include <stddef.h>

#include "host/can/can_bus.h"

/* Opens a node on the in-process bus NAME, as can_bus_open("mem:NAME") does. The bus exists while
 * one of its nodes is open. A frame sent by one node is queued, in send order, at every other node
 * (and at the sender too with opt->receive_own); it arrives with the timestamp_ns the sender put in
 * it, so a simulation that stamps frames with its own time gets identical runs. A node whose queue
 * (opt->mem_queue_frames) is full drops the frame and counts it in its stats.drops; the sender
 * never blocks. The fd is an eventfd readable while the node's queue holds a frame. Thread-safe:
 * nodes may live in different threads of the process. */
int can_mem_open(can_bus_t **out, const char *name, const can_bus_options_t *opt, char *err,
                 size_t errlen);

/* Frames waiting at a mem: node (0 for another kind of bus). */
size_t can_mem_pending(const can_bus_t *b);

#endif
