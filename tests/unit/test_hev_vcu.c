/* Unit tests of common/vcu: reference, saturation and empty-battery flags, engine sequencer, calibration. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "hev_timer.h"
#include "vcu.h"

static void setup(vcu_params_t *p, vcu_state_t *s, vcu_config_t config, int32_t soc0_ppm)
{
    vcu_defaults(p, config);
    assert_int_equal(vcu_validate(p), CORE_OK);
    assert_int_equal(vcu_init(s, p, soc0_ppm, 0), CORE_OK);
}

static vcu_inputs_t rest_inputs(void)
{
    vcu_inputs_t in = {0};
    in.pack_voltage_mv = 7700;
    in.pack_current_ma = 120; /* sensor offset only */
    return in;
}

static void calibrates_offset_while_stopped(void **state)
{
    (void)state;
    vcu_params_t p;
    vcu_state_t s;
    setup(&p, &s, VCU_CONFIG_ELECTRIC, 500000);
    vcu_inputs_t in = rest_inputs();
    vcu_outputs_t out;
    vcu_step(&s, &p, &in, 10000, &out);
    assert_true(out.flags & VCU_FLAG_STOPPED);
    assert_true(out.flags & VCU_FLAG_NOT_CALIBRATED);
    assert_false(out.motor_enable);
    for (int k = 0; k < 60; k++)
        vcu_step(&s, &p, &in, 10000, &out);
    assert_false(out.flags & VCU_FLAG_NOT_CALIBRATED);
    assert_int_equal(s.soc.offset_ma, 120);
    in.run = true;
    for (int k = 0; k < 36000; k++) /* an hour at rest with the offset: SOC does not move */
        vcu_step(&s, &p, &in, 10000, &out);
    assert_int_equal(out.soc_ppm, 500000);
}

static void soc0_from_rested_voltage(void **state)
{
    (void)state;
    vcu_params_t p;
    vcu_state_t s;
    vcu_defaults(&p, VCU_CONFIG_ELECTRIC);
    assert_int_equal(vcu_validate(&p), CORE_OK);
    int32_t mv = (int32_t)(ocv_pack_v(&p.ocv, 0.3f) * 1000.0f + 0.5f);
    vcu_init(&s, &p, -1, mv - 40); /* a first, noisy sample ... */
    vcu_inputs_t in = rest_inputs();
    in.pack_voltage_mv = mv;       /* ... refined by the mean over the calibration */
    vcu_outputs_t out;
    for (int k = 0; k < 60; k++)
        vcu_step(&s, &p, &in, 10000, &out);
    assert_true(out.soc_ppm > 298000 && out.soc_ppm < 302000);
}

static void follows_the_reference_and_saturates_beyond_the_motor(void **state)
{
    (void)state;
    vcu_params_t p;
    vcu_state_t s;
    setup(&p, &s, VCU_CONFIG_ELECTRIC, 800000);
    vcu_inputs_t in = rest_inputs();
    in.run = true;
    in.ref_speed_mps = 2.0f;
    in.motor_speed_rpm = hev_motor_rpm_from_mps(&p.drivetrain, 2.0f);
    vcu_outputs_t out;
    vcu_step(&s, &p, &in, 10000, &out);
    assert_float_equal(out.motor_speed_cmd_rpm, in.motor_speed_rpm, 1.0);
    assert_false(out.flags & VCU_FLAG_SPEED_LIMITED);
    in.ref_speed_mps = 20.0f; /* 45 mph: beyond 18,000 rpm of the motor */
    vcu_step(&s, &p, &in, 10000, &out);
    assert_true(out.flags & VCU_FLAG_SPEED_LIMITED);
    assert_float_equal(out.motor_speed_cmd_rpm, p.drivetrain.motor_max_speed_rpm, 1.0);
}

static void driver_mode_uses_the_dial(void **state)
{
    (void)state;
    vcu_params_t p;
    vcu_state_t s;
    vcu_defaults(&p, VCU_CONFIG_ELECTRIC);
    p.mode = VCU_MODE_DRIVER;
    assert_int_equal(vcu_validate(&p), CORE_OK);
    vcu_init(&s, &p, 800000, 0);
    vcu_inputs_t in = rest_inputs();
    in.run = true;
    in.dial_frac = 0.5f;
    in.ref_speed_mps = 3.0f; /* ignored in driver mode */
    vcu_outputs_t out;
    vcu_step(&s, &p, &in, 10000, &out);
    assert_float_equal(out.ref_speed_mps, 0.5f * p.dial_max_speed_mps, 1e-5);
    in.dial_frac = 7.0f; /* clamped to the full dial */
    vcu_step(&s, &p, &in, 10000, &out);
    assert_float_equal(out.ref_speed_mps, p.dial_max_speed_mps, 1e-5);
}

