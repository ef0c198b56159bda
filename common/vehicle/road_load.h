/* Road load (SPEC 2.1): rolling, aerodynamic and grade resistance at the tyre contact. */
#ifndef ROAD_LOAD_H
#define ROAD_LOAD_H

#include "common/base/core_error.h"

typedef enum {
    ROAD_LOAD_PHYSICAL = 0,  /* m g f_r cos(a) + 0.5 rho Cd A (v + v_w)^2 + m g sin(a) */
    ROAD_LOAD_COASTDOWN = 1, /* A + B v + C v^2 (chassis-dynamometer coefficients) + grade */
} road_load_model_t;

typedef struct {
    road_load_model_t model;
    float mass_kg;
    float gravity_mps2;
    /* physical model */
    float rolling_coeff;     /* f_r, dimensionless */
    float air_density_kgpm3; /* rho_a */
    float drag_area_m2;      /* C_D * A_f */
    /* coast-down model: F = A + B v + C v^2 for forward motion (A, B sign follow the motion) */
    float coast_a_n;
    float coast_b_nspm;   /* N / (m/s) */
    float coast_c_ns2pm2; /* N / (m/s)^2 */
    /* Zero-speed band: rolling force (and coast-down A, B terms) ramp linearly from 0 at v = 0 to
     * full value at |v| = band, so the force is continuous through zero and exactly 0 at rest. */
    float zero_speed_band_mps;
} road_load_params_t;

typedef struct {
    float rolling_n; /* opposes motion; 0 at rest */
    float aero_n;    /* opposes the air-relative speed v + v_w */
    float grade_n;   /* m g sin(alpha): positive uphill */
    float total_n;   /* sum: the resistive force F_R */
} road_load_forces_t;

/* Default zero-speed band (project default, docs/physics.md): 0.05 m/s = 0.18 km/h. */
#define ROAD_LOAD_ZERO_SPEED_BAND_MPS 0.05f

/* Checks ranges: mass > 0, g > 0, coefficients >= 0, band > 0. */
core_err_t road_load_validate(const road_load_params_t *p);

/* Resistive forces at vehicle speed v (m/s, negative = reverse), grade (rad, positive uphill),
 * head-wind speed (m/s, positive against the direction of travel). */
road_load_forces_t road_load_forces(const road_load_params_t *p, float speed_mps, float grade_rad,
                                    float headwind_mps);

/* The same with the grade given as its sine and cosine (the fast path: no trigonometry). */
road_load_forces_t road_load_forces_sc(const road_load_params_t *p, float speed_mps,
                                       float sin_grade, float cos_grade, float headwind_mps);

/* Total resistive force only (grade as sine and cosine). */
float road_load_force_n(const road_load_params_t *p, float speed_mps, float sin_grade,
                        float cos_grade, float headwind_mps);

#endif
