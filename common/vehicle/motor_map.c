/* Motor efficiency map over speed and torque (bilinear, held at the edges). */
#include "common/vehicle/motor_map.h"

#include "common/base/units.h"

core_err_t motor_map_validate(const motor_map_t *m)
{
    if (!m)
        return CORE_ERR_NULL;
    if (m->speed_count < 2 || m->speed_count > MOTOR_MAP_MAX_SPEEDS || m->torque_count < 2 ||
        m->torque_count > MOTOR_MAP_MAX_TORQUES || !(m->speed_radps[0] >= 0.0f))
        return CORE_ERR_PARAM;
    for (unsigned i = 1; i < m->speed_count; i++)
        if (!(m->speed_radps[i] > m->speed_radps[i - 1]))
            return CORE_ERR_ORDER;
    for (unsigned j = 1; j < m->torque_count; j++)
        if (!(m->torque_nm[j] > m->torque_nm[j - 1]))
            return CORE_ERR_ORDER;
    for (unsigned i = 0; i < m->speed_count; i++)
        for (unsigned j = 0; j < m->torque_count; j++)
            if (!(m->eff[i][j] > 0.0f) || !(m->eff[i][j] <= 1.0f))
                return CORE_ERR_PARAM;
    return CORE_OK;
}

/* Index k of the cell [x_k, x_k+1] holding x (clamped into the axis) and its fraction in [0, 1]. */
static unsigned cell(const float *axis, unsigned n, float x, float *frac)
{
    if (x <= axis[0]) {
        *frac = 0.0f;
        return 0;
    }
    if (x >= axis[n - 1]) {
        *frac = 1.0f;
        return n - 2;
    }
    unsigned k = 0;
    while (k + 2 < n && x > axis[k + 1])
        k++;
    *frac = (x - axis[k]) / (axis[k + 1] - axis[k]);
    return k;
}

float motor_map_eff(const motor_map_t *m, float omega_radps, float torque_nm)
{
    float w = absf(omega_radps);
    float t = m->torque_nm[0] >= 0.0f ? absf(torque_nm) : torque_nm;
    float fw, ft;
    unsigned i = cell(m->speed_radps, m->speed_count, w, &fw);
    unsigned j = cell(m->torque_nm, m->torque_count, t, &ft);
    float e00 = m->eff[i][j], e01 = m->eff[i][j + 1];
    float e10 = m->eff[i + 1][j], e11 = m->eff[i + 1][j + 1];
    float lo = e00 + (e01 - e00) * ft;
    float hi = e10 + (e11 - e10) * ft;
    return lo + (hi - lo) * fw;
}