static void empty_battery_stops_the_motor_with_a_flag(void **state)
{
    (void)state;
    vcu_params_t p;
    vcu_state_t s;
    setup(&p, &s, VCU_CONFIG_ELECTRIC, 15000); /* 1.5 % < 2 % empty level */
    vcu_inputs_t in = rest_inputs();
    in.run = true;
    in.ref_speed_mps = 3.0f;
    vcu_outputs_t out;
    vcu_step(&s, &p, &in, 10000, &out);
    assert_true(out.flags & VCU_FLAG_BATTERY_EMPTY);
    assert_float_equal(out.ref_speed_mps, 0.0f, 0.0f);
    assert_float_equal(out.motor_speed_cmd_rpm, 0.0f, 0.0f);
    /* a sagging pack (below 6.0 V for 1 s) also counts as empty */
    setup(&p, &s, VCU_CONFIG_ELECTRIC, 500000);
    in.pack_voltage_mv = 5800;
    for (int k = 0; k < 99; k++)
        vcu_step(&s, &p, &in, 10000, &out);
    assert_false(out.flags & VCU_FLAG_BATTERY_EMPTY);
    for (int k = 0; k < 2; k++)
        vcu_step(&s, &p, &in, 10000, &out);
    assert_true(out.flags & VCU_FLAG_BATTERY_EMPTY);
}

static void engine_sequencer_cranks_runs_and_faults(void **state)
{
    (void)state;
    vcu_params_t p;
    vcu_state_t s;
    setup(&p, &s, VCU_CONFIG_SERIES, 300000); /* below the window: engine wanted */
    vcu_inputs_t in = rest_inputs();
    in.run = true;
    vcu_outputs_t out;
    vcu_step(&s, &p, &in, 10000, &out);
    assert_int_equal(out.engine_state, VCU_ENGINE_CRANKING);
    assert_true(out.starter_on && out.engine_ignition);
    in.engine_speed_rpm = 7000.0f;
    vcu_step(&s, &p, &in, 10000, &out);
    assert_int_equal(out.engine_state, VCU_ENGINE_RUNNING);
    assert_false(out.starter_on);
    /* running: the generator holds the engine speed; too fast -> more current than the feed-forward */
    in.engine_speed_rpm = p.thermostat.engine_speed_rpm + 2000.0f;
    in.generator_speed_rpm = 20000.0f;
    vcu_step(&s, &p, &in, 10000, &out);
    assert_true(out.generator_current_cmd_a > p.thermostat.charge_current_a);
    assert_true(out.generator_duty > 0.0f && out.generator_duty < p.generator_duty_max);
    /* stall -> fault, outputs safe, retry after 2 s */
    in.engine_speed_rpm = 1000.0f;
    vcu_step(&s, &p, &in, 10000, &out);
    assert_int_equal(out.engine_state, VCU_ENGINE_FAULT);
    assert_true(out.flags & VCU_FLAG_ENGINE_FAULT);
    assert_false(out.engine_ignition);
    assert_float_equal(out.generator_duty, 0.0f, 0.0f);
    for (int k = 0; k < 201; k++)
        vcu_step(&s, &p, &in, 10000, &out);
    assert_int_equal(out.engine_state, VCU_ENGINE_CRANKING);
    /* a start that never catches: fault after crank_timeout_ms */
    for (int k = 0; k < 301; k++)
        vcu_step(&s, &p, &in, 10000, &out);
    assert_int_equal(out.engine_state, VCU_ENGINE_FAULT);
}

