/* Small-scale HEV drivetrain geometry: speed conversions between vehicle, motor, engine, generator.
 */
#include "common/hev/hev_drivetrain.h"

#include "common/base/units.h"

core_err_t hev_drivetrain_validate(hev_drivetrain_t *d)
{
    if (!d)
        return CORE_ERR_NULL;
    if (!(d->wheel_radius_m > 0.0f) || !(d->motor_per_wheel > 0.0f) ||
        !(d->engine_per_carrier > 0.0f) || !(d->motor_max_speed_rpm > 0.0f) ||
        !(d->generator_k_vs_per_rad > 0.0f) || !(d->generator_resistance_ohm > 0.0f) ||
        !(d->generator_max_current_a > 0.0f))
        return CORE_ERR_PARAM;
    core_err_t err = planetary_validate(&d->gear);
    if (err != CORE_OK)
        return err;
    return hev_engine_map_init(&d->engine);
}

core_err_t hev_drivetrain_fix(const hev_drivetrain_t *d, hev_drivetrain_fix_t *k)
{
    if (!d || !k)
        return CORE_ERR_NULL;
    float sun_share = planetary_carrier_per_sun_ring_locked(&d->gear);  /* Z_s / (Z_s + Z_r) */
    float ring_share = planetary_carrier_per_ring_sun_locked(&d->gear); /* Z_r / (Z_s + Z_r) */
    if (!(d->motor_max_speed_rpm < 65535.0f && d->generator_max_current_a < 100.0f))
        return CORE_ERR_PARAM;
    core_err_t err = fix_q16_from_float(
        &k->motor_rpm_per_mmps, rpm_from_radps(d->motor_per_wheel / d->wheel_radius_m) * 1e-3f);
    if (err == CORE_OK)
        err = fix_q16_from_float(&k->mmps_per_motor_rpm,
                                 radps_from_rpm(d->wheel_radius_m / d->motor_per_wheel) * 1e3f);
    if (err == CORE_OK)
        err = fix_q16_from_float(&k->engine_per_sun, d->engine_per_carrier * sun_share);
    if (err == CORE_OK)
        err = fix_q16_from_float(&k->engine_per_ring, d->engine_per_carrier * ring_share);
    if (err == CORE_OK)
        err = fix_q16_from_float(&k->generator_mv_per_rpm,
                                 radps_from_rpm(d->generator_k_vs_per_rad) * 1e3f);
    if (err == CORE_OK)
        err = fix_q16_from_float(&k->generator_mv_per_ma, d->generator_resistance_ohm);
    if (err == CORE_OK)
        err = fix_q16_from_float(&k->generator_ma_per_engine_unm,
                                 d->engine_per_carrier * sun_share / d->generator_k_vs_per_rad *
                                     1e-3f);
    if (err != CORE_OK)
        return err;
    k->motor_max_speed_rpm = fix_round_i32(d->motor_max_speed_rpm);
    k->generator_max_current_ma = fix_round_i32(d->generator_max_current_a * 1e3f);
    return hev_engine_map_fix(&d->engine, &k->engine);
}

int32_t hev_motor_rpm_from_mmps(const hev_drivetrain_fix_t *k, int32_t speed_mmps)
{
    return fix_q16_apply(k->motor_rpm_per_mmps, speed_mmps);
}

int32_t hev_mmps_from_motor_rpm(const hev_drivetrain_fix_t *k, int32_t motor_speed_rpm)
{
    return fix_q16_apply(k->mmps_per_motor_rpm, motor_speed_rpm);
}

int32_t hev_engine_rpm_for_generator(const hev_drivetrain_fix_t *k, int32_t motor_rpm,
                                     int32_t generator_rpm)
{
    return fix_q16_apply(k->engine_per_sun, generator_rpm) +
           fix_q16_apply(k->engine_per_ring, motor_rpm);
}
