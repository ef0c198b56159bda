/* Serial frame codec: encoder and a resynchronising byte-stream decoder (no heap, no stdio). */
#include "common/link/frame.h"

#include <string.h>

#include "common/base/crc.h"

size_t frame_encode(uint8_t *out, size_t out_size, uint8_t id, uint8_t seq, const uint8_t *payload,
                    uint8_t len)
{
    if (!out || (len > 0 && !payload) || len > FRAME_MAX_PAYLOAD ||
        out_size < (size_t)len + FRAME_OVERHEAD)
        return 0;
    out[0] = FRAME_SYNC0;
    out[1] = FRAME_SYNC1;
    out[2] = len;
    out[3] = id;
    out[4] = seq;
    if (len > 0)
        memcpy(out + FRAME_HEADER_BYTES, payload, len);
    uint16_t crc = crc16(out + 2, (size_t)len + 3u);
    out[FRAME_HEADER_BYTES + len] = (uint8_t)crc;
    out[FRAME_HEADER_BYTES + len + 1] = (uint8_t)(crc >> 8);
    return (size_t)len + FRAME_OVERHEAD;
}

/* The decoder's counters are 32-bit: one out-of-line add (the AVR spends 30-40 B of flash on each
 * inline 32-bit increment of a static structure). */
__attribute__((noinline)) static void count(uint32_t *c, uint8_t n)
{
    *c += n;
}

void frame_decoder_init(frame_decoder_t *d)
{
    memset(d, 0, sizeof *d);
}

static void drop_front(frame_decoder_t *d, uint8_t n)
{
    if (n >= d->count) {
        d->count = 0;
        return;
    }
    /* a forward copy (the destination is below the source): the VCU links no memmove for it */
    uint8_t rest = (uint8_t)(d->count - n);
    for (uint8_t i = 0; i < rest; i++)
        d->buf[i] = d->buf[i + n];
    d->count = rest;
}

void frame_decoder_push(frame_decoder_t *d, uint8_t byte)
{
    if (d->count >= FRAME_MAX_BYTES) {
        drop_front(d, 1);
        count(&d->stats.bytes_dropped, 1);
    }
    d->buf[d->count++] = byte;
}

bool frame_decoder_poll(frame_decoder_t *d, frame_t *out)
{
    for (;;) {
        /* hunt for "A5 5A" at the front */
        uint8_t skip = 0;
        while (skip < d->count && !(d->buf[skip] == FRAME_SYNC0 &&
                                    (skip + 1 >= d->count || d->buf[skip + 1] == FRAME_SYNC1)))
            skip++;
        if (skip > 0) {
            count(&d->stats.bytes_dropped, skip);
            drop_front(d, skip);
        }
        if (d->count < FRAME_HEADER_BYTES)
            return false;
        uint8_t len = d->buf[2];
        if (len > FRAME_MAX_PAYLOAD) {
            count(&d->stats.length_errors, 1);
            count(&d->stats.bytes_dropped, 1);
            drop_front(d, 1);
            continue;
        }
        uint8_t total = (uint8_t)(len + FRAME_OVERHEAD);
        if (d->count < total)
            return false;
        uint16_t crc = crc16(d->buf + 2, (size_t)len + 3u);
        uint16_t got = (uint16_t)(d->buf[FRAME_HEADER_BYTES + len] |
                                  ((uint16_t)d->buf[FRAME_HEADER_BYTES + len + 1] << 8));
        if (crc != got) {
            count(&d->stats.crc_errors, 1);
            count(&d->stats.bytes_dropped, 1);
            drop_front(d, 1);
            continue;
        }
        out->len = len;
        out->id = d->buf[3];
        out->seq = d->buf[4];
        memcpy(out->payload, d->buf + FRAME_HEADER_BYTES, len);
        drop_front(d, total);
        count(&d->stats.frames_ok, 1);
        return true;
    }
}
