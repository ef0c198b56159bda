/* Unit tests of host/can/can_udp_codec: python-can's bytes, round trips, malformed datagrams. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <string.h>

#include "host/can/can_bus.h"
#include "host/can/can_udp_codec.h"

/* python-can 4.1 pack_message(Message(timestamp=1.5, arbitration_id=0x123,
 * is_extended_id=False, data=b'\xde\xad')) with msgpack 1.0.3 (use_bin_type=True). */
static const uint8_t python_can_123_dead[156] = {
    0x8b, 0xa9, 0x74, 0x69, 0x6d, 0x65, 0x73, 0x74, 0x61, 0x6d, 0x70, 0xcb, 0x3f, 0xf8, 0x00, 0x00,
    0x00, 0x00, 0x00, 0x00, 0xae, 0x61, 0x72, 0x62, 0x69, 0x74, 0x72, 0x61, 0x74, 0x69, 0x6f, 0x6e,
    0x5f, 0x69, 0x64, 0xcd, 0x01, 0x23, 0xae, 0x69, 0x73, 0x5f, 0x65, 0x78, 0x74, 0x65, 0x6e, 0x64,
    0x65, 0x64, 0x5f, 0x69, 0x64, 0xc2, 0xaf, 0x69, 0x73, 0x5f, 0x72, 0x65, 0x6d, 0x6f, 0x74, 0x65,
    0x5f, 0x66, 0x72, 0x61, 0x6d, 0x65, 0xc2, 0xae, 0x69, 0x73, 0x5f, 0x65, 0x72, 0x72, 0x6f, 0x72,
    0x5f, 0x66, 0x72, 0x61, 0x6d, 0x65, 0xc2, 0xa7, 0x63, 0x68, 0x61, 0x6e, 0x6e, 0x65, 0x6c, 0xc0,
    0xa3, 0x64, 0x6c, 0x63, 0x02, 0xa4, 0x64, 0x61, 0x74, 0x61, 0xc4, 0x02, 0xde, 0xad, 0xa5, 0x69,
    0x73, 0x5f, 0x66, 0x64, 0xc2, 0xae, 0x62, 0x69, 0x74, 0x72, 0x61, 0x74, 0x65, 0x5f, 0x73, 0x77,
    0x69, 0x74, 0x63, 0x68, 0xc2, 0xb5, 0x65, 0x72, 0x72, 0x6f, 0x72, 0x5f, 0x73, 0x74, 0x61, 0x74,
    0x65, 0x5f, 0x69, 0x6e, 0x64, 0x69, 0x63, 0x61, 0x74, 0x6f, 0x72, 0xc2,
};

static can_udp_decoder_t *dec;

static int setup(void **st)
{
    (void)st;
    dec = can_udp_decoder_new();
    return dec ? 0 : -1;
}

static int teardown(void **st)
{
    (void)st;
    can_udp_decoder_free(dec);
    return 0;
}

static void test_encoder_writes_python_cans_bytes(void **st)
{
    (void)st;
    can_frame_t f = {.id = 0x123, .dlc = 2, .data = {0xde, 0xad}};
    uint8_t buf[CAN_UDP_DATAGRAM_MAX];
    size_t n = can_udp_encode(&f, 1.5, buf, sizeof buf);
    assert_int_equal(n, sizeof python_can_123_dead);
    assert_memory_equal(buf, python_can_123_dead, n);
    can_frame_t g;
    char err[160];
    assert_int_equal(can_udp_decode(dec, python_can_123_dead, n, &g, err, sizeof err), 0);
    assert_true(can_frame_equal(&f, &g));
    assert_int_equal(can_udp_encode(&f, 1.5, buf, 100), 0); /* too small: nothing half-written */
}

static void test_round_trip_every_field(void **st)
{
    (void)st;
    uint8_t buf[CAN_UDP_DATAGRAM_MAX];
    char err[160];
    for (unsigned dlc = 0; dlc <= 8; dlc++)
        for (int kind = 0; kind < 5; kind++) {
            can_frame_t f = {.dlc = (uint8_t)dlc};
            switch (kind) {
            case 0:
                f.id = 0x7FF;
                break;
            case 1:
                f.id = 0x1FFFFFFF, f.extended = true;
                break;
            case 2:
                f.id = 0x100, f.rtr = true;
                break;
            case 3:
                f.id = 0x12345, f.extended = true, f.rtr = true;
                break;
            default:
                f.id = 0x244, f.error = true;
                break;
            }
            for (unsigned i = 0; i < dlc && !f.rtr; i++)
                f.data[i] = (uint8_t)(0xA0 + 7 * i + kind);
            size_t n = can_udp_encode(&f, 1700000000.25, buf, sizeof buf);
            assert_true(n > 0 && n <= CAN_UDP_DATAGRAM_MAX);
            can_frame_t g;
            if (can_udp_decode(dec, buf, n, &g, err, sizeof err) != 0)
                fail_msg("dlc %u kind %d: %s", dlc, kind, err);
            assert_true(can_frame_equal(&f, &g));
            assert_int_equal(g.timestamp_ns, 0);
        }
    can_frame_t bad = {.id = 0x800};
    assert_int_equal(can_udp_encode(&bad, 0, buf, sizeof buf), 0);
}

