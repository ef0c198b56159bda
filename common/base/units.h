/* Unit conversions and physical constants used across hevlab (names say both ends). */
#ifndef UNITS_H
#define UNITS_H

#define UNITS_GRAVITY_MPS2 9.81f
#define UNITS_PI_F 3.14159265358979f
#define UNITS_MPS_PER_MPH 0.44704f /* exact by definition of the mile */
#define UNITS_MPS_PER_KMH (1.0f / 3.6f)
#define UNITS_J_PER_WH 3600.0f

static inline float radps_from_rpm(float speed_rpm)
{
    return speed_rpm * (2.0f * UNITS_PI_F / 60.0f);
}
static inline float rpm_from_radps(float omega_radps)
{
    return omega_radps * (60.0f / (2.0f * UNITS_PI_F));
}
static inline float mps_from_mph(float speed_mph)
{
    return speed_mph * UNITS_MPS_PER_MPH;
}
static inline float mph_from_mps(float speed_mps)
{
    return speed_mps / UNITS_MPS_PER_MPH;
}
static inline float mps_from_kmh(float speed_kmh)
{
    return speed_kmh * UNITS_MPS_PER_KMH;
}
static inline float kmh_from_mps(float speed_mps)
{
    return speed_mps * 3.6f;
}
static inline float absf(float x)
{
    return x < 0.0f ? -x : x;
}
static inline float clampf(float x, float lo, float hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

#endif
