/* Parallel power follower: engine idles below the base speed, supplies speed-dependent power above.
 */
#include "common/hev/strategy_follower.h"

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
    float power_max_mw = (float)HEV_ENGINE_POWER_MAX_MW;
    if (!(p->base_motor_speed_rpm > 0.0f && p->base_motor_speed_rpm < 65535.0f) ||
        !(p->engine_power_w_per_mps >= 0.0f) || !(p->engine_power_max_w > 0.0f) ||
        !(p->engine_power_max_w * 1e3f <= power_max_mw) || p->soc_min_ppm < 0 ||
        p->soc_charge_stop_ppm > 1000000 || p->soc_min_ppm > p->soc_charge_stop_ppm ||
        !(p->charge_power_w >= 0.0f && p->charge_power_w * 1e3f <= power_max_mw))
        return CORE_ERR_PARAM;
    return CORE_OK;
}

core_err_t strategy_follower_fix(const strategy_follower_params_t *p, strategy_follower_fix_t *k)
{
    core_err_t err = strategy_follower_validate(p);
    if (err != CORE_OK)
        return err;
    if (!k)
        return CORE_ERR_NULL;
    k->base_motor_speed_rpm = fix_round_i32(p->base_motor_speed_rpm);
    k->engine_power_max_mw = fix_round_i32(p->engine_power_max_w * 1e3f);
    k->soc_min_ppm = p->soc_min_ppm;
    k->soc_charge_stop_ppm = p->soc_charge_stop_ppm;
    k->charge_power_mw = fix_round_i32(p->charge_power_w * 1e3f);
    return fix_q16_from_float(&k->power_mw_per_mmps,
                              p->engine_power_w_per_mps); /* W per m/s = mW per mm/s */
}

void strategy_follower_init(strategy_follower_state_t *s)
{
    s->charging = false;
}

void strategy_follower_step(strategy_follower_state_t *s, const strategy_follower_fix_t *p,
                            const hev_drivetrain_fix_t *d, const hev_strategy_in_t *in,
                            hev_strategy_out_t *out)
{
    if (in->soc_ppm < p->soc_min_ppm)
        s->charging = true;
    else if (in->soc_ppm >= p->soc_charge_stop_ppm)
        s->charging = false;
    out->motor_speed_cmd_rpm = in->ref_motor_rpm;
    out->engine_on = true; /* baseline: the engine runs all the time, idling when not needed */
    out->engine_speed_cmd_rpm = 0; /* speed set by the vehicle through the locked sun */
    out->generator_reacts = false;
    /* engine speed is tied to the motor once the clutch is engaged (sun locked) */
    out->engine_op_speed_rpm = fix_q16_apply(d->engine_per_ring, in->motor_speed_rpm);
    if (in->motor_speed_rpm < p->base_motor_speed_rpm) {
        out->engine_power_mw = HEV_ENGINE_IDLE;
        out->phase = FOLLOWER_PHASE_IDLE;
        return;
    }
    int32_t ref_mmps = fix_clamp_i32(in->ref_speed_mmps, 0, 1000000);
    int32_t power_mw = fix_q16_apply(p->power_mw_per_mmps, ref_mmps);
    if (s->charging)
        power_mw += p->charge_power_mw;
    out->engine_power_mw = fix_clamp_i32(power_mw, 0, p->engine_power_max_mw);
    out->phase = s->charging ? FOLLOWER_PHASE_CHARGE : FOLLOWER_PHASE_ASSIST;
}
