/* Serial frame codec (PC <-> VCU): sync, length, id, sequence, payload, CRC-16;
 * docs/protocol-serial.md. */
#ifndef FRAME_H
#define FRAME_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* On the wire: A5 5A LEN ID SEQ PAYLOAD[LEN] CRC_LO CRC_HI.
 * CRC-16/CCITT-FALSE over LEN, ID, SEQ and the payload (not the sync bytes). */
#define FRAME_SYNC0 0xA5u
#define FRAME_SYNC1 0x5Au
#define FRAME_MAX_PAYLOAD 48u
#define FRAME_HEADER_BYTES 5u /* sync0 sync1 len id seq */
#define FRAME_OVERHEAD 7u     /* header + 2 CRC bytes */
#define FRAME_MAX_BYTES (FRAME_MAX_PAYLOAD + FRAME_OVERHEAD)

typedef struct {
    uint8_t id;
    uint8_t seq;
    uint8_t len;
    uint8_t payload[FRAME_MAX_PAYLOAD];
} frame_t;

/* Counters of what the decoder saw; bad frames are counted and dropped, never delivered. */
typedef struct {
    uint32_t frames_ok;
    uint32_t crc_errors;    /* a complete candidate frame whose CRC did not match */
    uint32_t length_errors; /* LEN above FRAME_MAX_PAYLOAD */
    uint32_t bytes_dropped; /* bytes skipped while hunting for a sync (noise, resync) */
} frame_stats_t;

typedef struct {
    uint8_t buf[FRAME_MAX_BYTES];
    uint8_t count;
    frame_stats_t stats;
} frame_decoder_t;

/* Writes one frame into out (out_size >= len + FRAME_OVERHEAD). Returns the byte count, 0 if
 * len > FRAME_MAX_PAYLOAD, out is too small or a pointer is NULL (payload may be NULL if len = 0).
 */
size_t frame_encode(uint8_t *out, size_t out_size, uint8_t id, uint8_t seq, const uint8_t *payload,
                    uint8_t len);

void frame_decoder_init(frame_decoder_t *d);
/* Appends one received byte (drops the oldest buffered byte, counted, if the buffer is full;
 * that cannot happen when frame_decoder_poll is called until false after every push). */
void frame_decoder_push(frame_decoder_t *d, uint8_t byte);
/* Extracts the next valid frame from the buffered bytes into *out. Returns false when no complete
 * valid frame is buffered. After a CRC or length error it resynchronises on the byte after the
 * false sync, so a good frame hidden inside garbage is still found. Call until it returns false. */
bool frame_decoder_poll(frame_decoder_t *d, frame_t *out);

#endif
