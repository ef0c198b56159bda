/* Fuzz target: the serial frame decoder (common/link/frame) on an arbitrary byte stream, as the VCU
 * and the PC receive it. */
#include "common/link/frame.h"
#include "tests/fuzz/fuzz_util.h"

/* Promise (no misparsed frame): every frame the decoder delivers is, byte for byte, a valid
 * encoded frame that was on the wire (re-encoding it gives a run of the input), and the counters
 * agree with what it delivered. Polled until false after every byte, as both ends do. */
static int occurs_in(const uint8_t *hay, size_t n, const uint8_t *needle, size_t m)
{
    for (size_t i = 0; i + m <= n; i++)
        if (!memcmp(hay + i, needle, m))
            return 1;
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    frame_decoder_t d;
    frame_decoder_init(&d);
    uint32_t delivered = 0;
    for (size_t i = 0; i < size; i++) {
        frame_decoder_push(&d, data[i]);
        frame_t f;
        while (frame_decoder_poll(&d, &f)) {
            FUZZ_REQUIRE(f.len <= FRAME_MAX_PAYLOAD);
            uint8_t enc[FRAME_MAX_BYTES];
            size_t n = frame_encode(enc, sizeof enc, f.id, f.seq, f.payload, f.len);
            FUZZ_REQUIRE(n == (size_t)f.len + FRAME_OVERHEAD);
            FUZZ_REQUIRE(occurs_in(data, i + 1, enc, n));
            delivered++;
        }
        FUZZ_REQUIRE(d.count <= FRAME_MAX_BYTES);
    }
    FUZZ_REQUIRE(d.stats.frames_ok == delivered);
    FUZZ_REQUIRE(d.stats.bytes_dropped <= size);
    return 0;
}
