/* Nitro engine calibration: derives the curve from idle/top speeds, torque and inverse (throttle).
 */
#include "common/hev/hev_engine_map.h"

#include "common/base/units.h"

static float friction_nm(const hev_engine_map_t *m, float omega_radps)
{
    return m->friction_nm + m->friction_nms_per_rad * omega_radps;
}

/* Square root by Newton iterations (init-time only; avoids libm double promotion on AVR). */
static float sqrt_newton(float x)
{
    if (!(x > 0.0f))
        return 0.0f;
    float r = x > 1.0f ? x : 1.0f;
    for (int i = 0; i < 40; i++)
        r = 0.5f * (r + x / r);
    return r;
}

core_err_t hev_engine_map_init(hev_engine_map_t *m)
{
    if (!m)
        return CORE_ERR_NULL;
    if (!(m->peak_torque_nm > 0.0f) || !(m->friction_nm >= 0.0f) ||
        !(m->friction_nms_per_rad >= 0.0f) || !(m->idle_speed_rpm > 0.0f) ||
        !(m->top_speed_rpm > m->idle_speed_rpm))
        return CORE_ERR_PARAM;
    float w_top = radps_from_rpm(m->top_speed_rpm);
    float w_idle = radps_from_rpm(m->idle_speed_rpm);
    float f_top = friction_nm(m, w_top);
    if (!(f_top < m->peak_torque_nm))
        return CORE_ERR_PARAM;
    /* full throttle, no load: peak (1 - (w_top/W)^2) = f(w_top) */
    m->top_omega_radps = w_top / sqrt_newton(1.0f - f_top / m->peak_torque_nm);
    float r = w_idle / m->top_omega_radps;
    m->idle_frac = friction_nm(m, w_idle) / (m->peak_torque_nm * (1.0f - r * r));
    if (!(m->idle_frac > 0.0f && m->idle_frac < 1.0f))
        return CORE_ERR_PARAM;
    m->inv_top_omega_s = 1.0f / m->top_omega_radps;
    m->inv_throttle_span = 1.0f / (1.0f - m->idle_frac);
    return CORE_OK;
}

core_err_t hev_engine_map_fix(const hev_engine_map_t *m, hev_engine_map_fix_t *k)
{
    if (!m || !k)
        return CORE_ERR_NULL;
    float unm = 1e6f;
    float need_max_unm =
        (2.0f * m->peak_torque_nm + friction_nm(m, radps_from_rpm(65535.0f))) * unm;
    if (!(m->top_omega_radps > 0.0f) || !(need_max_unm * 1000.0f * m->inv_throttle_span < 2e9f))
        return CORE_ERR_PARAM; /* the step's products stay in int32 */
    k->peak_unm = fix_round_i32(m->peak_torque_nm * unm);
    k->friction_unm = fix_round_i32(m->friction_nm * unm);
    core_err_t err =
        fix_q16_from_float(&k->friction_unm_per_rpm, radps_from_rpm(m->friction_nms_per_rad) * unm);
    if (err == CORE_OK)
        err =
            fix_q16_from_float(&k->top_q15_per_rpm, 32768.0f / rpm_from_radps(m->top_omega_radps));
    if (err == CORE_OK)
        err = fix_q16_from_float(&k->peak_unm_per_q15, (float)k->peak_unm / 32768.0f);
    if (err == CORE_OK)
        err = fix_q16_from_float(&k->span_permille, 1000.0f * m->inv_throttle_span);
    k->idle_span_permille = fix_round_i32(1000.0f * m->idle_frac * m->inv_throttle_span);
    return err;
}

static float curve_nm(const hev_engine_map_t *m, float omega_radps)
{
    float r = omega_radps * m->inv_top_omega_s;
    float c = m->peak_torque_nm * (1.0f - r * r);
    return c > 0.0f ? c : 0.0f;
}

float hev_engine_map_throttle(const hev_engine_map_t *m, float torque_nm, float omega_radps)
{
    float c = curve_nm(m, omega_radps);
    if (!(c > 1e-6f))
        return 0.0f;
    float eff = (torque_nm + friction_nm(m, omega_radps)) / c;
    return clampf((eff - m->idle_frac) * m->inv_throttle_span, 0.0f, 1.0f);
}

/* power (mW) x 60 / (2 pi) x 1e-3 / n (rpm) x 1e6 = uN m: 9549.297 x 2^16 */
static const fix_q16_t unm_rpm_per_mw = 625823342ul;

int32_t hev_engine_torque_unm_from_power(int32_t power_mw, int32_t speed_rpm)
{
    power_mw = fix_clamp_i32(power_mw, 0, HEV_ENGINE_POWER_MAX_MW); /* x 9549 < 2^31 */
    return fix_div(fix_q16_apply(unm_rpm_per_mw, power_mw),
                   speed_rpm > 0 ? (uint32_t)speed_rpm : 1u);
}

hev_engine_curve_t hev_engine_map_curve(const hev_engine_map_fix_t *m, int32_t speed_rpm)
{
    hev_engine_curve_t c;
    if (speed_rpm < 0)
        speed_rpm = 0;
    /* curve c(n) = peak (1 - (n / N_top)^2), r = n / N_top in Q15 */
    int32_t r_q15 = fix_clamp_i32(fix_q16_apply(m->top_q15_per_rpm, speed_rpm), 0, 32768);
    uint32_t r2 =
        fix_umul16((uint16_t)r_q15, (uint16_t)r_q15); /* >> 15 as word move, double, bit 15 */
    int32_t r2_q15 = (int32_t)((r2 >> 16) * 2u + ((uint16_t)r2 >> 15));
    c.full_unm = m->peak_unm - fix_q16_apply(m->peak_unm_per_q15, r2_q15);
    c.loss_unm = m->friction_unm + fix_q16_apply(m->friction_unm_per_rpm, speed_rpm);
    return c;
}

uint16_t hev_engine_map_throttle_at(const hev_engine_map_fix_t *m, hev_engine_curve_t c,
                                    int32_t torque_unm)
{
    if (c.full_unm < 1)
        return 0;
    torque_unm =
        fix_clamp_i32(torque_unm, -m->peak_unm, 2 * m->peak_unm); /* throttle clips anyway */
    int32_t need_unm = torque_unm + c.loss_unm;
    if (need_unm <= 0)
        return 0;
    /* (span need) / c rounded; a quotient of 2^16 or more saturates (the throttle clips anyway) */
    int32_t q =
        fix_div_sat16((uint32_t)fix_q16_apply(m->span_permille, need_unm), (uint32_t)c.full_unm);
    return (uint16_t)fix_clamp_i32(q - m->idle_span_permille, 0, 1000);
}

uint16_t hev_engine_map_throttle_permille(const hev_engine_map_fix_t *m, int32_t torque_unm,
                                          int32_t speed_rpm)
{
    return hev_engine_map_throttle_at(m, hev_engine_map_curve(m, speed_rpm), torque_unm);
}
