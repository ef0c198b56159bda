/* Fuzz target: Intel HEX images (sim/avr/uno_boot_hex), hevlab uno sim --boot FILE and the
 * images it is flashed with. */
#include <string.h>

#include "sim/avr/uno_boot_hex.h"
#include "tests/fuzz/fuzz_util.h"

#define FUZZ_HEX_MEM 32768u /* the Uno's flash */

/* Promise: a refused image gives one "FILE:LINE: what" line; an accepted one wrote some data
 * and only inside the flash and its span (lo < hi <= 32 KB; the erased 0xFF stays outside it),
 * and reading it again gives the same flash and span. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static uint8_t mem[FUZZ_HEX_MEM], again[FUZZ_HEX_MEM];
    memset(mem, 0xFF, sizeof mem);
    uno_hex_span_t span = {0, 0, 0};
    char err[512] = "";
    const char *path = fuzz_scratch_file(data, size, "hex");
    int rc = uno_hex_read(path, mem, FUZZ_HEX_MEM, &span, err, sizeof err);
    fuzz_require_one_line_error(rc, err, path);
    if (rc != 0)
        return 0;
    FUZZ_REQUIRE(span.bytes > 0 && span.lo < span.hi && span.hi <= FUZZ_HEX_MEM);
    for (uint32_t a = 0; a < FUZZ_HEX_MEM; a++)
        FUZZ_REQUIRE((a >= span.lo && a < span.hi) || mem[a] == 0xFF);
    memset(again, 0xFF, sizeof again);
    uno_hex_span_t span2 = {0, 0, 0};
    FUZZ_REQUIRE(uno_hex_read(path, again, FUZZ_HEX_MEM, &span2, err, sizeof err) == 0);
    FUZZ_REQUIRE(!memcmp(mem, again, sizeof mem) && span2.lo == span.lo && span2.hi == span.hi &&
                 span2.bytes == span.bytes);
    return 0;
}
