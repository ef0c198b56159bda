/* Fuzz target: motor efficiency maps (host/files/motor_map_csv, a vehicle file's
 * motor.efficiency_map). */
#include <math.h>

#include "host/files/motor_map_csv.h"
#include "tests/fuzz/fuzz_util.h"

/* Promise: a refused file gives one "FILE[:LINE:COLUMN]: problem" line and leaves no map; an
 * accepted map passes motor_map_validate (2..24 strictly increasing speeds >= 0 and torques,
 * efficiencies in (0, 1]) and its lookup stays in (0, 1] everywhere, inside and beyond the grid. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    motor_map_t m;
    char err[512] = "";
    const char *path = fuzz_scratch_file(data, size, "csv");
    int rc = motor_map_csv_load(path, &m, err, sizeof err);
    fuzz_require_one_line_error(rc, err, path);
    if (rc != 0) {
        FUZZ_REQUIRE(m.speed_count == 0 && m.torque_count == 0);
        return 0;
    }
    FUZZ_REQUIRE(motor_map_validate(&m) == CORE_OK);
    float w_hi = m.speed_radps[m.speed_count - 1], t_lo = m.torque_nm[0],
          t_hi = m.torque_nm[m.torque_count - 1];
    for (int i = -1; i <= 9; i++)
        for (int j = -1; j <= 9; j++) {
            float w = w_hi * (float)i / 8.0f;
            float t = t_lo + (t_hi - t_lo) * (float)j / 8.0f;
            float e = motor_map_eff(&m, w, t);
            FUZZ_REQUIRE(isfinite(e) && e > 0.0f && e <= 1.0f);
        }
    return 0;
}
