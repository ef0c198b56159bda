/* Road grade as a function of distance travelled (piecewise linear, held beyond the ends). */
#ifndef GRADE_PROFILE_H
#define GRADE_PROFILE_H

#include <stdint.h>

#include "common/base/core_error.h"

typedef struct {
    const float *distance_m; /* strictly increasing; NULL or count 0 = flat road */
    const float *grade_rad;  /* road slope alpha at each distance, positive uphill */
    uint32_t count;
} grade_profile_t;

core_err_t grade_profile_validate(const grade_profile_t *g);
float grade_profile_rad(const grade_profile_t *g, float distance_m);

#endif
