/* Small-scale HEV drivetrain geometry the controller knows: wheel, ratios, planetary, engine, generator. */
#ifndef HEV_DRIVETRAIN_H
#define HEV_DRIVETRAIN_H

#include "core_error.h"
#include "hev_engine_map.h"
#include "planetary.h"

/* Motor on the ring gear and directly on the differential: omega_motor = motor_per_wheel * omega_wheel,
 * v = omega_wheel * wheel_radius. Engine on the carrier through its clutch-bell pinion:
 * omega_engine = engine_per_carrier * omega_carrier. Generator on the sun. */
typedef struct {
    float wheel_radius_m;
    float motor_per_wheel;       /* overall motor-to-wheel ratio G */
    float engine_per_carrier;    /* engine crank to carrier reduction */
    float motor_max_speed_rpm;   /* source: 18,000 rpm */
    float generator_k_vs_per_rad;/* generator EMF (and torque) constant */
    float generator_resistance_ohm;
    float generator_max_current_a;
    planetary_params_t gear;
    hev_engine_map_t engine;
    /* derived by hev_drivetrain_validate() (the control step multiplies, never divides) */
    float motor_rpm_per_mps;     /* G / r x 60 / 2 pi */
    float mps_per_motor_rpm;     /* its inverse */
    float engine_per_sun;        /* engine_per_carrier x Z_s / (Z_s + Z_r) (Willis, carrier from sun) */
    float engine_per_ring;       /* engine_per_carrier x Z_r / (Z_s + Z_r) */
    float generator_a_per_engine_nm; /* engine_per_carrier x Z_s / (Z_s + Z_r) / k: ideal sun reaction */
} hev_drivetrain_t;

/* Validates d, derives the engine map and the ratios above. */
core_err_t hev_drivetrain_validate(hev_drivetrain_t *d);
float hev_motor_rpm_from_mps(const hev_drivetrain_t *d, float speed_mps);
float hev_mps_from_motor_rpm(const hev_drivetrain_t *d, float motor_speed_rpm);
/* Engine speed that makes the generator (sun) turn at generator_rpm for this motor (ring) speed. */
float hev_engine_rpm_for_generator(const hev_drivetrain_t *d, float motor_rpm, float generator_rpm);

#endif
