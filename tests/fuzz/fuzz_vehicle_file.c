/* Fuzz target: vehicle/bench INI files (host/files/vehicle_file, then host/files/plant_file on the
 * same file, as bench sim reads it). */
#include <math.h>

#include "host/files/plant_file.h"
#include "host/files/vehicle_file.h"
#include "tests/fuzz/fuzz_util.h"

/* Promise: a refused file gives one "FILE[:LINE]: problem" line; an accepted vehicle has a
 * positive finite mass. Through a scratch file: the loaders take a path (inih reads a FILE). */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static vehicle_params_t v;
    static bench_plant_params_t p;
    char err[512] = "";
    const char *path = fuzz_scratch_file(data, size, "ini");
    int rc = vehicle_load(path, &v, err, sizeof err);
    fuzz_require_one_line_error(rc, err, path);
    if (rc != 0)
        return 0;
    FUZZ_REQUIRE(isfinite(v.mass_kg) && v.mass_kg > 0.0f);
    err[0] = '\0';
    rc = plant_file_load(path, &v, &p, err, sizeof err);
    fuzz_require_one_line_error(rc, err, path);
    return 0;
}
