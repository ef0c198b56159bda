/* data/hev/car.ini loader (inih): plant parameters of the small-scale HEV and the VCU calibration.
 */
#ifndef HEV_CAR_FILE_H
#define HEV_CAR_FILE_H

#include <stddef.h>

#include "sim/hev/hev_car.h"
#include "common/hev/vcu.h"

/* Starts from the defaults (hev_car_defaults, vcu_defaults keep their config), then applies the
 * file. Unknown sections/keys, non-numbers and out-of-range values give -1 with "FILE:LINE:
 * problem" in err; a bare name such as "car" means data/hev/car.ini. */
int hev_car_file_load(const char *path_or_name, hev_car_params_t *car, vcu_params_t *vcu, char *err,
                      size_t err_len);

#endif
