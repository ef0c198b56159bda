/* Unit tests of common/hev/vcu: reference, flags, engine sequencer, calibration, vcu_compile. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <string.h>
#include <cmocka.h>

#include "common/hev/hev_engine_map.h"
#include "common/hev/hev_generator_ff.h"
#include "common/hev/hev_timer.h"
#include "common/hev/settings_vcu.h"
#include "common/base/units.h"
#include "common/hev/vcu.h"

/* The float configuration p, its compiled coefficients k and a state started at soc0_ppm. */
static void setup(vcu_params_t *p, vcu_coef_t *k, vcu_state_t *s, vcu_config_t config,
                  int32_t soc0_ppm)
{
    vcu_defaults(p, config);
    assert_int_equal(vcu_compile(p, k), CORE_OK);
    assert_int_equal(vcu_init(s, k, soc0_ppm, 0), CORE_OK);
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
    vcu_coef_t k;
    vcu_state_t s;
    setup(&p, &k, &s, VCU_CONFIG_ELECTRIC, 500000);
    vcu_inputs_t in = rest_inputs();
    vcu_outputs_t out;
    vcu_step(&s, &k, &in, 10000, &out);
    assert_true(out.flags & VCU_FLAG_STOPPED);
    assert_true(out.flags & VCU_FLAG_NOT_CALIBRATED);
    assert_false(out.motor_enable);
    for (int n = 0; n < 60; n++)
        vcu_step(&s, &k, &in, 10000, &out);
    assert_false(out.flags & VCU_FLAG_NOT_CALIBRATED);
    assert_int_equal(s.soc.offset_ma, 120);
    in.run = true;
    for (int n = 0; n < 36000; n++) /* an hour at rest with the offset: SOC does not move */
        vcu_step(&s, &k, &in, 10000, &out);
    assert_int_equal(out.soc_ppm, 500000);
}

static void soc0_from_rested_voltage(void **state)
{
    (void)state;
    vcu_params_t p;
    vcu_coef_t k;
    vcu_state_t s;
    vcu_defaults(&p, VCU_CONFIG_ELECTRIC);
    assert_int_equal(vcu_compile(&p, &k), CORE_OK);
    int32_t mv = (int32_t)(ocv_pack_v(&p.ocv, 0.3f) * 1000.0f + 0.5f);
    vcu_init(&s, &k, -1, mv - 40); /* a first, noisy sample ... */
    vcu_inputs_t in = rest_inputs();
    in.pack_voltage_mv = mv; /* ... refined by the mean over the calibration */
    vcu_outputs_t out;
    for (int n = 0; n < 60; n++)
        vcu_step(&s, &k, &in, 10000, &out);
    assert_true(out.soc_ppm > 298000 && out.soc_ppm < 302000);
}

static void follows_the_reference_and_saturates_beyond_the_motor(void **state)
{
    (void)state;
    vcu_params_t p;
    vcu_coef_t k;
    vcu_state_t s;
    setup(&p, &k, &s, VCU_CONFIG_ELECTRIC, 800000);
    vcu_inputs_t in = rest_inputs();
    in.run = true;
    in.ref_speed_mmps = 2000;
    in.motor_speed_rpm = (uint16_t)hev_motor_rpm_from_mmps(&k.drivetrain, 2000);
    vcu_outputs_t out;
    vcu_step(&s, &k, &in, 10000, &out);
    /* was within 1 rpm (float); now exact: the same integer conversion, zero error, zero PI trim */
    assert_int_equal(out.motor_speed_cmd_rpm, in.motor_speed_rpm);
    assert_false(out.flags & VCU_FLAG_SPEED_LIMITED);
    in.ref_speed_mmps = 20000; /* 45 mph: beyond 18,000 rpm of the motor */
    vcu_step(&s, &k, &in, 10000, &out);
    assert_true(out.flags & VCU_FLAG_SPEED_LIMITED);
    /* was within 1 rpm; the limit is the integer motor_max_speed_rpm itself: exact */
    assert_int_equal(out.motor_speed_cmd_rpm, k.drivetrain.motor_max_speed_rpm);
    assert_int_equal(out.motor_speed_cmd_rpm, (int32_t)p.drivetrain.motor_max_speed_rpm);
}

static void driver_mode_uses_the_dial(void **state)
{
    (void)state;
    vcu_params_t p;
    vcu_coef_t k;
    vcu_state_t s;
    vcu_defaults(&p, VCU_CONFIG_ELECTRIC);
    p.mode = VCU_MODE_DRIVER;
    assert_int_equal(vcu_compile(&p, &k), CORE_OK);
    vcu_init(&s, &k, 800000, 0);
    vcu_inputs_t in = rest_inputs();
    in.run = true;
    in.dial_permille = 500;
    in.ref_speed_mmps = 3000; /* ignored in driver mode */
    vcu_outputs_t out;
    vcu_step(&s, &k, &in, 10000, &out);
    /* was 1e-5 m/s; now 1 mm/s: the output rounding (0.5 mm/s) plus the Q16 gain rounding
     * (0.5 / 65536 mm/s per per mille x 1000 = 0.008 mm/s) */
    double max_mmps = (double)p.dial_max_speed_mps * 1000.0;
    assert_float_equal(out.ref_speed_mmps, 0.5 * max_mmps, 1.0);
    in.dial_permille = 7000; /* clamped to the full dial */
    vcu_step(&s, &k, &in, 10000, &out);
    assert_float_equal(out.ref_speed_mmps, max_mmps, 1.0);
}