/* A map built from key/value pieces of msgpack bytes. */
static size_t build(uint8_t *out, const char *const *keys, const uint8_t *const *vals,
                    const size_t *vlens, size_t n)
{
    size_t len = 0;
    out[len++] = (uint8_t)(0x80 | n);
    for (size_t i = 0; i < n; i++) {
        size_t kl = strlen(keys[i]);
        out[len++] = (uint8_t)(0xa0 | kl);
        memcpy(out + len, keys[i], kl);
        len += kl;
        memcpy(out + len, vals[i], vlens[i]);
        len += vlens[i];
    }
    return len;
}

/* The byte after the first occurrence of key[0..klen) in buf (the test fails if absent). */
static uint8_t *after(uint8_t *buf, size_t n, const char *key, size_t klen)
{
    for (size_t i = 0; i + klen <= n; i++)
        if (!memcmp(buf + i, key, klen))
            return buf + i + klen;
    fail_msg("'%s' not in the datagram", key);
    return NULL;
}

static void expect_malformed(const uint8_t *buf, size_t n, const char *want)
{
    can_frame_t f = {.id = 0x55};
    char err[160] = "";
    int rc = can_udp_decode(dec, buf, n, &f, err, sizeof err);
    if (rc != CAN_BUS_INVALID || !strstr(err, want))
        fail_msg("rc %d, message '%s' lacks '%s'", rc, err, want);
    assert_int_equal(f.id, 0x55); /* never decoded half */
}

static void test_minimal_map_and_defaults(void **st)
{
    (void)st;
    const char *k[] = {"arbitration_id", "is_extended_id", "dlc", "data"};
    const uint8_t id[] = {0x10}, f_[] = {0xc2}, dlc[] = {0x01}, data[] = {0xc4, 0x01, 0x42};
    const uint8_t *v[] = {id, f_, dlc, data};
    size_t vl[] = {1, 1, 1, 3};
    uint8_t buf[64];
    size_t n = build(buf, k, v, vl, 4);
    can_frame_t g;
    char err[160];
    assert_int_equal(can_udp_decode(dec, buf, n, &g, err, sizeof err), 0);
    assert_int_equal(g.id, 0x10);
    assert_int_equal(g.dlc, 1);
    assert_int_equal(g.data[0], 0x42);
    assert_false(g.rtr || g.error || g.extended);
    expect_malformed(buf, 3 * 4, "ends early"); /* every truncation is refused */
    for (size_t cut = 0; cut < n; cut++) {
        char e2[160];
        assert_int_equal(can_udp_decode(dec, buf, cut, &g, e2, sizeof e2), CAN_BUS_INVALID);
    }
    buf[n] = 0xc0;
    expect_malformed(buf, n + 1, "1 bytes after the map");
    /* a missing required key */
    n = build(buf, k, v, vl, 3);
    expect_malformed(buf, n, "key 'data' missing");
}

