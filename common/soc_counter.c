/* Integer coulomb counter: exact nano-coulomb accumulation, offset calibration, clamp to [0, Q_T]. */
#include "soc_counter.h"

#define NC_PER_MAH 3600000000LL /* 1 mAh = 3.6 C = 3.6e9 nC */

core_err_t soc_counter_validate(const soc_counter_params_t *p)
{
    if (!p)
        return CORE_ERR_NULL;
    if (p->capacity_mah == 0 || p->capacity_mah > 1000000UL || p->charge_eff_q16 == 0 ||
        p->calibration_samples == 0 || p->calibration_samples > 1000)
        return CORE_ERR_PARAM;
    return CORE_OK;
}

static int32_t clamp_ppm(int32_t soc_ppm, uint8_t *flags)
{
    if (soc_ppm < 0) {
        *flags |= SOC_FLAG_EMPTY;
        return 0;
    }
    if (soc_ppm > SOC_PPM_FULL) {
        *flags |= SOC_FLAG_FULL;
        return SOC_PPM_FULL;
    }
    return soc_ppm;
}

core_err_t soc_counter_init(soc_counter_state_t *s, const soc_counter_params_t *p, int32_t soc0_ppm)
{
    core_err_t err = soc_counter_validate(p);
    if (err != CORE_OK)
        return err;
    if (!s)
        return CORE_ERR_NULL;
    s->flags = 0;
    soc0_ppm = clamp_ppm(soc0_ppm, &s->flags);
    s->capacity_nc = (int64_t)p->capacity_mah * NC_PER_MAH;
    /* capacity_nc * ppm / 1e6 without overflow: capacity_nc <= 3.6e15, ppm <= 1e6 -> split */
    s->charge_nc = (s->capacity_nc / 1000000LL) * soc0_ppm;
    s->offset_ma = 0;
    s->cal_sum_ma = 0;
    s->cal_count = 0;
    return CORE_OK;
}

bool soc_counter_calibrate(soc_counter_state_t *s, const soc_counter_params_t *p, int32_t raw_current_ma)
{
    if (s->flags & SOC_FLAG_CALIBRATED)
        return true;
    if (raw_current_ma > SOC_COUNTER_MAX_CURRENT_MA)
        raw_current_ma = SOC_COUNTER_MAX_CURRENT_MA;
    if (raw_current_ma < -SOC_COUNTER_MAX_CURRENT_MA)
        raw_current_ma = -SOC_COUNTER_MAX_CURRENT_MA;
    s->cal_sum_ma += raw_current_ma; /* <= 1000 samples x 1e5 mA: fits int32 */
    s->cal_count++;
    if (s->cal_count < p->calibration_samples)
        return false;
    int32_t n = (int32_t)s->cal_count;
    /* rounded mean */
    s->offset_ma = (s->cal_sum_ma >= 0 ? s->cal_sum_ma + n / 2 : s->cal_sum_ma - n / 2) / n;
    s->flags |= SOC_FLAG_CALIBRATED;
    return true;
}

void soc_counter_step(soc_counter_state_t *s, const soc_counter_params_t *p, int32_t raw_current_ma,
                      uint32_t dt_us)
{
    int32_t current_ma = raw_current_ma - s->offset_ma;
    if (current_ma > SOC_COUNTER_MAX_CURRENT_MA) {
        current_ma = SOC_COUNTER_MAX_CURRENT_MA;
        s->flags |= SOC_FLAG_INPUT_CLAMPED;
    } else if (current_ma < -SOC_COUNTER_MAX_CURRENT_MA) {
        current_ma = -SOC_COUNTER_MAX_CURRENT_MA;
        s->flags |= SOC_FLAG_INPUT_CLAMPED;
    }
    if (dt_us > SOC_COUNTER_MAX_DT_US) {
        dt_us = SOC_COUNTER_MAX_DT_US;
        s->flags |= SOC_FLAG_INPUT_CLAMPED;
    }
    int32_t dq_nc = current_ma * (int32_t)dt_us; /* |.| <= 1e5 * 2e4 = 2e9 < 2^31 */
    int64_t dq = dq_nc;
    if (dq > 0)
        dq = (dq * p->charge_eff_q16) >> 16; /* coulombic efficiency on charge only */
    s->charge_nc += dq;
    if (s->charge_nc < 0) {
        s->charge_nc = 0;
        s->flags |= SOC_FLAG_EMPTY;
    } else if (s->charge_nc > s->capacity_nc) {
        s->charge_nc = s->capacity_nc;
        s->flags |= SOC_FLAG_FULL;
    }
}

int32_t soc_counter_soc_ppm(const soc_counter_state_t *s)
{
    /* charge / (capacity / 1e6): capacity_nc is a multiple of 3.6e9, so capacity/1e6 is exact. */
    int64_t nc_per_ppm = s->capacity_nc / 1000000LL;
    return (int32_t)((s->charge_nc + nc_per_ppm / 2) / nc_per_ppm);
}

void soc_counter_clear_flags(soc_counter_state_t *s)
{
    s->flags &= SOC_FLAG_CALIBRATED;
}
