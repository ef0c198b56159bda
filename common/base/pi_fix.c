/* Fixed-point PI (see pi_fix.h; the same steps as pi_step() in pi_ctrl.c). */
#include "common/base/pi_fix.h"

#define PI_FIX_LIMIT_MAX 8388607.0f /* 2^23 - 1 output units: x 256 stays in int32 */

core_err_t pi_fix_from_float(pi_fix_params_t *f, const pi_params_t *p, float err_per_unit,
                             float out_per_unit, uint32_t period_us)
{
    if (!f || !p)
        return CORE_ERR_NULL;
    core_err_t err = pi_validate(p);
    if (err != CORE_OK)
        return err;
    if (!(err_per_unit > 0.0f) || !(out_per_unit > 0.0f) || period_us == 0)
        return CORE_ERR_PARAM;
    float per_err = out_per_unit / err_per_unit * 256.0f;
    float lo = p->out_min * out_per_unit, hi = p->out_max * out_per_unit;
    if (!(lo >= -PI_FIX_LIMIT_MAX && hi <= PI_FIX_LIMIT_MAX))
        return CORE_ERR_PARAM;
    err = fix_q16_from_float(&f->kp_q8, p->kp * per_err);
    if (err == CORE_OK)
        err = fix_q16_from_float(&f->ki_dt_q8, p->ki_ps * (float)period_us * 1e-6f * per_err);
    f->out_min_q8 = fix_round_i32(lo * 256.0f);
    f->out_max_q8 = fix_round_i32(hi * 256.0f);
    if (err == CORE_OK && !(f->out_min_q8 < f->out_max_q8))
        err = CORE_ERR_PARAM;
    return err;
}

void pi_fix_set_gains_x1000(pi_fix_params_t *f, int32_t kp_x1000, int32_t ki_x1000,
                            uint32_t period_us)
{
    uint32_t kp = kp_x1000 > 0 ? (uint32_t)kp_x1000 : 0u;
    uint32_t ki = ki_x1000 > 0 ? (uint32_t)ki_x1000 : 0u;
    /* kp x 256 in Q16 = kp_x1000 x 16,777.216 */
    f->kp_q8 = kp * 16777u + (kp * 216u + 500u) / 1000u;
    /* ki x dt x 256 in Q16 = ki_x1000 x period_us x 2^24 / 1e9 = (that >> 6) x 1.073741824 */
    uint32_t a = (ki * period_us) >> 6;
    f->ki_dt_q8 = a + (uint32_t)fix_q16_apply(4833u, (int32_t)a); /* 0.0737418 x 2^16 */
}