static void test_malformed_datagrams_refused_with_reason(void **st)
{
    (void)st;
    const uint8_t garbage[] = "hello, CAN";
    expect_malformed(garbage, sizeof garbage - 1, "not a map (first byte 0x68)");
    expect_malformed(garbage, 0, "empty datagram");
    const uint8_t arr[] = {0x91, 0x01};
    expect_malformed(arr, sizeof arr, "not a map");
    const uint8_t map32[] = {0xdf, 0xff, 0xff, 0xff, 0xff};
    expect_malformed(map32, sizeof map32, "16/32-bit length");
    const uint8_t nested[] = {0x81, 0xa4, 'd', 'a', 't', 'a', 0xdd, 0xff, 0xff, 0xff, 0xff};
    expect_malformed(nested, sizeof nested, "nested array or map");
    const uint8_t longbin[] = {0x81, 0xa4, 'd', 'a', 't', 'a', 0xc6, 0x7f, 0xff, 0xff, 0xff, 0};
    expect_malformed(longbin, sizeof longbin, "ends early (12 bytes) inside the value at byte 6");
    const uint8_t extension[] = {0x81, 0xa4, 'd', 'a', 't', 'a', 0xd4, 0x01, 0x02};
    expect_malformed(extension, sizeof extension, "byte 6 (0xD4): an extension");
    const uint8_t intkey[] = {0x81, 0x01, 0x02};
    expect_malformed(intkey, sizeof intkey, "key 1 is an integer, not a string");
    const uint8_t unknown[] = {0x81, 0xa3, 'f', 'o', 'o', 0xc0};
    expect_malformed(unknown, sizeof unknown, "unknown key 'foo'");
    const uint8_t twice[] = {0x82, 0xa3, 'd', 'l', 'c', 0x01, 0xa3, 'd', 'l', 'c', 0x01};
    expect_malformed(twice, sizeof twice, "key 'dlc' twice");

    /* full maps with one field wrong, starting from hevlab's own encoding */
    uint8_t buf[CAN_UDP_DATAGRAM_MAX];
    can_frame_t f = {.id = 0x123, .dlc = 2, .data = {1, 2}};
    size_t n = can_udp_encode(&f, 1.0, buf, sizeof buf);
    uint8_t *dlc = after(buf, n,
                         "\xa3"
                         "dlc",
                         4);
    *dlc = 9;
    expect_malformed(buf, n, "key 'dlc': 9 is above 8");
    *dlc = 3;
    expect_malformed(buf, n, "key 'dlc' is 3 but 'data' has 2 bytes");
    *dlc = 2;
    uint8_t *ext = after(buf, n, "is_extended_id", 14);
    *ext = 0x01; /* an integer for a boolean */
    expect_malformed(buf, n, "key 'is_extended_id': an integer, not a boolean");
    *ext = 0xc2;
    uint8_t *id = after(buf, n, "arbitration_id", 14); /* cd 01 23 -> cd 08 00 */
    id[1] = 0x08, id[2] = 0x00;
    expect_malformed(buf, n, "standard id 0x800 is above 0x7FF");
    id[1] = 0x01, id[2] = 0x23;
    uint8_t *rtr = after(buf, n, "is_remote_frame", 15);
    *rtr = 0xc3;
    expect_malformed(buf, n, "a remote frame with 2 data bytes");
    uint8_t *err_ = after(buf, n, "is_error_frame", 14);
    *err_ = 0xc3;
    expect_malformed(buf, n, "a remote and an error frame at once");
    *rtr = 0xc2, *err_ = 0xc2;
    uint8_t *brs = after(buf, n, "bitrate_switch", 14);
    *brs = 0xc3;
    expect_malformed(buf, n, "key 'bitrate_switch' set on a classic frame");
    *brs = 0xc2;
    uint8_t *ts = after(buf, n, "timestamp", 9); /* cb + 8 bytes: make it NaN */
    uint8_t saved[9];
    memcpy(saved, ts, 9);
    memcpy(ts, "\xcb\x7f\xf8\x00\x00\x00\x00\x00\x00", 9);
    expect_malformed(buf, n, "not a finite number");
    memcpy(ts, saved, 9);
    uint8_t *chan = after(buf, n, "channel", 7);
    *chan = 0xc3;
    expect_malformed(buf, n, "key 'channel': a boolean, not nil or a string");
    *chan = 0xc0;
    can_frame_t g;
    char e[160];
    assert_int_equal(can_udp_decode(dec, buf, n, &g, e, sizeof e), 0); /* restored: fine again */
}

static void test_fd_frames_are_unsupported_not_malformed(void **st)
{
    (void)st;
    uint8_t buf[CAN_UDP_DATAGRAM_MAX];
    can_frame_t f = {.id = 0x123, .dlc = 2, .data = {1, 2}};
    size_t n = can_udp_encode(&f, 1.0, buf, sizeof buf);
    uint8_t *fd = after(buf, n,
                        "\xa5"
                        "is_fd",
                        6);
    *fd = 0xc3;
    can_frame_t g = {.id = 0x55};
    char err[160];
    assert_int_equal(can_udp_decode(dec, buf, n, &g, err, sizeof err), CAN_BUS_UNSUPPORTED);
    assert_int_equal(g.id, 0x55);
}

static void test_decoder_survives_random_bytes(void **st)
{
    (void)st;
    uint8_t buf[CAN_UDP_DATAGRAM_MAX];
    can_frame_t f = {.id = 0x1ABCDE, .extended = true, .dlc = 8, .data = {1, 2, 3, 4, 5, 6, 7, 8}};
    size_t n = can_udp_encode(&f, 2.0, buf, sizeof buf);
    uint32_t x = 12345;
    unsigned ok = 0;
    for (int round = 0; round < 20000; round++) {
        uint8_t m[CAN_UDP_DATAGRAM_MAX];
        memcpy(m, buf, n);
        for (int k = 0; k < 3; k++) { /* flip a few bytes: a cheap stand-in until the fuzz target */
            x = x * 1103515245u + 12345u;
            m[(x >> 8) % n] = (uint8_t)(x >> 16);
        }
        can_frame_t g;
        char err[160];
        int rc = can_udp_decode(dec, m, n, &g, err, sizeof err);
        assert_true(rc == 0 || rc == CAN_BUS_INVALID || rc == CAN_BUS_UNSUPPORTED);
        if (rc == 0) {
            ok++;
            assert_true(g.dlc <= 8);
            assert_int_equal(can_frame_check(&g, NULL, 0), 0);
        }
    }
    print_message("%u of 20000 mutated datagrams still decoded as valid frames\n", ok);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_encoder_writes_python_cans_bytes),
        cmocka_unit_test(test_round_trip_every_field),
        cmocka_unit_test(test_minimal_map_and_defaults),
        cmocka_unit_test(test_malformed_datagrams_refused_with_reason),
        cmocka_unit_test(test_fd_frames_are_unsupported_not_malformed),
        cmocka_unit_test(test_decoder_survives_random_bytes),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
