/* Vehicle/bench parameter files (INI, parsed with inih): docs/parameters.md lists every key. */
#ifndef VEHICLE_FILE_H
#define VEHICLE_FILE_H

#include <stddef.h>

#include "common/vehicle/vehicle.h"

/* Loads defaults, then the file; unknown sections/keys, non-numbers, out-of-range values and a
 * failing vehicle_finalize() give -1 with "FILE:LINE: problem" in err. A bare name such as
 * "bench_a" is looked up in data/vehicles/NAME.ini. */
int vehicle_load(const char *path_or_name, vehicle_params_t *out, char *err, size_t err_len);

#endif
