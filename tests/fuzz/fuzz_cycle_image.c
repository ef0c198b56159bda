/* Fuzz target: the VCU's EEPROM drive-cycle image (common/vehicle/cycle_image), whose header the
 * firmware and the FIL replay (sim/avr/fil_conform.c) read and whose CRC they check. */
#include <stdlib.h>
#include <string.h>

#include "common/link/msg_serial.h"
#include "common/link/msg_wire.h"
#include "common/vehicle/cycle_code.h"
#include "common/vehicle/cycle_image.h"
#include "tests/fuzz/fuzz_util.h"

#define FUZZ_AREA_BYTES MSG_CYCLE_AREA_BYTES

/* Input: an EEPROM cycle area (at most FUZZ_AREA_BYTES). Promises: the header reader reads only
 * its 8 bytes and accepts only fields in range whose code fits the area; an accepted image's code,
 * padded with zero bytes to its worst-case length as the replay pads it, decodes without reading
 * past that; and the samples it decodes to (when a cycle may hold them) build an image that reads
 * back with the same header fields, a right CRC and the same samples. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < CYCLE_IMAGE_HEADER_BYTES || size > FUZZ_AREA_BYTES)
        return 0;
    uint8_t *hdr = malloc(CYCLE_IMAGE_HEADER_BYTES); /* exactly the header: no read beyond */
    FUZZ_REQUIRE(hdr != NULL);
    memcpy(hdr, data, CYCLE_IMAGE_HEADER_BYTES);
    cycle_image_header_t h;
    core_err_t e = cycle_image_header_read(hdr, size, &h);
    free(hdr);
    if (e != CORE_OK) {
        FUZZ_REQUIRE(e == CORE_ERR_RANGE);
        return 0;
    }
    FUZZ_REQUIRE(h.samples >= 2 && h.samples < CYCLE_CODE_NONE && h.max_raw >= 1 &&
                 h.max_raw <= CYCLE_CODE_VALUE_MAX &&
                 (size_t)h.code_bytes + CYCLE_IMAGE_HEADER_BYTES <= size);
    size_t cap = CYCLE_CODE_MAX_BYTES(h.samples);
    uint8_t *code = calloc(1, cap);
    uint16_t *v = calloc(h.samples, sizeof *v);
    FUZZ_REQUIRE(code && v);
    memcpy(code, data + CYCLE_IMAGE_HEADER_BYTES, h.code_bytes);
    (void)cycle_image_crc(data, code, h.code_bytes);
    cycle_code_t c;
    cycle_code_init(&c, code, h.samples);
    for (uint16_t i = 0; i < h.samples; i++)
        v[i] = cycle_code_sample(&c, i);
    FUZZ_REQUIRE(c.next <= code + cap);
    uint8_t *img = malloc(CYCLE_IMAGE_HEADER_BYTES + cap);
    FUZZ_REQUIRE(img != NULL);
    size_t len = 0;
    uint16_t bad = 0;
    if (cycle_image_build(v, h.samples, img, CYCLE_IMAGE_HEADER_BYTES + cap, &len, &bad) ==
        CORE_OK) {
        cycle_image_header_t g;
        FUZZ_REQUIRE(cycle_image_header_read(img, len, &g) == CORE_OK);
        FUZZ_REQUIRE(g.samples == h.samples && g.code_bytes + CYCLE_IMAGE_HEADER_BYTES == len);
        FUZZ_REQUIRE(g.crc == cycle_image_crc(img, img + CYCLE_IMAGE_HEADER_BYTES, g.code_bytes));
        cycle_code_init(&c, img + CYCLE_IMAGE_HEADER_BYTES, g.samples);
        uint16_t max = 0;
        for (uint16_t i = 0; i < g.samples; i++) {
            FUZZ_REQUIRE(cycle_code_sample(&c, i) == v[i]);
            max = v[i] > max ? v[i] : max;
        }
        FUZZ_REQUIRE(g.max_raw == max);
    }
    free(img);
    free(code);
    free(v);
    return 0;
}
