/* Vehicle control unit: reference, SOC, strategy, engine sequencer, speed PI and generator converter. */
#include "vcu.h"

#include "hev_timer.h"
#include "strategy_electric.h"
#include "units.h"

#define VCU_EMPTY_RELEASE_PPM 20000 /* battery-empty flag releases 2 % above the empty level */
#define VCU_FAULT_RETRY_MS 2000u
#define VCU_SUN_BRAKE_RPM 300.0f /* split, engine off: the generator brakes the sun above this */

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
    strategy_thermostat_defaults(&p->thermostat);
    strategy_follower_defaults(&p->follower);
    strategy_split_defaults(&p->split);
}

core_err_t vcu_validate(vcu_params_t *p)
{
    if (!p)
        return CORE_ERR_NULL;
    if ((unsigned)p->config >= (unsigned)VCU_CONFIG_COUNT || (unsigned)p->mode > (unsigned)VCU_MODE_DRIVER ||
        !(p->dial_max_speed_mps > 0.0f) || !(p->engine_running_rpm > p->engine_stall_rpm) ||
        !(p->generator_duty_max > 0.0f && p->generator_duty_max < 1.0f) || p->crank_timeout_ms == 0 ||
        !(p->throttle_rate_per_s > 0.0f))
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

core_err_t vcu_init(vcu_state_t *s, const vcu_params_t *p, int32_t soc0_ppm, int32_t rested_pack_mv)
{
    if (!s || !p)
        return CORE_ERR_NULL;
    s->soc_from_ocv = soc0_ppm < 0;
    s->cal_voltage_sum_mv = 0;
    if (soc0_ppm < 0)
        soc0_ppm = ocv_soc_ppm_from_mv(&p->ocv, rested_pack_mv, 0);
    core_err_t err = soc_counter_init(&s->soc, &p->soc, soc0_ppm);
    if (err != CORE_OK)
        return err;
    s->time_ms = 0;
    s->time_frac_us = 0;
    s->dt_us = 0;
    s->dt_ms = 0;
    s->dt_rem_us = 0;
    s->dt_s = 0.0f;
    s->ref_seg_valid = false;
    s->engine_timer_ms = 0;
    s->engine_state = VCU_ENGINE_OFF;
    s->throttle_frac = 0.0f;
    s->battery_empty = false;
    s->low_voltage_ms = 0;
    pi_reset(&s->speed_pi, &p->speed_pi, 0.0f, 0.0f);
    pi_reset(&s->gen_pi, &p->gen_pi, 0.0f, 0.0f);
    strategy_thermostat_init(&s->thermostat, &p->thermostat);
    strategy_follower_init(&s->follower);
    strategy_split_init(&s->split);
    return CORE_OK;
}

static uint32_t vcu_add_ms(uint32_t t_ms, uint32_t add_ms) /* saturating */
{
    uint32_t t = t_ms + add_ms;
    return t < t_ms ? UINT32_MAX : t;
}

/* time += dt with the period split once into whole ms and a remainder (< 1000 us each, so the
 * carry is at most one ms): no division per step */
static void vcu_advance_clock(vcu_state_t *s)
{
    uint32_t us = s->time_frac_us + s->dt_rem_us;
    uint32_t carry = us >= 1000u ? 1u : 0u;
    s->time_frac_us = us - carry * 1000u;
    s->time_ms = vcu_add_ms(s->time_ms, s->dt_ms + carry);
}

/* Drive-cycle reference at the clock. A single pass sampled every 1 s (the UDDS in the VCU's
 * flash; the usual cycle files) is linear over each second: the segment's start speed and slope
 * are derived once when the clock enters it (one 32-bit division, two samples), every other step
 * costs one conversion, one multiply and one add instead of the general interpolation (~2,000 AVR
 * cycles). Other cycles, and the time after the end, take drive_cycle_speed_mps(). */
static float vcu_cycle_reference(vcu_state_t *s, const drive_cycle_t *c)
{
    uint32_t t_ms = s->time_ms;
    uint32_t into_ms = t_ms - s->ref_seg_t0_ms; /* wraps (a miss) when the clock went back */
    if (!s->ref_seg_valid || into_ms >= 1000u) {
        uint32_t i = t_ms / 1000u;
        s->ref_seg_valid = !c->time_s && c->repeat_count == 1 && c->sample_period_s == 1.0f &&
                           i < c->sample_count - 1;
        if (!s->ref_seg_valid)
            return drive_cycle_speed_mps(c, (float)t_ms * 1e-3f);
        s->ref_seg_t0_ms = i * 1000u;
        into_ms = t_ms - s->ref_seg_t0_ms;
        s->ref_seg_v0_mps = c->speed_scale * c->read_speed(c->ctx, i);
        s->ref_seg_mps_per_ms = (c->speed_scale * c->read_speed(c->ctx, i + 1) - s->ref_seg_v0_mps) * 1e-3f;
    }
    return s->ref_seg_v0_mps + s->ref_seg_mps_per_ms * (float)into_ms;
}

static float vcu_reference_mps(vcu_state_t *s, const vcu_params_t *p, const vcu_inputs_t *in)
{
    if (p->mode == VCU_MODE_DRIVER)
        return clampf(in->dial_frac, 0.0f, 1.0f) * p->dial_max_speed_mps;
    if (p->cycle)
        return vcu_cycle_reference(s, p->cycle);
    return in->ref_speed_mps > 0.0f ? in->ref_speed_mps : 0.0f;
}

static void vcu_run_strategy(vcu_state_t *s, const vcu_params_t *p, const hev_strategy_in_t *si,
                             hev_strategy_out_t *so)
{
    switch (p->config) {
    case VCU_CONFIG_SERIES:
        strategy_thermostat_step(&s->thermostat, &p->thermostat, &p->drivetrain, si, so);
        break;
    case VCU_CONFIG_PARALLEL:
        strategy_follower_step(&s->follower, &p->follower, &p->drivetrain, si, so);
        break;
    case VCU_CONFIG_SPLIT:
        strategy_split_step(&s->split, &p->split, &p->drivetrain, si, so);
        break;
    default:
        strategy_electric_step(&p->drivetrain, si, so);
        break;
    }
}

static void vcu_engine_goto(vcu_state_t *s, vcu_engine_state_t next)
{
    s->engine_state = (uint8_t)next;
    s->engine_timer_ms = 0;
}

/* Engine start/stop sequencer: OFF -> CRANKING -> RUNNING, FAULT on a failed start or a stall. */
static void vcu_engine_sequence(vcu_state_t *s, const vcu_params_t *p, bool request, float engine_rpm)
{
    s->engine_timer_ms = vcu_add_ms(s->engine_timer_ms, s->dt_ms);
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
        else if (s->engine_timer_ms >= p->crank_timeout_ms)
            vcu_engine_goto(s, VCU_ENGINE_FAULT);
        break;
    case VCU_ENGINE_RUNNING:
        if (!request)
            vcu_engine_goto(s, VCU_ENGINE_OFF);
        else if (engine_rpm < p->engine_stall_rpm)
            vcu_engine_goto(s, VCU_ENGINE_FAULT);
        break;
    default:
        if (s->engine_timer_ms >= VCU_FAULT_RETRY_MS)
            vcu_engine_goto(s, VCU_ENGINE_OFF);
        break;
    }
}

