/* Fuzz target: the FASTSim importer (host/files/fastsim_vehicle over host/files/csv_reader),
 * `hevlab vehicle import fastsim FILE.csv --select N | --name TEXT`. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "host/files/fastsim_vehicle.h"
#include "host/files/vehicle_file.h"
#include "tests/fuzz/fuzz_util.h"

/* Promise: a refused database gives one "FILE[:LINE[:COLUMN]]: problem" line; an accepted row
 * writes a vehicle file that hevlab's own loader takes (whatever the row's texts hold: a name
 * with a line break cannot add a key) with the mass the importer reported. The row is picked by
 * selection 19 (the Leaf of the seed), then by the name of the seed's row. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static int out_fd = -1;
    static char out_path[64];
    if (out_fd < 0) {
#ifdef SYS_memfd_create
        out_fd = (int)syscall(SYS_memfd_create, "hevlab-fuzz-out", 0u);
#endif
        FUZZ_REQUIRE(out_fd >= 0);
        snprintf(out_path, sizeof out_path, "/proc/self/fd/%d", out_fd);
    }
    const char *path = fuzz_scratch_file(data, size, "csv");
    const fastsim_pick_t picks[] = {{false, 19, NULL}, {true, 0, "2016 Leaf 24 kWh"}};
    for (size_t k = 0; k < sizeof picks / sizeof picks[0]; k++) {
        FUZZ_REQUIRE(ftruncate(out_fd, 0) == 0);
        FILE *out = fopen(out_path, "w");
        FUZZ_REQUIRE(out != NULL);
        fastsim_import_info_t info;
        char err[1024] = "";
        int rc = fastsim_vehicle_import(path, &picks[k], out, &info, err, sizeof err);
        FUZZ_REQUIRE(fclose(out) == 0);
        fuzz_require_one_line_error(rc, err, path);
        if (rc != 0)
            continue;
        static vehicle_params_t v;
        err[0] = '\0';
        int lrc = vehicle_load(out_path, &v, err, sizeof err);
        if (lrc != 0)
            fprintf(stderr, "the imported file is refused: %s\n", err);
        FUZZ_REQUIRE(lrc == 0);
        FUZZ_REQUIRE(isfinite(v.mass_kg) && v.mass_kg > 0.0f);
        FUZZ_REQUIRE(fabs((double)v.mass_kg - info.mass_kg) <= 1e-3 * info.mass_kg + 1e-3);
    }
    return 0;
}