static void empty_battery_stops_the_motor_with_a_flag(void **state)
{
    (void)state;
    vcu_params_t p;
    vcu_coef_t k;
    vcu_state_t s;
    setup(&p, &k, &s, VCU_CONFIG_ELECTRIC, 15000); /* 1.5 % < 2 % empty level */
    vcu_inputs_t in = rest_inputs();
    in.run = true;
    in.ref_speed_mmps = 3000;
    vcu_outputs_t out;
    vcu_step(&s, &k, &in, 10000, &out);
    assert_true(out.flags & VCU_FLAG_BATTERY_EMPTY);
    assert_int_equal(out.ref_speed_mmps, 0);
    assert_int_equal(out.motor_speed_cmd_rpm, 0);
    /* a sagging pack (below 6.0 V for 1 s) also counts as empty */
    setup(&p, &k, &s, VCU_CONFIG_ELECTRIC, 500000);
    in.pack_voltage_mv = 5800;
    for (int n = 0; n < 99; n++)
        vcu_step(&s, &k, &in, 10000, &out);
    assert_false(out.flags & VCU_FLAG_BATTERY_EMPTY);
    /* the battery is checked at 10 Hz (VCU_TICK_BATTERY): empty at the first check at or after
     * 1 s below the cutoff, within one check period (10 steps) */
    int more = 0;
    while (!(out.flags & VCU_FLAG_BATTERY_EMPTY) && more < 40) {
        vcu_step(&s, &k, &in, 10000, &out);
        more++;
    }
    assert_true(out.flags & VCU_FLAG_BATTERY_EMPTY);
    assert_true(more >= 1 && more <= 11);
}

/* n control steps of 10 ms with the same inputs; out is the last step's. */
static void steps(vcu_state_t *s, const vcu_coef_t *k, const vcu_inputs_t *in, int n,
                  vcu_outputs_t *out)
{
    for (int i = 0; i < n; i++)
        vcu_step(s, k, in, 10000, out);
}

/* The latch while the car still moves: from the first latched step on, the motor command is 0 in
 * every step, also when the speed trim was wound up positive (the car lagging its reference) and
 * the car is crawling just above the rest band, where the trim alone would drive it forward. */
static void empty_battery_zeroes_the_moving_motor_command(void **state)
{
    (void)state;
    for (int crawl = 0; crawl <= 1; crawl++) {
        vcu_params_t p;
        vcu_coef_t k;
        vcu_state_t s;
        setup(&p, &k, &s, VCU_CONFIG_ELECTRIC, 500000);
        vcu_inputs_t in = rest_inputs();
        in.run = true;
        in.ref_speed_mmps = 3000;
        /* 0.2 m/s behind for 12 s: the integral winds up (kp x error stays inside the limits) */
        in.motor_speed_rpm = (uint16_t)hev_motor_rpm_from_mmps(&k.drivetrain, 2800);
        vcu_outputs_t out;
        steps(&s, &k, &in, 1200, &out);
        int32_t ref_rpm = hev_motor_rpm_from_mmps(&k.drivetrain, 3000);
        assert_true(s.speed_pi.integral_q8 > k.speed_pi.out_max_q8 / 2); /* wound up positive */
        assert_true(out.motor_speed_cmd_rpm > ref_rpm);
        if (crawl)
            in.motor_speed_rpm = (uint16_t)(k.at_rest_motor_rpm + 20);
        in.pack_voltage_mv = 5800; /* sagging: empty after 1 s below the cut-off */
        int latched = 0, bad = 0;
        for (int n = 0; n < 300; n++) {
            vcu_step(&s, &k, &in, 10000, &out);
            if (out.flags & VCU_FLAG_BATTERY_EMPTY)
                latched++;
            if (latched && (out.motor_speed_cmd_rpm != 0 || out.ref_speed_mmps != 0))
                bad++;
        }
        assert_true(latched > 150); /* latched after about 1 s, and held */
        assert_int_equal(bad, 0);
    }
}