/* Buck-boost averaged converter: generator terminal voltage V_t = V_b (1 - D) / D, so the duty for a
 * generator current i is D = V_b / (V_b + E_g - i R). Returns the duty; *saturated when clipped. */
static float vcu_generator_duty(const vcu_params_t *p, float current_a, float generator_rpm,
                                float pack_v, bool *saturated)
{
    *saturated = false;
    if (!(current_a > 0.0f) || !(pack_v > 0.5f))
        return 0.0f;
    const hev_drivetrain_t *d = &p->drivetrain;
    float terminal_v = d->generator_k_vs_per_rad * radps_from_rpm(generator_rpm) -
                       current_a * d->generator_resistance_ohm;
    float duty = terminal_v > 0.0f ? pack_v / (pack_v + terminal_v) : p->generator_duty_max;
    if (duty > p->generator_duty_max) {
        *saturated = true;
        duty = p->generator_duty_max;
    }
    return duty;
}

/* Returns the SOC in ppm after this sample. */
static int32_t vcu_update_soc(vcu_state_t *s, const vcu_params_t *p, const vcu_inputs_t *in, uint32_t dt_us)
{
    if (!in->run && !(s->soc.flags & SOC_FLAG_CALIBRATED)) {
        s->cal_voltage_sum_mv += in->pack_voltage_mv; /* <= 1000 samples x < 2,000 V: fits int32 */
        if (soc_counter_calibrate(&s->soc, &p->soc, in->pack_current_ma) && s->soc_from_ocv) {
            int32_t mean_mv = s->cal_voltage_sum_mv / (int32_t)p->soc.calibration_samples;
            int32_t offset_ma = s->soc.offset_ma;
            soc_counter_init(&s->soc, &p->soc, ocv_soc_ppm_from_mv(&p->ocv, mean_mv, 0));
            s->soc.offset_ma = offset_ma;
            s->soc.flags |= SOC_FLAG_CALIBRATED;
        }
    } else
        soc_counter_step(&s->soc, &p->soc, in->pack_current_ma, dt_us);
    int32_t soc = soc_counter_soc_ppm(&s->soc);
    bool low_v = in->run && in->pack_voltage_mv < p->pack_cutoff_mv;
    uint32_t low_ms = low_v ? vcu_add_ms(s->low_voltage_ms, s->dt_ms) : 0u;
    s->low_voltage_ms = (uint16_t)(low_ms > 60000u ? 60000u : low_ms);
    if (soc <= p->soc_empty_ppm || s->low_voltage_ms >= p->low_voltage_ms)
        s->battery_empty = true;
    else if (soc >= p->soc_empty_ppm + VCU_EMPTY_RELEASE_PPM && !low_v)
        s->battery_empty = false;
    return soc;
}

