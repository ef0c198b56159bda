/* Sensor models: deterministic xorshift32 noise, ADC quantization of current and pack voltage. */
#include "sim/hev/hev_sensors.h"

#include <math.h>

void hev_sensors_init(hev_sensors_state_t *s, const hev_sensors_params_t *p)
{
    s->rng = p->seed ? p->seed : 0x9e3779b9u;
}

/* Uniform in [-1, 1). */
static sunrealtype noise_unit(hev_sensors_state_t *s)
{
    uint32_t x = s->rng;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    s->rng = x;
    return (sunrealtype)x / 2147483648.0 - 1.0;
}

static int32_t quantize(sunrealtype v, sunrealtype lsb)
{
    if (lsb > 0.0)
        v = floor(v / lsb + 0.5) * lsb;
    return (int32_t)lround(v);
}

int32_t hev_sensors_current_ma(hev_sensors_state_t *s, const hev_sensors_params_t *p,
                               sunrealtype current_a)
{
    sunrealtype ma =
        current_a * 1000.0 + p->current_offset_ma + p->current_noise_ma * noise_unit(s);
    return quantize(ma, p->current_lsb_ma);
}

int32_t hev_sensors_voltage_mv(hev_sensors_state_t *s, const hev_sensors_params_t *p,
                               sunrealtype voltage_v)
{
    sunrealtype mv = voltage_v * 1000.0 + p->voltage_noise_mv * noise_unit(s);
    return quantize(mv < 0.0 ? 0.0 : mv, p->voltage_lsb_mv);
}