static void engine_sequencer_cranks_runs_and_faults(void **state)
{
    (void)state;
    vcu_params_t p;
    vcu_coef_t k;
    vcu_state_t s;
    setup(&p, &k, &s, VCU_CONFIG_SERIES, 300000); /* below the window: engine wanted */
    vcu_inputs_t in = rest_inputs();
    in.run = true;
    vcu_outputs_t out;
    /* the strategy decides in its own step (VCU_TICK_STRATEGY); until then the decision is idle */
    steps(&s, &k, &in, (int)VCU_TICK_STRATEGY, &out);
    assert_int_equal(out.engine_state, VCU_ENGINE_OFF);
    vcu_step(&s, &k, &in, 10000, &out);
    assert_int_equal(out.engine_state, VCU_ENGINE_CRANKING);
    assert_true(out.starter_on && out.engine_ignition);
    in.engine_speed_rpm = 7000;
    vcu_step(&s, &k, &in, 10000, &out);
    assert_int_equal(out.engine_state, VCU_ENGINE_RUNNING);
    assert_false(out.starter_on);
    /* running: the generator holds the engine speed; too fast -> more current than the feed-forward
     * (solved at VCU_TICK_OP_CURRENT, applied by the next generator step: through the tick 7) */
    in.engine_speed_rpm = (uint16_t)(k.thermostat.engine_speed_rpm + 2000);
    in.generator_speed_rpm = 20000;
    steps(&s, &k, &in, (int)(VCU_TICK_OP_CURRENT + 2u - s.tick), &out);
    assert_int_equal(s.tick, VCU_TICK_OP_CURRENT + 2u); /* the generator step 7 is done */
    assert_true(s.op_current_ma > 0);
    assert_true(out.generator_current_cmd_ma > s.op_current_ma);
    assert_true(out.generator_current_cmd_ma > k.thermostat.charge_current_ma);
    assert_true(out.generator_duty_permille > 0 &&
                out.generator_duty_permille < k.generator_duty_max_permille);
    /* stall -> fault, outputs safe, retry after 2 s. The stall is seen in an even step (tick 8),
     * where the generator loop does not run: ignition, starter, throttle and the converter (duty
     * and current) still go to zero in that same step */
    assert_false(s.tick & 1u);
    in.engine_speed_rpm = 1000;
    vcu_step(&s, &k, &in, 10000, &out);
    assert_int_equal(out.generator_duty_permille, 0);
    assert_int_equal(out.generator_current_cmd_ma, 0);
    assert_int_equal(out.engine_state, VCU_ENGINE_FAULT);
    assert_true(out.flags & VCU_FLAG_ENGINE_FAULT);
    assert_false(out.engine_ignition);
    assert_false(out.starter_on);
    assert_int_equal(out.throttle_permille, 0);
    vcu_step(&s, &k, &in, 10000, &out);
    assert_int_equal(out.generator_duty_permille, 0);
    assert_int_equal(out.generator_current_cmd_ma, 0);
    steps(&s, &k, &in, 200, &out);
    assert_int_equal(out.engine_state, VCU_ENGINE_CRANKING);
    /* a start that never catches: fault after crank_timeout_ms */
    steps(&s, &k, &in, 301, &out);
    assert_int_equal(out.engine_state, VCU_ENGINE_FAULT);
}

static void split_brakes_the_free_sun_while_the_engine_is_off(void **state)
{
    (void)state;
    vcu_params_t p;
    vcu_coef_t k;
    vcu_state_t s;
    setup(&p, &k, &s, VCU_CONFIG_SPLIT, 700000); /* charge depleting: engine off */
    vcu_inputs_t in = rest_inputs();
    in.run = true;
    in.ref_speed_mmps = 2000;
    in.generator_speed_rpm = 6000;
    vcu_outputs_t out;
    /* one whole rate-group cycle: the strategy has decided (charge depleting), the brake holds in
     * every step, odd and even */
    for (unsigned n = 0; n < VCU_TICKS; n++) {
        vcu_step(&s, &k, &in, 10000, &out);
        assert_int_equal(out.engine_state, VCU_ENGINE_OFF);
        /* was 1e-6 of duty; the duty limit is the integer coefficient itself: exact */
        assert_int_equal(out.generator_duty_permille, k.generator_duty_max_permille);
    }
    assert_int_equal(out.strategy_phase, SPLIT_PHASE_CD);
    assert_int_equal(k.generator_duty_max_permille, 950);
    in.generator_speed_rpm = 100; /* slow enough: converter off */
    vcu_step(&s, &k, &in, 10000, &out);
    assert_int_equal(out.generator_duty_permille, 0);
    setup(&p, &k, &s, VCU_CONFIG_ELECTRIC, 700000); /* other configurations leave it off */
    in.generator_speed_rpm = 6000;
    steps(&s, &k, &in, (int)VCU_TICKS, &out);
    assert_int_equal(out.generator_duty_permille, 0);
}

/* The thermostat's operating point through the VCU (strategy at tick 2, torque, curve and current,
 * throttle in the even steps after it, the generator loop in the odd steps), with the engine held
 * at its speed (no PI trim), against the float chain: the reaction torque of the charge current
 * (hev_engine_torque_for_generator_current) and the float map's throttle for it. Bounds: 2 mA,
 * 2 per mille. Measured: current 0 mA (3000), throttle 0.96 per mille (181 against 180.04). */
