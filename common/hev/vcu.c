/* Vehicle control unit: reference, SOC, strategy, engine sequencer, speed PI and generator
 * converter. */
#include "common/hev/vcu.h"

#include <stddef.h>
#include <string.h>

#include "common/hev/hev_generator_ff.h"
#include "common/hev/hev_timer.h"
#include "common/hev/strategy_electric.h"
#include "common/base/units.h"

#define VCU_EMPTY_RELEASE_PPM 20000 /* battery-empty flag releases 2 % above the empty level */
#define VCU_FAULT_RETRY_MS 2000u
#define VCU_SUN_BRAKE_RPM 300 /* split, engine off: the generator brakes the sun above this */
#define VCU_AT_REST_MPS                                                                            \
    0.05f /* reference 0 and slower than this: hold zero, bleed the speed trim */
#define VCU_REF_MAX_MMPS 100000 /* references are clipped here (100 m/s) */
/* The firmware build sets this to 1: its drive-cycle reference is always the integer table, so the
 * float interpolation of coef.cycle is not linked in (flash). */
#ifndef VCU_TABLE_REFERENCE_ONLY
#define VCU_TABLE_REFERENCE_ONLY 0
#endif

void vcu_defaults(vcu_params_t *p, vcu_config_t config)
{
    hev_drivetrain_t *d = &p->drivetrain;
    p->config = config;
    p->mode = VCU_MODE_DRIVE_CYCLE;
    d->wheel_radius_m = 0.05f;
    d->motor_per_wheel = 10.0f;
    d->engine_per_carrier = 2.5f;
    d->motor_max_speed_rpm = 18000.0f;
    d->generator_k_vs_per_rad = 0.005f;
    d->generator_resistance_ohm = 0.6f;
    d->generator_max_current_a = 6.0f;
    d->gear.sun_teeth = 14;
    d->gear.ring_teeth = 46;
    d->engine.peak_torque_nm = 0.2f;
    d->engine.friction_nm = 0.006f;
    d->engine.friction_nms_per_rad = 6e-6f;
    d->engine.idle_speed_rpm = 8000.0f;
    d->engine.top_speed_rpm = 30000.0f;
    p->cycle = 0;
    p->dial_max_speed_mps = mps_from_mph(10.0f);
    p->speed_pi.kp = 0.3f;
    p->speed_pi.ki_ps = 0.3f;
    p->speed_pi.out_min = -0.5f;
    p->speed_pi.out_max = 0.5f;
    p->gen_pi.kp = 0.0015f;
    p->gen_pi.ki_ps = 0.004f;
    p->gen_pi.out_min = -6.0f;
    p->gen_pi.out_max = 6.0f;
    p->soc.capacity_mah = 1200;
    p->soc.charge_eff_q16 = 59310; /* 0.905 */
    p->soc.calibration_samples = 50;
    ocv_nimh_default(&p->ocv, 6);
    p->soc_empty_ppm = 20000;
    p->pack_cutoff_mv = 6000;
    p->low_voltage_ms = 1000;
    p->engine_running_rpm = 6000.0f;
    p->engine_stall_rpm = 3000.0f;
    p->crank_timeout_ms = 3000;
    p->crank_throttle_frac = 0.1f;
    p->throttle_rate_per_s = 0.5f;
    p->generator_duty_max = 0.95f;
    p->period_us = 10000;
    strategy_thermostat_defaults(&p->thermostat);
    strategy_follower_defaults(&p->follower);
    strategy_split_defaults(&p->split);
}

core_err_t vcu_validate(vcu_params_t *p)
{
    if (!p)
        return CORE_ERR_NULL;
    if ((unsigned)p->config >= (unsigned)VCU_CONFIG_COUNT ||
        (unsigned)p->mode > (unsigned)VCU_MODE_DRIVER ||
        !(p->dial_max_speed_mps > 0.0f && p->dial_max_speed_mps < 60.0f) ||
        !(p->engine_running_rpm > p->engine_stall_rpm && p->engine_running_rpm < 65535.0f) ||
        !(p->engine_stall_rpm >= 0.0f) ||
        !(p->crank_throttle_frac >= 0.0f && p->crank_throttle_frac <= 1.0f) ||
        !(p->generator_duty_max > 0.0f && p->generator_duty_max < 1.0f) ||
        p->crank_timeout_ms == 0 ||
        !(p->throttle_rate_per_s > 0.0f && p->throttle_rate_per_s < 1e5f) || p->period_us == 0 ||
        p->period_us > SOC_COUNTER_MAX_DT_US)
        return CORE_ERR_PARAM;
    core_err_t err = hev_drivetrain_validate(&p->drivetrain);
    if (err == CORE_OK)
        err = pi_validate(&p->speed_pi);
    if (err == CORE_OK)
        err = pi_validate(&p->gen_pi);
    if (err == CORE_OK)
        err = soc_counter_validate(&p->soc);
    if (err == CORE_OK)
        err = ocv_validate(&p->ocv);
    if (err == CORE_OK)
        err = strategy_thermostat_validate(&p->thermostat);
    if (err == CORE_OK)
        err = strategy_follower_validate(&p->follower);
    if (err == CORE_OK)
        err = strategy_split_validate(&p->split);
    return err;
}

