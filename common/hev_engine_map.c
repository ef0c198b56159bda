/* Nitro engine calibration: derives the curve from idle/top speeds, torque and inverse (throttle). */
#include "hev_engine_map.h"

#include "units.h"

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
    if (!(m->peak_torque_nm > 0.0f) || !(m->friction_nm >= 0.0f) || !(m->friction_nms_per_rad >= 0.0f) ||
        !(m->idle_speed_rpm > 0.0f) || !(m->top_speed_rpm > m->idle_speed_rpm))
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

static float curve_nm(const hev_engine_map_t *m, float omega_radps)
{
    float r = omega_radps * m->inv_top_omega_s;
    float c = m->peak_torque_nm * (1.0f - r * r);
    return c > 0.0f ? c : 0.0f;
}

float hev_engine_map_torque_nm(const hev_engine_map_t *m, float throttle_frac, float omega_radps)
{
    float thr = clampf(throttle_frac, 0.0f, 1.0f);
    float eff = m->idle_frac + (1.0f - m->idle_frac) * thr;
    return eff * curve_nm(m, omega_radps) - friction_nm(m, omega_radps);
}

float hev_engine_map_throttle(const hev_engine_map_t *m, float torque_nm, float omega_radps)
{
    float c = curve_nm(m, omega_radps);
    if (!(c > 1e-6f))
        return 0.0f;
    float eff = (torque_nm + friction_nm(m, omega_radps)) / c;
    return clampf((eff - m->idle_frac) * m->inv_throttle_span, 0.0f, 1.0f);
}
