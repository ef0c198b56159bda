/* Generator current <-> engine torque through the engine reduction and the planetary sun share. */
#include "hev_generator_ff.h"

float hev_generator_current_for_engine_torque(const hev_drivetrain_t *d, float engine_torque_nm)
{
    float i = engine_torque_nm * d->generator_a_per_engine_nm; /* carrier, sun Z_s/(Z_s+Z_r), / k */
    return i > 0.0f ? i : 0.0f;
}

float hev_engine_torque_for_generator_current(const hev_drivetrain_t *d, float current_a)
{
    float sun_nm = current_a * d->generator_k_vs_per_rad;
    return sun_nm / planetary_carrier_per_sun_ring_locked(&d->gear) / d->engine_per_carrier;
}