core_err_t vcu_compile(vcu_params_t *p, vcu_coef_t *k)
{
    core_err_t err = vcu_validate(p);
    if (err != CORE_OK)
        return err;
    if (!k)
        return CORE_ERR_NULL;
    const hev_drivetrain_t *d = &p->drivetrain;
    float rpm_per_mps = rpm_from_radps(d->motor_per_wheel / d->wheel_radius_m);
    k->config = (uint8_t)p->config;
    k->mode = (uint8_t)p->mode;
    k->cycle = p->cycle;
    k->ref_table = 0;
    k->soc = p->soc;
    err = ocv_table_from_params(&p->ocv, &k->ocv);
    if (err != CORE_OK)
        return err;
    k->soc_empty_ppm = p->soc_empty_ppm;
    k->pack_cutoff_mv = p->pack_cutoff_mv;
    k->low_voltage_ms = p->low_voltage_ms;
    k->crank_timeout_ms = p->crank_timeout_ms;
    k->period_us = p->period_us;
    k->dial_max_speed_mmps = (uint16_t)fix_round_i32(p->dial_max_speed_mps * 1e3f);
    err = fix_q16_from_float(&k->dial_mmps_per_permille, p->dial_max_speed_mps);
    if (err == CORE_OK)
        err = pi_fix_from_float(&k->speed_pi, &p->speed_pi, rpm_per_mps, rpm_per_mps, p->period_us);
    if (err == CORE_OK)
        err = pi_fix_from_float(&k->gen_pi, &p->gen_pi, 1.0f, 1e3f,
                                p->period_us * 2u); /* 50 Hz loop */
    if (err == CORE_OK)
        err = hev_drivetrain_fix(d, &k->drivetrain);
    if (err == CORE_OK)
        err = strategy_thermostat_fix(&p->thermostat, d, &k->thermostat);
    if (err == CORE_OK)
        err = strategy_follower_fix(&p->follower, &k->follower);
    if (err == CORE_OK)
        err = strategy_split_fix(&p->split, &k->split);
    k->at_rest_motor_rpm = fix_round_i32(VCU_AT_REST_MPS * rpm_per_mps);
    k->engine_running_rpm = fix_round_i32(p->engine_running_rpm);
    k->engine_stall_rpm = fix_round_i32(p->engine_stall_rpm);
    k->crank_throttle_q8 = fix_round_i32(p->crank_throttle_frac * 256000.0f);
    k->throttle_step_q8 =
        fix_round_i32(p->throttle_rate_per_s * (float)p->period_us * 1e-6f * 256000.0f);
    if (k->throttle_step_q8 < 1)
        k->throttle_step_q8 = 1;
    k->generator_duty_max_permille = (uint16_t)fix_round_i32(p->generator_duty_max * 1000.0f);
    return err;
}

/* The strategy's decision and the engine operating point as after a stop: engine off, idle. */
static FIX_NOINLINE void vcu_idle_strategy(vcu_state_t *s)
{
    s->so.engine_on = false;
    s->so.engine_speed_cmd_rpm = 0;
    s->so.engine_power_mw = HEV_ENGINE_IDLE;
    s->so.engine_op_speed_rpm = 0;
    s->so.generator_reacts = false;
    s->so.phase = 0;
    s->op_torque_unm = 0;
    s->op_throttle_permille = 0;
    s->op_current_ma = 0;
    s->gen_current_ma = 0;
    s->gen_duty_permille = 0;
    s->gen_saturated = false;
    s->tick = 0;
    s->soc_turn =
        true; /* the first VCU_TICK_SOC step prefetches (then the 1 s segment starts, every
               * 100th step at 10 ms, fall on prefetch turns: 10 frames, an even count) */
    s->strategy_at_ms = s->time_ms;
}

void vcu_reference_changed(vcu_state_t *s)
{
    s->ref_seg_valid = false;
    s->ref_next_valid = false;
}

