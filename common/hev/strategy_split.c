/* Series-parallel: charge depleting until the CS level, then charge sustaining with the engine
 * speed decoupled. */
#include "common/hev/strategy_split.h"

#include "common/hev/hev_timer.h"

void strategy_split_defaults(strategy_split_params_t *p)
{
    p->cs_soc_ppm = 500000;
    p->engine_speed_min_rpm = 12000.0f;
    p->generator_speed_rpm = 4000.0f;
    p->engine_speed_max_rpm = 27000.0f;
    p->engine_speed_per_soc_rpm = 20000.0f; /* +200 rpm per % below the level */
    p->engine_power_base_w = 12.0f;
    p->engine_power_per_soc_w = 600.0f; /* 6 W per % below the level */
    p->engine_power_max_w = 50.0f;
    p->engine_on_speed_mps = 1.0f;
    p->soc_force_on_ppm = 30000;
    p->min_on_ms = 20000;
    p->min_off_ms = 10000;
}

core_err_t strategy_split_validate(const strategy_split_params_t *p)
{
    if (!p)
        return CORE_ERR_NULL;
    float power_max_mw = (float)HEV_ENGINE_POWER_MAX_MW;
    if (p->cs_soc_ppm <= 0 || p->cs_soc_ppm >= 1000000 || !(p->engine_speed_min_rpm > 0.0f) ||
        !(p->engine_speed_max_rpm > p->engine_speed_min_rpm &&
          p->engine_speed_max_rpm < 65535.0f) ||
        !(p->generator_speed_rpm >= 0.0f && p->generator_speed_rpm < 65535.0f) ||
        !(p->engine_power_max_w > 0.0f && p->engine_power_max_w * 1e3f <= power_max_mw) ||
        !(p->engine_power_base_w >= 0.0f && p->engine_power_base_w * 1e3f <= power_max_mw) ||
        !(p->engine_power_per_soc_w >= 0.0f) || p->soc_force_on_ppm < 0 ||
        !(p->engine_speed_per_soc_rpm >= 0.0f) ||
        !(p->engine_on_speed_mps >= 0.0f && p->engine_on_speed_mps < 1000.0f))
        return CORE_ERR_PARAM;
    return CORE_OK;
}

core_err_t strategy_split_fix(const strategy_split_params_t *p, strategy_split_fix_t *k)
{
    core_err_t err = strategy_split_validate(p);
    if (err != CORE_OK)
        return err;
    if (!k)
        return CORE_ERR_NULL;
    k->cs_soc_ppm = p->cs_soc_ppm;
    k->soc_force_on_ppm = p->soc_force_on_ppm;
    k->min_on_ms = p->min_on_ms;
    k->min_off_ms = p->min_off_ms;
    k->engine_speed_min_rpm = fix_round_i32(p->engine_speed_min_rpm);
    k->engine_speed_max_rpm = fix_round_i32(p->engine_speed_max_rpm);
    k->generator_speed_rpm = fix_round_i32(p->generator_speed_rpm);
    k->engine_power_base_mw = fix_round_i32(p->engine_power_base_w * 1e3f);
    k->engine_power_max_mw = fix_round_i32(p->engine_power_max_w * 1e3f);
    k->engine_on_speed_mmps = fix_round_i32(p->engine_on_speed_mps * 1e3f);
    err = fix_q16_from_float(&k->engine_rpm_per_soc_16ppm, p->engine_speed_per_soc_rpm * 16e-6f);
    if (err == CORE_OK) /* W per unit SOC = mW per 1,000 ppm */
        err = fix_q16_from_float(&k->engine_mw_per_soc_16ppm, p->engine_power_per_soc_w * 16e-3f);
    return err;
}

void strategy_split_init(strategy_split_state_t *s)
{
    s->sustaining = false;
    s->engine_on = false;
    s->time_in_state_ms = UINT32_MAX;
}

static bool split_engine_wanted(const strategy_split_fix_t *p, const hev_strategy_in_t *in)
{
    return in->ref_speed_mmps > p->engine_on_speed_mmps ||
           in->soc_ppm < p->cs_soc_ppm - p->soc_force_on_ppm;
}

static void split_update_engine(strategy_split_state_t *s, const strategy_split_fix_t *p,
                                const hev_strategy_in_t *in)
{
    s->time_in_state_ms = hev_timer_add_ms(s->time_in_state_ms, in->dt_ms);
    bool want = split_engine_wanted(p, in);
    uint32_t min_ms = s->engine_on ? p->min_on_ms : p->min_off_ms;
    if (want != s->engine_on && s->time_in_state_ms >= min_ms) {
        s->engine_on = want;
        s->time_in_state_ms = 0;
    }
}

void strategy_split_step(strategy_split_state_t *s, const strategy_split_fix_t *p,
                         const hev_drivetrain_fix_t *d, const hev_strategy_in_t *in,
                         hev_strategy_out_t *out)
{
    if (!s->sustaining && in->soc_ppm <= p->cs_soc_ppm)
        s->sustaining = true;
    out->motor_speed_cmd_rpm = in->ref_motor_rpm;
    out->engine_speed_cmd_rpm = 0;
    out->engine_power_mw = HEV_ENGINE_IDLE;
    out->engine_op_speed_rpm = 0;
    out->generator_reacts = true;
    out->engine_on = false;
    out->phase = SPLIT_PHASE_CD;
    if (!s->sustaining)
        return;
    split_update_engine(s, p, in);
    out->engine_on = s->engine_on;
    out->phase = s->engine_on ? SPLIT_PHASE_CS_ENGINE : SPLIT_PHASE_CS_ELECTRIC;
    if (!s->engine_on)
        return;
    /* optimal engine speed: keep the generator at its speed for the reference ring speed (Willis),
     * with a floor that rises as SOC falls below the level (more power at the same torque) */
    int32_t soc_deficit_ppm = p->cs_soc_ppm - in->soc_ppm; /* |.| <= 1,000,000 */
    int32_t deficit_ppm = soc_deficit_ppm > 0 ? soc_deficit_ppm : 0;
    int32_t floor_rpm =
        p->engine_speed_min_rpm +
        (int32_t)fix_q16_apply_u16(p->engine_rpm_per_soc_16ppm,
                                   (uint16_t)fix_asr4_i32(deficit_ppm)) /* <= 62,500 */;
    int32_t ring_rpm = fix_clamp_i32(out->motor_speed_cmd_rpm, 0, 65535);
    int32_t engine_rpm =
        hev_engine_rpm_for_generator_u16(d, (uint16_t)ring_rpm, (uint16_t)p->generator_speed_rpm);
    engine_rpm = fix_clamp_i32(engine_rpm > floor_rpm ? engine_rpm : floor_rpm,
                               p->engine_speed_min_rpm, p->engine_speed_max_rpm);
    int32_t power_mw =
        fix_clamp_i32(p->engine_power_base_mw +
                          fix_q16_apply_i17(p->engine_mw_per_soc_16ppm,
                                            fix_asr4_i32(soc_deficit_ppm)) /* |.| <= 62,500 */,
                      0, p->engine_power_max_mw);
    out->engine_speed_cmd_rpm = engine_rpm;
    out->engine_op_speed_rpm = engine_rpm;
    out->engine_power_mw = power_mw;
}
