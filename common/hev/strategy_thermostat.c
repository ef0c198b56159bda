/* Series thermostat: SOC window with minimum on/off times; engine-generator at its optimal point.
 */
#include "common/hev/strategy_thermostat.h"

#include "common/hev/hev_generator_ff.h"
#include "common/hev/hev_timer.h"
#include "common/base/units.h"

void strategy_thermostat_defaults(strategy_thermostat_params_t *p)
{
    p->soc_low_ppm = 400000;
    p->soc_high_ppm = 600000;
    p->min_on_ms = 20000;
    p->min_off_ms = 20000;
    p->engine_speed_rpm = 12000.0f;
    p->charge_current_a = 3.0f;
}

core_err_t strategy_thermostat_validate(const strategy_thermostat_params_t *p)
{
    if (!p)
        return CORE_ERR_NULL;
    if (p->soc_low_ppm < 0 || p->soc_high_ppm > 1000000 || p->soc_low_ppm >= p->soc_high_ppm ||
        !(p->engine_speed_rpm > 0.0f && p->engine_speed_rpm < 65535.0f) ||
        !(p->charge_current_a > 0.0f && p->charge_current_a < 100.0f))
        return CORE_ERR_PARAM;
    return CORE_OK;
}

core_err_t strategy_thermostat_fix(const strategy_thermostat_params_t *p, const hev_drivetrain_t *d,
                                   strategy_thermostat_fix_t *k)
{
    core_err_t err = strategy_thermostat_validate(p);
    if (err != CORE_OK)
        return err;
    if (!d || !k)
        return CORE_ERR_NULL;
    k->soc_low_ppm = p->soc_low_ppm;
    k->soc_high_ppm = p->soc_high_ppm;
    k->min_on_ms = p->min_on_ms;
    k->min_off_ms = p->min_off_ms;
    k->engine_speed_rpm = fix_round_i32(p->engine_speed_rpm);
    k->charge_current_ma = fix_round_i32(p->charge_current_a * 1e3f);
    /* the operating point as a power at the speed: the reaction torque of the charge current */
    float torque_nm = hev_engine_torque_for_generator_current(d, p->charge_current_a);
    float power_w = torque_nm * radps_from_rpm((float)k->engine_speed_rpm);
    if (!(power_w * 1e3f < (float)HEV_ENGINE_POWER_MAX_MW))
        return CORE_ERR_PARAM;
    k->charge_power_mw = fix_round_i32(power_w * 1e3f);
    return CORE_OK;
}

void strategy_thermostat_init(strategy_thermostat_state_t *s, const strategy_thermostat_fix_t *p)
{
    s->engine_on = false;
    s->time_in_state_ms = p->min_off_ms; /* a start is allowed at once */
}

static bool thermostat_switch(strategy_thermostat_state_t *s, const strategy_thermostat_fix_t *p,
                              int32_t soc_ppm)
{
    if (s->engine_on)
        return soc_ppm >= p->soc_high_ppm && s->time_in_state_ms >= p->min_on_ms;
    return soc_ppm <= p->soc_low_ppm && s->time_in_state_ms >= p->min_off_ms;
}

void strategy_thermostat_step(strategy_thermostat_state_t *s, const strategy_thermostat_fix_t *p,
                              const hev_strategy_in_t *in, hev_strategy_out_t *out)
{
    s->time_in_state_ms = hev_timer_add_ms(s->time_in_state_ms, in->dt_ms);
    if (thermostat_switch(s, p, in->soc_ppm)) {
        s->engine_on = !s->engine_on;
        s->time_in_state_ms = 0;
    }
    out->motor_speed_cmd_rpm = in->ref_motor_rpm;
    out->engine_on = s->engine_on;
    out->phase = s->engine_on ? THERMOSTAT_PHASE_CHARGING : THERMOSTAT_PHASE_OFF;
    out->engine_op_speed_rpm = p->engine_speed_rpm;
    out->generator_reacts = true;
    if (!s->engine_on) {
        out->engine_speed_cmd_rpm = 0;
        out->engine_power_mw = HEV_ENGINE_IDLE;
        return;
    }
    out->engine_speed_cmd_rpm = p->engine_speed_rpm;
    out->engine_power_mw = p->charge_power_mw;
}
