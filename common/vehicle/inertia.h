/* Equivalent rotational inertia of the vehicle (SPEC 2.2): mass factor, wheel- and motor-side. */
#ifndef INERTIA_H
#define INERTIA_H

/* Source's empirical passenger-car constants. */
#define INERTIA_DELTA1 0.04f
#define INERTIA_DELTA2 0.0025f

/* delta = 1 + delta_1 + delta_2 G^2 (empirical). */
float inertia_mass_factor_empirical(float gear_ratio);

/* delta = 1 + I_w/(m r^2) + G^2 I_p/(m r^2): I_w all wheels, I_p power-plant side (motor shaft). */
float inertia_mass_factor_explicit(float mass_kg, float wheel_radius_m, float wheels_inertia_kgm2,
                                   float powerplant_inertia_kgm2, float gear_ratio);

/* J_ew = delta m r_d^2: the whole vehicle as one flywheel turning with the wheels. */
float inertia_wheel_side_kgm2(float mass_kg, float mass_factor, float wheel_radius_m);

/* J_em = J_ew / G^2: the same flywheel seen from the motor shaft (w_m = G w_w). */
float inertia_motor_side_kgm2(float wheel_side_kgm2, float gear_ratio);

#endif
