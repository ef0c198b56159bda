/* DC source (battery emulator) of the DM drive: ideal regulated bidirectional supply + meter. */
#include "sim/bench/dc_source.h"

int dc_source_validate(const dc_source_params_t *p, const char **what)
{
    const char *bad = NULL;
    if (!(p->voltage_max_v > 0.0))
        bad = "voltage_max_v";
    else if (!(p->voltage_v > 0.0) || !(p->voltage_v <= p->voltage_max_v))
        bad = "voltage_v";
    if (what)
        *what = bad;
    return bad ? -1 : 0;
}

dc_source_meter_t dc_source_meter(const dc_source_params_t *p, sunrealtype power_w)
{
    dc_source_meter_t m;
    m.voltage_v = p->voltage_v;
    m.power_w = power_w;
    m.current_a = power_w / p->voltage_v;
    return m;
}
