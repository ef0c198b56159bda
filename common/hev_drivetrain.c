/* Small-scale HEV drivetrain geometry: speed conversions between vehicle, motor, engine, generator. */
#include "hev_drivetrain.h"

#include "units.h"

core_err_t hev_drivetrain_validate(hev_drivetrain_t *d)
{
    if (!d)
        return CORE_ERR_NULL;
    if (!(d->wheel_radius_m > 0.0f) || !(d->motor_per_wheel > 0.0f) || !(d->engine_per_carrier > 0.0f) ||
        !(d->motor_max_speed_rpm > 0.0f) || !(d->generator_k_vs_per_rad > 0.0f) ||
        !(d->generator_resistance_ohm > 0.0f) || !(d->generator_max_current_a > 0.0f))
        return CORE_ERR_PARAM;
    core_err_t err = planetary_validate(&d->gear);
    if (err != CORE_OK)
        return err;
    d->motor_rpm_per_mps = rpm_from_radps(d->motor_per_wheel / d->wheel_radius_m);
    d->mps_per_motor_rpm = radps_from_rpm(d->wheel_radius_m / d->motor_per_wheel);
    float sun_share = planetary_carrier_per_sun_ring_locked(&d->gear);   /* Z_s / (Z_s + Z_r) */
    float ring_share = planetary_carrier_per_ring_sun_locked(&d->gear);  /* Z_r / (Z_s + Z_r) */
    d->engine_per_sun = d->engine_per_carrier * sun_share;
    d->engine_per_ring = d->engine_per_carrier * ring_share;
    d->generator_a_per_engine_nm = d->engine_per_carrier * sun_share / d->generator_k_vs_per_rad;
    return hev_engine_map_init(&d->engine);
}

float hev_motor_rpm_from_mps(const hev_drivetrain_t *d, float speed_mps)
{
    return speed_mps * d->motor_rpm_per_mps;
}

float hev_mps_from_motor_rpm(const hev_drivetrain_t *d, float motor_speed_rpm)
{
    return motor_speed_rpm * d->mps_per_motor_rpm;
}

float hev_engine_rpm_for_generator(const hev_drivetrain_t *d, float motor_rpm, float generator_rpm)
{
    return d->engine_per_sun * generator_rpm + d->engine_per_ring * motor_rpm;
}