core_err_t vcu_init(vcu_state_t *s, const vcu_coef_t *p, int32_t soc0_ppm, int32_t rested_pack_mv)
{
    if (!s || !p)
        return CORE_ERR_NULL;
    bool from_ocv = soc0_ppm < 0;
    if (from_ocv)
        soc0_ppm = ocv_table_soc_ppm(&p->ocv, rested_pack_mv);
    core_err_t err = soc_counter_init(&s->soc, &p->soc, soc0_ppm);
    if (err != CORE_OK)
        return err;
    /* every field before the counter's to 0 / false / VCU_ENGINE_OFF in one memset (the clock,
     * the period's split, the reference's segment and prefetch, the engine's state and throttle,
     * the calibration's sum, the checks' timers; the rest is set below): 39 stores of a zero byte
     * otherwise */
    memset(s, 0, offsetof(vcu_state_t, soc));
    s->soc_from_ocv = from_ocv;
    s->soc_ppm = s->soc.soc_ppm; /* no remainder yet */
    s->battery_empty = s->soc_ppm <= p->soc_empty_ppm;
    pi_fix_reset(&s->speed_pi, &p->speed_pi, 0, 0);
    pi_fix_reset(&s->gen_pi, &p->gen_pi, 0, 0);
    vcu_idle_strategy(s);
    strategy_thermostat_init(&s->thermostat, &p->thermostat);
    strategy_follower_init(&s->follower);
    strategy_split_init(&s->split);
    return CORE_OK;
}

/* time += dt with the period split once into whole ms and a remainder (< 1000 us each, so the
 * carry is at most one ms): no division per step */
static void vcu_advance_clock(vcu_state_t *s)
{
    uint32_t add_ms = s->dt_ms;
    if (s->dt_rem_us) { /* periods of whole ms skip this */
        uint16_t us = (uint16_t)(s->time_frac_us + s->dt_rem_us);
        if (us >= 1000u) {
            us = (uint16_t)(us - 1000u);
            add_ms++;
        }
        s->time_frac_us = us;
    }
    s->time_ms = hev_timer_add_ms(s->time_ms, add_ms);
}

static int32_t vcu_mmps_from_mps(float speed_mps)
{
    float v = speed_mps * 1e3f;
    return v > (float)VCU_REF_MAX_MMPS ? VCU_REF_MAX_MMPS : (v > 0.0f ? (int32_t)(v + 0.5f) : 0);
}

/* mm/s per s -> mm/s per ms x 2^16: x 65.536, as a Q16 gain */
static const fix_q16_t vcu_q16_per_ms_per_s = 4294967ul;

core_err_t vcu_ref_table_init(vcu_ref_table_t *t, uint16_t (*read_raw)(void *ctx, uint32_t index),
                              void *ctx, uint32_t count, uint16_t max_mmps)
{
    if (!t || !read_raw)
        return CORE_ERR_NULL;
    if (count < 2)
        return CORE_ERR_EMPTY;
    uint16_t max_raw = 0;
    for (uint32_t i = 0; i < count; i++) {
        uint16_t v = read_raw(ctx, i);
        max_raw = v > max_raw ? v : max_raw;
    }
    return vcu_ref_table_init_max(t, read_raw, ctx, count, max_raw, max_mmps);
}

core_err_t vcu_ref_table_init_max(vcu_ref_table_t *t,
                                  uint16_t (*read_raw)(void *ctx, uint32_t index), void *ctx,
                                  uint32_t count, uint16_t max_raw, uint16_t max_mmps)
{
    if (!t || !read_raw)
        return CORE_ERR_NULL;
    if (count < 2)
        return CORE_ERR_EMPTY;
    if (max_raw == 0 || max_mmps == 0)
        return CORE_ERR_PARAM;
    t->read_raw = read_raw;
    t->ctx = ctx;
    t->count = count;
    t->mmps_per_raw =
        (fix_q16_t)fix_div((int32_t)((uint32_t)max_mmps << 15), max_raw) * 2u; /* Q16 */
    return CORE_OK;
}

/* The drive-cycle reference has samples: the integer table, or (not in the firmware) a cycle. */
static bool vcu_has_cycle(const vcu_coef_t *p)
{
    return p->ref_table || (!VCU_TABLE_REFERENCE_ONLY && p->cycle);
}

/* Sample i of the reference in mm/s: from the integer table when there is one, else the cycle. */
static FIX_NOINLINE int32_t vcu_sample_mmps(const vcu_coef_t *p, uint32_t i)
{
    const vcu_ref_table_t *t = p->ref_table;
    if (VCU_TABLE_REFERENCE_ONLY || t)
        return fix_clamp_i32(fix_q16_apply(t->mmps_per_raw, t->read_raw(t->ctx, i)), 0,
                             VCU_REF_MAX_MMPS);
    const drive_cycle_t *c = p->cycle;
    return vcu_mmps_from_mps(c->speed_scale * c->read_speed(c->ctx, i));
}

/* The reference is linear over [seg, seg + 1) s: a single pass sampled every second. */
static bool vcu_segmented(const vcu_coef_t *p, uint32_t seg)
{
    if (VCU_TABLE_REFERENCE_ONLY || p->ref_table)
        return seg < p->ref_table->count - 1u;
    const drive_cycle_t *c = p->cycle;
    return !c->time_s && c->repeat_count == 1 && c->sample_period_s == 1.0f &&
           seg < c->sample_count - 1;
}

