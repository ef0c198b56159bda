/* Fuzz target: the [hil] section of a bench file (host/files/hil_limits_file, hevlab bench run's
 * safety limits). */
#include <math.h>

#include "host/files/hil_limits_file.h"
#include "tests/fuzz/fuzz_util.h"

/* Promise: a refused file gives one "FILE[:LINE]: problem" line and leaves the limits untouched;
 * accepted limits are each inside their documented range (docs/hil.md), keys not given at their
 * defaults. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    hil_limits_t l, mark;
    memset(&mark, 0x5a, sizeof mark);
    l = mark;
    char err[512] = "";
    const char *path = fuzz_scratch_file(data, size, "ini");
    int rc = hil_limits_load(path, &l, err, sizeof err);
    fuzz_require_one_line_error(rc, err, path);
    if (rc != 0) {
        FUZZ_REQUIRE(memcmp(&l, &mark, sizeof l) == 0);
        return 0;
    }
    FUZZ_REQUIRE(isfinite(l.dm_torque_rate_nmps) && l.dm_torque_rate_nmps >= 0.0 &&
                 l.dm_torque_rate_nmps <= 1e7);
    FUZZ_REQUIRE(isfinite(l.dyno_torque_rate_nmps) && l.dyno_torque_rate_nmps >= 0.0 &&
                 l.dyno_torque_rate_nmps <= 1e7);
    FUZZ_REQUIRE(l.torque_trip_margin_pct >= 0.0 && l.torque_trip_margin_pct <= 100.0);
    FUZZ_REQUIRE(l.speed_trip_margin_pct >= 0.0 && l.speed_trip_margin_pct <= 100.0);
    FUZZ_REQUIRE(l.tpdo_timeout_syncs >= 1 && l.tpdo_timeout_syncs <= 10);
    FUZZ_REQUIRE(l.sync_window_pct >= 10.0 && l.sync_window_pct <= 90.0);
    FUZZ_REQUIRE(l.trace_miss_max <= 1000000000u);
    return 0;
}
