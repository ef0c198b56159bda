/* Unit tests of the four strategies with synthetic SOC and speeds (common/strategy_*). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "strategy_electric.h"
#include "strategy_follower.h"
#include "strategy_split.h"
#include "strategy_thermostat.h"
#include "vcu.h"

static hev_drivetrain_t drivetrain(void)
{
    vcu_params_t p;
    vcu_defaults(&p, VCU_CONFIG_SERIES);
    assert_int_equal(vcu_validate(&p), CORE_OK);
    return p.drivetrain;
}

static hev_strategy_in_t input(float ref_mps, int32_t soc_ppm, const hev_drivetrain_t *d)
{
    hev_strategy_in_t in = {0};
    in.ref_speed_mps = ref_mps;
    in.vehicle_speed_mps = ref_mps;
    in.motor_speed_rpm = hev_motor_rpm_from_mps(d, ref_mps);
    in.engine_speed_rpm = 12000.0f;
    in.soc_ppm = soc_ppm;
    in.pack_voltage_v = 7.6f;
    in.dt_us = 10000;
    return in;
}

static void electric_never_starts_the_engine(void **state)
{
    (void)state;
    hev_drivetrain_t d = drivetrain();
    hev_strategy_in_t in = input(3.0f, 10000, &d);
    hev_strategy_out_t out;
    strategy_electric_step(&d, &in, &out);
    assert_false(out.engine_on);
    assert_float_equal(out.motor_speed_cmd_rpm, hev_motor_rpm_from_mps(&d, 3.0f), 1e-3);
    assert_float_equal(out.generator_current_cmd_a, 0.0f, 0.0f);
}

/* SOC falls 0.05 %/s with the engine off and rises 0.08 %/s with it on; one hour at 100 Hz. */
static void thermostat_stays_in_window_and_respects_min_times(void **state)
{
    (void)state;
    hev_drivetrain_t d = drivetrain();
    strategy_thermostat_params_t p;
    strategy_thermostat_defaults(&p);
    strategy_thermostat_state_t s;
    strategy_thermostat_init(&s, &p);
    double soc = 0.7;
    int reached = 0, switches = 0;
    long last_switch = -1000000, min_gap = 1000000;
    bool prev = false;
    for (long k = 0; k < 360000; k++) {
        hev_strategy_in_t in = input(2.0f, (int32_t)(soc * 1e6), &d);
        hev_strategy_out_t out;
        strategy_thermostat_step(&s, &p, &d, &in, &out);
        if (out.engine_on != prev) {
            switches++;
            if (k - last_switch < min_gap)
                min_gap = k - last_switch;
            last_switch = k;
            prev = out.engine_on;
        }
        soc += out.engine_on ? 0.0008 * 0.01 : -0.0005 * 0.01;
        if (soc <= 0.40)
            reached = 1;
        if (reached) {
            assert_true(soc >= 0.40 - 0.0005 * 0.01 * 2); /* the switch happens at the limit */
            assert_true(soc <= 0.60 + 0.0008 * 0.01 * 2);
        }
        if (out.engine_on) {
            assert_true(out.engine_speed_cmd_rpm > 0.0f);
            assert_true(out.throttle_frac > 0.0f && out.throttle_frac < 1.0f);
            assert_float_equal(out.generator_current_cmd_a, p.charge_current_a, 1e-6);
        }
    }
    assert_true(reached);
    assert_true(switches >= 4);
    assert_true(min_gap * 10 >= (long)p.min_on_ms); /* both minimum times are 20 s */
}

static void thermostat_min_times_stop_chatter(void **state)
{
    (void)state;
    hev_drivetrain_t d = drivetrain();
    strategy_thermostat_params_t p;
    strategy_thermostat_defaults(&p);
    strategy_thermostat_state_t s;
    strategy_thermostat_init(&s, &p);
    /* SOC noise around both limits: at most one switch per minimum time */
    long last = -100000, switches = 0;
    bool prev = false;
    for (long k = 0; k < 60000; k++) {
        int32_t soc = (k / 7) % 2 ? 390000 : 610000;
        hev_strategy_in_t in = input(0.0f, soc, &d);
        hev_strategy_out_t out;
        strategy_thermostat_step(&s, &p, &d, &in, &out);
        if (out.engine_on != prev) {
            if (switches)
                assert_true((k - last) * 10 >= 20000);
            last = k;
            prev = out.engine_on;
            switches++;
        }
    }
    assert_true(switches >= 2);
}

