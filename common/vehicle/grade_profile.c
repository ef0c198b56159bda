/* Road grade vs distance: linear interpolation between points, held beyond the ends. */
#include "common/vehicle/grade_profile.h"

core_err_t grade_profile_validate(const grade_profile_t *g)
{
    if (!g)
        return CORE_ERR_NULL;
    if (g->count == 0)
        return CORE_OK;
    if (!g->distance_m || !g->grade_rad)
        return CORE_ERR_NULL;
    for (uint32_t i = 0; i < g->count; i++) {
        if (!(g->grade_rad[i] > -0.5f && g->grade_rad[i] < 0.5f)) /* |alpha| < ~29 degrees */
            return CORE_ERR_RANGE;
        if (i > 0 && !(g->distance_m[i] > g->distance_m[i - 1]))
            return CORE_ERR_ORDER;
    }
    return CORE_OK;
}

float grade_profile_rad(const grade_profile_t *g, float distance_m)
{
    if (!g || g->count == 0)
        return 0.0f;
    if (distance_m <= g->distance_m[0])
        return g->grade_rad[0];
    uint32_t last = g->count - 1;
    if (distance_m >= g->distance_m[last])
        return g->grade_rad[last];
    uint32_t lo = 0, hi = last;
    while (hi - lo > 1) {
        uint32_t mid = lo + (hi - lo) / 2;
        if (g->distance_m[mid] <= distance_m)
            lo = mid;
        else
            hi = mid;
    }
    float f = (distance_m - g->distance_m[lo]) / (g->distance_m[hi] - g->distance_m[lo]);
    return g->grade_rad[lo] + (g->grade_rad[hi] - g->grade_rad[lo]) * f;
}