static void vcu_outputs_off(vcu_outputs_t *out)
{
    out->motor_speed_cmd_rpm = 0.0f;
    out->motor_enable = false;
    out->engine_ignition = false;
    out->starter_on = false;
    out->throttle_frac = 0.0f;
    out->generator_duty = 0.0f;
    out->generator_current_cmd_a = 0.0f;
}

/* Motor speed set-point: reference plus the vehicle speed PI trim, saturated at the motor's top speed. */
static float vcu_motor_command(vcu_state_t *s, const vcu_params_t *p, float ref_mps, float meas_mps,
                               uint16_t *flags)
{
    const hev_drivetrain_t *d = &p->drivetrain;
    float max_mps = hev_mps_from_motor_rpm(d, d->motor_max_speed_rpm);
    float trim = pi_step(&s->speed_pi, &p->speed_pi, ref_mps - meas_mps, 0.0f, s->dt_s);
    if (s->speed_pi.saturated)
        *flags |= VCU_FLAG_SPEED_PI_SAT;
    float cmd_mps = ref_mps + trim;
    if (ref_mps > max_mps || cmd_mps > max_mps) {
        *flags |= VCU_FLAG_SPEED_LIMITED;
        cmd_mps = max_mps;
    }
    if (ref_mps <= 0.0f && meas_mps < 0.05f) {
        cmd_mps = 0.0f; /* at rest: hold zero and bleed the trim (no creep) */
        pi_reset(&s->speed_pi, &p->speed_pi, 0.0f, 0.0f);
    }
    return hev_motor_rpm_from_mps(d, cmd_mps > 0.0f ? cmd_mps : 0.0f);
}

