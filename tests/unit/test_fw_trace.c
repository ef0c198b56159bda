/* Unit tests of common/link/msg_trace (AVR <-> host step record) and common/hev/settings_vcu. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "common/link/msg_trace.h"
#include "common/hev/settings_vcu.h"

/* Every field at an extreme of its type (sign bits, all bits of u16) survives the 52-byte record.
 */
static void test_trace_round_trip_bit_exact(void **st)
{
    (void)st;
    vcu_inputs_t in, in2;
    vcu_outputs_t out, out2;
    memset(&in, 0, sizeof in);
    memset(&out, 0, sizeof out);
    in.ref_speed_mmps = -1234567; /* negative: sign extension */
    in.dial_permille = 333;
    in.motor_speed_rpm = 65535; /* all bits of a u16 */
    in.engine_speed_rpm = 0;
    in.generator_speed_rpm = 0x8001; /* top and bottom bit */
    in.pack_voltage_mv = 7234;
    in.pack_current_ma = -17000;
    in.run = true;
    out.motor_speed_cmd_rpm = 17999;
    out.motor_enable = true;
    out.engine_ignition = false;
    out.starter_on = true;
    out.throttle_permille = 180;
    out.generator_duty_permille = 950;
    out.generator_current_cmd_ma = INT32_MIN;
    out.ref_speed_mmps = INT32_MAX;
    out.soc_ppm = 612345;
    out.engine_state = 2;
    out.strategy_phase = 1;
    out.flags = 0xA5A5;
    uint8_t rec[MSG_TRACE_BYTES + 1];
    rec[MSG_TRACE_BYTES] = 0x5A; /* guard: the record is exactly MSG_TRACE_BYTES */
    msg_trace_pack(rec, 123456, 10000, &in, &out);
    assert_int_equal(rec[MSG_TRACE_BYTES], 0x5A);
    assert_int_equal(MSG_TRACE_BYTES, 52);
    uint32_t step, dt;
    memset(&in2, 0, sizeof in2);
    memset(&out2, 0, sizeof out2);
    msg_trace_unpack(rec, &step, &dt, &in2, &out2);
    assert_int_equal(step, 123456);
    assert_int_equal(dt, 10000);
    assert_int_equal(in2.ref_speed_mmps, -1234567);
    assert_int_equal(in2.dial_permille, 333);
    assert_int_equal(in2.motor_speed_rpm, 65535);
    assert_int_equal(in2.engine_speed_rpm, 0);
    assert_int_equal(in2.generator_speed_rpm, 0x8001);
    assert_int_equal(in2.pack_voltage_mv, 7234);
    assert_int_equal(in2.pack_current_ma, -17000);
    assert_true(in2.run);
    assert_true(out2.motor_enable && out2.starter_on && !out2.engine_ignition);
    assert_int_equal(out2.motor_speed_cmd_rpm, 17999);
    assert_int_equal(out2.throttle_permille, 180);
    assert_int_equal(out2.generator_duty_permille, 950);
    assert_true(out2.generator_current_cmd_ma == INT32_MIN);
    assert_true(out2.ref_speed_mmps == INT32_MAX);
    assert_int_equal(out2.soc_ppm, 612345);
    assert_int_equal(out2.flags, 0xA5A5);
    assert_int_equal(out2.engine_state, 2);
    assert_int_equal(out2.strategy_phase, 1);
    assert_int_equal(rec[0], 0x40); /* little-endian 123456 = 0x01E240 */
    assert_int_equal(rec[1], 0xE2);
    assert_int_equal(rec[2], 0x01);
    assert_int_equal(rec[3], 0x00);
    /* the record is the value's bytes whatever the padding of the structs: pack(unpack(rec)) == rec
     */
    uint8_t rec2[MSG_TRACE_BYTES];
    msg_trace_pack(rec2, step, dt, &in2, &out2);
    assert_memory_equal(rec, rec2, MSG_TRACE_BYTES);
}

/* The EEPROM settings land in the compiled VCU (the firmware's path and the host's replay). */
static void test_settings_map_onto_vcu(void **st)
{
    (void)st;
    settings_t s;
    settings_defaults(&s);
    settings_set(&s, SET_CONFIG, VCU_CONFIG_SPLIT);
    settings_set(&s, SET_SOC_LOW_PERMILLE, 350);
    settings_set(&s, SET_SOC_HIGH_PERMILLE, 650);
    settings_set(&s, SET_CS_SOC_PERMILLE, 450);
    settings_set(&s, SET_MODE, 1);
    /* the settings over the compiled defaults (the firmware's path), in integers */
    vcu_coef_t k;
    assert_int_equal(settings_to_vcu_coef(&s, &k), CORE_OK);
    assert_int_equal(k.config, VCU_CONFIG_SPLIT);
    assert_int_equal(k.mode, VCU_MODE_DRIVER);
    assert_int_equal(k.thermostat.soc_low_ppm, 350000);
    assert_int_equal(k.thermostat.soc_high_ppm, 650000);
    assert_int_equal(k.follower.soc_min_ppm, 350000);
    assert_int_equal(k.split.cs_soc_ppm, 450000);
    assert_true(k.cycle == NULL && k.ref_table == NULL);
    s.value[SET_SOC_LOW_PERMILLE] = 700; /* inconsistent window */
    assert_int_not_equal(settings_to_vcu_coef(&s, &k), CORE_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_trace_round_trip_bit_exact),
        cmocka_unit_test(test_settings_map_onto_vcu),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
