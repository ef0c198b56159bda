/* Fuzz target: the drive-cycle reader of the firmware's build tool cycle_pack
 * (firmware/tools/cycle_pack_read), which makes the VCU's flash table from a CSV file. */
#include "common/vehicle/cycle_code.h"
#include "firmware/tools/cycle_pack_read.h"
#include "tests/fuzz/fuzz_util.h"

/* Promise: a refused file gives one "FILE[:LINE]: problem" line; an accepted one has 2 to
 * PACK_MAX_SAMPLES samples, each within the code's 0..CYCLE_CODE_VALUE_MAX (0.1 mph), and the
 * code packs them or says which second difference it cannot take. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static uint16_t v[PACK_MAX_SAMPLES];
    static uint8_t code[CYCLE_CODE_MAX_BYTES(PACK_MAX_SAMPLES)];
    char err[512] = "";
    uint16_t n = 0;
    const char *path = fuzz_scratch_file(data, size, "csv");
    int rc = cycle_pack_read(path, v, &n, err, sizeof err);
    fuzz_require_one_line_error(rc, err, path);
    if (rc != 0)
        return 0;
    FUZZ_REQUIRE(n >= 2 && n <= PACK_MAX_SAMPLES);
    for (uint16_t i = 0; i < n; i++)
        FUZZ_REQUIRE(v[i] <= CYCLE_CODE_VALUE_MAX);
    size_t len = 0;
    uint16_t bad = 0;
    core_err_t e = cycle_code_encode(v, n, code, sizeof code, &len, &bad);
    FUZZ_REQUIRE(e == CORE_OK || (e == CORE_ERR_RANGE && bad < n));
    if (e == CORE_OK) {
        cycle_code_t c;
        cycle_code_init(&c, code, n);
        for (uint16_t i = 0; i < n; i++)
            FUZZ_REQUIRE(cycle_code_sample(&c, i) == v[i]);
    }
    return 0;
}