static void thermostat_operating_point_through_the_vcu_matches_the_float_map(void **state)
{
    (void)state;
    vcu_params_t p;
    vcu_coef_t k;
    vcu_state_t s;
    setup(&p, &k, &s, VCU_CONFIG_SERIES, 300000); /* below the window: charging */
    vcu_inputs_t in = rest_inputs();
    in.run = true;
    in.engine_speed_rpm = (uint16_t)k.thermostat.engine_speed_rpm; /* catches at once, held there */
    in.generator_speed_rpm = 20000;
    vcu_outputs_t out;
    /* >= 10 steps for the operating point; 200 for the throttle slew from the crank throttle */
    steps(&s, &k, &in, 200, &out);
    const hev_drivetrain_t *d = &p.drivetrain;
    float torque_nm = hev_engine_torque_for_generator_current(d, p.thermostat.charge_current_a);
    double want_permille =
        1000.0 * (double)hev_engine_map_throttle(&d->engine, torque_nm,
                                                 radps_from_rpm(p.thermostat.engine_speed_rpm));
    double want_ma = 1000.0 * (double)p.thermostat.charge_current_a;
    double worst_ma = 0.0, worst_permille = 0.0;
    for (unsigned n = 0; n < VCU_TICKS; n++) { /* every rate group: the outputs hold */
        vcu_step(&s, &k, &in, 10000, &out);
        assert_int_equal(out.engine_state, VCU_ENGINE_RUNNING);
        assert_int_equal(out.strategy_phase, THERMOSTAT_PHASE_CHARGING);
        assert_int_equal(out.generator_current_cmd_ma, s.op_current_ma); /* no trim: speed held */
        double e_ma = fabs((double)out.generator_current_cmd_ma - want_ma);
        double e_permille = fabs((double)out.throttle_permille - want_permille);
        worst_ma = e_ma > worst_ma ? e_ma : worst_ma;
        worst_permille = e_permille > worst_permille ? e_permille : worst_permille;
    }
    print_message(
        "thermostat op point via the VCU: %d mA (float %.1f), throttle %u (float %.2f) per mille\n",
        out.generator_current_cmd_ma, want_ma, out.throttle_permille, want_permille);
    assert_true(worst_ma <= 2.0);
    assert_true(worst_permille <= 2.0);
    assert_true(want_permille > 50.0 && want_permille < 950.0); /* a throttle inside the map */
}

/* vcu_init() leaves nothing of what the state held before: a state full of other bytes, and one
 * that ran another configuration for 30 s, give the outputs of a zeroed one step for step, in every
 * configuration, engine on and off (the fields vcu_init() does not set are written before they are
 * read; it clears the ones before the counter with one memset). */
static void init_leaves_nothing_of_the_state_before(void **state)
{
    (void)state;
    static const vcu_config_t configs[] = {VCU_CONFIG_ELECTRIC, VCU_CONFIG_SERIES,
                                           VCU_CONFIG_PARALLEL, VCU_CONFIG_SPLIT};
    static float speed_mps[40];
    for (int i = 0; i < 40; i++)
        speed_mps[i] = (float)(i % 13) * 0.35f;
    drive_cycle_t cyc;
    assert_int_equal(drive_cycle_init_array(&cyc, NULL, speed_mps, 40, 1.0f), CORE_OK);
    int running = 0;
    for (size_t c = 0; c < sizeof configs / sizeof configs[0]; c++) {
        vcu_params_t p, q;
        vcu_coef_t k, kq;
        static vcu_state_t s[3];
        vcu_defaults(&p, configs[c]);
        assert_int_equal(vcu_compile(&p, &k), CORE_OK);
        vcu_defaults(&q, configs[(c + 1) % 4]);
        assert_int_equal(vcu_compile(&q, &kq), CORE_OK);
        k.cycle = kq.cycle = &cyc; /* the reference: the clock and the segment cache count */
        memset(&s[0], 0, sizeof s[0]);
        memset(&s[1], 0xA5, sizeof s[1]);
        memset(&s[2], 0, sizeof s[2]);
        assert_int_equal(vcu_init(&s[2], &kq, 350000, 0), CORE_OK);
        vcu_inputs_t in = rest_inputs();
        in.run = true;
        in.engine_speed_rpm = 3000;
        in.generator_speed_rpm = 12000;
        vcu_outputs_t out;
        for (int n = 0; n < 3000; n++) /* another run: every field written with its values */
            vcu_step(&s[2], &kq, &in, 10000, &out);
        for (int i = 0; i < 3; i++) /* SOC_0 from the rested voltage in two configurations */
            assert_int_equal(vcu_init(&s[i], &k, c & 1u ? -1 : 300000, 7000), CORE_OK);
        for (int n = 0; n < 6000; n++) {
            vcu_inputs_t v = rest_inputs();
            v.run = n < 5000; /* at once: stopped steps would reset much of the state */
            v.motor_speed_rpm = (uint16_t)(n % 1000 * 5);
            v.engine_speed_rpm = (uint16_t)(6800 + n % 50 * 10); /* the engine catches */
            v.generator_speed_rpm = (uint16_t)(10000 + n % 90 * 20);
            v.pack_current_ma = 120 + n % 37 * 300 - 5000;
            if (n % 1000 >= 900) /* below the cutoff for a while: the low-voltage debounce */
                v.pack_voltage_mv = 5000;
            vcu_outputs_t o[3];
            for (int i = 0; i < 3; i++) {
                memset(&o[i], 0, sizeof o[i]);
                vcu_step(&s[i], &k, &v, 10000, &o[i]);
            }
            assert_memory_equal(&o[0], &o[1], sizeof o[0]);
            assert_memory_equal(&o[0], &o[2], sizeof o[0]);
            running += o[0].engine_state == VCU_ENGINE_RUNNING && o[0].throttle_permille > 0;
        }
    }
    print_message("state before vcu_init: the same outputs; %d steps with the engine running\n",
                  running);
    assert_true(running > 5000); /* the engine, its throttle and the generator loop took part */
}

