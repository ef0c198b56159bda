/* Fuzz target: the PC side's receive path (host/link/serial_link over a socket pair): frames,
 * sequence gaps, command ACKs, message decoding. */
#include <errno.h>
#include <sys/socket.h>

#include "host/link/serial_link.h"
#include "tests/fuzz/fuzz_util.h"

/* Input: MODE, then the bytes the board sends (the other end is closed after them, so the
 * link ends with EOF). MODE bit 0: receive every frame (serial_link_recv); else one command
 * (serial_link_command, id from MODE) that waits for its ACK among the frames. Promises: each
 * frame received is a valid frame of the input, never more frames than the input holds, a
 * sequence gap is counted only between frames, EOF ends the link (-1), nothing blocks. */
typedef struct {
    unsigned frames;
} seen_t;

static void decode(const frame_t *f)
{
    FUZZ_REQUIRE(f->len <= FRAME_MAX_PAYLOAD);
    msg_telemetry_t t;
    msg_ack_t a;
    msg_param_t p;
    msg_info_t i;
    switch (f->id) { /* what hev monitor does with them */
    case MSG_TELEMETRY:
        (void)msg_unpack_telemetry(f->payload, f->len, &t);
        break;
    case MSG_ACK:
        (void)msg_unpack_ack(f->payload, f->len, &a);
        break;
    case MSG_PARAM_VALUE:
        (void)msg_unpack_param(f->payload, f->len, &p);
        break;
    case MSG_INFO:
        (void)msg_unpack_info(f->payload, f->len, &i);
        break;
    default:
        break;
    }
}

static void on_other(void *ctx, const frame_t *f)
{
    ((seen_t *)ctx)->frames++;
    decode(f);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1 || size > 65536)
        return 0;
    int sv[2];
    FUZZ_REQUIRE(socketpair(AF_UNIX, SOCK_STREAM, 0, sv) == 0);
    size_t off = 1;
    while (off < size) {
        ssize_t w = write(sv[1], data + off, size - off);
        FUZZ_REQUIRE(w > 0 || errno == EINTR);
        if (w > 0)
            off += (size_t)w;
    }
    FUZZ_REQUIRE(shutdown(sv[1], SHUT_WR) == 0);
    serial_link_t l;
    memset(&l, 0, sizeof l);
    frame_decoder_init(&l.dec);
    l.fd = sv[0];
    unsigned max_frames = (unsigned)((size - 1) / FRAME_OVERHEAD);
    if (data[0] & 1u) {
        unsigned frames = 0;
        frame_t f;
        int r;
        while ((r = serial_link_recv(&l, &f, 1000)) == 1) {
            decode(&f);
            frames++;
            FUZZ_REQUIRE(frames <= max_frames);
        }
        FUZZ_REQUIRE(r == -1); /* EOF, not a timeout */
        FUZZ_REQUIRE(l.dec.stats.frames_ok == frames);
        FUZZ_REQUIRE(frames == 0 || l.seq_gaps < frames);
    } else {
        seen_t seen = {0};
        uint8_t id = (uint8_t)(data[0] >> 1);
        int r = serial_link_command(&l, id, NULL, 0, 1000, on_other, &seen);
        FUZZ_REQUIRE(r == -100 || (r >= -128 && r <= 127)); /* EOF before an ACK, or its status */
        FUZZ_REQUIRE(seen.frames <= max_frames);
    }
    serial_link_close(&l);
    close(sv[1]);
    return 0;
}
