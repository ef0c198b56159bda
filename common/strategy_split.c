/* Series-parallel: charge depleting until the CS level, then charge sustaining with the engine speed decoupled. */
#include "strategy_split.h"

#include "hev_generator_ff.h"
#include "hev_timer.h"
#include "units.h"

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
    if (p->cs_soc_ppm <= 0 || p->cs_soc_ppm >= 1000000 || !(p->engine_speed_min_rpm > 0.0f) ||
        !(p->engine_speed_max_rpm > p->engine_speed_min_rpm) || !(p->generator_speed_rpm >= 0.0f) ||
        !(p->engine_power_max_w > 0.0f) || !(p->engine_power_per_soc_w >= 0.0f) || p->soc_force_on_ppm < 0 ||
        !(p->engine_speed_per_soc_rpm >= 0.0f))
        return CORE_ERR_PARAM;
    return CORE_OK;
}

void strategy_split_init(strategy_split_state_t *s)
{
    s->sustaining = false;
    s->engine_on = false;
    s->time_in_state_ms = UINT32_MAX;
}

static bool split_engine_wanted(const strategy_split_params_t *p, const hev_strategy_in_t *in)
{
    return in->ref_speed_mps > p->engine_on_speed_mps || in->soc_ppm < p->cs_soc_ppm - p->soc_force_on_ppm;
}

static void split_update_engine(strategy_split_state_t *s, const strategy_split_params_t *p,
                                const hev_strategy_in_t *in)
{
    s->time_in_state_ms = hev_timer_add_ms(s->time_in_state_ms, in->dt_us);
    bool want = split_engine_wanted(p, in);
    uint32_t min_ms = s->engine_on ? p->min_on_ms : p->min_off_ms;
    if (want != s->engine_on && s->time_in_state_ms >= min_ms) {
        s->engine_on = want;
        s->time_in_state_ms = 0;
    }
}

void strategy_split_step(strategy_split_state_t *s, const strategy_split_params_t *p,
                         const hev_drivetrain_t *d, const hev_strategy_in_t *in,
                         hev_strategy_out_t *out)
{
    if (!s->sustaining && in->soc_ppm <= p->cs_soc_ppm)
        s->sustaining = true;
    out->motor_speed_cmd_rpm = hev_motor_rpm_from_mps(d, in->ref_speed_mps);
    out->engine_speed_cmd_rpm = 0.0f;
    out->throttle_frac = 0.0f;
    out->generator_current_cmd_a = 0.0f;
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
    float soc_deficit = (float)(p->cs_soc_ppm - in->soc_ppm) * 1e-6f;
    float floor_rpm = p->engine_speed_min_rpm + p->engine_speed_per_soc_rpm * (soc_deficit > 0.0f ? soc_deficit : 0.0f);
    float ring_rpm = out->motor_speed_cmd_rpm;
    float engine_rpm = hev_engine_rpm_for_generator(d, ring_rpm, p->generator_speed_rpm);
    engine_rpm = clampf(engine_rpm > floor_rpm ? engine_rpm : floor_rpm, p->engine_speed_min_rpm, p->engine_speed_max_rpm);
    float power_w = clampf(p->engine_power_base_w + p->engine_power_per_soc_w * soc_deficit, 0.0f,
                           p->engine_power_max_w);
    float engine_radps = radps_from_rpm(engine_rpm);
    float torque_nm = power_w / engine_radps;
    out->engine_speed_cmd_rpm = engine_rpm;
    out->throttle_frac = hev_engine_map_throttle(&d->engine, torque_nm, engine_radps);
    out->generator_current_cmd_a = clampf(hev_generator_current_for_engine_torque(d, torque_nm), 0.0f,
                                          d->generator_max_current_a);
}
