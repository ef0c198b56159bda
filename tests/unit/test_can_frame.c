/* Unit tests of host/can/can_frame and can_error: candump text both ways, checks, error frames. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <string.h>

#include "host/can/can_error.h"
#include "host/can/can_frame.h"

static void roundtrip(const char *text, uint32_t id, bool ext, bool rtr, bool error, unsigned dlc,
                      const char *hex)
{
    can_frame_t f;
    char err[128], out[CAN_FRAME_TEXT_MAX];
    assert_int_equal(can_frame_parse(text, &f, err, sizeof err), 0);
    assert_int_equal(f.id, id);
    assert_int_equal(f.extended, ext);
    assert_int_equal(f.rtr, rtr);
    assert_int_equal(f.error, error);
    assert_int_equal(f.dlc, dlc);
    for (unsigned i = 0; !rtr && i < dlc; i++) {
        unsigned v;
        sscanf(hex + 2 * i, "%2x", &v);
        assert_int_equal(f.data[i], v);
    }
    assert_int_equal(can_frame_check(&f, NULL, 0), 0);
    size_t n = can_frame_format(&f, out, sizeof out);
    assert_int_equal(n, strlen(out));
    can_frame_t g;
    assert_int_equal(can_frame_parse(out, &g, err, sizeof err), 0);
    assert_true(can_frame_equal(&f, &g));
}

static void test_parse_cansend_forms(void **st)
{
    (void)st;
    roundtrip("123#DEADBEEF", 0x123, false, false, false, 4, "DEADBEEF");
    roundtrip("1F334455#", 0x1F334455, true, false, false, 0, "");
    roundtrip("123#R", 0x123, false, true, false, 0, "");
    roundtrip("123#R5", 0x123, false, true, false, 5, "");
    roundtrip("7FF#0011223344556677", 0x7FF, false, false, false, 8, "0011223344556677");
    roundtrip("5AA#11.22.33.44", 0x5AA, false, false, false, 4, "11223344");
    roundtrip("00000123#ab", 0x123, true, false, false, 1, "AB");
    roundtrip("000#", 0, false, false, false, 0, "");
    roundtrip("20000040#0000000000000000", 0x40, false, false, true, 8, "0000000000000000");
}

static void test_format_matches_candump(void **st)
{
    (void)st;
    char out[CAN_FRAME_TEXT_MAX];
    can_frame_t f = {.id = 0x12, .dlc = 2, .data = {0xde, 0xad}};
    can_frame_format(&f, out, sizeof out);
    assert_string_equal(out, "012#DEAD");
    f = (can_frame_t){.id = 0x1234, .extended = true, .rtr = true, .dlc = 8};
    can_frame_format(&f, out, sizeof out);
    assert_string_equal(out, "00001234#R8");
    f = (can_frame_t){.id = 0x44, .error = true, .dlc = 8, .data = {0, 0x10}};
    can_frame_format(&f, out, sizeof out);
    assert_string_equal(out, "20000044#0010000000000000");
    char small[8] = "x";
    assert_int_equal(can_frame_format(&f, small, sizeof small), 0);
    assert_string_equal(small, "");
}

static void expect_bad(const char *text, const char *want)
{
    can_frame_t f;
    char err[128] = "";
    assert_int_equal(can_frame_parse(text, &f, err, sizeof err), -1);
    if (!strstr(err, want))
        fail_msg("'%s': message '%s' lacks '%s'", text, err, want);
}

static void test_parse_rejects_with_position(void **st)
{
    (void)st;
    expect_bad("", "empty frame");
    expect_bad("123", "no '#'");
    expect_bad("12#00", "id of 2 hex digits");
    expect_bad("1234#00", "id of 4 hex digits");
    expect_bad("123456789#", "longer than 8");
    expect_bad("12G#00", "column 3: 'G' is not a hex digit of the id");
    expect_bad("800#00", "standard id 800 is above 7FF");
    expect_bad("40000000#", "extended id 40000000 is above 1FFFFFFF");
    expect_bad("60000000#", "bits above 3FFFFFFF");
    expect_bad("123#DEADBEE", "odd number of data digits");
    expect_bad("123#DEADBEEG", "column 12: 'G' is not a hex digit");
    expect_bad("123#001122334455667788", "column 21: more than 8 data bytes");
    expect_bad("123#R9", "column 6: remote-request length '9'");
    expect_bad("123#R12", "column 7: '2' after the remote request");
    expect_bad("20000004#R", "error frame cannot be a remote request");
    expect_bad("123#00 11", "column 7: a space");
    expect_bad("123#00\x01", "0x01");
}

static void test_check(void **st)
{
    (void)st;
    char err[128];
    can_frame_t f = {.id = 0x800};
    assert_int_equal(can_frame_check(&f, err, sizeof err), -1);
    assert_non_null(strstr(err, "standard id 0x800 is above 0x7FF"));
    f = (can_frame_t){.id = 0x20000000, .extended = true};
    assert_int_equal(can_frame_check(&f, err, sizeof err), -1);
    f = (can_frame_t){.id = 1, .dlc = 9};
    assert_int_equal(can_frame_check(&f, err, sizeof err), -1);
    assert_non_null(strstr(err, "dlc 9"));
    f = (can_frame_t){.id = 1, .rtr = true, .error = true};
    assert_int_equal(can_frame_check(&f, err, sizeof err), -1);
    f = (can_frame_t){.id = 0x1FFFFFFF, .extended = true, .dlc = 8};
    assert_int_equal(can_frame_check(&f, err, sizeof err), 0);
}

static void test_error_frames_decoded(void **st)
{
    (void)st;
    can_frame_t f;
    char err[128], text[256];
    can_error_info_t e;
    /* bus-off + controller tx error passive + counters, as the kernel's
     * can_bus_off/can_change_state */
    assert_int_equal(can_frame_parse("20000244#0020000000008001", &f, err, sizeof err), 0);
    assert_int_equal(can_error_decode(&f, &e), 0);
    assert_true(e.bus_off);
    assert_true(e.controller);
    assert_true(e.tx_passive);
    assert_true(e.error_passive);
    assert_false(e.rx_passive);
    assert_true(e.counters_valid);
    assert_int_equal(e.tx_errors, 0x80);
    assert_int_equal(e.rx_errors, 1);
    can_error_text(&f, text, sizeof text);
    assert_string_equal(
        text, "bus-off; error passive; controller: tx-error-passive; tx errors 128, rx errors 1");
    /* lost arbitration at bit 7 */
    assert_int_equal(can_frame_parse("20000002#07", &f, err, sizeof err), 0);
    can_error_decode(&f, &e);
    assert_true(e.lost_arbitration);
    assert_int_equal(e.lost_arbitration_bit, 7);
    can_error_text(&f, text, sizeof text);
    assert_string_equal(text, "lost arbitration at bit 7");
    /* protocol violation: stuff error at the data section, plus no ACK */
    assert_int_equal(can_frame_parse("20000028#0000040A", &f, err, sizeof err), 0);
    can_error_text(&f, text, sizeof text);
    assert_string_equal(text, "protocol violation: stuff (location 0x0A); no ACK on transmission");
    /* rx overflow from the controller */
    assert_int_equal(can_frame_parse("20000004#0001", &f, err, sizeof err), 0);
    can_error_decode(&f, &e);
    assert_true(e.rx_overflow);
    /* a data frame is not an error frame; a short buffer truncates like snprintf */
    assert_int_equal(can_frame_parse("123#00", &f, err, sizeof err), 0);
    assert_int_equal(can_error_decode(&f, &e), -1);
    can_error_text(&f, text, sizeof text);
    assert_string_equal(text, "not an error frame");
    assert_int_equal(can_frame_parse("200001C4#0010", &f, err, sizeof err), 0);
    char tiny[10];
    size_t n = can_error_text(&f, tiny, sizeof tiny);
    assert_int_equal(n, 9);
    assert_string_equal(tiny, "bus-off; ");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parse_cansend_forms),
        cmocka_unit_test(test_format_matches_candump),
        cmocka_unit_test(test_parse_rejects_with_position),
        cmocka_unit_test(test_check),
        cmocka_unit_test(test_error_frames_decoded),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