/* mm/s per s -> slope in mm/s per ms x 2^16; |dv| <= 30 m/s in 1 s (cycle files are refused above
 * 10 m/s^2), so slope x 1000 ms stays in int32 */
static FIX_NOINLINE int32_t vcu_seg_slope_q16(int32_t v0_mmps, int32_t v1_mmps)
{
    return fix_q16_apply(vcu_q16_per_ms_per_s, fix_clamp_i32(v1_mmps - v0_mmps, -30000, 30000));
}

/* Makes 1 s segment seg the current one (next: it follows the current one): its start speed, end
 * speed and slope, copied from the prefetched sample when there is one. false: not segmented. */
static bool vcu_seg_enter(vcu_state_t *s, const vcu_coef_t *p, uint32_t seg, bool next)
{
    if (next && s->ref_next_valid) { /* prefetched in the spare slot (segmented): copies only */
        s->ref_seg_v0_mmps = s->ref_seg_v1_mmps;
        s->ref_seg_v1_mmps = s->ref_next_v1_mmps;
        s->ref_seg_q16 = s->ref_next_q16;
    } else {
        s->ref_seg_valid = vcu_segmented(p, seg);
        if (!s->ref_seg_valid)
            return false;
        s->ref_seg_v0_mmps = next ? s->ref_seg_v1_mmps : vcu_sample_mmps(p, seg);
        s->ref_seg_v1_mmps = vcu_sample_mmps(p, seg + 1u);
        s->ref_seg_q16 = vcu_seg_slope_q16(s->ref_seg_v0_mmps, s->ref_seg_v1_mmps);
    }
    s->ref_next_valid = false;
    s->ref_seg_t0_ms = next ? s->ref_seg_t0_ms + 1000u : seg * 1000u;
    s->ref_seg_index = seg;
    return true;
}

/* The spare slot (VCU_TICK_PREFETCH): reads the sample that ends the next segment, so entering it
 * costs no read and no multiply. */
static void vcu_seg_prefetch(vcu_state_t *s, const vcu_coef_t *p)
{
    if (!s->ref_seg_valid || s->ref_next_valid || !vcu_has_cycle(p))
        return;
    uint32_t seg = s->ref_seg_index + 1u;
    if (!vcu_segmented(p, seg))
        return;
    s->ref_next_v1_mmps = vcu_sample_mmps(p, seg + 1u);
    s->ref_next_q16 = vcu_seg_slope_q16(s->ref_seg_v1_mmps, s->ref_next_v1_mmps);
    s->ref_next_valid = true;
}

/* Drive-cycle reference at the clock. A single pass sampled every 1 s (the UDDS in the VCU's
 * flash; the usual cycle files) is linear over each second: the segment's start speed and slope
 * are set when the clock enters it (from the sample prefetched in the spare slot; the segment at
 * the clock's start is prepared while stopped), every other step costs one multiply and one add.
 * Other cycles take the general interpolation drive_cycle_speed_mps() (float; host cycle files);
 * after its last sample a table holds that sample. */
static int32_t vcu_cycle_reference(vcu_state_t *s, const vcu_coef_t *p)
{
    uint32_t t_ms = s->time_ms;
    uint32_t into_ms = t_ms - s->ref_seg_t0_ms; /* wraps (a miss) when the clock went back */
    if (!s->ref_seg_valid || into_ms >= 1000u) {
        bool next = s->ref_seg_valid && into_ms < 2000u;
        uint32_t seg = next ? s->ref_seg_index + 1u : hev_ms_from_us(t_ms); /* floor(t / 1000) */
        if (!vcu_seg_enter(s, p, seg, next))
            return VCU_TABLE_REFERENCE_ONLY || p->ref_table
                       ? vcu_sample_mmps(p, p->ref_table->count - 1u)
                       : vcu_mmps_from_mps(drive_cycle_speed_mps(p->cycle, (float)t_ms * 1e-3f));
        into_ms = t_ms - s->ref_seg_t0_ms;
    }
    /* slope x time as a Q16 gain on the 16-bit time: no 32 x 32 product */
    int32_t q16 = s->ref_seg_q16;
    uint16_t dv_mmps = (uint16_t)fix_q16_apply_u16((fix_q16_t)(q16 < 0 ? -q16 : q16),
                                                   (uint16_t)into_ms); /* < 1000 */
    return q16 < 0 ? s->ref_seg_v0_mmps - dv_mmps : s->ref_seg_v0_mmps + dv_mmps;
}

