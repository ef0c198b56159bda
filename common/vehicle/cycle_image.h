/* A drive cycle as the VCU keeps it in its EEPROM (loaded over the serial link, MSG_CYCLE_WRITE):
 * an 8-byte header, then the cycle_code of its whole 0.1 mph samples at 1 Hz. The host builds the
 * image; the firmware checks the header's CRC over header and code before it runs the cycle. */
#ifndef CYCLE_IMAGE_H
#define CYCLE_IMAGE_H

#include <stddef.h>
#include <stdint.h>

#include "common/base/core_error.h"

/* Header, little-endian: samples u16, max_raw u16 (the largest sample), code_bytes u16, then the
 * CRC-16 (common/base/crc.h) of the six bytes before it and the code_bytes bytes of code after. */
#define CYCLE_IMAGE_HEADER_BYTES 8u
#define CYCLE_IMAGE_AT_SAMPLES 0u
#define CYCLE_IMAGE_AT_MAX_RAW 2u
#define CYCLE_IMAGE_AT_CODE_BYTES 4u
#define CYCLE_IMAGE_AT_CRC 6u
#define CYCLE_IMAGE_MPS_PER_RAW 0.044704 /* a sample's unit: 0.1 mph */

typedef struct {
    uint16_t samples;    /* 2 .. CYCLE_CODE_NONE - 1 */
    uint16_t max_raw;    /* 1 .. CYCLE_CODE_VALUE_MAX: the VCU scales its reference by it */
    uint16_t code_bytes; /* after the header */
    uint16_t crc;
} cycle_image_header_t;

/* The image of samples v[0..n) (each in 0.1 mph, 0 .. CYCLE_CODE_VALUE_MAX) in out[0..cap); *len =
 * header + code bytes. Errors as cycle_code_encode() (CORE_ERR_RANGE with *bad = the first sample
 * out of range, CORE_ERR_OVERFLOW when the image does not fit cap); CORE_ERR_PARAM for all-zero
 * samples (no maximum to scale by). */
core_err_t cycle_image_build(const uint16_t *v, uint16_t n, uint8_t *out, size_t cap, size_t *len,
                             uint16_t *bad);
/* The header of hdr (CYCLE_IMAGE_HEADER_BYTES) if its fields are in range and the code fits in an
 * area of cap bytes (header included): CORE_OK, else CORE_ERR_RANGE. The CRC is not checked here
 * (the caller runs cycle_image_crc() over what it stores). */
core_err_t cycle_image_header_read(const uint8_t *hdr, size_t cap, cycle_image_header_t *h);
/* The CRC of an image: of its header's first six bytes and its code (code_bytes of them). */
uint16_t cycle_image_crc(const uint8_t *hdr, const uint8_t *code, uint16_t code_bytes);

#endif
