/* Series thermostat: SOC window with minimum on/off times; engine-generator at its optimal point. */
#include "strategy_thermostat.h"

#include "hev_generator_ff.h"
#include "hev_timer.h"
#include "units.h"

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
        !(p->engine_speed_rpm > 0.0f) || !(p->charge_current_a > 0.0f))
        return CORE_ERR_PARAM;
    return CORE_OK;
}

void strategy_thermostat_init(strategy_thermostat_state_t *s, const strategy_thermostat_params_t *p)
{
    s->engine_on = false;
    s->time_in_state_ms = p->min_off_ms; /* a start is allowed at once */
    s->throttle_frac = 0.0f;
}

static bool thermostat_switch(strategy_thermostat_state_t *s, const strategy_thermostat_params_t *p,
                              int32_t soc_ppm)
{
    if (s->engine_on)
        return soc_ppm >= p->soc_high_ppm && s->time_in_state_ms >= p->min_on_ms;
    return soc_ppm <= p->soc_low_ppm && s->time_in_state_ms >= p->min_off_ms;
}

void strategy_thermostat_step(strategy_thermostat_state_t *s, const strategy_thermostat_params_t *p,
                              const hev_drivetrain_t *d, const hev_strategy_in_t *in,
                              hev_strategy_out_t *out)
{
    s->time_in_state_ms = hev_timer_add_ms(s->time_in_state_ms, in->dt_us);
    if (thermostat_switch(s, p, in->soc_ppm)) {
        s->engine_on = !s->engine_on;
        s->time_in_state_ms = 0;
        if (s->engine_on) {
            float torque_nm = hev_engine_torque_for_generator_current(d, p->charge_current_a);
            s->throttle_frac = hev_engine_map_throttle(&d->engine, torque_nm, radps_from_rpm(p->engine_speed_rpm));
        }
    }
    out->motor_speed_cmd_rpm = hev_motor_rpm_from_mps(d, in->ref_speed_mps);
    out->engine_on = s->engine_on;
    out->phase = s->engine_on ? THERMOSTAT_PHASE_CHARGING : THERMOSTAT_PHASE_OFF;
    if (!s->engine_on) {
        out->engine_speed_cmd_rpm = 0.0f;
        out->throttle_frac = 0.0f;
        out->generator_current_cmd_a = 0.0f;
        return;
    }
    out->engine_speed_cmd_rpm = p->engine_speed_rpm;
    out->throttle_frac = s->throttle_frac;
    out->generator_current_cmd_a = p->charge_current_a;
}
