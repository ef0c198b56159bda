/* Ideal planetary gear set: Willis speed relation and torque ratios (see planetary.h). */
#include "common/hev/planetary.h"

core_err_t planetary_validate(const planetary_params_t *p)
{
    if (!p)
        return CORE_ERR_NULL;
    if (p->sun_teeth == 0 || p->ring_teeth <= p->sun_teeth)
        return CORE_ERR_PARAM;
    return CORE_OK;
}

float planetary_carrier_speed(const planetary_params_t *p, float sun, float ring)
{
    float zs = (float)p->sun_teeth, zr = (float)p->ring_teeth;
    return (zs * sun + zr * ring) / (zs + zr);
}

float planetary_sun_speed(const planetary_params_t *p, float carrier, float ring)
{
    float zs = (float)p->sun_teeth, zr = (float)p->ring_teeth;
    return ((zs + zr) * carrier - zr * ring) / zs;
}

float planetary_ring_speed(const planetary_params_t *p, float carrier, float sun)
{
    float zs = (float)p->sun_teeth, zr = (float)p->ring_teeth;
    return ((zs + zr) * carrier - zs * sun) / zr;
}

void planetary_torques_from_carrier(const planetary_params_t *p, float carrier_torque_nm,
                                    float *sun_torque_nm, float *ring_torque_nm)
{
    float zs = (float)p->sun_teeth, zr = (float)p->ring_teeth;
    /* T_s : T_r : T_c = Z_s : Z_r : -(Z_s + Z_r) */
    *sun_torque_nm = -carrier_torque_nm * zs / (zs + zr);
    *ring_torque_nm = -carrier_torque_nm * zr / (zs + zr);
}

float planetary_carrier_per_sun_ring_locked(const planetary_params_t *p)
{
    float zs = (float)p->sun_teeth, zr = (float)p->ring_teeth;
    return zs / (zs + zr);
}

float planetary_carrier_per_ring_sun_locked(const planetary_params_t *p)
{
    float zs = (float)p->sun_teeth, zr = (float)p->ring_teeth;
    return zr / (zs + zr);
}
