/* CANopen messages on the CAN bus seam: canopen_msg_t <-> can_frame_t, send and receive. */
#include "host/canopen/co_frame.h"

#include <string.h>

int co_msg_from_frame(const can_frame_t *f, canopen_msg_t *m)
{
    if (f->extended || f->rtr || f->error || f->id > CAN_FRAME_STD_ID_MAX || f->dlc > 8u)
        return -1;
    m->cob_id = (uint16_t)f->id;
    m->dlc = f->dlc;
    memcpy(m->data, f->data, 8);
    return 0;
}

void co_frame_from_msg(const canopen_msg_t *m, int64_t timestamp_ns, can_frame_t *f)
{
    memset(f, 0, sizeof *f);
    f->id = m->cob_id;
    f->dlc = m->dlc;
    memcpy(f->data, m->data, 8);
    f->timestamp_ns = timestamp_ns;
}

int co_send(can_bus_t *bus, const canopen_msg_t *m, int64_t timestamp_ns)
{
    can_frame_t f;
    co_frame_from_msg(m, timestamp_ns, &f);
    return can_bus_send(bus, &f);
}
