/* Fuzz target: drive-cycle files (host/files/cycle_file, in memory through cycle_parse) and the
 * statistics of what they give. */
#include <math.h>

#include "common/vehicle/cycle_stats.h"
#include "host/files/cycle_file.h"
#include "tests/fuzz/fuzz_util.h"

/* Promise: a refused file gives one "FILE[:LINE]: problem" line; an accepted one is a cycle the
 * core can use: at least 2 samples, times strictly increasing within +-1e6 s, speeds in
 * [0, 200] m/s, finite interpolation and statistics. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    cycle_data_t c;
    char err[512] = "";
    int rc = cycle_parse("fuzz.csv", (const char *)data, size, &c, err, sizeof err);
    fuzz_require_one_line_error(rc, err, "fuzz.csv");
    if (rc != 0) {
        FUZZ_REQUIRE(c.time_s == NULL && c.speed_mps == NULL);
        return 0;
    }
    FUZZ_REQUIRE(c.count >= 2);
    for (uint32_t i = 0; i < c.count; i++) {
        FUZZ_REQUIRE(isfinite(c.time_s[i]) && fabsf(c.time_s[i]) <= 1e6f);
        FUZZ_REQUIRE(c.speed_mps[i] >= 0.0f && c.speed_mps[i] <= 200.0f);
        FUZZ_REQUIRE(i == 0 || c.time_s[i] > c.time_s[i - 1]);
    }
    float d = drive_cycle_duration_s(&c.cycle);
    FUZZ_REQUIRE(isfinite(d) && d > 0.0f);
    for (int k = 0; k <= 8; k++) {
        float t = d * (float)k / 8.0f;
        float v = drive_cycle_speed_mps(&c.cycle, t);
        FUZZ_REQUIRE(isfinite(v) && v >= 0.0f && v <= 200.0f);
        FUZZ_REQUIRE(isfinite(drive_cycle_accel_mps2(&c.cycle, t)));
    }
    cycle_stats_t s = cycle_stats_compute(&c.cycle);
    FUZZ_REQUIRE(s.samples == c.count);
    FUZZ_REQUIRE(isfinite(s.distance_m) && s.distance_m >= 0.0f);
    FUZZ_REQUIRE(isfinite(s.mean_speed_mps) && isfinite(s.max_accel_mps2));
    FUZZ_REQUIRE(s.idle_fraction >= 0.0f && s.idle_fraction <= 1.0f);
    cycle_free(&c);
    return 0;
}
