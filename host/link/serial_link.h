/* Host side of the PC <-> VCU serial link: raw tty (or pseudo-terminal), frames in and out,
 * statistics. */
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

/* True when baud is a rate serial_link_open() can set: 9600, 19200, 38400, 57600, 115200, 230400.
 */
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
int serial_link_command(serial_link_t *l, uint8_t id, const uint8_t *payload, uint8_t len,
                        int timeout_ms, void (*on_other)(void *ctx, const frame_t *f), void *ctx);
/* Same, but sends the identical frame again (same sequence number) when an attempt got no answer
 * within attempt_ms, at most tries times in all; an ACK of any attempt answers. The board cannot
 * tell a retry from a new command: a retried START whose first ACK was lost is refused as "bad
 * state" (the first one started the board). *sent (may be NULL) = how many times it was sent. */
int serial_link_command_tries(serial_link_t *l, uint8_t id, const uint8_t *payload, uint8_t len,
                              int attempt_ms, int tries, int *sent,
                              void (*on_other)(void *ctx, const frame_t *f), void *ctx);
/* Waits, sending nothing, until the board is up after the port was opened: an Uno resets when its
 * port opens (DTR) and its bootloader listens for about 0.5-1 s, so anything sent earlier is lost
 * or taken by the bootloader. Up = its INFO frame (it sends one at boot), or telemetry arriving for
 * SERIAL_LINK_RUNNING_MS (a board that did not reset). Every frame goes to on_other.
 * SERIAL_LINK_BOOT_INFO, SERIAL_LINK_BOOT_RUNNING, 0 = nothing within timeout_ms, -1 = I/O error.
 */
#define SERIAL_LINK_BOOT_INFO 1
#define SERIAL_LINK_BOOT_RUNNING 2
#define SERIAL_LINK_RUNNING_MS 250
int serial_link_wait_boot(serial_link_t *l, int timeout_ms,
                          void (*on_other)(void *ctx, const frame_t *f), void *ctx);
/* For adapters without auto-reset: clears HUPCL, so closing the port does not drop DTR (and the
 * next open does not raise it again: no reset edge on a board that has the DTR capacitor). 0 or -1.
 */
int serial_link_keep_dtr(serial_link_t *l);
/* What the last I/O error was, for a message: strerror(io_errno), or "port closed" for EOF. */
const char *serial_link_io_error(const serial_link_t *l);

#endif
