/* Small-scale HEV drivetrain geometry the controller knows: wheel, ratios, planetary, engine,
 * generator. */
#ifndef HEV_DRIVETRAIN_H
#define HEV_DRIVETRAIN_H

#include <stdint.h>

#include "common/base/core_error.h"
#include "common/base/fix_math.h"
#include "common/hev/hev_engine_map.h"
#include "common/hev/planetary.h"

/* Motor on the ring gear and directly on the differential: omega_motor = motor_per_wheel *
 * omega_wheel, v = omega_wheel * wheel_radius. Engine on the carrier through its clutch-bell
 * pinion: omega_engine = engine_per_carrier * omega_carrier. Generator on the sun. */
typedef struct {
    float wheel_radius_m;
    float motor_per_wheel;        /* overall motor-to-wheel ratio G */
    float engine_per_carrier;     /* engine crank to carrier reduction */
    float motor_max_speed_rpm;    /* source: 18,000 rpm */
    float generator_k_vs_per_rad; /* generator EMF (and torque) constant */
    float generator_resistance_ohm;
    float generator_max_current_a;
    planetary_params_t gear;
    hev_engine_map_t engine;
} hev_drivetrain_t;

/* The drivetrain in fixed point for the control step: vehicle speed in mm/s, shaft speeds in rpm,
 * currents in mA, voltages in mV, torque in uN m (the step multiplies, never divides). */
typedef struct {
    fix_q16_t motor_rpm_per_mmps; /* G / r x 60 / 2 pi / 1000 */
    fix_q16_t mmps_per_motor_rpm; /* its inverse */
    fix_q16_t
        engine_per_sun; /* engine_per_carrier x Z_s / (Z_s + Z_r) (Willis, carrier from sun) */
    fix_q16_t engine_per_ring;             /* engine_per_carrier x Z_r / (Z_s + Z_r) */
    fix_q16_t generator_mv_per_rpm;        /* EMF: k x 2 pi / 60 x 1000 */
    fix_q16_t generator_mv_per_ma;         /* armature resistance */
    fix_q16_t generator_ma_per_engine_unm; /* engine_per_carrier x Z_s / (Z_s + Z_r) / k: ideal sun
                                              reaction */
    int32_t motor_max_speed_rpm;
    int32_t generator_max_current_ma;
    hev_engine_map_fix_t engine;
} hev_drivetrain_fix_t;

/* Validates d and derives its engine map. */
core_err_t hev_drivetrain_validate(hev_drivetrain_t *d);
/* The fixed-point form of a validated drivetrain. */
core_err_t hev_drivetrain_fix(const hev_drivetrain_t *d, hev_drivetrain_fix_t *k);
/* Vehicle speed (mm/s, |v| < 1,000,000) <-> motor speed (rpm), rounded. */
int32_t hev_motor_rpm_from_mmps(const hev_drivetrain_fix_t *k, int32_t speed_mmps);
int32_t hev_mmps_from_motor_rpm(const hev_drivetrain_fix_t *k, int32_t motor_speed_rpm);
/* Engine speed that makes the generator (sun) turn at generator_rpm for this motor (ring) speed. */
int32_t hev_engine_rpm_for_generator(const hev_drivetrain_fix_t *k, int32_t motor_rpm,
                                     int32_t generator_rpm);
/* For the control step, inline (no call, no argument moves), the same results:
 * hev_motor_rpm_from_mmps() for any speed, its usual 0 .. 65,535 mm/s on the short path; and
 * hev_engine_rpm_for_generator() for motor and generator speeds in 0 .. 65,535 rpm only. */
static inline FIX_ALWAYS_INLINE int32_t
hev_motor_rpm_from_mmps_inline(const hev_drivetrain_fix_t *k, int32_t speed_mmps)
{
    return fix_q16_apply_fast(k->motor_rpm_per_mmps, speed_mmps);
}
static inline FIX_ALWAYS_INLINE int32_t hev_engine_rpm_for_generator_u16(
    const hev_drivetrain_fix_t *k, uint16_t motor_rpm, uint16_t generator_rpm)
{
    return (int32_t)(fix_q16_apply_u16(k->engine_per_sun, generator_rpm) +
                     fix_q16_apply_u16(k->engine_per_ring, motor_rpm));
}

#endif
