/* Fuzz target: replay traces of driver mode (host/bench/driver_replay over host/util/trace_csv),
 * bench sim --driver replay. */
#include <math.h>

#include "host/bench/driver_replay.h"
#include "tests/fuzz/fuzz_util.h"

/* Promise: a refused trace gives one "FILE[:LINE]: problem" line; an accepted one gives a
 * finite demand within +-1e6 N m at every instant, before, inside and after the trace. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    driver_replay_t d;
    char err[512] = "";
    const char *path = fuzz_scratch_file(data, size, "csv");
    int rc = driver_replay_load(&d, path, "dm_torque_nm", err, sizeof err);
    fuzz_require_one_line_error(rc, err, path);
    if (rc != 0)
        return 0;
    driver_if_t drv;
    driver_replay_bind(&d, &drv);
    double t_end = csv_table_at(&d.table, d.table.rows - 1, d.col_t);
    for (int k = -1; k <= 20; k++) {
        float t = (float)(t_end * (double)k / 16.0);
        if (!isfinite(t))
            continue;
        float nm = drv.demand_nm(drv.ctx, t, 0.01f, 0.0f);
        FUZZ_REQUIRE(isfinite(nm) && fabsf(nm) <= 1e6f);
    }
    driver_replay_free(&d);
    return 0;
}