/* The integer reference table: scaled by the maximum it finds by reading every sample, or by the
 * one given (the firmware's, packed with its flash table): the same scale; bad input refused. */
static uint16_t raw_at(void *ctx, uint32_t i)
{
    return ((const uint16_t *)ctx)[i];
}

static void ref_table_given_max_equals_the_scanned_one(void **state)
{
    (void)state;
    static const uint16_t raw[] = {0, 12, 567, 300, 566, 1};
    vcu_ref_table_t a = {0}, b = {0};
    assert_int_equal(vcu_ref_table_init(&a, raw_at, (void *)raw, 6, VCU_SCALED_UDDS_MAX_MMPS),
                     CORE_OK);
    assert_int_equal(
        vcu_ref_table_init_max(&b, raw_at, (void *)raw, 6, 567, VCU_SCALED_UDDS_MAX_MMPS), CORE_OK);
    assert_int_equal(a.mmps_per_raw, b.mmps_per_raw);
    assert_int_equal(a.count, b.count);
    assert_true(a.read_raw == b.read_raw && a.ctx == b.ctx);
    assert_int_equal(vcu_ref_table_init_max(&b, raw_at, (void *)raw, 6, 0, 4470), CORE_ERR_PARAM);
    assert_int_equal(vcu_ref_table_init_max(&b, raw_at, (void *)raw, 6, 567, 0), CORE_ERR_PARAM);
    assert_int_equal(vcu_ref_table_init_max(&b, raw_at, (void *)raw, 1, 567, 4470), CORE_ERR_EMPTY);
    assert_int_equal(vcu_ref_table_init_max(&b, NULL, (void *)raw, 6, 567, 4470), CORE_ERR_NULL);
    assert_int_equal(vcu_ref_table_init_max(NULL, raw_at, (void *)raw, 6, 567, 4470),
                     CORE_ERR_NULL);
}

/* Another cycle in the table while stopped (the firmware's EEPROM load): without
 * vcu_reference_changed() the next run starts on the old cycle's cached first segment. */
static void reference_follows_a_table_changed_while_stopped(void **state)
{
    (void)state;
    static const uint16_t old_raw[] = {0, 500, 500, 0}, new_raw[] = {0, 100, 567, 0};
    for (int tell = 0; tell < 2; tell++) {
        vcu_params_t p;
        vcu_coef_t k;
        vcu_state_t s;
        setup(&p, &k, &s, VCU_CONFIG_ELECTRIC, 600000);
        vcu_ref_table_t t;
        assert_int_equal(vcu_ref_table_init_max(&t, raw_at, (void *)old_raw, 4, 567, 4470),
                         CORE_OK);
        k.ref_table = &t;
        vcu_inputs_t in = {0};
        in.pack_voltage_mv = 7200;
        vcu_outputs_t out;
        for (int n = 0; n < 20; n++) /* stopped: the first segment is cached */
            vcu_step(&s, &k, &in, 10000, &out);
        assert_true(s.ref_seg_valid);
        assert_int_equal(vcu_ref_table_init_max(&t, raw_at, (void *)new_raw, 4, 567, 4470),
                         CORE_OK);
        if (tell)
            vcu_reference_changed(&s);
        vcu_step(&s, &k, &in, 10000, &out); /* stopped */
        in.run = true;
        for (int n = 0; n < 50; n++) /* 50 steps into the run */
            vcu_step(&s, &k, &in, 10000, &out);
        /* the 50th running step's reference is at 0.49 s of the first segment: 0.49 of sample 1
         * (100 raw of the new cycle, 500 of the old) x 4470 / 567 mm/s: 386 or 1,932 */
        int32_t want = (tell ? 100 : 500) * 4470 / 567 * 49 / 100;
        print_message("%s vcu_reference_changed: %ld mm/s at 0.49 s\n", tell ? "with" : "without",
                      (long)out.ref_speed_mmps);
        assert_in_range(out.ref_speed_mmps, want - 10, want + 10);
    }
}

/* The operating point of a strategy decision solved directly (as vcu_op_point_stage does). */
typedef struct {
    uint16_t throttle_permille;
    int32_t current_ma;
} op_point_t;

static op_point_t op_point(const hev_drivetrain_fix_t *k, const hev_strategy_out_t *so)
{
    op_point_t op = {.throttle_permille = 0, .current_ma = 0};
    if (so->engine_power_mw == HEV_ENGINE_IDLE)
        return op;
    int32_t torque_unm =
        hev_engine_torque_unm_from_power(so->engine_power_mw, so->engine_op_speed_rpm);
    op.throttle_permille =
        hev_engine_map_throttle_permille(&k->engine, torque_unm, so->engine_op_speed_rpm);
    op.current_ma =
        so->generator_reacts ? hev_generator_current_ma_for_engine_torque(k, torque_unm) : 0;
    return op;
}

