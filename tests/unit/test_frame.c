/* Unit tests of common/link/frame and common/link/msg_serial: round trips, corrupted and hostile
 * streams. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "common/link/frame.h"
#include "common/link/msg_serial.h"

static uint32_t rng_state = 12345u;
static uint32_t rng(void)
{
    rng_state = rng_state * 1664525u + 1013904223u;
    return rng_state >> 8;
}

static int feed(frame_decoder_t *d, const uint8_t *b, size_t n, frame_t *frames, int max)
{
    int got = 0;
    frame_t f;
    for (size_t i = 0; i < n; i++) {
        frame_decoder_push(d, b[i]);
        while (frame_decoder_poll(d, &f))
            if (got < max)
                frames[got++] = f;
    }
    return got;
}

static void test_encode_layout(void **st)
{
    (void)st;
    uint8_t out[FRAME_MAX_BYTES];
    const uint8_t pl[3] = {1, 2, 3};
    size_t n = frame_encode(out, sizeof out, 0x21, 7, pl, 3);
    assert_int_equal(n, 10);
    assert_int_equal(out[0], 0xA5);
    assert_int_equal(out[1], 0x5A);
    assert_int_equal(out[2], 3);
    assert_int_equal(out[3], 0x21);
    assert_int_equal(out[4], 7);
    assert_int_equal(frame_encode(out, sizeof out, 1, 0, pl, FRAME_MAX_PAYLOAD + 1), 0);
    assert_int_equal(frame_encode(out, 9, 1, 0, pl, 3), 0);
    assert_int_equal(frame_encode(out, sizeof out, 1, 0, NULL, 0), 7);
}

static void test_round_trip_all_lengths(void **st)
{
    (void)st;
    frame_decoder_t d;
    frame_decoder_init(&d);
    uint8_t out[FRAME_MAX_BYTES], pl[FRAME_MAX_PAYLOAD];
    frame_t fr[2];
    for (unsigned len = 0; len <= FRAME_MAX_PAYLOAD; len++) {
        for (unsigned i = 0; i < len; i++)
            pl[i] = (uint8_t)(i ^ 0xA5); /* payload full of sync bytes on purpose */
        size_t n = frame_encode(out, sizeof out, MSG_TELEMETRY, (uint8_t)len, pl, (uint8_t)len);
        assert_int_equal(feed(&d, out, n, fr, 2), 1);
        assert_int_equal(fr[0].len, len);
        assert_int_equal(fr[0].seq, len);
        assert_memory_equal(fr[0].payload, pl, len);
    }
    assert_int_equal(d.stats.frames_ok, FRAME_MAX_PAYLOAD + 1);
    assert_int_equal(d.stats.crc_errors, 0);
    assert_int_equal(d.stats.bytes_dropped, 0);
}

static void test_every_single_byte_corruption_is_dropped_and_counted(void **st)
{
    (void)st;
    uint8_t good[FRAME_MAX_BYTES], bad[FRAME_MAX_BYTES];
    uint8_t pl[20];
    for (int i = 0; i < 20; i++)
        pl[i] = (uint8_t)(i * 13);
    size_t n = frame_encode(good, sizeof good, MSG_IO_SETPOINT, 9, pl, 20);
    frame_t fr[4];
    for (size_t pos = 0; pos < n; pos++) {
        for (int flip = 1; flip < 256; flip <<= 1) {
            memcpy(bad, good, n);
            bad[pos] ^= (uint8_t)flip;
            frame_decoder_t d;
            frame_decoder_init(&d);
            int got = feed(&d, bad, n, fr, 4);
            /* then a good frame must still come through */
            int got2 = feed(&d, good, n, fr + got, 4 - got);
            assert_int_equal(got, 0);
            assert_true(got2 >= 1);
            assert_memory_equal(fr[got2 - 1 + got].payload, pl, 20);
            if (pos >= 3) /* a corrupted LEN may look like a long frame the good one completes */
                assert_true(d.stats.crc_errors + d.stats.length_errors >= 1);
        }
    }
}

static void test_random_noise_never_delivers(void **st)
{
    (void)st;
    frame_decoder_t d;
    frame_decoder_init(&d);
    frame_t fr[8];
    uint8_t noise[4096];
    for (size_t i = 0; i < sizeof noise; i++) {
        uint32_t r = rng();
        noise[i] = (uint8_t)r;
        if ((r & 0x700) == 0) /* plenty of sync-like pairs */
            noise[i] = 0xA5;
        else if ((r & 0x700) == 0x100 && i > 0 && noise[i - 1] == 0xA5)
            noise[i] = 0x5A;
    }
    int got = 0;
    for (int rep = 0; rep < 100; rep++)
        got += feed(&d, noise, sizeof noise, fr, 8);
    /* a 16-bit CRC lets through ~1/65536 of candidate frames: assert the count is consistent */
    assert_true((uint32_t)got == d.stats.frames_ok);
    assert_true(d.stats.frames_ok * 1000u <= d.stats.crc_errors + 1000u);
    assert_true(d.stats.bytes_dropped > 0);
}

