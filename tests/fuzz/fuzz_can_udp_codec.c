/* Fuzz target: the virtual CAN bus's datagrams (host/can/can_udp_codec: python-can's msgpack map,
 * strictly decoded). */
#include "host/can/can_bus.h"
#include "host/can/can_udp_codec.h"
#include "tests/fuzz/fuzz_util.h"

/* Promises: a datagram either decodes into a frame that passes can_frame_check, or is refused
 * (CAN_BUS_INVALID with a one-line reason, CAN_BUS_UNSUPPORTED for CAN FD) leaving *f as it
 * was; a decoded frame encodes into a datagram that decodes to the same frame. One decoder
 * for the whole run, as a receiver keeps it (its memory zone reused between datagrams). */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static can_udp_decoder_t *dec;
    if (!dec)
        dec = can_udp_decoder_new();
    FUZZ_REQUIRE(dec != NULL);
    can_frame_t f, untouched;
    memset(&f, 0x5A, sizeof f);
    untouched = f;
    char err[256] = "";
    int rc = can_udp_decode(dec, data, size, &f, err, sizeof err);
    if (rc != 0) {
        FUZZ_REQUIRE(rc == CAN_BUS_INVALID || rc == CAN_BUS_UNSUPPORTED);
        FUZZ_REQUIRE(rc != CAN_BUS_INVALID || (err[0] != '\0' && strchr(err, '\n') == NULL));
        FUZZ_REQUIRE(!memcmp(&f, &untouched, sizeof f));
        return 0;
    }
    FUZZ_REQUIRE(can_frame_check(&f, NULL, 0) == 0);
    FUZZ_REQUIRE(f.timestamp_ns == 0);
    uint8_t buf[CAN_UDP_DATAGRAM_MAX];
    size_t n = can_udp_encode(&f, 1.5, buf, sizeof buf);
    FUZZ_REQUIRE(n > 0 && n <= sizeof buf);
    can_frame_t back;
    FUZZ_REQUIRE(can_udp_decode(dec, buf, n, &back, err, sizeof err) == 0);
    FUZZ_REQUIRE(can_frame_equal(&f, &back));
    return 0;
}
