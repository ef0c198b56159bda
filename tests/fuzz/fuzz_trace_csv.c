/* Fuzz target: numeric CSV tables (host/util/trace_csv: read, column lookup, interpolation), the
 * reader of traces. */
#include <math.h>

#include "host/util/trace_csv.h"
#include "tests/fuzz/fuzz_util.h"

/* Promise: a refused file gives one "FILE[:LINE]: problem" line; an accepted table has a named
 * column for each index, finite numbers in every cell, and interpolation over a non-decreasing
 * first column stays between the values it interpolates. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    csv_table_t t;
    char err[512] = "";
    const char *path = fuzz_scratch_file(data, size, "csv");
    int rc = csv_table_read(path, &t, err, sizeof err);
    fuzz_require_one_line_error(rc, err, path);
    if (rc != 0)
        return 0;
    FUZZ_REQUIRE(t.cols >= 1 && t.rows >= 2);
    for (size_t c = 0; c < t.cols; c++) {
        int found = csv_table_column(&t, t.names[c]);
        FUZZ_REQUIRE(found >= 0 && (size_t)found <= c); /* the first column of that name */
    }
    double lo = INFINITY, hi = -INFINITY;
    int monotonic = 1;
    for (size_t r = 0; r < t.rows; r++) {
        for (size_t c = 0; c < t.cols; c++)
            FUZZ_REQUIRE(isfinite(csv_table_at(&t, r, (int)c)));
        double y = csv_table_at(&t, r, (int)(t.cols - 1));
        lo = y < lo ? y : lo;
        hi = y > hi ? y : hi;
        if (r > 0 && csv_table_at(&t, r, 0) < csv_table_at(&t, r - 1, 0))
            monotonic = 0;
    }
    if (monotonic) {
        double x0 = csv_table_at(&t, 0, 0), x1 = csv_table_at(&t, t.rows - 1, 0);
        size_t cursor = 0;
        for (int k = -1; k <= 9; k++) {
            double x = x0 + (x1 - x0) * (double)k / 8.0;
            double y = csv_table_interp(&t, 0, (int)(t.cols - 1), x, &cursor);
            if (isfinite(x1 - x0))
                FUZZ_REQUIRE(!isfinite(y) ||
                             (y >= lo - 1e-9 * fabs(lo) && y <= hi + 1e-9 * fabs(hi)));
        }
    }
    csv_table_free(&t);
    return 0;
}
