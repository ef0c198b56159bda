/* Fuzz target: the drive-cycle trace code (common/vehicle/cycle_code), the UDDS in the VCU's
 * flash that the FIL replay decodes from vcu.elf (sim/avr/fil_conform.c). */
#include <stdlib.h>
#include <string.h>

#include "common/vehicle/cycle_code.h"
#include "tests/fuzz/fuzz_util.h"

#define FUZZ_CODE_SAMPLES_MAX 4096u
#define FUZZ_CODE_READS 32u /* random reads an input makes */

/* Input: two bytes of sample count (1..4096), then the code. Promise, with the code padded by
 * zero bytes to its worst-case length as fil_conform pads it: decoding never reads past that; a
 * cursor read in any order (the input's own bytes pick the samples, with cycle_code_ahead()
 * between reads) returns what the forward decode gave; and samples that a cycle may hold encode
 * back to a code that decodes to the same samples. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 2)
        return 0;
    uint16_t n = (uint16_t)(1u + (unsigned)(data[0] | data[1] << 8) % FUZZ_CODE_SAMPLES_MAX);
    size_t cap = CYCLE_CODE_MAX_BYTES(n);
    size_t len = size - 2 < cap ? size - 2 : cap;
    uint8_t *code = calloc(1, cap), *again = calloc(1, cap);
    uint16_t *v = calloc(n, sizeof *v);
    FUZZ_REQUIRE(code && again && v);
    memcpy(code, data + 2, len);
    cycle_code_t c;
    cycle_code_init(&c, code, n);
    for (uint16_t i = 0; i < n; i++)
        v[i] = cycle_code_sample(&c, i);
    FUZZ_REQUIRE(c.next <= code + cap);
    cycle_code_t r;
    cycle_code_init(&r, code, n);
    for (size_t k = 2; k < size && k < 2 + FUZZ_CODE_READS; k++) { /* each may decode n */
        uint16_t i = (uint16_t)((data[k] | (k + 1 < size ? data[k + 1] << 8 : 0)) % (n + 1u));
        uint16_t want = v[i < n ? i : n - 1u]; /* past the end: the last sample */
        FUZZ_REQUIRE(cycle_code_sample(&r, i) == want);
        cycle_code_ahead(&r);
        FUZZ_REQUIRE(r.next <= code + cap);
    }
    size_t out_len = 0;
    uint16_t bad = 0;
    if (n >= 2 && cycle_code_encode(v, n, again, cap, &out_len, &bad) == CORE_OK) {
        FUZZ_REQUIRE(out_len <= cap);
        cycle_code_init(&r, again, n);
        for (uint16_t i = 0; i < n; i++)
            FUZZ_REQUIRE(cycle_code_sample(&r, i) == v[i]);
    }
    free(code);
    free(again);
    free(v);
    return 0;
}