static int32_t vcu_reference_mmps(vcu_state_t *s, const vcu_coef_t *p, const vcu_inputs_t *in)
{
    if (p->mode == VCU_MODE_DRIVER)
        return fix_q16_apply(p->dial_mmps_per_permille,
                             in->dial_permille > 1000u ? 1000 : in->dial_permille);
    if (vcu_has_cycle(p))
        return vcu_cycle_reference(s, p);
    return fix_clamp_i32(in->ref_speed_mmps, 0, VCU_REF_MAX_MMPS);
}

static void vcu_run_strategy(vcu_state_t *s, const vcu_coef_t *p, const hev_strategy_in_t *si,
                             hev_strategy_out_t *so)
{
    switch (p->config) {
    case VCU_CONFIG_SERIES:
        strategy_thermostat_step(&s->thermostat, &p->thermostat, si, so);
        break;
    case VCU_CONFIG_PARALLEL:
        strategy_follower_step(&s->follower, &p->follower, &p->drivetrain, si, so);
        break;
    case VCU_CONFIG_SPLIT:
        strategy_split_step(&s->split, &p->split, &p->drivetrain, si, so);
        break;
    default:
        strategy_electric_step(si, so);
        break;
    }
}

static void vcu_engine_goto(vcu_state_t *s, vcu_engine_state_t next)
{
    s->engine_state = (uint8_t)next;
    s->engine_since_ms = s->time_ms;
}

/* Engine start/stop sequencer: OFF -> CRANKING -> RUNNING, FAULT on a failed start or a stall. */
static void vcu_engine_sequence(vcu_state_t *s, const vcu_coef_t *p, bool request,
                                int32_t engine_rpm)
{
    /* the time in the state (the clock only restarts in OFF) is taken only where a timeout is
     * tested: not in the running steps */
    switch (s->engine_state) {
    case VCU_ENGINE_OFF:
        if (request)
            vcu_engine_goto(s, VCU_ENGINE_CRANKING);
        break;
    case VCU_ENGINE_CRANKING:
        if (!request)
            vcu_engine_goto(s, VCU_ENGINE_OFF);
        else if (engine_rpm >= p->engine_running_rpm)
            vcu_engine_goto(s, VCU_ENGINE_RUNNING);
        else if (s->time_ms - s->engine_since_ms >= p->crank_timeout_ms)
            vcu_engine_goto(s, VCU_ENGINE_FAULT);
        break;
    case VCU_ENGINE_RUNNING:
        if (!request)
            vcu_engine_goto(s, VCU_ENGINE_OFF);
        else if (engine_rpm < p->engine_stall_rpm)
            vcu_engine_goto(s, VCU_ENGINE_FAULT);
        break;
    default:
        if (s->time_ms - s->engine_since_ms >= VCU_FAULT_RETRY_MS)
            vcu_engine_goto(s, VCU_ENGINE_OFF);
        break;
    }
}

/* Buck-boost averaged converter: generator terminal voltage V_t = V_b (1 - D) / D, so the duty for
 * a generator current i is D = V_b / (V_b + E_g - i R). Returns the duty in per mille; *saturated
 * when clipped. */
static uint16_t vcu_generator_duty(const vcu_coef_t *p, int32_t current_ma, uint16_t generator_rpm,
                                   int32_t pack_mv, bool *saturated)
{
    *saturated = false;
    if (current_ma <= 0 || pack_mv <= 500)
        return 0;
    const hev_drivetrain_fix_t *d = &p->drivetrain;
    uint16_t pack16 =
        (uint16_t)(pack_mv < 32767 ? pack_mv : 32767); /* x 1000 < 2^25 (the pack: 7.2 V) */
    uint16_t i16 = (uint16_t)(current_ma < 65535 ? current_ma : 65535);
    int32_t terminal_mv = (int32_t)fix_q16_apply_u16(d->generator_mv_per_rpm, generator_rpm) -
                          (int32_t)fix_q16_apply_u16(d->generator_mv_per_ma, i16);
    uint16_t duty = p->generator_duty_max_permille;
    if (terminal_mv > 0) { /* D = V_b / (V_b + V_t), rounded; the sum clipped to 16 bits */
        uint16_t den = (uint16_t)(terminal_mv < 65535 - pack16 ? pack16 + terminal_mv : 65535);
        duty = fix_udiv_q10(fix_umul16(pack16, 1000u) + (den >> 1),
                            den); /* den >= pack: <= 1000, 10 bits */
    }
    if (duty > p->generator_duty_max_permille) {
        *saturated = true;
        duty = p->generator_duty_max_permille;
    }
    return duty;
}

/* While stopped and not calibrated: one current-offset calibration sample (and the rested
 * voltage for SOC_0); afterwards while stopped the charge is integrated and read at once. */
