/* Fuzz target: the serial frame encoder into the decoder (common/link/frame), behind noise: what is
 * sent is what is received. */
#include "common/link/frame.h"
#include "tests/fuzz/fuzz_util.h"

/* Input: NOISE_LEN, noise bytes, then frames as ID SEQ LEN PAYLOAD... (LEN taken modulo 49).
 * Noise without a sync byte is dropped (and counted exactly); every frame encoded is then
 * delivered, in order, with its id, sequence and payload; nothing else is. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1)
        return 0;
    size_t noise = data[0] < size - 1 ? data[0] : size - 1;
    const uint8_t *p = data + 1 + noise;
    size_t left = size - 1 - noise;
    frame_decoder_t d;
    frame_decoder_init(&d);
    uint32_t clean_noise = 0;
    for (size_t i = 0; i < noise; i++) {
        uint8_t b = data[1 + i] == FRAME_SYNC0 ? 0x00 : data[1 + i];
        frame_decoder_push(&d, b);
        frame_t f;
        FUZZ_REQUIRE(!frame_decoder_poll(&d, &f));
        clean_noise++;
    }
    uint32_t frames = 0;
    while (left >= 3) {
        uint8_t id = p[0], seq = p[1], len = (uint8_t)(p[2] % (FRAME_MAX_PAYLOAD + 1u));
        p += 3;
        left -= 3;
        uint8_t payload[FRAME_MAX_PAYLOAD] = {0};
        size_t take = len < left ? len : left;
        memcpy(payload, p, take);
        p += take;
        left -= take;
        uint8_t enc[FRAME_MAX_BYTES];
        size_t n = frame_encode(enc, sizeof enc, id, seq, payload, len);
        FUZZ_REQUIRE(n == (size_t)len + FRAME_OVERHEAD);
        FUZZ_REQUIRE(frame_encode(enc, n - 1, id, seq, payload, len) == 0); /* too small: refused */
        int got = 0;
        for (size_t i = 0; i < n; i++) {
            frame_decoder_push(&d, enc[i]);
            frame_t f;
            while (frame_decoder_poll(&d, &f)) {
                FUZZ_REQUIRE(i == n - 1 && !got);
                FUZZ_REQUIRE(f.id == id && f.seq == seq && f.len == len);
                FUZZ_REQUIRE(!memcmp(f.payload, payload, len));
                got = 1;
            }
        }
        FUZZ_REQUIRE(got);
        frames++;
    }
    FUZZ_REQUIRE(d.stats.frames_ok == frames);
    FUZZ_REQUIRE(d.stats.bytes_dropped == clean_noise);
    FUZZ_REQUIRE(d.stats.crc_errors == 0 && d.stats.length_errors == 0);
    return 0;
}
