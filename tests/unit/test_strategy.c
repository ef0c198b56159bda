/* Unit tests of the four strategies with synthetic SOC and speeds (common/strategy_*). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "common/hev/hev_engine_map.h"
#include "common/hev/hev_generator_ff.h"
#include "common/hev/strategy_electric.h"
#include "common/hev/strategy_follower.h"
#include "common/hev/strategy_split.h"
#include "common/hev/strategy_thermostat.h"
#include "common/hev/vcu.h"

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

/* The engine operating point a strategy asks for, solved as the VCU does (vcu_op_point_stage):
 * power at a speed -> torque -> throttle feed-forward and, when the generator reacts, the
 * generator current feed-forward. HEV_ENGINE_IDLE: throttle closed, no current. */
typedef struct {
    int32_t torque_unm;
    uint16_t throttle_permille;
    int32_t current_ma;
} op_point_t;

static op_point_t op_point(const hev_drivetrain_fix_t *k, const hev_strategy_out_t *out)
{
    op_point_t op = {.torque_unm = 0, .throttle_permille = 0, .current_ma = 0};
    if (out->engine_power_mw == HEV_ENGINE_IDLE)
        return op;
    assert_true(out->engine_power_mw >= 0 && out->engine_op_speed_rpm >= 1);
    op.torque_unm =
        hev_engine_torque_unm_from_power(out->engine_power_mw, out->engine_op_speed_rpm);
    op.throttle_permille =
        hev_engine_map_throttle_permille(&k->engine, op.torque_unm, out->engine_op_speed_rpm);
    if (out->generator_reacts)
        op.current_ma = hev_generator_current_ma_for_engine_torque(k, op.torque_unm);
    return op;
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
    /* no operating point: throttle closed, no generator current */
    assert_int_equal(out.engine_power_mw, HEV_ENGINE_IDLE);
    assert_false(out.generator_reacts);
    assert_int_equal(out.engine_speed_cmd_rpm, 0);
    op_point_t op = op_point(&dp.k, &out);
    assert_int_equal(op.throttle_permille, 0);
    assert_int_equal(op.current_ma, 0);
}

/* A thermostat on the default drivetrain: parameters p, compiled k, state s after init. */
typedef struct {
    drivetrain_pair_t dp;
    strategy_thermostat_params_t p;
    strategy_thermostat_fix_t k;
    strategy_thermostat_state_t s;
} thermostat_case_t;

static void thermostat_case(thermostat_case_t *t)
{
    t->dp = drivetrain();
    strategy_thermostat_defaults(&t->p);
    assert_int_equal(strategy_thermostat_fix(&t->p, &t->dp.d, &t->k), CORE_OK);
    strategy_thermostat_init(&t->s, &t->k);
}

/* SOC falls 0.05 %/s with the engine off and rises 0.08 %/s with it on; one hour at 100 Hz. */
static void thermostat_stays_in_window_and_respects_min_times(void **state)
{
    (void)state;
    thermostat_case_t t;
    thermostat_case(&t);
    double soc = 0.7;
    int reached = 0, switches = 0;
    long last_switch = -1000000, min_gap = 1000000;
    bool prev = false;
    for (long n = 0; n < 360000; n++) {
        hev_strategy_in_t in = input(2000, (int32_t)(soc * 1e6), &t.dp.k);
        hev_strategy_out_t out;
        strategy_thermostat_step(&t.s, &t.k, &in, &out);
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
        /* the operating point is asked for, not solved, by the strategy: the charge power at the
         * engine speed the generator holds, reacted by the generator */
        assert_true(out.generator_reacts);
        assert_int_equal(out.engine_op_speed_rpm, t.k.engine_speed_rpm);
        if (out.engine_on) {
            assert_int_equal(out.engine_speed_cmd_rpm, t.k.engine_speed_rpm);
            assert_true(out.engine_speed_cmd_rpm > 0);
            assert_int_equal(out.engine_power_mw, t.k.charge_power_mw);
        } else {
            assert_int_equal(out.engine_speed_cmd_rpm, 0);
            assert_int_equal(out.engine_power_mw, HEV_ENGINE_IDLE);
        }
    }
    assert_true(reached);
    assert_true(switches >= 4);
    assert_true(min_gap * 10 >= (long)t.p.min_on_ms); /* both minimum times are 20 s */
}

/* The thermostat's operating point solved as the VCU solves it: a throttle inside the map and the
 * charge current back. Was: the throttle and current the strategy gave (current exact, 1e-6 A in
 * float). Now the charge power (float torque of the current x speed, rounded to 1 mW) goes
 * through the integer torque and the current feed-forward: bound 2 mA. Measured 0 mA (32,314 mW at
 * 12,000 rpm -> 25,714 uN m -> 3,000 mA; throttle 181 per mille). */
static void thermostat_operating_point_reacts_the_charge_current(void **state)
{
    (void)state;
    thermostat_case_t t;
    thermostat_case(&t);
    hev_strategy_in_t in = input(2000, 300000, &t.dp.k); /* below the window: charging */
    hev_strategy_out_t out;
    strategy_thermostat_step(&t.s, &t.k, &in, &out);
    assert_true(out.engine_on);
    op_point_t op = op_point(&t.dp.k, &out);
    print_message("thermostat op point: %d mW at %d rpm -> %d uNm, throttle %u, current %d mA "
                  "(charge %d mA)\n",
                  out.engine_power_mw, out.engine_op_speed_rpm, op.torque_unm, op.throttle_permille,
                  op.current_ma, t.k.charge_current_ma);
    assert_true(op.throttle_permille > 0 && op.throttle_permille < 1000);
    assert_int_equal(t.k.charge_current_ma, (int32_t)(t.p.charge_current_a * 1000.0f + 0.5f));
    assert_true(op.current_ma >= t.k.charge_current_ma - 2 &&
                op.current_ma <= t.k.charge_current_ma + 2);
}

