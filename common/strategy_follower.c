/* Parallel power follower: engine idles below the base speed, supplies speed-dependent power above. */
#include "strategy_follower.h"

#include "units.h"

void strategy_follower_defaults(strategy_follower_params_t *p)
{
    p->base_motor_speed_rpm = 5000.0f;
    p->engine_power_w_per_mps = 4.0f;
    p->engine_power_max_w = 80.0f;
    p->soc_min_ppm = 400000;
    p->soc_charge_stop_ppm = 450000;
    p->charge_power_w = 40.0f;
}

core_err_t strategy_follower_validate(const strategy_follower_params_t *p)
{
    if (!p)
        return CORE_ERR_NULL;
    if (!(p->base_motor_speed_rpm > 0.0f) || !(p->engine_power_w_per_mps >= 0.0f) ||
        !(p->engine_power_max_w > 0.0f) || p->soc_min_ppm < 0 || p->soc_charge_stop_ppm > 1000000 ||
        p->soc_min_ppm > p->soc_charge_stop_ppm || !(p->charge_power_w >= 0.0f))
        return CORE_ERR_PARAM;
    return CORE_OK;
}

void strategy_follower_init(strategy_follower_state_t *s)
{
    s->charging = false;
}

void strategy_follower_step(strategy_follower_state_t *s, const strategy_follower_params_t *p,
                            const hev_drivetrain_t *d, const hev_strategy_in_t *in,
                            hev_strategy_out_t *out)
{
    if (in->soc_ppm < p->soc_min_ppm)
        s->charging = true;
    else if (in->soc_ppm >= p->soc_charge_stop_ppm)
        s->charging = false;
    out->motor_speed_cmd_rpm = hev_motor_rpm_from_mps(d, in->ref_speed_mps);
    out->engine_on = true; /* baseline: the engine runs all the time, idling when not needed */
    out->engine_speed_cmd_rpm = 0.0f;   /* speed set by the vehicle through the locked sun */
    out->generator_current_cmd_a = 0.0f;
    if (in->motor_speed_rpm < p->base_motor_speed_rpm) {
        out->throttle_frac = 0.0f;
        out->phase = FOLLOWER_PHASE_IDLE;
        return;
    }
    float power_w = clampf(p->engine_power_w_per_mps * in->ref_speed_mps, 0.0f, p->engine_power_max_w);
    if (s->charging)
        power_w = clampf(power_w + p->charge_power_w, 0.0f, p->engine_power_max_w);
    /* engine speed is tied to the motor once the clutch is engaged (sun locked) */
    float engine_radps = radps_from_rpm(in->motor_speed_rpm * d->engine_per_ring);
    out->throttle_frac = hev_engine_map_throttle(&d->engine, power_w / engine_radps, engine_radps);
    out->phase = s->charging ? FOLLOWER_PHASE_CHARGE : FOLLOWER_PHASE_ASSIST;
}
