/* Road load (SPEC 2.1): rolling, aerodynamic and grade forces with a well-defined zero-speed band.
 */
#include "common/vehicle/road_load.h"

#include <math.h>

#include "common/base/units.h"

core_err_t road_load_validate(const road_load_params_t *p)
{
    if (!p)
        return CORE_ERR_NULL;
    if (!(p->mass_kg > 0.0f) || !(p->gravity_mps2 > 0.0f) || !(p->zero_speed_band_mps > 0.0f))
        return CORE_ERR_PARAM;
    if (p->model == ROAD_LOAD_PHYSICAL) {
        if (!(p->rolling_coeff >= 0.0f) || !(p->air_density_kgpm3 >= 0.0f) ||
            !(p->drag_area_m2 >= 0.0f))
            return CORE_ERR_PARAM;
    } else if (p->model == ROAD_LOAD_COASTDOWN) {
        if (!(p->coast_a_n >= 0.0f) || !(p->coast_b_nspm >= 0.0f) || !(p->coast_c_ns2pm2 >= 0.0f))
            return CORE_ERR_PARAM;
    } else {
        return CORE_ERR_PARAM;
    }
    return CORE_OK;
}

/* Signed ramp: v/band inside the band, sign(v) outside. Continuous, odd, 0 at rest. */
static float motion_sign(float speed_mps, float band_mps)
{
    float s = speed_mps / band_mps;
    if (s > 1.0f)
        return 1.0f;
    if (s < -1.0f)
        return -1.0f;
    return s;
}

static void forces_into(const road_load_params_t *p, float speed_mps, float sin_grade,
                        float cos_grade, float headwind_mps, road_load_forces_t *f)
{
    float dir = motion_sign(speed_mps, p->zero_speed_band_mps);
    float weight_n = p->mass_kg * p->gravity_mps2;
    if (p->model == ROAD_LOAD_COASTDOWN) {
        /* A and B act like rolling (motion-dependent); C is aerodynamic on air-relative speed. */
        float air_mps = speed_mps + headwind_mps;
        f->rolling_n = dir * p->coast_a_n * cos_grade + p->coast_b_nspm * speed_mps;
        f->aero_n = p->coast_c_ns2pm2 * air_mps * absf(air_mps);
    } else {
        float air_mps = speed_mps + headwind_mps;
        f->rolling_n = dir * weight_n * p->rolling_coeff * cos_grade;
        f->aero_n = 0.5f * p->air_density_kgpm3 * p->drag_area_m2 * air_mps * absf(air_mps);
    }
    f->grade_n = weight_n * sin_grade;
    f->total_n = f->rolling_n + f->aero_n + f->grade_n;
}

road_load_forces_t road_load_forces(const road_load_params_t *p, float speed_mps, float grade_rad,
                                    float headwind_mps)
{
    road_load_forces_t f;
    forces_into(p, speed_mps, sinf(grade_rad), cosf(grade_rad), headwind_mps, &f);
    return f;
}

road_load_forces_t road_load_forces_sc(const road_load_params_t *p, float speed_mps,
                                       float sin_grade, float cos_grade, float headwind_mps)
{
    road_load_forces_t f;
    forces_into(p, speed_mps, sin_grade, cos_grade, headwind_mps, &f);
    return f;
}

float road_load_force_n(const road_load_params_t *p, float speed_mps, float sin_grade,
                        float cos_grade, float headwind_mps)
{
    road_load_forces_t f;
    forces_into(p, speed_mps, sin_grade, cos_grade, headwind_mps, &f);
    return f.total_n;
}
