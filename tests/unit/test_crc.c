/* Unit tests of common/base/crc: published check values and incremental use. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "common/base/crc.h"

static const uint8_t check[] = "123456789";

static void test_crc16_check_value(void **st)
{
    (void)st;
    assert_int_equal(crc16(check, 9), 0x29B1); /* CRC-16/CCITT-FALSE catalogue check */
    assert_int_equal(crc16(check, 0), 0xFFFF);
}

static void test_crc16_incremental(void **st)
{
    (void)st;
    uint16_t c = CRC16_INIT;
    for (int i = 0; i < 9; i++)
        c = crc16_update(c, check[i]);
    assert_int_equal(c, 0x29B1);
    const uint8_t a = 'A';
    assert_int_equal(crc16(&a, 1), 0xB915); /* CCITT-FALSE of "A" */
}

static void test_crc8_check_value(void **st)
{
    (void)st;
    assert_int_equal(crc8(check, 9), 0xF4); /* CRC-8/SMBus catalogue check */
    assert_int_equal(crc8(check, 0), 0x00);
}

static void test_crc16_detects_single_bit_flips(void **st)
{
    (void)st;
    uint8_t buf[32];
    for (int i = 0; i < 32; i++)
        buf[i] = (uint8_t)(i * 37 + 11);
    uint16_t ref = crc16(buf, sizeof buf);
    for (int bit = 0; bit < 32 * 8; bit++) {
        buf[bit / 8] ^= (uint8_t)(1u << (bit % 8));
        assert_int_not_equal(crc16(buf, sizeof buf), ref);
        buf[bit / 8] ^= (uint8_t)(1u << (bit % 8));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crc16_check_value),
        cmocka_unit_test(test_crc16_incremental),
        cmocka_unit_test(test_crc8_check_value),
        cmocka_unit_test(test_crc16_detects_single_bit_flips),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
