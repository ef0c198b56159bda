/* Unit tests of the four strategies with synthetic SOC and speeds (common/strategy_*). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "strategy_electric.h"
#include "strategy_follower.h"
#include "strategy_split.h"
#include "strategy_thermostat.h"
#include "vcu.h"

/* The default drivetrain, float (d) and compiled (k). */
typedef struct {
    hev_drivetrain_t d;
    hev_drivetrain_fix_t k;
} drivetrain_pair_t;

static drivetrain_pair_t drivetrain(void)
{
    vcu_params_t p;
    memset(&p, 0, sizeof p); /* LTO cannot see that a failed assert does not return */
    vcu_defaults(&p, VCU_CONFIG_SERIES);
    assert_int_equal(vcu_validate(&p), CORE_OK);
    drivetrain_pair_t dp;
    dp.d = p.drivetrain;
    assert_int_equal(hev_drivetrain_fix(&dp.d, &dp.k), CORE_OK);
    return dp;
}

static hev_strategy_in_t input(int32_t ref_mmps, int32_t soc_ppm, const hev_drivetrain_fix_t *k)
{
    hev_strategy_in_t in = {0};
    in.ref_speed_mmps = ref_mmps;
    in.ref_motor_rpm = hev_motor_rpm_from_mmps(k, ref_mmps);
    in.motor_speed_rpm = in.ref_motor_rpm;
    in.soc_ppm = soc_ppm;
    in.dt_ms = 10;
    return in;
}

static void electric_never_starts_the_engine(void **state)
{
    (void)state;
    drivetrain_pair_t dp = drivetrain();
    hev_strategy_in_t in = input(3000, 10000, &dp.k);
    hev_strategy_out_t out;
    strategy_electric_step(&in, &out);
    assert_false(out.engine_on);
    /* was 1e-3 rpm (float); the set-point is the reference's motor speed: exact */
    assert_int_equal(out.motor_speed_cmd_rpm, hev_motor_rpm_from_mmps(&dp.k, 3000));
    assert_int_equal(out.generator_current_cmd_ma, 0);
    assert_int_equal(out.throttle_permille, 0);
}

static void thermostat_fix(const drivetrain_pair_t *dp, strategy_thermostat_params_t *p,
                           strategy_thermostat_fix_t *k, strategy_thermostat_state_t *s)
{
    strategy_thermostat_defaults(p);
    assert_int_equal(strategy_thermostat_fix(p, &dp->d, &dp->k, k), CORE_OK);
    strategy_thermostat_init(s, k);
}

/* SOC falls 0.05 %/s with the engine off and rises 0.08 %/s with it on; one hour at 100 Hz. */
static void thermostat_stays_in_window_and_respects_min_times(void **state)
{
    (void)state;
    drivetrain_pair_t dp = drivetrain();
    strategy_thermostat_params_t p;
    strategy_thermostat_fix_t k;
    strategy_thermostat_state_t s;
    thermostat_fix(&dp, &p, &k, &s);
    double soc = 0.7;
    int reached = 0, switches = 0;
    long last_switch = -1000000, min_gap = 1000000;
    bool prev = false;
    for (long n = 0; n < 360000; n++) {
        hev_strategy_in_t in = input(2000, (int32_t)(soc * 1e6), &dp.k);
        hev_strategy_out_t out;
        strategy_thermostat_step(&s, &k, &in, &out);
        if (out.engine_on != prev) {
            switches++;
            if (n - last_switch < min_gap)
                min_gap = n - last_switch;
            last_switch = n;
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
            assert_true(out.engine_speed_cmd_rpm > 0);
            assert_true(out.throttle_permille > 0 && out.throttle_permille < 1000);
            /* was 1e-6 A; now the compiled current itself (exact), within 0.5 mA of the float one
             */
            assert_int_equal(out.generator_current_cmd_ma, k.charge_current_ma);
            assert_float_equal(out.generator_current_cmd_ma, (double)p.charge_current_a * 1000.0,
                               0.5);
        }
    }
    assert_true(reached);
    assert_true(switches >= 4);
    assert_true(min_gap * 10 >= (long)p.min_on_ms); /* both minimum times are 20 s */
}

static void thermostat_min_times_stop_chatter(void **state)
{
    (void)state;
    drivetrain_pair_t dp = drivetrain();
    strategy_thermostat_params_t p;
    strategy_thermostat_fix_t k;
    strategy_thermostat_state_t s;
    thermostat_fix(&dp, &p, &k, &s);
    /* SOC noise around both limits: at most one switch per minimum time */
    long last = -100000, switches = 0;
    bool prev = false;
    for (long n = 0; n < 60000; n++) {
        int32_t soc = (n / 7) % 2 ? 390000 : 610000;
        hev_strategy_in_t in = input(0, soc, &dp.k);
        hev_strategy_out_t out;
        strategy_thermostat_step(&s, &k, &in, &out);
        if (out.engine_on != prev) {
            if (switches)
                assert_true((n - last) * 10 >= 20000);
            last = n;
            prev = out.engine_on;
            switches++;
        }
    }
    assert_true(switches >= 2);
}

