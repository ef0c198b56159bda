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
    int io_errno;      /* errno of the last failed read or write; 0 = the port closed (EOF) */
} serial_link_t;

/* True when baud is a rate serial_link_open() can set: 9600, 19200, 38400, 57600, 115200, 230400. */
int serial_link_baud_supported(uint32_t baud);
/* Opens port raw 8N1 at baud (ignored on a pseudo-terminal) and discards whatever the port had
 * received before (stale telemetry). The port must be a terminal or pseudo-terminal and baud
 * supported. 0, or -1 with err ("PORT: ..."). */
int serial_link_open(serial_link_t *l, const char *port, uint32_t baud, char *err, int err_len);
void serial_link_close(serial_link_t *l);
/* Sends one frame. 0 or -1 (io_errno set). */
int serial_link_send(serial_link_t *l, uint8_t id, const uint8_t *payload, uint8_t len);
/* Waits up to timeout_ms for the next valid frame: 1 = got one, 0 = timeout, -1 = error/EOF
 * (io_errno set). */
int serial_link_recv(serial_link_t *l, frame_t *out, int timeout_ms);
/* serial_link_command() on a timeout and on an I/O error (the ACK statuses are 0 or negative
 * small numbers, msg_ack_status_t). */
#define SERIAL_LINK_TIMEOUT 1
#define SERIAL_LINK_IO_ERROR (-100)
/* Sends a command and waits (up to timeout_ms) for its ACK, passing other frames to on_other.
 * Returns the ACK status (msg_ack_status_t), SERIAL_LINK_TIMEOUT or SERIAL_LINK_IO_ERROR. */
int serial_link_command(serial_link_t *l, uint8_t id, const uint8_t *payload, uint8_t len, int timeout_ms,
                        void (*on_other)(void *ctx, const frame_t *f), void *ctx);
/* What the last I/O error was, for a message: strerror(io_errno), or "port closed" for EOF. */
const char *serial_link_io_error(const serial_link_t *l);

#endif
