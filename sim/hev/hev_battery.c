/* NiMH pack plant: OCV and resistance tables from data/battery (ADVISOR ESS_NIMH6), scaled to the
 * pack. */
#include "sim/hev/hev_battery.h"

/* Per cell, SOC 0..1 step 0.1: data/battery/nimh_ocv.csv. */
static const sunrealtype ocv_cell_v[11] = {1.20617, 1.23412, 1.25177, 1.26455, 1.27432, 1.28182,
                                           1.28823, 1.29443, 1.30130, 1.31905, 1.39408};
/* Per 6-cell 6.5 Ah module (data/README.md, battery section). */
static const sunrealtype r_dis_module_ohm[11] = {0.0377, 0.0338, 0.0300, 0.0280, 0.0275, 0.0268,
                                                 0.0269, 0.0273, 0.0283, 0.0298, 0.0312};
static const sunrealtype r_chg_module_ohm[11] = {0.0235, 0.0220, 0.0205, 0.0198, 0.0198, 0.0196,
                                                 0.0198, 0.0197, 0.0203, 0.0204, 0.0204};

static sunrealtype table_at(const sunrealtype *t, sunrealtype soc)
{
    if (soc <= 0.0)
        return t[0];
    if (soc >= 1.0)
        return t[10];
    sunrealtype x = soc * 10.0;
    int i = (int)x;
    sunrealtype f = x - i;
    return t[i] + f * (t[i + 1] - t[i]);
}

sunrealtype hev_battery_ocv_v(const hev_battery_params_t *p, sunrealtype soc_frac)
{
    return table_at(ocv_cell_v, soc_frac) * p->cells;
}

sunrealtype hev_battery_resistance_ohm(const hev_battery_params_t *p, sunrealtype soc_frac,
                                       int charging)
{
    sunrealtype r = table_at(charging ? r_chg_module_ohm : r_dis_module_ohm, soc_frac);
    return r * p->resistance_scale * p->cells / 6.0;
}
