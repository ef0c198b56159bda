/* Equivalent rotational inertia of the vehicle (SPEC 2.2). */
#include "common/vehicle/inertia.h"

float inertia_mass_factor_empirical(float gear_ratio)
{
    return 1.0f + INERTIA_DELTA1 + INERTIA_DELTA2 * gear_ratio * gear_ratio;
}

float inertia_mass_factor_explicit(float mass_kg, float wheel_radius_m, float wheels_inertia_kgm2,
                                   float powerplant_inertia_kgm2, float gear_ratio)
{
    float mr2 = mass_kg * wheel_radius_m * wheel_radius_m;
    return 1.0f + wheels_inertia_kgm2 / mr2 +
           gear_ratio * gear_ratio * powerplant_inertia_kgm2 / mr2;
}

float inertia_wheel_side_kgm2(float mass_kg, float mass_factor, float wheel_radius_m)
{
    return mass_factor * mass_kg * wheel_radius_m * wheel_radius_m;
}

float inertia_motor_side_kgm2(float wheel_side_kgm2, float gear_ratio)
{
    return wheel_side_kgm2 / (gear_ratio * gear_ratio);
}