static int32_t abs_i32(int32_t x)
{
    return x < 0 ? -x : x;
}

/* Rate groups in the split, charge sustaining, engine held at its commanded speed: the reference
 * alternates every 37 steps (so its change falls on every tick), the generator speed and pack
 * voltage change every step. Each new decision (VCU_TICK_STRATEGY) reaches the outputs within 10
 * steps: the generator current equals the directly solved feed-forward, the op-point throttle
 * equals the solved one and the throttle output has slewed towards it at throttle_step per step
 * since VCU_TICK_OP_THROTTLE. The converter duty changes only in odd steps. */
static void rate_groups_decision_within_ten_steps_duty_on_odd_steps(void **state)
{
    (void)state;
    vcu_params_t p;
    vcu_coef_t k;
    vcu_state_t s;
    setup(&p, &k, &s, VCU_CONFIG_SPLIT, 470000); /* below the CS level: engine on */
    vcu_inputs_t in = rest_inputs();
    in.run = true;
    vcu_outputs_t out;
    uint16_t prev_duty = 0, thr_before = 0;
    int decisions = 0, duty_changes = 0, worst_decision = 0, worst_input = 0;
    long decided = -100, changed = 0,
         since_change = -1; /* steps from a reference change to its decision */
    op_point_t want = {.throttle_permille = 0, .current_ma = 0};
    bool current_seen = true;
    int32_t step_permille = k.throttle_step_q8 / 256;
    for (long n = 0; n < 1200; n++) {
        int32_t ref_mmps = (n / 37) % 2 ? 1500 : 3000;
        if (ref_mmps != in.ref_speed_mmps)
            changed = n;
        in.ref_speed_mmps = ref_mmps;
        in.motor_speed_rpm = (uint16_t)hev_motor_rpm_from_mmps(&k.drivetrain, ref_mmps);
        in.engine_speed_rpm =
            (uint16_t)(s.so.engine_speed_cmd_rpm > 0 ? s.so.engine_speed_cmd_rpm : 0);
        in.generator_speed_rpm = (uint16_t)(8000 + (n * 113) % 3000);
        in.pack_voltage_mv = 7600 + (int32_t)((n * 7) % 200);
        unsigned tick = s.tick;
        hev_strategy_out_t before = s.so;
        vcu_step(&s, &k, &in, 10000, &out);
        if (n > 0 && out.generator_duty_permille != prev_duty) {
            assert_int_equal(tick & 1u, 1);
            duty_changes++;
        }
        prev_duty = out.generator_duty_permille;
        if (tick == VCU_TICK_STRATEGY &&
            (before.engine_power_mw != s.so.engine_power_mw ||
             before.engine_op_speed_rpm != s.so.engine_op_speed_rpm ||
             before.engine_speed_cmd_rpm != s.so.engine_speed_cmd_rpm)) {
            assert_true(current_seen); /* the previous decision reached the current */
            since_change = changed > decided ? n - changed : -1;
            decided = n;
            want = op_point(&k.drivetrain, &s.so);
            current_seen = want.current_ma == out.generator_current_cmd_ma;
            decisions++;
        }
        if (!current_seen && out.generator_current_cmd_ma == want.current_ma) {
            current_seen = true;
            int lat = (int)(n - decided), lat_in = (int)(since_change + lat);
            worst_decision = lat > worst_decision ? lat : worst_decision;
            worst_input = since_change >= 0 && lat_in > worst_input ? lat_in : worst_input;
        }
        if (n == decided + (long)VCU_TICK_OP_THROTTLE - (long)VCU_TICK_STRATEGY - 1)
            thr_before = out.throttle_permille;   /* the last step on the previous op throttle */
        if (n == decided + (long)VCU_TICKS - 1) { /* the last step before the next decision */
            assert_int_equal(out.engine_state, VCU_ENGINE_RUNNING);
            assert_int_equal(out.strategy_phase, SPLIT_PHASE_CS_ENGINE);
            assert_true(current_seen);
            assert_int_equal(out.generator_current_cmd_ma,
                             want.current_ma); /* no trim: speed held */
            assert_int_equal(s.op_throttle_permille, want.throttle_permille);
            int32_t slewed =
                (int32_t)(VCU_TICKS + VCU_TICK_STRATEGY - VCU_TICK_OP_THROTTLE) * step_permille;
            int32_t left = abs_i32((int32_t)thr_before - want.throttle_permille) - slewed;
            assert_true(abs_i32((int32_t)out.throttle_permille - want.throttle_permille) <=
                        (left > 0 ? left : 0) + 1);
        }
    }
    print_message("rate groups: %d decisions, %d duty changes (odd steps only); decision -> "
                  "current %d steps, "
                  "reference change -> current %d steps\n",
                  decisions, duty_changes, worst_decision, worst_input);
    assert_true(decisions >= 20); /* the reference changes every 37 steps: the checks are live */
    assert_true(duty_changes >= 100);
    assert_true(worst_decision > 0 && worst_decision < (int)VCU_TICKS);
    assert_true(worst_input <
                (int)(VCU_TICKS + VCU_TICKS)); /* the next decision, then the stages */
}