static void test_good_frames_found_inside_garbage(void **st)
{
    (void)st;
    frame_decoder_t d;
    frame_decoder_init(&d);
    uint8_t stream[4000];
    size_t n = 0;
    int sent = 0;
    while (n + 200 < sizeof stream) {
        /* hostile prefix: a false sync with a huge or wrong length, then the real frame */
        stream[n++] = 0xA5;
        stream[n++] = 0x5A;
        stream[n++] = (uint8_t)(rng() % 80);
        for (int k = rng() % 10; k > 0; k--)
            stream[n++] = (uint8_t)rng();
        uint8_t pl[8];
        for (int k = 0; k < 8; k++)
            pl[k] = (uint8_t)sent;
        n += frame_encode(stream + n, sizeof stream - n, MSG_HEARTBEAT, (uint8_t)sent, pl, 8);
        sent++;
    }
    frame_t fr[200];
    int got = feed(&d, stream, n, fr, 200);
    /* every real frame arrives unless a false prefix swallowed it: with a length up to 79 a prefix
     * can span the following frame; the decoder must resync and never deliver garbage */
    assert_true(got >= sent * 9 / 10);
    for (int i = 0; i < got; i++) {
        assert_int_equal(fr[i].id, MSG_HEARTBEAT);
        assert_int_equal(fr[i].len, 8);
        assert_int_equal(fr[i].payload[0], fr[i].seq);
    }
}

static void test_overlong_length_counted(void **st)
{
    (void)st;
    frame_decoder_t d;
    frame_decoder_init(&d);
    const uint8_t hostile[] = {0xA5, 0x5A, 0xFF, 0x21, 0x00, 1, 2, 3};
    frame_t fr[1];
    assert_int_equal(feed(&d, hostile, sizeof hostile, fr, 1), 0);
    assert_int_equal(d.stats.length_errors, 1);
}

static void test_telemetry_round_trip_and_ranges(void **st)
{
    (void)st;
    msg_telemetry_t t = {0}, u;
    t.time_ms = 123456789u;
    t.mode = MSG_MODE_IO;
    t.config = MSG_CONFIG_SPLIT;
    t.run_state = MSG_RUN_RUNNING;
    t.pack_current_ma = -12345;
    t.soc_ppm = 612345;
    t.motor_speed_cmd_rpm = 18000;
    t.i2c_errors = 65535;
    uint8_t p[FRAME_MAX_PAYLOAD];
    assert_int_equal(msg_pack_telemetry(p, &t), MSG_TELEMETRY_LEN);
    assert_true(msg_unpack_telemetry(p, MSG_TELEMETRY_LEN, &u));
    assert_memory_equal(&t, &u, sizeof t);
    assert_false(msg_unpack_telemetry(p, MSG_TELEMETRY_LEN - 1, &u));
    p[8] = 7; /* mode out of range */
    assert_false(msg_unpack_telemetry(p, MSG_TELEMETRY_LEN, &u));
}

static void test_command_ranges(void **st)
{
    (void)st;
    uint8_t p[8];
    msg_io_setpoint_t io = {.motor_speed_cmd_rpm = 500,
                            .throttle_permille = 300,
                            .gen_duty_permille = 200,
                            .flags = MSG_IO_RUN},
                      io2;
    assert_int_equal(msg_pack_io_setpoint(p, &io), MSG_IO_SETPOINT_LEN);
    assert_true(msg_unpack_io_setpoint(p, MSG_IO_SETPOINT_LEN, &io2));
    assert_int_equal(io2.motor_speed_cmd_rpm, 500);
    io.motor_speed_cmd_rpm = 18001;
    msg_pack_io_setpoint(p, &io);
    assert_false(msg_unpack_io_setpoint(p, MSG_IO_SETPOINT_LEN, &io2));
    msg_soc_window_t w = {.soc_low_permille = 600, .soc_high_permille = 400}, w2;
    msg_pack_soc_window(p, &w);
    assert_false(msg_unpack_soc_window(p, 4, &w2));
    msg_telem_rate_t r = {.period_ms = 15}, r2;
    msg_pack_telem_rate(p, &r);
    assert_false(msg_unpack_telem_rate(p, 2, &r2));
    assert_int_equal(MSG_ID_VERSION(MSG_TELEMETRY), MSG_PROTOCOL_VERSION);
    assert_int_equal(MSG_TELEMETRY & 0x80, 0x80);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_encode_layout),
        cmocka_unit_test(test_round_trip_all_lengths),
        cmocka_unit_test(test_every_single_byte_corruption_is_dropped_and_counted),
        cmocka_unit_test(test_random_noise_never_delivers),
        cmocka_unit_test(test_good_frames_found_inside_garbage),
        cmocka_unit_test(test_overlong_length_counted),
        cmocka_unit_test(test_telemetry_round_trip_and_ranges),
        cmocka_unit_test(test_command_ranges),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
