/* Simulated-plant sections of a bench file ([pmsm] [dcm] [shaft] [inverter] [dc_source] [solver]).
 */
#ifndef PLANT_FILE_H
#define PLANT_FILE_H

#include <stddef.h>

#include "sim/bench/bench_plant.h"
#include "common/vehicle/vehicle.h"

/* Project defaults, then the vehicle's bench numbers (rotor inertias, viscous friction), then
 * the plant sections of the file (other sections are the vehicle loader's and are skipped);
 * speed loops are tuned last for the bench's total inertia. A bare name such as "bench_a" is
 * data/vehicles/NAME.ini. Returns 0, or -1 with "FILE:LINE: problem" in err. Keys: see
 * docs/bench-sim.md. */
int plant_file_load(const char *path_or_name, const vehicle_params_t *v, bench_plant_params_t *out,
                    char *err, size_t err_len);

/* The sections this loader reads (NULL-terminated); the vehicle loader skips them. */
extern const char *const plant_file_sections[];

/* Only the vehicle -> plant step (no file): inertias split DM + coupling/2 | dyno + coupling/2
 * (a total-only rotor inertia is split in the default proportions 0.016 : 0.019 : 0.003). */
int plant_params_from_vehicle(bench_plant_params_t *p, const vehicle_params_t *v, char *err,
                              size_t err_len);

#endif
