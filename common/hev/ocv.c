/* NiMH OCV polynomial (per cell, centred variable) and its bisection inverse; shipped fit
 * coefficients. */
#include "common/hev/ocv.h"

/* Degree-7 least-squares fit of data/battery/nimh_ocv.csv (ADVISOR ESS_NIMH6, per cell) in
 * x = 2 soc - 1, made by `hevlab ocv-fit data/battery/nimh_ocv.csv --cells 1 --degree 7`;
 * residuals in docs/hev-sim.md. */
static const float nimh_coef_v[8] = {
    1.281638910e+00f,  3.387065501e-02f,  -6.197275355e-03f, 2.655759411e-02f,
    -5.070956668e-02f, -4.462060866e-02f, 7.538041258e-02f,  7.814779558e-02f,
};

void ocv_nimh_default(ocv_params_t *p, uint8_t cells)
{
    p->degree = 7;
    p->cells = cells;
    for (uint8_t k = 0; k <= OCV_MAX_DEGREE; k++)
        p->coef_v[k] = k <= 7 ? nimh_coef_v[k] : 0.0f;
}

core_err_t ocv_validate(const ocv_params_t *p)
{
    if (!p)
        return CORE_ERR_NULL;
    if (p->degree < 1 || p->degree > OCV_MAX_DEGREE || p->cells == 0)
        return CORE_ERR_PARAM;
    return CORE_OK;
}

static float cell_v(const ocv_params_t *p, float soc_frac)
{
    float x = 2.0f * soc_frac - 1.0f;
    float v = p->coef_v[p->degree];
    for (int k = (int)p->degree - 1; k >= 0; k--)
        v = v * x + p->coef_v[k];
    return v;
}

float ocv_pack_v(const ocv_params_t *p, float soc_frac)
{
    float s = soc_frac < 0.0f ? 0.0f : (soc_frac > 1.0f ? 1.0f : soc_frac);
    return cell_v(p, s) * (float)p->cells;
}

int32_t ocv_soc_ppm_from_mv(const ocv_params_t *p, int32_t voltage_mv, uint8_t *flags)
{
    float v = (float)voltage_mv * 1e-3f;
    uint8_t f = 0;
    int32_t lo = 0, hi = 1000000;
    if (v <= ocv_pack_v(p, 0.0f)) {
        f = OCV_FLAG_BELOW;
        hi = 0;
    } else if (v >= ocv_pack_v(p, 1.0f)) {
        f = OCV_FLAG_ABOVE;
        lo = 1000000;
    }
    /* invariant: ocv(lo) <= v < ocv(hi); 20 halvings of 1e6 ppm leave < 1 ppm */
    while (hi - lo > 1) {
        int32_t mid = lo + (hi - lo) / 2;
        if (ocv_pack_v(p, (float)mid * 1e-6f) <= v)
            lo = mid;
        else
            hi = mid;
    }
    if (flags)
        *flags = f;
    return f == OCV_FLAG_BELOW ? 0 : (f == OCV_FLAG_ABOVE ? 1000000 : lo);
}

core_err_t ocv_table_from_params(const ocv_params_t *p, ocv_table_t *t)
{
    core_err_t err = ocv_validate(p);
    if (err != CORE_OK || !t)
        return err != CORE_OK ? err : CORE_ERR_NULL;
    for (int i = 0; i < OCV_TABLE_POINTS; i++) {
        float mv = ocv_pack_v(p, (float)i / (float)(OCV_TABLE_POINTS - 1)) * 1000.0f;
        if (!(mv > 0.0f && mv < 32767.0f))
            return CORE_ERR_PARAM;
        t->pack_mv[i] = (int16_t)fix_round_i32(mv);
        if (i > 0 && t->pack_mv[i] <= t->pack_mv[i - 1])
            return CORE_ERR_PARAM;
    }
    return CORE_OK;
}

int32_t ocv_table_soc_ppm(const ocv_table_t *t, int32_t voltage_mv)
{
    if (voltage_mv <= t->pack_mv[0])
        return 0;
    if (voltage_mv >= t->pack_mv[OCV_TABLE_POINTS - 1])
        return 1000000;
    uint8_t i = 0;
    while (voltage_mv >= t->pack_mv[i + 1]) /* stops before the last point (above) */
        i++;
    int32_t span_mv = t->pack_mv[i + 1] - t->pack_mv[i]; /* > 0, < 32767 */
    int32_t step_ppm = 1000000 / (OCV_TABLE_POINTS - 1);
    return (int32_t)i * step_ppm +
           fix_div((voltage_mv - t->pack_mv[i]) * step_ppm, (uint32_t)span_mv);
}