static void vcu_soc_stopped(vcu_state_t *s, const vcu_coef_t *p, const vcu_inputs_t *in,
                            uint32_t dt_us)
{
    if (!(s->soc.flags & SOC_FLAG_CALIBRATED)) {
        s->cal_voltage_sum_mv += in->pack_voltage_mv; /* <= 1000 samples x < 2,000 V: fits int32 */
        if (soc_counter_calibrate(&s->soc, &p->soc, in->pack_current_ma) && s->soc_from_ocv) {
            int32_t mean_mv = s->cal_voltage_sum_mv / (int32_t)p->soc.calibration_samples;
            int32_t offset_ma = s->soc.offset_ma;
            soc_counter_init(&s->soc, &p->soc, ocv_table_soc_ppm(&p->ocv, mean_mv));
            s->soc.offset_ma = offset_ma;
            s->soc.flags |= SOC_FLAG_CALIBRATED;
        }
    } else
        soc_counter_accumulate(&s->soc, &p->soc, in->pack_current_ma, dt_us);
}

/* The SOC read (VCU_TICK_SOC and while stopped): the accumulated charge carried into whole ppm. */
static void vcu_soc_read(vcu_state_t *s)
{
    soc_counter_normalize(&s->soc);
    s->soc_ppm = soc_counter_soc_ppm(&s->soc);
}

/* The battery-empty latch (VCU_TICK_BATTERY and while stopped): the SOC as last read at the empty
 * level, or the pack below the cutoff for low_voltage_ms (timed by the clock since the previous
 * check). */
static void vcu_battery_check(vcu_state_t *s, const vcu_coef_t *p, const vcu_inputs_t *in)
{
    uint16_t elapsed_ms = (uint16_t)((uint16_t)s->time_ms - s->battery_check_ms);
    s->battery_check_ms = (uint16_t)s->time_ms;
    int32_t soc = s->soc_ppm;
    bool low_v = in->run && in->pack_voltage_mv < p->pack_cutoff_mv;
    uint32_t low_ms = low_v ? (uint32_t)s->low_voltage_ms + elapsed_ms : 0u;
    s->low_voltage_ms = (uint16_t)(low_ms > 60000u ? 60000u : low_ms);
    if (soc <= p->soc_empty_ppm || s->low_voltage_ms >= p->low_voltage_ms)
        s->battery_empty = true;
    else if (soc >= p->soc_empty_ppm + VCU_EMPTY_RELEASE_PPM && !low_v)
        s->battery_empty = false;
}

static void vcu_outputs_off(vcu_outputs_t *out)
{
    out->motor_speed_cmd_rpm = 0;
    out->motor_enable = false;
    out->engine_ignition = false;
    out->starter_on = false;
    out->throttle_permille = 0;
    out->generator_duty_permille = 0;
    out->generator_current_cmd_ma = 0;
}

/* Motor speed set-point: reference plus the vehicle speed PI trim, saturated at the motor's top
 * speed. The PI runs on motor rpm (its gains are dimensionless; limits and the rest band converted
 * in vcu_validate()), so the measured speed needs no conversion. */
static uint16_t vcu_motor_command(vcu_state_t *s, const vcu_coef_t *p, int32_t ref_rpm,
                                  int32_t meas_rpm, uint16_t *flags)
{
    if (ref_rpm <= 0 && meas_rpm < p->at_rest_motor_rpm) {
        /* at rest: hold zero and bleed the trim (no creep); the PI's output would be discarded */
        if (s->speed_pi.integral_q8 != 0 || s->speed_pi.saturated)
            pi_fix_reset(&s->speed_pi, &p->speed_pi, 0, 0);
        return 0;
    }
    int32_t max_rpm = p->drivetrain.motor_max_speed_rpm;
    int32_t trim = pi_fix_step(&s->speed_pi, &p->speed_pi, ref_rpm - meas_rpm, 0);
    if (s->speed_pi.saturated)
        *flags |= VCU_FLAG_SPEED_PI_SAT;
    int32_t cmd_rpm = ref_rpm + trim;
    if (ref_rpm > max_rpm || cmd_rpm > max_rpm) {
        *flags |= VCU_FLAG_SPEED_LIMITED;
        cmd_rpm = max_rpm;
    }
    return (uint16_t)(cmd_rpm > 0 ? cmd_rpm : 0); /* max_rpm < 65535 */
}

/* The generator loop (50 Hz, odd steps): the engine-speed PI trims the operating point's current
 * feed-forward, the converter duty follows from the current. Held between its steps. */