static void thermostat_min_times_stop_chatter(void **state)
{
    (void)state;
    thermostat_case_t t;
    thermostat_case(&t);
    /* SOC noise around both limits: at most one switch per minimum time */
    long last = -100000, switches = 0;
    bool prev = false;
    for (long n = 0; n < 60000; n++) {
        int32_t soc = (n / 7) % 2 ? 390000 : 610000;
        hev_strategy_in_t in = input(0, soc, &t.dp.k);
        hev_strategy_out_t out;
        strategy_thermostat_step(&t.s, &t.k, &in, &out);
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
        /* the engine speed is tied to the motor (sun locked); the motor reacts, not the generator
         */
        assert_int_equal(out.engine_op_speed_rpm,
                         fix_q16_apply(dp.k.engine_per_ring, in.motor_speed_rpm));
        assert_false(out.generator_reacts);
        assert_int_equal(op_point(&dp.k, &out).current_ma, 0);
        if (in.motor_speed_rpm < k.base_motor_speed_rpm) {
            assert_int_equal(out.engine_power_mw, HEV_ENGINE_IDLE);
            assert_int_equal(op_point(&dp.k, &out).throttle_permille, 0);
            assert_int_equal(out.phase, FOLLOWER_PHASE_IDLE);
            idle++;
        } else {
            assert_true(out.engine_power_mw > 0 && out.engine_power_mw <= k.engine_power_max_mw);
            assert_true(op_point(&dp.k, &out).throttle_permille > 0);
            assert_int_equal(out.phase, FOLLOWER_PHASE_ASSIST);
            assist++;
        }
    }
    assert_true(idle > 0 && assist > 0); /* both sides of the base speed were visited */
    /* low SOC above the base speed: the charge power on top, so more throttle at the same engine
     * speed (the motor generates) */
    hev_strategy_in_t in = input(4000, 600000, &dp.k);
    strategy_follower_step(&s, &k, &dp.k, &in, &out);
    hev_strategy_out_t assist_out = out;
    in = input(4000, 300000, &dp.k);
    strategy_follower_step(&s, &k, &dp.k, &in, &out);
    assert_int_equal(out.phase, FOLLOWER_PHASE_CHARGE);
    assert_int_equal(out.engine_op_speed_rpm, assist_out.engine_op_speed_rpm);
    assert_int_equal(out.engine_power_mw,
                     (assist_out.engine_power_mw + k.charge_power_mw < k.engine_power_max_mw
                          ? assist_out.engine_power_mw + k.charge_power_mw
                          : k.engine_power_max_mw));
    assert_true(out.engine_power_mw > assist_out.engine_power_mw);
    assert_true(op_point(&dp.k, &out).throttle_permille >
                op_point(&dp.k, &assist_out).throttle_permille);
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
    assert_int_equal(out.engine_power_mw, HEV_ENGINE_IDLE);
    assert_int_equal(op_point(&dp.k, &out).current_ma, 0);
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
    /* the generator reacts the engine torque at the speed it holds */
    assert_true(out.generator_reacts);
    assert_int_equal(out.engine_op_speed_rpm, out.engine_speed_cmd_rpm);
    assert_true(out.engine_power_mw > 0 && out.engine_power_mw <= k.engine_power_max_mw);
    op_point_t op = op_point(&dp.k, &out);
    assert_true(op.current_ma > 0);
    /* lower SOC -> more engine power (more throttle at the same speed) */
    hev_strategy_out_t at_level = out;
    in = input(3000, 470000, &dp.k);
    strategy_split_step(&s, &k, &dp.k, &in, &out);
    assert_true(out.engine_power_mw > at_level.engine_power_mw);
    assert_int_equal(out.engine_op_speed_rpm, at_level.engine_op_speed_rpm);
    assert_true(op_point(&dp.k, &out).throttle_permille > op.throttle_permille);
    assert_true(op_point(&dp.k, &out).current_ma > op.current_ma);
    /* at low speed the engine speed floor rises as SOC falls (SOC enters the optimal speed) */
    in = input(1500, 499000, &dp.k);
    strategy_split_step(&s, &k, &dp.k, &in, &out);
    int32_t rpm_at_level = out.engine_speed_cmd_rpm;
    /* below the crossover (ring (60 x 12,000 / 2.5 - 14 x 4,000) / 46 = 5,043 rpm) the floor, not
     * the generator target, sets the engine speed: 12,000 + 20 rpm for 0.1 % below the level, and
     * the generator turns faster than its target, at the floor's Willis speed */
    assert_true(out.motor_speed_cmd_rpm < 5043);
    assert_int_equal(out.engine_speed_cmd_rpm, 12020);
    gen_rpm = planetary_sun_speed(&d->gear, (float)out.engine_speed_cmd_rpm / d->engine_per_carrier,
                                  (float)out.motor_speed_cmd_rpm);
    assert_true(gen_rpm > p.generator_speed_rpm + 5000.0f);
    assert_float_equal(planetary_sun_speed(&d->gear, 12000.0f / d->engine_per_carrier, 0.0f),
                       20571.4f, 0.1f); /* at rest: 60 x 12,000 / (2.5 x 14) */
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
        cmocka_unit_test(thermostat_operating_point_reacts_the_charge_current),
        cmocka_unit_test(thermostat_min_times_stop_chatter),
        cmocka_unit_test(follower_idles_below_base_speed),
        cmocka_unit_test(split_depletes_then_sustains),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
