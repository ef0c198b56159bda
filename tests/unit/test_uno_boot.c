/* sim/avr/uno_boot_hex (the bootloader image of `hevlab uno sim`): Intel HEX read strictly, every
 * bad record refused with the file, the line and what is wrong. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "sim/avr/uno_boot.h"
#include "sim/avr/uno_boot_hex.h"

static char path[64];
static uint8_t mem[UNO_FLASH_BYTES];

static int read_text(const char *text, uno_hex_span_t *span, char *err, size_t err_len)
{
    snprintf(path, sizeof path, "/tmp/test_uno_boot_XXXXXX");
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    assert_int_equal(write(fd, text, strlen(text)), (ssize_t)strlen(text));
    close(fd);
    memset(mem, 0xFF, sizeof mem);
    int rc = uno_hex_read(path, mem, sizeof mem, span, err, err_len);
    unlink(path);
    return rc;
}

/* optiboot's own tail: data at 0x7E00, the version word at 0x7FFE, a start-address record (03) */
static const char good[] = ":047E0000112484B70E\n"
                           ":027FFE00040479\n"
                           ":0400000300007E007B\n"
                           ":00000001FF\n";

static void test_reads_data_and_span(void **state)
{
    (void)state;
    uno_hex_span_t s;
    char err[200] = "";
    assert_int_equal(read_text(good, &s, err, sizeof err), 0);
    assert_int_equal(s.lo, 0x7E00);
    assert_int_equal(s.hi, 0x8000);
    assert_int_equal(s.bytes, 6);
    assert_int_equal(mem[0x7E00], 0x11);
    assert_int_equal(mem[0x7E03], 0xB7);
    assert_int_equal(mem[0x7E04], 0xFF); /* not written */
    assert_int_equal(mem[0x7FFE], 0x04);
}

static void test_extended_linear_address(void **state)
{
    (void)state;
    uno_hex_span_t s;
    char err[200] = "";
    /* 04 record: upper address 0x0001 -> 0x10000, past the 32 KB flash */
    assert_int_equal(
        read_text(":020000040001F9\n:0100000055AA\n:00000001FF\n", &s, err, sizeof err), -1);
    assert_non_null(strstr(err, ":2: 1 bytes at 0x10000 do not fit the 32768-byte flash"));
    /* base 0xFFFF0000 + address 0xFFFF: the end address wraps past 2^32 (found by fuzz_uno_hex's
     * review: the check once added before comparing, and wrote far outside the flash) */
    assert_int_equal(
        read_text(":02000004FFFFFC\n:02FFFF000102FD\n:00000001FF\n", &s, err, sizeof err), -1);
    assert_non_null(strstr(err, ":2: 2 bytes at 0xffffffff do not fit the 32768-byte flash"));
}

static void expect_refused(const char *text, const char *want)
{
    uno_hex_span_t s;
    char err[300] = "";
    assert_int_equal(read_text(text, &s, err, sizeof err), -1);
    if (!strstr(err, want))
        fail_msg("error '%s' lacks '%s'", err, want);
    if (strncmp(err, path, strlen(path)) != 0)
        fail_msg("error '%s' does not start with the file name", err);
}

static void test_refuses_bad_records(void **state)
{
    (void)state;
    expect_refused(":047E0000112484B7B2\n:00000001FF\n",
                   ":1: checksum 0xb2, the record's bytes need 0x0e");
    expect_refused(":00000001FF\n:047E0000112484B70E\n",
                   ":2: a record after the end-of-file record");
    expect_refused("047E0000112484B7B1\n", ":1: a record starts with ':'");
    expect_refused(":047E0000112484G70E\n", ":1: column 16: 'G' is not a hex digit");
    expect_refused(":047E0000112484B70\n", ":1: 17 hex digits after ':'");
    expect_refused(":057E0000112484B70E\n", ":1: the record holds 9 bytes, its byte count says 5");
    expect_refused(":047E0000112484B70E\n", ":1: no end-of-file record");
    expect_refused(":00000006FA\n", ":1: record type 0x06 is not Intel HEX");
    expect_refused(":02000001AABB98\n", ":1: an end-of-file record carries no data");
    expect_refused(":00000001FF\n", "no data records");
    expect_refused(":048000000102030472\n:00000001FF\n", ":1: 4 bytes at 0x08000 do not fit");
}

static void test_missing_file(void **state)
{
    (void)state;
    uno_hex_span_t s;
    char err[200] = "";
    assert_int_equal(uno_hex_read("/nonexistent/boot.hex", mem, sizeof mem, &s, err, sizeof err),
                     -1);
    assert_non_null(strstr(err, "/nonexistent/boot.hex: No such file"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reads_data_and_span),
        cmocka_unit_test(test_extended_linear_address),
        cmocka_unit_test(test_refuses_bad_records),
        cmocka_unit_test(test_missing_file),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
