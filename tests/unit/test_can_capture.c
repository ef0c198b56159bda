/* Unit tests of host/can/can_capture: candump -L lines both ways, pcap bytes, unbuffered writes. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "host/can/can_capture.h"

static char dir[] = "/tmp/can-test-capture-XXXXXX";

static int setup(void **st)
{
    (void)st;
    return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **st)
{
    (void)st;
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    return system(cmd);
}

static size_t slurp(const char *path, uint8_t *buf, size_t cap)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    size_t n = fread(buf, 1, cap, f);
    fclose(f);
    return n;
}

static const can_frame_t frames[] = {
    {.id = 0x123, .dlc = 4, .data = {0xde, 0xad, 0xbe, 0xef}, .timestamp_ns = 1700000000123456789},
    {.id = 0x1F334455, .extended = true, .timestamp_ns = 1700000000200000000},
    {.id = 0x100, .rtr = true, .dlc = 3, .timestamp_ns = 1700000001000001000},
    {.id = 0x40, .error = true, .dlc = 8, .data = {0, 0x20}, .timestamp_ns = 1700000002000000000},
};

static void test_log_file_is_candump_L(void **st)
{
    (void)st;
    char path[96], err[160];
    snprintf(path, sizeof path, "%s/a.log", dir);
    can_capture_t *c = can_capture_open(path, "vcan0", err, sizeof err);
    assert_non_null(c);
    for (size_t i = 0; i < 4; i++)
        assert_int_equal(can_capture_write(c, &frames[i]), 0);
    /* written through at once: readable before close (a killed run keeps it) */
    uint8_t buf[1024];
    size_t n = slurp(path, buf, sizeof buf - 1);
    buf[n] = 0;
    assert_string_equal((char *)buf, "(1700000000.123456) vcan0 123#DEADBEEF\n"
                                     "(1700000000.200000) vcan0 1F334455#\n"
                                     "(1700000001.000001) vcan0 100#R3\n"
                                     "(1700000002.000000) vcan0 20000040#0020000000000000\n");
    assert_int_equal(can_capture_count(c), 4);
    assert_int_equal(can_capture_close(c), 0);
    /* and each line parses back */
    char *line = strtok((char *)buf, "\n");
    for (size_t i = 0; i < 4; i++, line = strtok(NULL, "\n")) {
        can_frame_t g;
        char chan[16];
        assert_int_equal(can_capture_parse_log_line(line, &g, chan, sizeof chan, err, sizeof err),
                         0);
        assert_true(can_frame_equal(&g, &frames[i]));
        assert_int_equal(g.timestamp_ns / 1000, frames[i].timestamp_ns / 1000);
        assert_string_equal(chan, "vcan0");
    }
}

static void test_pcap_bytes(void **st)
{
    (void)st;
    char path[96], err[160];
    snprintf(path, sizeof path, "%s/a.pcap", dir);
    can_capture_t *c = can_capture_open(path, "udp", err, sizeof err);
    assert_non_null(c);
    for (size_t i = 0; i < 4; i++)
        assert_int_equal(can_capture_write(c, &frames[i]), 0);
    uint8_t b[512];
    size_t n = slurp(path, b, sizeof b);
    assert_int_equal(n, 24 + 4 * 32);
    const uint8_t head[24] = {0xd4, 0xc3, 0xb2, 0xa1, 2,  0, 4, 0, 0,   0, 0, 0,
                              0,    0,    0,    0,    16, 0, 0, 0, 227, 0, 0, 0};
    assert_memory_equal(b, head, 24);
    const uint8_t rec0[32] = {0x00, 0xf1, 0x53, 0x65, 0x40, 0xe2, 0x01, 0x00, 16,   0, 0,
                              0,    16,   0,    0,    0,    0x00, 0x00, 0x01, 0x23, 4, 0,
                              0,    0,    0xde, 0xad, 0xbe, 0xef, 0,    0,    0,    0};
    assert_memory_equal(b + 24, rec0, 32);           /* 1700000000 s, 123456 us; id big-endian */
    const uint8_t id1[4] = {0x9f, 0x33, 0x44, 0x55}; /* CAN_EFF_FLAG | id */
    assert_memory_equal(b + 24 + 32 + 16, id1, 4);
    const uint8_t id2[4] = {0x40, 0x00, 0x01, 0x00}; /* CAN_RTR_FLAG | 0x100 */
    assert_memory_equal(b + 24 + 64 + 16, id2, 4);
    assert_int_equal(b[24 + 64 + 20], 3);
    const uint8_t id3[4] = {0x20, 0x00, 0x00, 0x40}; /* CAN_ERR_FLAG | bus-off */
    assert_memory_equal(b + 24 + 96 + 16, id3, 4);
    assert_int_equal(can_capture_close(c), 0);
}

static void test_open_and_parse_errors(void **st)
{
    (void)st;
    char err[200], chan[16];
    assert_null(can_capture_open("/tmp/can-x.txt", "can0", err, sizeof err));
    assert_non_null(strstr(err, "ends in .log (candump -L) or .pcap"));
    assert_null(can_capture_open("/nonexistent/dir/x.log", "can0", err, sizeof err));
    assert_non_null(strstr(err, "/nonexistent/dir/x.log: cannot write"));
    assert_null(can_capture_open("/tmp/can-x.log", "has space", err, sizeof err));
    assert_int_equal(can_capture_format_for(".pcap"), -1);
    can_frame_t f;
    static const struct {
        const char *line, *want;
    } bad[] = {
        {"1700000000.123456 can0 123#00", "column 1"},
        {"(1700000000.1234) can0 123#00", "column 17: want six digits"},
        {"(x.123456) can0 123#00", "column 2: want seconds"},
        {"(1700000000.123456) can0", "column 21: want a channel"},
        {"(1700000000.123456) can0 12G#00", "frame at column 26: column 3: 'G'"},
        {"(1700000000.123456) can0 123#00 extra", "frame at column 26: column 7: a space"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        err[0] = 0;
        assert_int_equal(
            can_capture_parse_log_line(bad[i].line, &f, chan, sizeof chan, err, sizeof err), -1);
        if (!strstr(err, bad[i].want))
            fail_msg("'%s': '%s' lacks '%s'", bad[i].line, err, bad[i].want);
    }
    assert_int_equal(
        can_capture_parse_log_line("(1.000000) c 001#\r\n", &f, chan, sizeof chan, err, sizeof err),
        0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_log_file_is_candump_L),
        cmocka_unit_test(test_pcap_bytes),
        cmocka_unit_test(test_open_and_parse_errors),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