/* us -> ms without a division (common/hev/hev_timer.c): exact over the fast range and beyond. */
static void us_to_ms_is_exact_and_timers_saturate(void **state)
{
    (void)state;
    for (uint32_t us = 0; us < 2000000u; us++)
        if (hev_ms_from_us(us) != us / 1000u)
            fail_msg("hev_ms_from_us(%u) = %u", us, hev_ms_from_us(us));
    for (uint32_t us = UINT32_MAX - 100000u; us != 0; us++)
        if (hev_ms_from_us(us) != us / 1000u)
            fail_msg("hev_ms_from_us(%u)", us);
    /* the timers add whole ms: 10,999 us is 10 ms */
    assert_int_equal(hev_timer_add_ms(5, hev_ms_from_us(10999)), 15);
    assert_int_equal(hev_timer_add_ms(5, 10), 15);
    assert_int_equal(hev_timer_add_ms(UINT32_MAX - 3, 10), UINT32_MAX);
    assert_int_equal(hev_timer_add_ms(UINT32_MAX - 3, 3), UINT32_MAX);
    assert_int_equal(hev_timer_add_ms(UINT32_MAX, UINT32_MAX), UINT32_MAX);
}

/* VCU_FLAG_PERIOD in every step, running or stopped, whose dt is not the compiled period (it is
 * derived when dt changes and after vcu_init), and in no other. */
static void period_flag_follows_dt(void **state)
{
    (void)state;
    vcu_params_t p;
    vcu_coef_t k;
    vcu_state_t s;
    setup(&p, &k, &s, VCU_CONFIG_SERIES, 600000);
    vcu_inputs_t in = rest_inputs();
    vcu_outputs_t out;
    static const uint32_t dt_us[] = {10000, 10000, 20000, 20000, 9999, 10000, 10000};
    for (int run = 0; run < 2; run++) {
        in.run = run == 1;
        for (unsigned i = 0; i < sizeof dt_us / sizeof dt_us[0]; i++) {
            vcu_step(&s, &k, &in, dt_us[i], &out);
            assert_int_equal((out.flags & VCU_FLAG_PERIOD) != 0, dt_us[i] != k.period_us);
        }
    }
    /* a new period with vcu_init: the same dt is now off it */
    k.period_us = 20000;
    assert_int_equal(vcu_init(&s, &k, 600000, 0), CORE_OK);
    vcu_step(&s, &k, &in, 10000, &out);
    assert_true(out.flags & VCU_FLAG_PERIOD);
    vcu_step(&s, &k, &in, 20000, &out);
    assert_false(out.flags & VCU_FLAG_PERIOD);
}

/* The drive-cycle reference from the cached 1 s segment equals the interpolation of
 * drive_cycle_speed_mps() at the VCU's clock, with periods that are and are not whole ms, across
 * every segment, after the end and after the clock restarts. Was within 2e-6 m/s (float rounding);
 * now within 1.01 mm/s: the segment end speeds are rounded to 1 mm/s (an interpolation of two
 * errors of at most 0.5 mm/s stays within 0.5), the output is rounded to 1 mm/s (0.5), the Q16
 * slope adds at most 0.5 / 65536 x 1000 ms = 0.008 mm/s, float rounding of the reference below
 * 0.001 mm/s. Measured worst 0.501 mm/s. */
static void cycle_reference_matches_the_interpolation(void **state)
{
    (void)state;
    static const float speed_mps[] = {0.0f, 0.5f, 1.7f, 1.7f, 3.0f, 2.2f, 0.4f, 0.0f, 0.0f, 1.1f};
    drive_cycle_t c;
    assert_int_equal(drive_cycle_init_array(&c, NULL, speed_mps, 10, 1.0f), CORE_OK);
    c.speed_scale = 1.3f;
    const uint32_t periods_us[] = {10000, 7300, 20000};
    double worst_mmps = 0.0;
    for (int j = 0; j < 3; j++) {
        vcu_params_t p;
        vcu_coef_t k;
        vcu_state_t s;
        setup(&p, &k, &s, VCU_CONFIG_ELECTRIC, 600000);
        k.cycle = &c; /* before the first step: the segment cache is still empty */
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
            double want_mmps =
                1000.0 * (double)drive_cycle_speed_mps(&c, (float)(uint32_t)(t_us / 1000u) * 1e-3f);
            vcu_step(&s, &k, &in, periods_us[j], &out);
            double e = fabs((double)out.ref_speed_mmps - want_mmps);
            worst_mmps = e > worst_mmps ? e : worst_mmps;
            assert_float_equal(out.ref_speed_mmps, want_mmps, 1.01);
            t_us += periods_us[j];
        }
    }
    print_message("cycle reference: worst |fixed - float| %.3f mm/s\n", worst_mmps);
    assert_true(worst_mmps > 0.0); /* the comparison is live: the reference is quantised */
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

/* vcu_compile() of the defaults with one field changed by edit(): the expected result. */
static void expect_compile(void (*edit)(vcu_params_t *), core_err_t want)
{
    vcu_params_t p;
    vcu_coef_t k;
    vcu_defaults(&p, VCU_CONFIG_SERIES);
    edit(&p);
    assert_int_equal(vcu_compile(&p, &k), want);
}

