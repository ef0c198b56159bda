/* Generator current <-> engine torque through the engine reduction and the planetary sun share. */
#include "common/hev/hev_generator_ff.h"

int32_t hev_generator_current_ma_for_engine_torque(const hev_drivetrain_fix_t *k,
                                                   int32_t engine_torque_unm)
{
    /* carrier, sun Z_s/(Z_s+Z_r), / k; the torque clipped so the product stays in int32 */
    int32_t i_ma = fix_q16_apply(k->generator_ma_per_engine_unm,
                                 fix_clamp_i32(engine_torque_unm, 0, 100000000));
    return i_ma < k->generator_max_current_ma ? i_ma : k->generator_max_current_ma;
}

float hev_engine_torque_for_generator_current(const hev_drivetrain_t *d, float current_a)
{
    float sun_nm = current_a * d->generator_k_vs_per_rad;
    return sun_nm / planetary_carrier_per_sun_ring_locked(&d->gear) / d->engine_per_carrier;
}