static void follower_idles_below_base_speed(void **state)
{
    (void)state;
    hev_drivetrain_t d = drivetrain();
    strategy_follower_params_t p;
    strategy_follower_defaults(&p);
    strategy_follower_state_t s;
    strategy_follower_init(&s);
    hev_strategy_out_t out;
    for (float v = 0.0f; v < 4.5f; v += 0.1f) {
        hev_strategy_in_t in = input(v, 600000, &d);
        strategy_follower_step(&s, &p, &d, &in, &out);
        assert_true(out.engine_on);
        if (in.motor_speed_rpm < p.base_motor_speed_rpm) {
            assert_float_equal(out.throttle_frac, 0.0f, 0.0f);
            assert_int_equal(out.phase, FOLLOWER_PHASE_IDLE);
        } else {
            assert_true(out.throttle_frac > 0.0f);
            assert_int_equal(out.phase, FOLLOWER_PHASE_ASSIST);
        }
    }
    /* low SOC above the base speed: more throttle (the motor generates) */
    hev_strategy_in_t in = input(4.0f, 600000, &d);
    strategy_follower_step(&s, &p, &d, &in, &out);
    float assist = out.throttle_frac;
    in = input(4.0f, 300000, &d);
    strategy_follower_step(&s, &p, &d, &in, &out);
    assert_int_equal(out.phase, FOLLOWER_PHASE_CHARGE);
    assert_true(out.throttle_frac > assist);
    in = input(4.0f, 420000, &d); /* hysteresis: still charging until soc_charge_stop */
    strategy_follower_step(&s, &p, &d, &in, &out);
    assert_int_equal(out.phase, FOLLOWER_PHASE_CHARGE);
    in = input(4.0f, 460000, &d);
    strategy_follower_step(&s, &p, &d, &in, &out);
    assert_int_equal(out.phase, FOLLOWER_PHASE_ASSIST);
}

static void split_depletes_then_sustains(void **state)
{
    (void)state;
    hev_drivetrain_t d = drivetrain();
    strategy_split_params_t p;
    strategy_split_defaults(&p);
    strategy_split_state_t s;
    strategy_split_init(&s);
    hev_strategy_out_t out;
    hev_strategy_in_t in = input(3.0f, 700000, &d);
    strategy_split_step(&s, &p, &d, &in, &out);
    assert_int_equal(out.phase, SPLIT_PHASE_CD);
    assert_false(out.engine_on);
    in = input(3.0f, 499000, &d);
    strategy_split_step(&s, &p, &d, &in, &out);
    assert_int_equal(out.phase, SPLIT_PHASE_CS_ENGINE);
    assert_true(out.engine_on);
    /* engine speed keeps the generator (sun) at its target for the ring speed, within limits */
    float gen_rpm = planetary_sun_speed(&d.gear, out.engine_speed_cmd_rpm / d.engine_per_carrier,
                                        out.motor_speed_cmd_rpm);
    assert_float_equal(gen_rpm, p.generator_speed_rpm, 1.0);
    assert_true(out.generator_current_cmd_a > 0.0f);
    /* lower SOC -> more engine power (more throttle at the same speed) */
    float thr = out.throttle_frac;
    in = input(3.0f, 470000, &d);
    strategy_split_step(&s, &p, &d, &in, &out);
    assert_true(out.throttle_frac > thr);
    /* at low speed the engine speed floor rises as SOC falls (SOC enters the optimal speed) */
    in = input(1.5f, 499000, &d);
    strategy_split_step(&s, &p, &d, &in, &out);
    float rpm_at_level = out.engine_speed_cmd_rpm;
    in = input(1.5f, 470000, &d);
    strategy_split_step(&s, &p, &d, &in, &out);
    assert_float_equal(out.engine_speed_cmd_rpm - rpm_at_level, p.engine_speed_per_soc_rpm * 0.029f, 1.0);
    /* back above the level, CS stays latched */
    in = input(0.0f, 700000, &d);
    for (int k = 0; k < 3000; k++)
        strategy_split_step(&s, &p, &d, &in, &out);
    assert_int_equal(out.phase, SPLIT_PHASE_CS_ELECTRIC);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(electric_never_starts_the_engine),
        cmocka_unit_test(thermostat_stays_in_window_and_respects_min_times),
        cmocka_unit_test(thermostat_min_times_stop_chatter),
        cmocka_unit_test(follower_idles_below_base_speed),
        cmocka_unit_test(split_depletes_then_sustains),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