static void split_brakes_the_free_sun_while_the_engine_is_off(void **state)
{
    (void)state;
    vcu_params_t p;
    vcu_state_t s;
    setup(&p, &s, VCU_CONFIG_SPLIT, 700000); /* charge depleting: engine off */
    vcu_inputs_t in = rest_inputs();
    in.run = true;
    in.ref_speed_mps = 2.0f;
    in.generator_speed_rpm = 6000.0f;
    vcu_outputs_t out;
    vcu_step(&s, &p, &in, 10000, &out);
    assert_int_equal(out.engine_state, VCU_ENGINE_OFF);
    assert_float_equal(out.generator_duty, p.generator_duty_max, 1e-6);
    in.generator_speed_rpm = 100.0f; /* slow enough: converter off */
    vcu_step(&s, &p, &in, 10000, &out);
    assert_float_equal(out.generator_duty, 0.0f, 0.0f);
    setup(&p, &s, VCU_CONFIG_ELECTRIC, 700000); /* other configurations leave it off */
    in.generator_speed_rpm = 6000.0f;
    vcu_step(&s, &p, &in, 10000, &out);
    assert_float_equal(out.generator_duty, 0.0f, 0.0f);
}

/* us -> ms without a division (common/hev_timer.c): exact over the fast range and beyond. */
static void us_to_ms_is_exact_and_timers_saturate(void **state)
{
    (void)state;
    for (uint32_t us = 0; us < 2000000u; us++)
        if (hev_ms_from_us(us) != us / 1000u)
            fail_msg("hev_ms_from_us(%u) = %u", us, hev_ms_from_us(us));
    for (uint32_t us = UINT32_MAX - 100000u; us != 0; us++)
        if (hev_ms_from_us(us) != us / 1000u)
            fail_msg("hev_ms_from_us(%u)", us);
    assert_int_equal(hev_timer_add_ms(5, 10999), 15);
    assert_int_equal(hev_timer_add_ms(UINT32_MAX - 3, 10000), UINT32_MAX);
}

/* The drive-cycle reference from the cached 1 s segment equals the interpolation of
 * drive_cycle_speed_mps() at the VCU's clock (float rounding only), with periods that are and are
 * not whole ms, across every segment, after the end and after the clock restarts. */
static void cycle_reference_matches_the_interpolation(void **state)
{
    (void)state;
    static const float speed_mps[] = {0.0f, 0.5f, 1.7f, 1.7f, 3.0f, 2.2f, 0.4f, 0.0f, 0.0f, 1.1f};
    drive_cycle_t c;
    assert_int_equal(drive_cycle_init_array(&c, NULL, speed_mps, 10, 1.0f), CORE_OK);
    c.speed_scale = 1.3f;
    const uint32_t periods_us[] = {10000, 7300, 20000};
    for (int k = 0; k < 3; k++) {
        vcu_params_t p;
        vcu_state_t s;
        setup(&p, &s, VCU_CONFIG_ELECTRIC, 600000);
        p.cycle = &c;
        vcu_inputs_t in = {0};
        in.run = true;
        in.pack_voltage_mv = 7200;
        vcu_outputs_t out;
        uint64_t t_us = 0;
        for (int n = 0; n < 2000; n++) {
            if (n == 1500) { /* START again: the drive-cycle clock restarts */
                s.time_ms = 0;
                s.time_frac_us = 0;
                t_us = 0;
            }
            float want = drive_cycle_speed_mps(&c, (float)(uint32_t)(t_us / 1000u) * 1e-3f);
            vcu_step(&s, &p, &in, periods_us[k], &out);
            assert_float_equal(out.ref_speed_mps, want, 2e-6);
            t_us += periods_us[k];
        }
    }
}

static void validate_rejects_bad_params(void **state)
{
    (void)state;
    vcu_params_t p;
    vcu_defaults(&p, VCU_CONFIG_SERIES);
    p.thermostat.soc_low_ppm = 700000; /* above the high limit */
    assert_int_equal(vcu_validate(&p), CORE_ERR_PARAM);
    vcu_defaults(&p, VCU_CONFIG_SERIES);
    p.config = VCU_CONFIG_COUNT;
    assert_int_equal(vcu_validate(&p), CORE_ERR_PARAM);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(calibrates_offset_while_stopped),
        cmocka_unit_test(soc0_from_rested_voltage),
        cmocka_unit_test(follows_the_reference_and_saturates_beyond_the_motor),
        cmocka_unit_test(driver_mode_uses_the_dial),
        cmocka_unit_test(empty_battery_stops_the_motor_with_a_flag),
        cmocka_unit_test(engine_sequencer_cranks_runs_and_faults),
        cmocka_unit_test(split_brakes_the_free_sun_while_the_engine_is_off),
        cmocka_unit_test(us_to_ms_is_exact_and_timers_saturate),
        cmocka_unit_test(cycle_reference_matches_the_interpolation),
        cmocka_unit_test(validate_rejects_bad_params),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