static void vcu_generator_loop(vcu_state_t *s, const vcu_coef_t *p, const vcu_inputs_t *in)
{
    int32_t current_ma = 0;
    if (s->engine_state == VCU_ENGINE_RUNNING && s->so.engine_speed_cmd_rpm > 0) {
        /* generator torque holds the engine speed: too fast -> more current */
        int32_t trim = pi_fix_step(&s->gen_pi, &p->gen_pi,
                                   (int32_t)in->engine_speed_rpm - s->so.engine_speed_cmd_rpm, 0);
        current_ma =
            fix_clamp_i32(s->op_current_ma + trim, 0, p->drivetrain.generator_max_current_ma);
    } else if (s->gen_pi.integral_q8 != 0 || s->gen_pi.saturated) { /* a reset once it is idle */
        pi_fix_reset(&s->gen_pi, &p->gen_pi, 0, 0);
    }
    s->gen_current_ma = current_ma;
    s->gen_duty_permille = vcu_generator_duty(p, current_ma, in->generator_speed_rpm,
                                              in->pack_voltage_mv, &s->gen_saturated);
}

/* The engine operating point, one stage per even slot after the strategy (4, 6, 8): power at a
 * speed -> torque (a division); the engine curve at that speed and the generator current
 * feed-forward for the torque; the throttle feed-forward from the two (a division). No step
 * carries more than one division. */
static void vcu_op_point_stage(vcu_state_t *s, const vcu_coef_t *p, uint8_t tick)
{
    const hev_strategy_out_t *so = &s->so;
    bool idle = so->engine_power_mw < 0;
    if (tick == VCU_TICK_OP_TORQUE) {
        s->op_torque_unm =
            idle ? 0
                 : hev_engine_torque_unm_from_power(so->engine_power_mw, so->engine_op_speed_rpm);
    } else if (tick == VCU_TICK_OP_CURRENT) {
        if (!idle)
            s->op_curve = hev_engine_map_curve(&p->drivetrain.engine, so->engine_op_speed_rpm);
        s->op_current_ma =
            idle || !so->generator_reacts
                ? 0
                : hev_generator_current_ma_for_engine_torque(&p->drivetrain, s->op_torque_unm);
    } else if (tick == VCU_TICK_OP_THROTTLE) {
        s->op_throttle_permille =
            idle ? 0
                 : hev_engine_map_throttle_at(&p->drivetrain.engine, s->op_curve, s->op_torque_unm);
    }
}

static void vcu_engine_outputs(vcu_state_t *s, const vcu_coef_t *p, const vcu_inputs_t *in,
                               bool generator_step, vcu_outputs_t *out)
{
    uint8_t state = s->engine_state;
    out->engine_ignition = state == VCU_ENGINE_CRANKING || state == VCU_ENGINE_RUNNING;
    out->starter_on = state == VCU_ENGINE_CRANKING;
    int32_t want_q8 = 0; /* off or fault: closed at once */
    if (state == VCU_ENGINE_RUNNING) {
        /* the operating point's throttle, at most full (tested on the 16-bit per mille), then
         * slew-limited */
        uint16_t th = s->op_throttle_permille;
        want_q8 = th > 1000u ? 256000 : (int32_t)th * 256;
        want_q8 = fix_clamp_i32(want_q8, s->throttle_q8 - p->throttle_step_q8,
                                s->throttle_q8 + p->throttle_step_q8);
    } else if (state == VCU_ENGINE_CRANKING) {
        want_q8 = p->crank_throttle_q8 > 256000 ? 256000 : p->crank_throttle_q8;
    }
    s->throttle_q8 = want_q8;
    out->throttle_permille = (uint16_t)((want_q8 + 128) >> 8);
    if (state == VCU_ENGINE_FAULT)
        out->flags |= VCU_FLAG_ENGINE_FAULT;
    if (state != VCU_ENGINE_RUNNING || s->so.engine_speed_cmd_rpm <= 0) {
        s->gen_current_ma = 0; /* off at once (the loop only runs on odd steps) */
        s->gen_duty_permille = 0;
        s->gen_saturated = false;
    }
    if (generator_step)
        vcu_generator_loop(s, p, in);
    bool sat = s->gen_saturated;
    out->generator_current_cmd_ma = s->gen_current_ma;
    out->generator_duty_permille = s->gen_duty_permille;
    if (p->config == VCU_CONFIG_SPLIT && s->engine_state != VCU_ENGINE_RUNNING &&
        in->generator_speed_rpm > VCU_SUN_BRAKE_RPM) {
        /* engine off in the split: brake the free-wheeling sun so the carrier stays near its lowest
         * speed and the centrifugal clutch does not grab a fast carrier at the next engine start */
        out->generator_duty_permille = p->generator_duty_max_permille;
        sat = false;
    }
    if (sat)
        out->flags |= VCU_FLAG_GEN_SATURATED;
}

/* The SOC as last read, and the counter's flags. */
static void vcu_soc_flags(const vcu_state_t *s, vcu_outputs_t *out)
{
    out->soc_ppm = s->soc_ppm;
    if (s->soc.flags & (SOC_FLAG_EMPTY | SOC_FLAG_FULL))
        out->flags |= VCU_FLAG_SOC_CLAMPED;
    if (!(s->soc.flags & SOC_FLAG_CALIBRATED))
        out->flags |= VCU_FLAG_NOT_CALIBRATED;
}