static void edit_nothing(vcu_params_t *p)
{
    (void)p;
}
static void edit_period_zero(vcu_params_t *p)
{
    p->period_us = 0;
}
static void edit_running_rpm_u16(vcu_params_t *p)
{
    p->engine_running_rpm = 65535.0f;
}
static void edit_running_rpm_above(vcu_params_t *p)
{
    p->engine_running_rpm = 70000.0f;
}
static void edit_window_empty(vcu_params_t *p)
{
    p->thermostat.soc_low_ppm = p->thermostat.soc_high_ppm;
}
static void edit_window_inverted(vcu_params_t *p)
{
    p->thermostat.soc_low_ppm = 700000;
}

/* settings_apply_vcu_coef() on compiled defaults with one setting changed: the expected result. */
static void expect_apply(int id, int32_t value, core_err_t want)
{
    vcu_params_t p;
    vcu_coef_t k;
    vcu_defaults(&p, VCU_CONFIG_SERIES);
    assert_int_equal(vcu_compile(&p, &k), CORE_OK);
    settings_t s;
    settings_defaults(&s);
    s.value[id] = value; /* directly: settings_set() would refuse some of these */
    assert_int_equal(settings_apply_vcu_coef(&s, &k), want);
}

static void compile_and_settings_reject_bad_params(void **state)
{
    (void)state;
    expect_compile(edit_nothing, CORE_OK);
    expect_compile(edit_period_zero, CORE_ERR_PARAM);
    expect_compile(edit_running_rpm_u16, CORE_ERR_PARAM);
    expect_compile(edit_running_rpm_above, CORE_ERR_PARAM);
    expect_compile(edit_window_empty, CORE_ERR_PARAM);
    expect_compile(edit_window_inverted, CORE_ERR_PARAM);
    settings_t d;
    settings_defaults(&d);
    expect_apply(SET_CONFIG, d.value[SET_CONFIG], CORE_OK);
    /* SOC window low = high, low > high (settings_validate() refuses these first) */
    expect_apply(SET_SOC_LOW_PERMILLE, d.value[SET_SOC_HIGH_PERMILLE], CORE_ERR_PARAM);
    expect_apply(SET_SOC_LOW_PERMILLE, d.value[SET_SOC_HIGH_PERMILLE] + 1, CORE_ERR_PARAM);
    expect_apply(SET_BASE_SPEED_RPM, 0, CORE_ERR_PARAM);
    expect_apply(SET_BASE_SPEED_RPM, 1, CORE_OK);
}

/* The host path (settings -> float params -> compile -> settings over the coef) gives the same
 * bytes as the firmware path (the compiled defaults, then the settings in integers). */
static void settings_to_coef_equals_compile_then_apply(void **state)
{
    (void)state;
    settings_t s;
    settings_defaults(&s);
    vcu_params_t p;
    vcu_coef_t host, fw;
    memset(&host, 0, sizeof host);
    memset(&fw, 0, sizeof fw);
    vcu_defaults(&p, (vcu_config_t)s.value[SET_CONFIG]);
    assert_int_equal(vcu_compile(&p, &fw), CORE_OK);
    assert_int_equal(settings_apply_vcu_coef(&s, &fw), CORE_OK);
    assert_int_equal(settings_to_vcu_coef(&s, &host), CORE_OK);
    assert_memory_equal(&host, &fw, sizeof host);
    /* and the settings landed */
    assert_int_equal(fw.thermostat.soc_low_ppm, s.value[SET_SOC_LOW_PERMILLE] * 1000);
    assert_int_equal(fw.follower.base_motor_speed_rpm, s.value[SET_BASE_SPEED_RPM]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(calibrates_offset_while_stopped),
        cmocka_unit_test(soc0_from_rested_voltage),
        cmocka_unit_test(follows_the_reference_and_saturates_beyond_the_motor),
        cmocka_unit_test(driver_mode_uses_the_dial),
        cmocka_unit_test(empty_battery_stops_the_motor_with_a_flag),
        cmocka_unit_test(empty_battery_zeroes_the_moving_motor_command),
        cmocka_unit_test(engine_sequencer_cranks_runs_and_faults),
        cmocka_unit_test(split_brakes_the_free_sun_while_the_engine_is_off),
        cmocka_unit_test(thermostat_operating_point_through_the_vcu_matches_the_float_map),
        cmocka_unit_test(rate_groups_decision_within_ten_steps_duty_on_odd_steps),
        cmocka_unit_test(us_to_ms_is_exact_and_timers_saturate),
        cmocka_unit_test(cycle_reference_matches_the_interpolation),
        cmocka_unit_test(period_flag_follows_dt),
        cmocka_unit_test(init_leaves_nothing_of_the_state_before),
        cmocka_unit_test(ref_table_given_max_equals_the_scanned_one),
        cmocka_unit_test(reference_follows_a_table_changed_while_stopped),
        cmocka_unit_test(validate_rejects_bad_params),
        cmocka_unit_test(compile_and_settings_reject_bad_params),
        cmocka_unit_test(settings_to_coef_equals_compile_then_apply),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