static void vcu_engine_outputs(vcu_state_t *s, const vcu_params_t *p, const vcu_inputs_t *in,
                               const hev_strategy_out_t *so, float pack_v, vcu_outputs_t *out)
{
    out->engine_ignition = s->engine_state == VCU_ENGINE_CRANKING || s->engine_state == VCU_ENGINE_RUNNING;
    out->starter_on = s->engine_state == VCU_ENGINE_CRANKING;
    float want = s->engine_state == VCU_ENGINE_CRANKING  ? p->crank_throttle_frac
                 : s->engine_state == VCU_ENGINE_RUNNING ? clampf(so->throttle_frac, 0.0f, 1.0f)
                                                         : 0.0f;
    float step = p->throttle_rate_per_s * s->dt_s;
    s->throttle_frac = s->engine_state == VCU_ENGINE_RUNNING ? clampf(want, s->throttle_frac - step, s->throttle_frac + step)
                                                             : want; /* closing at once when stopping */
    out->throttle_frac = s->throttle_frac;
    if (s->engine_state == VCU_ENGINE_FAULT)
        out->flags |= VCU_FLAG_ENGINE_FAULT;
    float current_a = 0.0f;
    if (s->engine_state == VCU_ENGINE_RUNNING && so->engine_speed_cmd_rpm > 0.0f) {
        /* generator torque holds the engine speed: too fast -> more current */
        float trim = pi_step(&s->gen_pi, &p->gen_pi, in->engine_speed_rpm - so->engine_speed_cmd_rpm, 0.0f,
                             s->dt_s);
        current_a = clampf(so->generator_current_cmd_a + trim, 0.0f, p->drivetrain.generator_max_current_a);
    } else {
        pi_reset(&s->gen_pi, &p->gen_pi, 0.0f, 0.0f);
    }
    bool sat = false;
    out->generator_current_cmd_a = current_a;
    out->generator_duty = vcu_generator_duty(p, current_a, in->generator_speed_rpm, pack_v, &sat);
    if (p->config == VCU_CONFIG_SPLIT && s->engine_state != VCU_ENGINE_RUNNING &&
        in->generator_speed_rpm > VCU_SUN_BRAKE_RPM) {
        /* engine off in the split: brake the free-wheeling sun so the carrier stays near its lowest
         * speed and the centrifugal clutch does not grab a fast carrier at the next engine start */
        out->generator_duty = p->generator_duty_max;
        sat = false;
    }
    if (sat)
        out->flags |= VCU_FLAG_GEN_SATURATED;
}

void vcu_step(vcu_state_t *s, const vcu_params_t *p, const vcu_inputs_t *in, uint32_t dt_us,
              vcu_outputs_t *out)
{
    out->flags = 0;
    if (dt_us != s->dt_us) { /* derived once per period, not every step */
        s->dt_us = dt_us;
        s->dt_ms = hev_ms_from_us(dt_us);
        s->dt_rem_us = (uint16_t)(dt_us - s->dt_ms * 1000u);
        s->dt_s = (float)dt_us * 1e-6f;
    }
    out->soc_ppm = vcu_update_soc(s, p, in, dt_us);
    if (s->soc.flags & (SOC_FLAG_EMPTY | SOC_FLAG_FULL))
        out->flags |= VCU_FLAG_SOC_CLAMPED;
    if (!(s->soc.flags & SOC_FLAG_CALIBRATED))
        out->flags |= VCU_FLAG_NOT_CALIBRATED;
    if (!in->run) {
        vcu_outputs_off(out);
        vcu_engine_goto(s, VCU_ENGINE_OFF);
        pi_reset(&s->speed_pi, &p->speed_pi, 0.0f, 0.0f);
        out->ref_speed_mps = 0.0f;
        out->engine_state = s->engine_state;
        out->strategy_phase = 0;
        out->flags |= VCU_FLAG_STOPPED;
        return;
    }
    float ref_mps = vcu_reference_mps(s, p, in);
    vcu_advance_clock(s);
    float meas_mps = hev_mps_from_motor_rpm(&p->drivetrain, in->motor_speed_rpm);
    if (s->battery_empty) {
        ref_mps = 0.0f;
        out->flags |= VCU_FLAG_BATTERY_EMPTY;
    }
    float pack_v = (float)in->pack_voltage_mv * 1e-3f;
    hev_strategy_in_t si = {ref_mps, meas_mps, in->motor_speed_rpm, in->engine_speed_rpm,
                            in->generator_speed_rpm, out->soc_ppm, pack_v,
                            s->engine_state == VCU_ENGINE_RUNNING, dt_us};
    hev_strategy_out_t so;
    vcu_run_strategy(s, p, &si, &so);
    vcu_engine_sequence(s, p, so.engine_on, in->engine_speed_rpm);
    out->motor_enable = true;
    out->motor_speed_cmd_rpm = vcu_motor_command(s, p, ref_mps, meas_mps, &out->flags);
    vcu_engine_outputs(s, p, in, &so, pack_v, out);
    out->ref_speed_mps = ref_mps;
    out->engine_state = s->engine_state;
    out->strategy_phase = so.phase;
}