/* The rate groups of the step (tick = steps since start modulo VCU_TICKS; VCU_TICK_* in vcu.h):
 *   every step (100 Hz): the coulomb counter's sample, reference, vehicle speed PI and motor
 *     command, engine sequencer, throttle slew, outputs;
 *   odd steps (50 Hz): the generator loop (engine-speed PI and converter duty);
 *   even slots (10 Hz each): 0 the SOC read and the drive-cycle prefetch in turns (5 Hz each),
 *     2 the strategy's decision, 4 / 6 / 8 the operating point's torque, engine curve and
 *     generator current (with the battery-empty check), throttle.
 * The budget is 2,000 AVR cycles for any step; the measured cycles per configuration and per
 * slot are in docs/firmware.md (re-measure them there after a change to the step). */
void vcu_step(vcu_state_t *s, const vcu_coef_t *p, const vcu_inputs_t *in, uint32_t dt_us,
              vcu_outputs_t *out)
{
    out->flags = 0;
    if (dt_us != s->dt_us) { /* derived once per period, not every step */
        s->dt_us = dt_us;
        s->dt_ms = hev_ms_from_us(dt_us);
        s->dt_rem_us = (uint16_t)(dt_us - s->dt_ms * 1000u);
        s->dt_off_period = dt_us != p->period_us;
    }
    if (s->dt_off_period)
        out->flags |= VCU_FLAG_PERIOD;
    if (!in->run) {
        vcu_soc_stopped(s, p, in, dt_us);
        vcu_soc_read(s);
        vcu_battery_check(s, p, in);
        vcu_soc_flags(s, out);
        vcu_outputs_off(out);
        /* the drive-cycle clock restarts with the next run; its first segment is prepared here,
         * outside the running steps */
        s->time_ms = 0;
        s->time_frac_us = 0;
        s->battery_check_ms = 0;
        vcu_engine_goto(s, VCU_ENGINE_OFF);
        if (p->mode == VCU_MODE_DRIVE_CYCLE && vcu_has_cycle(p) &&
            !(s->ref_seg_valid && s->ref_seg_t0_ms == 0u))
            vcu_seg_enter(s, p, 0u, false);
        pi_fix_reset(&s->speed_pi, &p->speed_pi, 0, 0);
        vcu_idle_strategy(s);
        out->ref_speed_mmps = 0;
        out->engine_state = s->engine_state;
        out->strategy_phase = 0;
        out->flags |= VCU_FLAG_STOPPED;
        return;
    }
    soc_counter_accumulate_inline(&s->soc, &p->soc, in->pack_current_ma, dt_us);
    int32_t ref_mmps = vcu_reference_mmps(s, p, in);
    vcu_advance_clock(s);
    if (s->battery_empty) {
        /* the motor is held at 0: without its integral the trim of a 0 reference is <= 0, so the
         * command is 0 (a trim wound up positive would otherwise drive a crawling car on) */
        ref_mmps = 0;
        pi_fix_reset(&s->speed_pi, &p->speed_pi, 0, 0);
        out->flags |= VCU_FLAG_BATTERY_EMPTY;
    }
    int32_t ref_rpm = hev_motor_rpm_from_mmps_inline(&p->drivetrain, ref_mmps);
    uint8_t tick = s->tick;
    s->tick = (uint8_t)(tick + 1u < VCU_TICKS ? tick + 1u : 0u);
    if (tick == VCU_TICK_STRATEGY) { /* told the time since its previous decision (or the start) */
        hev_strategy_in_t si = {ref_mmps, ref_rpm, in->motor_speed_rpm, s->soc_ppm,
                                s->time_ms - s->strategy_at_ms};
        s->strategy_at_ms = s->time_ms;
        vcu_run_strategy(s, p, &si, &s->so);
    } else if (tick == VCU_TICK_SOC) { /* the prefetch and the SOC read take turns (5 Hz each) */
        s->soc_turn = !s->soc_turn;
        if (s->soc_turn)
            vcu_soc_read(s);
        else
            vcu_seg_prefetch(s, p);
    } else if (!(tick & 1u)) {
        vcu_op_point_stage(s, p, tick);
        if (tick == VCU_TICK_BATTERY)
            vcu_battery_check(s, p, in);
    }
    vcu_engine_sequence(s, p, s->so.engine_on, in->engine_speed_rpm);
    out->motor_enable = true;
    out->motor_speed_cmd_rpm = vcu_motor_command(s, p, ref_rpm, in->motor_speed_rpm, &out->flags);
    vcu_engine_outputs(s, p, in, (tick & 1u) != 0, out);
    out->ref_speed_mmps = ref_mmps;
    out->engine_state = s->engine_state;
    out->strategy_phase = s->so.phase;
    vcu_soc_flags(s, out);
}
