/* Fuzz target: driver-mode dial traces (host/files/hev_dial_file, hevlab hev sim --dial). */
#include <math.h>

#include "host/files/hev_dial_file.h"
#include "tests/fuzz/fuzz_util.h"

/* Promise: a refused file gives one "FILE[:LINE]: problem" line; an accepted trace starts at 0,
 * has strictly increasing times and dial fractions in [0, 1] wherever it is sampled. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    hev_dial_t d;
    char err[512] = "";
    const char *path = fuzz_scratch_file(data, size, "csv");
    int rc = hev_dial_load(path, &d, err, sizeof err);
    fuzz_require_one_line_error(rc, err, path);
    if (rc != 0)
        return 0;
    FUZZ_REQUIRE(d.count >= 1);
    for (uint32_t i = 0; i < d.count; i++) {
        FUZZ_REQUIRE(isfinite(d.time_s[i]) && (i == 0 || d.time_s[i] > d.time_s[i - 1]));
        FUZZ_REQUIRE(d.dial_frac[i] >= 0.0f && d.dial_frac[i] <= 1.0f);
    }
    float dur = drive_cycle_duration_s(&d.trace);
    for (int k = 0; k <= 8; k++) {
        float v = drive_cycle_speed_mps(&d.trace, dur * (float)k / 8.0f);
        FUZZ_REQUIRE(v >= 0.0f && v <= 1.0f);
    }
    hev_dial_free(&d);
    return 0;
}
