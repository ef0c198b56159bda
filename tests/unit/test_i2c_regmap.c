/* Unit tests of common/link/i2c_regmap: snapshot, auto-increment, config writes, CRC check on the
 * master. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "common/link/i2c_regmap.h"

static void read_block(i2c_regmap_t *r, uint8_t *b)
{
    i2c_regmap_on_start(r);
    i2c_regmap_on_write(r, 0);
    for (int i = 0; i < I2C_BLOCK_LEN; i++)
        b[i] = i2c_regmap_on_read(r);
}

static void test_block_round_trip(void **st)
{
    (void)st;
    i2c_regmap_t r;
    i2c_regmap_init(&r);
    i2c_speed_report_t rep = {.status = I2C_STATUS_RUNNING,
                              .seq = 42,
                              .motor_rpm = 17999,
                              .engine_rpm = 8000,
                              .generator_rpm = 30000,
                              .age_ms = 3,
                              .errors = 1,
                              .reset_cause = 8},
                       got;
    i2c_regmap_set_report(&r, &rep);
    uint8_t b[I2C_BLOCK_LEN];
    read_block(&r, b);
    assert_true(i2c_speed_decode_block(b, &got));
    assert_int_equal(got.motor_rpm, 17999);
    assert_int_equal(got.engine_rpm, 8000);
    assert_int_equal(got.generator_rpm, 30000);
    assert_int_equal(got.seq, 42);
    assert_int_equal(got.reset_cause, 8);
}

static void test_snapshot_is_consistent(void **st)
{
    (void)st;
    i2c_regmap_t r;
    i2c_regmap_init(&r);
    i2c_speed_report_t a = {.seq = 1, .motor_rpm = 100, .engine_rpm = 200, .generator_rpm = 300},
                       b2 = {.seq = 2, .motor_rpm = 101, .engine_rpm = 201, .generator_rpm = 301},
                       got;
    i2c_regmap_set_report(&r, &a);
    i2c_regmap_on_start(&r);
    i2c_regmap_on_write(&r, 0); /* latch */
    uint8_t b[I2C_BLOCK_LEN];
    for (int i = 0; i < 8; i++)
        b[i] = i2c_regmap_on_read(&r);
    i2c_regmap_set_report(&r, &b2); /* update in the middle of the read */
    for (int i = 8; i < I2C_BLOCK_LEN; i++)
        b[i] = i2c_regmap_on_read(&r);
    assert_true(i2c_speed_decode_block(b, &got));
    assert_int_equal(got.seq, 1);
    assert_int_equal(got.generator_rpm, 300);
}

/* Before the application's first report (the speed board's first tick after a reset) a block
 * read is a valid block: speeds 0, not running. Its CRC byte was left at 0 and failed. */
static void test_block_before_first_report_is_valid(void **st)
{
    (void)st;
    i2c_regmap_t r;
    i2c_regmap_init(&r);
    uint8_t b[I2C_BLOCK_LEN];
    read_block(&r, b);
    i2c_speed_report_t got = {.status = 0xFF, .motor_rpm = 1};
    assert_true(i2c_speed_decode_block(b, &got));
    assert_int_equal(got.status & I2C_STATUS_RUNNING, 0);
    assert_int_equal(got.motor_rpm, 0);
    assert_int_equal(got.engine_rpm, 0);
    assert_int_equal(got.generator_rpm, 0);
    assert_int_equal(r.live[I2C_REG_CFG_TIMEOUT_10MS], 50); /* the configuration defaults stay */
}

static void test_corruption_rejected(void **st)
{
    (void)st;
    i2c_speed_report_t rep = {.seq = 9,
                              .motor_rpm = 1234,
                              .engine_rpm = 5678,
                              .generator_rpm = 9012},
                       got;
    uint8_t b[I2C_BLOCK_LEN];
    i2c_speed_encode_block(b, &rep);
    for (int i = 0; i < I2C_BLOCK_LEN; i++)
        for (int bit = 0; bit < 8; bit++) {
            b[i] ^= (uint8_t)(1u << bit);
            assert_false(i2c_speed_decode_block(b, &got));
            b[i] ^= (uint8_t)(1u << bit);
        }
    uint8_t ones[I2C_BLOCK_LEN];
    for (int i = 0; i < I2C_BLOCK_LEN; i++)
        ones[i] = 0xFF; /* what an absent slave (pulled-up bus) reads as */
    assert_false(i2c_speed_decode_block(ones, &got));
}

static void test_config_writes_checked(void **st)
{
    (void)st;
    i2c_regmap_t r;
    i2c_regmap_init(&r);
    i2c_regmap_on_start(&r);
    i2c_regmap_on_write(&r, I2C_REG_CFG_MOTOR_EPR);
    i2c_regmap_on_write(&r, 4);  /* motor */
    i2c_regmap_on_write(&r, 0);  /* engine: invalid, ignored */
    i2c_regmap_on_write(&r, 49); /* generator: invalid */
    i2c_regmap_on_write(&r, 20); /* timeout */
    assert_int_equal(r.live[I2C_REG_CFG_MOTOR_EPR], 4);
    assert_int_equal(r.live[I2C_REG_CFG_ENGINE_EPR], 1);
    assert_int_equal(r.live[I2C_REG_CFG_GEN_EPR], 1);
    assert_int_equal(r.live[I2C_REG_CFG_TIMEOUT_10MS], 20);
    /* read-only registers cannot be written */
    i2c_regmap_on_start(&r);
    i2c_regmap_on_write(&r, I2C_REG_WHO_AM_I + 1);
    i2c_regmap_on_write(&r, 0x77);
    assert_int_equal(r.live[I2C_REG_VERSION], I2C_SPEED_VERSION);
    /* reads past the map give 0xFF */
    i2c_regmap_on_start(&r);
    i2c_regmap_on_write(&r, 0x40);
    assert_int_equal(i2c_regmap_on_read(&r), 0xFF);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_block_round_trip),
        cmocka_unit_test(test_snapshot_is_consistent),
        cmocka_unit_test(test_block_before_first_report_is_valid),
        cmocka_unit_test(test_corruption_rejected),
        cmocka_unit_test(test_config_writes_checked),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
