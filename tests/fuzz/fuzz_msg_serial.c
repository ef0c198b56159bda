/* Fuzz target: the serial messages both ways (common/link/msg_serial): every unpacker on arbitrary
 * payloads, every packer on arbitrary values. */
#include "common/link/msg_serial.h"
#include "tests/fuzz/fuzz_util.h"

/* Input: KIND, then a payload (at most FRAME_MAX_PAYLOAD bytes, as a frame carries).
 * Promises: an unpacker reads only its own lengths (the payload sits in a buffer of exactly that
 * size; one length for every message but MSG_CYCLE_WRITE's min..max) and refuses any other; an
 * accepted payload is the canonical encoding of what it decoded
 * (pack gives the same bytes: no two payloads mean the same message, none is misread). Packing
 * arbitrary values writes exactly the message's length, and whatever of it the unpacker accepts
 * packs back to the same bytes. */
typedef bool (*unpack_fn)(const uint8_t *p, uint8_t len, void *m);
typedef uint8_t (*pack_fn)(uint8_t *p, const void *m);

/* Typed wrappers, so that every call goes through its own prototype. */
#define WRAP(name, type)                                                                           \
    static bool unpack_##name(const uint8_t *p, uint8_t len, void *m)                              \
    {                                                                                              \
        return msg_unpack_##name(p, len, (type *)m);                                               \
    }                                                                                              \
    static uint8_t pack_##name(uint8_t *p, const void *m)                                          \
    {                                                                                              \
        return msg_pack_##name(p, (const type *)m);                                                \
    }
static uint8_t msg_pack_u8(uint8_t *p, const msg_u8_t *m) /* the protocol has no packer for it */
{
    p[0] = m->value;
    return MSG_U8_LEN;
}
WRAP(telemetry, msg_telemetry_t)
WRAP(soc_window, msg_soc_window_t)
WRAP(driver_speed, msg_driver_speed_t)
WRAP(telem_rate, msg_telem_rate_t)
WRAP(param, msg_param_t)
WRAP(io_setpoint, msg_io_setpoint_t)
WRAP(ack, msg_ack_t)
WRAP(info, msg_info_t)
WRAP(u8, msg_u8_t)
WRAP(cycle_write, msg_cycle_write_t)
#define KIND(name, type, len) KIND_RANGE(name, type, len, len)
#define KIND_RANGE(name, type, min, max)                                                           \
    {                                                                                              \
        unpack_##name, pack_##name, sizeof(type), min, max                                         \
    }

static const struct {
    unpack_fn unpack;
    pack_fn pack;
    size_t size;
    uint8_t min_len, max_len;
} kinds[] = {
    KIND(telemetry, msg_telemetry_t, MSG_TELEMETRY_LEN),
    KIND(soc_window, msg_soc_window_t, MSG_SOC_WINDOW_LEN),
    KIND(driver_speed, msg_driver_speed_t, MSG_DRIVER_SPEED_LEN),
    KIND(telem_rate, msg_telem_rate_t, MSG_TELEM_RATE_LEN),
    KIND(param, msg_param_t, MSG_PARAM_LEN),
    KIND(io_setpoint, msg_io_setpoint_t, MSG_IO_SETPOINT_LEN),
    KIND(ack, msg_ack_t, MSG_ACK_LEN),
    KIND(info, msg_info_t, MSG_INFO_LEN),
    KIND(u8, msg_u8_t, MSG_U8_LEN),
    KIND_RANGE(cycle_write, msg_cycle_write_t, MSG_CYCLE_WRITE_MIN_LEN, 2u + MSG_CYCLE_CHUNK_MAX),
};
#define KINDS (sizeof kinds / sizeof kinds[0])

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1)
        return 0;
    const size_t k = data[0] % KINDS;
    size_t len = size - 1 > FRAME_MAX_PAYLOAD ? FRAME_MAX_PAYLOAD : size - 1;
    uint8_t *payload = malloc(len ? len : 1);
    FUZZ_REQUIRE(payload != NULL);
    memcpy(payload, data + 1, len);
    /* one way: bytes -> message -> bytes */
    union {
        msg_telemetry_t t;
        uint8_t raw[128];
    } m, m2;
    memset(&m, 0, sizeof m);
    bool ok = kinds[k].unpack(payload, (uint8_t)len, &m);
    FUZZ_REQUIRE(!ok || (len >= kinds[k].min_len && len <= kinds[k].max_len));
    if (ok) {
        uint8_t again[FRAME_MAX_PAYLOAD];
        FUZZ_REQUIRE(kinds[k].pack(again, &m) == len);
        FUZZ_REQUIRE(!memcmp(again, payload, len));
    }
    /* the other way: arbitrary values -> bytes -> message -> bytes */
    memset(&m2, 0, sizeof m2);
    memcpy(&m2, data + 1, size - 1 < kinds[k].size ? size - 1 : kinds[k].size);
    uint8_t wire[FRAME_MAX_PAYLOAD + 1];
    memset(wire, 0xEE, sizeof wire);
    uint8_t n = kinds[k].pack(wire, &m2);
    /* a fixed length exactly; MSG_CYCLE_WRITE's offset and its (clipped) bytes */
    FUZZ_REQUIRE(n <= kinds[k].max_len && wire[n] == 0xEE);
    FUZZ_REQUIRE(kinds[k].min_len != kinds[k].max_len ? n >= 2u : n == kinds[k].min_len);
    memset(&m, 0, sizeof m);
    if (kinds[k].unpack(wire, n, &m)) {
        uint8_t again[FRAME_MAX_PAYLOAD];
        FUZZ_REQUIRE(kinds[k].pack(again, &m) == n && !memcmp(again, wire, n));
    }
    /* a payload shorter than the shortest is refused */
    FUZZ_REQUIRE(!kinds[k].unpack(wire, (uint8_t)(kinds[k].min_len - 1u), &m));
    free(payload);
    return 0;
}
