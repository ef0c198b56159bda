/* Host side of the PC <-> VCU serial link: raw tty (or pseudo-terminal), frames in and out, statistics. */
#ifndef SERIAL_LINK_H
#define SERIAL_LINK_H

#include <stdint.h>

#include "common/link/frame.h"
#include "common/link/msg_serial.h"

typedef struct {
    int fd;
    frame_decoder_t dec;
    uint8_t tx_seq;
    int have_seq;
    uint8_t last_seq;
    uint32_t seq_gaps; /* frames from the board missing in the sequence */
    uint8_t rx[256];   /* bytes read but not yet given to the decoder: it holds one frame, so it */
    size_t rx_len;     /* is fed one byte at a time and polled after each (several frames can */
    size_t rx_pos;     /* arrive in one read) */
} serial_link_t;

/* Opens port raw 8N1 at baud (ignored on a pseudo-terminal). 0, or -1 with err. */
int serial_link_open(serial_link_t *l, const char *port, uint32_t baud, char *err, int err_len);
void serial_link_close(serial_link_t *l);
/* Sends one frame. 0 or -1. */
int serial_link_send(serial_link_t *l, uint8_t id, const uint8_t *payload, uint8_t len);
/* Waits up to timeout_ms for the next valid frame: 1 = got one, 0 = timeout, -1 = error/EOF. */
int serial_link_recv(serial_link_t *l, frame_t *out, int timeout_ms);
/* Sends a command and waits (up to timeout_ms) for its ACK, passing other frames to on_other.
 * Returns the ACK status (>= MSG_ACK_* values), or 1 on timeout, -100 on an I/O error. */
int serial_link_command(serial_link_t *l, uint8_t id, const uint8_t *payload, uint8_t len, int timeout_ms,
                        void (*on_other)(void *ctx, const frame_t *f), void *ctx);

#endif
