/* Fuzz target: OCV-vs-SOC measurement CSV files (host/files/hev_ocv_csv, the input of hevlab
 * ocv-fit). */
#include <math.h>

#include "host/files/hev_ocv_csv.h"
#include "tests/fuzz/fuzz_util.h"

/* Promise: a refused file gives one "FILE[:LINE]: problem" line; accepted points have SOC in
 * [0, 1] strictly increasing and voltages in (0, 1000) V. Read twice: the one column, and a named
 * column of a multi-column file. */
static void check(const char *path, const char *column)
{
    static hev_ocv_points_t pts;
    char err[512] = "";
    int rc = hev_ocv_csv_load(path, column, &pts, err, sizeof err);
    fuzz_require_one_line_error(rc, err, path);
    if (rc != 0)
        return;
    FUZZ_REQUIRE(pts.count <=
                 HEV_OCV_CSV_MAX_POINTS); /* none is allowed: ocv-fit names the count */
    for (size_t i = 0; i < pts.count; i++) {
        FUZZ_REQUIRE(pts.soc_frac[i] >= 0.0 && pts.soc_frac[i] <= 1.0);
        FUZZ_REQUIRE(i == 0 || pts.soc_frac[i] > pts.soc_frac[i - 1]);
        FUZZ_REQUIRE(isfinite(pts.voltage_v[i]) && pts.voltage_v[i] > 0.0 &&
                     pts.voltage_v[i] < 1000.0);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_scratch_file(data, size, "csv");
    check(path, NULL);
    check(path, "ovonic93_burke_v_per_cell");
    return 0;
}