static void follower_idles_below_base_speed(void **state)
{
    (void)state;
    drivetrain_pair_t dp = drivetrain();
    strategy_follower_params_t p;
    strategy_follower_defaults(&p);
    strategy_follower_fix_t k;
    memset(&k, 0, sizeof k);
    assert_int_equal(strategy_follower_fix(&p, &k), CORE_OK);
    strategy_follower_state_t s;
    strategy_follower_init(&s);
    hev_strategy_out_t out;
    int idle = 0, assist = 0;
    for (int32_t v_mmps = 0; v_mmps < 4500; v_mmps += 100) {
        hev_strategy_in_t in = input(v_mmps, 600000, &dp.k);
        strategy_follower_step(&s, &k, &dp.k, &in, &out);
        assert_true(out.engine_on);
        if (in.motor_speed_rpm < k.base_motor_speed_rpm) {
            assert_int_equal(out.throttle_permille, 0);
            assert_int_equal(out.phase, FOLLOWER_PHASE_IDLE);
            idle++;
        } else {
            assert_true(out.throttle_permille > 0);
            assert_int_equal(out.phase, FOLLOWER_PHASE_ASSIST);
            assist++;
        }
    }
    assert_true(idle > 0 && assist > 0); /* both sides of the base speed were visited */
    /* low SOC above the base speed: more throttle (the motor generates) */
    hev_strategy_in_t in = input(4000, 600000, &dp.k);
    strategy_follower_step(&s, &k, &dp.k, &in, &out);
    uint16_t assist_permille = out.throttle_permille;
    in = input(4000, 300000, &dp.k);
    strategy_follower_step(&s, &k, &dp.k, &in, &out);
    assert_int_equal(out.phase, FOLLOWER_PHASE_CHARGE);
    assert_true(out.throttle_permille > assist_permille);
    in = input(4000, 420000, &dp.k); /* hysteresis: still charging until soc_charge_stop */
    strategy_follower_step(&s, &k, &dp.k, &in, &out);
    assert_int_equal(out.phase, FOLLOWER_PHASE_CHARGE);
    in = input(4000, 460000, &dp.k);
    strategy_follower_step(&s, &k, &dp.k, &in, &out);
    assert_int_equal(out.phase, FOLLOWER_PHASE_ASSIST);
}

static void split_depletes_then_sustains(void **state)
{
    (void)state;
    drivetrain_pair_t dp = drivetrain();
    const hev_drivetrain_t *d = &dp.d;
    strategy_split_params_t p;
    strategy_split_defaults(&p);
    strategy_split_fix_t k;
    assert_int_equal(strategy_split_fix(&p, &k), CORE_OK);
    strategy_split_state_t s;
    strategy_split_init(&s);
    hev_strategy_out_t out;
    hev_strategy_in_t in = input(3000, 700000, &dp.k);
    strategy_split_step(&s, &k, &dp.k, &in, &out);
    assert_int_equal(out.phase, SPLIT_PHASE_CD);
    assert_false(out.engine_on);
    in = input(3000, 499000, &dp.k);
    strategy_split_step(&s, &k, &dp.k, &in, &out);
    assert_int_equal(out.phase, SPLIT_PHASE_CS_ENGINE);
    assert_true(out.engine_on);
    /* engine speed keeps the generator (sun) at its target for the ring speed, within limits.
     * Was 1 rpm (float); now 2 rpm: the engine speed is the sum of two products each rounded to
     * 1 rpm (together within 1 rpm, Q16 gains add 0.15 rpm), and 1 engine rpm moves the sun
     * (Z_s + Z_r) / Z_s / engine_per_carrier = 60 / 14 / 2.5 = 1.71 rpm. Measured worst 1.29 rpm
     * over every reference 0..9 m/s in 1 mm/s steps where the generator target sets the speed */
    float gen_rpm =
        planetary_sun_speed(&d->gear, (float)out.engine_speed_cmd_rpm / d->engine_per_carrier,
                            (float)out.motor_speed_cmd_rpm);
    assert_float_equal(gen_rpm, p.generator_speed_rpm, 2.0);
    assert_true(out.generator_current_cmd_ma > 0);
    /* lower SOC -> more engine power (more throttle at the same speed) */
    uint16_t thr = out.throttle_permille;
    in = input(3000, 470000, &dp.k);
    strategy_split_step(&s, &k, &dp.k, &in, &out);
    assert_true(out.throttle_permille > thr);
    /* at low speed the engine speed floor rises as SOC falls (SOC enters the optimal speed) */
    in = input(1500, 499000, &dp.k);
    strategy_split_step(&s, &k, &dp.k, &in, &out);
    int32_t rpm_at_level = out.engine_speed_cmd_rpm;
    in = input(1500, 470000, &dp.k);
    strategy_split_step(&s, &k, &dp.k, &in, &out);
    /* was 1 rpm; now 2 rpm: each floor is rounded to 1 rpm (0.5 each) and its SOC deficit is taken
     * in whole units of 16 ppm (up to 15 ppm x 0.02 rpm/ppm = 0.3 rpm each): 1.6 rpm together.
     * Measured worst 0.78 rpm over SOC 40..50 % */
    assert_float_equal(out.engine_speed_cmd_rpm - rpm_at_level, p.engine_speed_per_soc_rpm * 0.029f,
                       2.0);
    /* back above the level, CS stays latched */
    in = input(0, 700000, &dp.k);
    for (int n = 0; n < 3000; n++)
        strategy_split_step(&s, &k, &dp.k, &in, &out);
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
