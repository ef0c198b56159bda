/* Unit tests of common/msg_trace (AVR <-> host step record) and common/settings_vcu (settings -> VCU params). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "msg_trace.h"
#include "settings_vcu.h"

static void test_trace_round_trip_bit_exact(void **st)
{
    (void)st;
    vcu_inputs_t in, in2;
    vcu_outputs_t out, out2;
    memset(&in, 0, sizeof in);
    memset(&out, 0, sizeof out);
    in.ref_speed_mps = 1.2345678f;
    in.dial_frac = 0.3333333f;
    in.motor_speed_rpm = 17999.5f;
    in.engine_speed_rpm = -0.0f;
    in.generator_speed_rpm = 1e-30f;
    in.pack_voltage_mv = 7234;
    in.pack_current_ma = -17000;
    in.run = true;
    out.motor_speed_cmd_rpm = 3276.25f;
    out.motor_enable = true;
    out.engine_ignition = false;
    out.starter_on = true;
    out.throttle_frac = 0.18f;
    out.generator_duty = 0.95f;
    out.generator_current_cmd_a = 6.0f;
    out.ref_speed_mps = 4.4704f;
    out.soc_ppm = 612345;
    out.engine_state = 2;
    out.strategy_phase = 1;
    out.flags = 0xA5A5;
    uint8_t rec[MSG_TRACE_BYTES];
    msg_trace_pack(rec, 123456, 10000, &in, &out);
    uint32_t step, dt;
    memset(&in2, 0, sizeof in2);
    memset(&out2, 0, sizeof out2);
    msg_trace_unpack(rec, &step, &dt, &in2, &out2);
    assert_int_equal(step, 123456);
    assert_int_equal(dt, 10000);
    assert_memory_equal(&in.ref_speed_mps, &in2.ref_speed_mps, 4);
    assert_memory_equal(&in.engine_speed_rpm, &in2.engine_speed_rpm, 4); /* -0 keeps its sign */
    assert_memory_equal(&in.generator_speed_rpm, &in2.generator_speed_rpm, 4);
    assert_int_equal(in2.pack_current_ma, -17000);
    assert_true(in2.run);
    assert_true(out2.motor_enable && out2.starter_on && !out2.engine_ignition);
    assert_memory_equal(&out.throttle_frac, &out2.throttle_frac, 4);
    assert_int_equal(out2.soc_ppm, 612345);
    assert_int_equal(out2.flags, 0xA5A5);
    assert_int_equal(out2.engine_state, 2);
    assert_int_equal(rec[0], 0x40); /* little-endian 123456 = 0x01E240 */
    assert_int_equal(rec[1], 0xE2);
}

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
    vcu_params_t p;
    assert_int_equal(settings_to_vcu_params(&s, &p), CORE_OK);
    assert_int_equal(p.config, VCU_CONFIG_SPLIT);
    assert_int_equal(p.mode, VCU_MODE_DRIVER);
    assert_int_equal(p.thermostat.soc_low_ppm, 350000);
    assert_int_equal(p.thermostat.soc_high_ppm, 650000);
    assert_int_equal(p.split.cs_soc_ppm, 450000);
    assert_true(p.cycle == NULL);
    s.value[SET_SOC_LOW_PERMILLE] = 700; /* inconsistent window */
    assert_int_not_equal(settings_to_vcu_params(&s, &p), CORE_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_trace_round_trip_bit_exact),
        cmocka_unit_test(test_settings_map_onto_vcu),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
