/* CANopen messages on the CAN bus seam: canopen_msg_t <-> can_frame_t, send and receive. */
#ifndef CO_FRAME_H
#define CO_FRAME_H

#include <stdint.h>

#include "common/link/canopen.h"
#include "host/can/can_bus.h"

/* A received frame as a CANopen message: 0, or -1 for a frame CANopen does not use (extended
 * id, remote request, error frame) — the caller counts it. */
int co_msg_from_frame(const can_frame_t *f, canopen_msg_t *m);
void co_frame_from_msg(const canopen_msg_t *m, int64_t timestamp_ns, can_frame_t *f);

/* Sends m without blocking (can_bus_send's result). timestamp_ns goes with the frame on mem:. */
int co_send(can_bus_t *bus, const canopen_msg_t *m, int64_t timestamp_ns);

#endif
