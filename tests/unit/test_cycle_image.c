/* Unit tests of the VCU's EEPROM drive-cycle image (common/vehicle/cycle_image): the UDDS image
 * the firmware is built with, the header's range checks, the CRC over header and code. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "tests/unit/udds_decimph.h"

#include "common/link/msg_serial.h"
#include "common/link/msg_wire.h"
#include "common/vehicle/cycle_code.h"
#include "common/vehicle/cycle_image.h"

#define AREA_BYTES MSG_CYCLE_AREA_BYTES /* 896 B */
#define MAX_N 4096u

static uint16_t v[MAX_N];
static uint8_t img[2048];

/* The UDDS in whole 0.1 mph (tests/unit/udds_decimph.h). */
static uint16_t load_udds(void)
{
    return udds_decimph(v, MAX_N);
}

static void udds_image_is_header_and_code(void **state)
{
    (void)state;
    uint16_t n = load_udds();
    size_t len;
    uint16_t bad;
    assert_int_equal(cycle_image_build(v, n, img, AREA_BYTES, &len, &bad), CORE_OK);
    assert_int_equal(len, 8u + 766u); /* the 766 B of test_cycle_code behind the header */
    cycle_image_header_t h;
    assert_int_equal(cycle_image_header_read(img, AREA_BYTES, &h), CORE_OK);
    assert_int_equal(h.samples, 1370);
    assert_int_equal(h.max_raw, 567); /* 56.7 mph */
    assert_int_equal(h.code_bytes, 766);
    const uint8_t *code = img + CYCLE_IMAGE_HEADER_BYTES;
    assert_int_equal(h.crc, cycle_image_crc(img, code, h.code_bytes));
    cycle_code_t c; /* the code decodes to the samples */
    cycle_code_init(&c, code, h.samples);
    for (uint16_t i = 0; i < n; i++)
        assert_int_equal(cycle_code_sample(&c, i), v[i]);
    /* one byte short of the area: refused, nothing claimed written */
    assert_int_equal(cycle_image_build(v, n, img, len - 1u, &len, &bad), CORE_ERR_OVERFLOW);
}

static void crc_sees_every_flipped_bit(void **state)
{
    (void)state;
    uint16_t n = load_udds();
    size_t len;
    uint16_t bad;
    assert_int_equal(cycle_image_build(v, n, img, AREA_BYTES, &len, &bad), CORE_OK);
    uint16_t crc = wire_get_u16(img + CYCLE_IMAGE_AT_CRC);
    const uint8_t *code = img + CYCLE_IMAGE_HEADER_BYTES;
    for (size_t i = 0; i < len; i++) {
        if (i == CYCLE_IMAGE_AT_CRC || i == CYCLE_IMAGE_AT_CRC + 1u)
            continue;
        for (uint8_t b = 0; b < 8; b++) {
            img[i] ^= (uint8_t)(1u << b);
            assert_int_not_equal(cycle_image_crc(img, code, 766), crc);
            img[i] ^= (uint8_t)(1u << b);
        }
    }
    assert_int_equal(cycle_image_crc(img, code, 766), crc);
}

/* a header of these fields */
static core_err_t header(uint16_t samples, uint16_t max_raw, uint16_t code_bytes, size_t cap)
{
    uint8_t hdr[CYCLE_IMAGE_HEADER_BYTES] = {0};
    wire_put_u16(hdr + CYCLE_IMAGE_AT_SAMPLES, samples);
    wire_put_u16(hdr + CYCLE_IMAGE_AT_MAX_RAW, max_raw);
    wire_put_u16(hdr + CYCLE_IMAGE_AT_CODE_BYTES, code_bytes);
    cycle_image_header_t h;
    return cycle_image_header_read(hdr, cap, &h);
}

static void header_fields_in_range_only(void **state)
{
    (void)state;
    assert_int_equal(header(1370, 567, 766, AREA_BYTES), CORE_OK);
    assert_int_equal(header(2, 1, 1, 9), CORE_OK); /* the smallest: 2 samples of 3 bits */
    assert_int_equal(header(1, 567, 1, AREA_BYTES), CORE_ERR_RANGE);        /* one sample */
    assert_int_equal(header(0xFFFF, 567, 766, AREA_BYTES), CORE_ERR_RANGE); /* erased EEPROM */
    assert_int_equal(header(0, 0, 0, AREA_BYTES), CORE_ERR_RANGE);          /* zeroed */
    assert_int_equal(header(1370, 0, 766, AREA_BYTES), CORE_ERR_RANGE);     /* no maximum */
    assert_int_equal(header(1370, 1024, 766, AREA_BYTES), CORE_ERR_RANGE);  /* above 10 bits */
    assert_int_equal(header(1370, 567, 513, AREA_BYTES), CORE_ERR_RANGE);   /* < 3 bits a sample */
    assert_int_equal(header(1370, 567, 514, AREA_BYTES), CORE_OK);
    assert_int_equal(header(16, 567, 31, AREA_BYTES), CORE_ERR_RANGE); /* > 15 bits a sample */
    assert_int_equal(header(16, 567, 30, AREA_BYTES), CORE_OK);
    assert_int_equal(header(1370, 567, 766, 773), CORE_ERR_RANGE); /* beyond the area */
    assert_int_equal(header(1370, 567, 766, 774), CORE_OK);
    cycle_image_header_t h;
    assert_int_equal(cycle_image_header_read(NULL, AREA_BYTES, &h), CORE_ERR_NULL);
}

static void build_refusals(void **state)
{
    (void)state;
    size_t len;
    uint16_t bad = 0;
    uint16_t zero[3] = {0, 0, 0};
    assert_int_equal(cycle_image_build(zero, 3, img, AREA_BYTES, &len, &bad), CORE_ERR_PARAM);
    uint16_t jump[3] = {0, 10, 90}; /* d2 = 70 at sample 2 */
    assert_int_equal(cycle_image_build(jump, 3, img, AREA_BYTES, &len, &bad), CORE_ERR_RANGE);
    assert_int_equal(bad, 2);
    assert_int_equal(cycle_image_build(jump, 1, img, AREA_BYTES, &len, &bad), CORE_ERR_EMPTY);
    assert_int_equal(cycle_image_build(jump, 3, img, 7, &len, &bad), CORE_ERR_OVERFLOW);
    assert_int_equal(cycle_image_build(NULL, 3, img, AREA_BYTES, &len, &bad), CORE_ERR_NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(udds_image_is_header_and_code),
        cmocka_unit_test(crc_sees_every_flipped_bit),
        cmocka_unit_test(header_fields_in_range_only),
        cmocka_unit_test(build_refusals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
