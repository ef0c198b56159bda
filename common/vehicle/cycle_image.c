/* The EEPROM image of a drive cycle (see cycle_image.h). */
#include "common/vehicle/cycle_image.h"

#include "common/base/crc.h"
#include "common/link/msg_wire.h"
#include "common/vehicle/cycle_code.h"

uint16_t cycle_image_crc(const uint8_t *hdr, const uint8_t *code, uint16_t code_bytes)
{
    uint16_t crc = crc16(hdr, CYCLE_IMAGE_AT_CRC);
    for (uint16_t i = 0; i < code_bytes; i++)
        crc = crc16_update(crc, code[i]);
    return crc;
}

core_err_t cycle_image_build(const uint16_t *v, uint16_t n, uint8_t *out, size_t cap, size_t *len,
                             uint16_t *bad)
{
    if (!v || !out || !len || !bad)
        return CORE_ERR_NULL;
    if (cap < CYCLE_IMAGE_HEADER_BYTES)
        return CORE_ERR_OVERFLOW;
    if (n >= CYCLE_CODE_NONE)
        return CORE_ERR_RANGE;
    size_t code_len = 0;
    core_err_t e = cycle_code_encode(v, n, out + CYCLE_IMAGE_HEADER_BYTES,
                                     cap - CYCLE_IMAGE_HEADER_BYTES, &code_len, bad);
    if (e != CORE_OK)
        return e;
    uint16_t max = 0;
    for (uint16_t i = 0; i < n; i++)
        max = v[i] > max ? v[i] : max;
    if (max == 0)
        return CORE_ERR_PARAM;
    wire_put_u16(out + CYCLE_IMAGE_AT_SAMPLES, n);
    wire_put_u16(out + CYCLE_IMAGE_AT_MAX_RAW, max);
    wire_put_u16(out + CYCLE_IMAGE_AT_CODE_BYTES, (uint16_t)code_len);
    wire_put_u16(out + CYCLE_IMAGE_AT_CRC,
                 cycle_image_crc(out, out + CYCLE_IMAGE_HEADER_BYTES, (uint16_t)code_len));
    *len = CYCLE_IMAGE_HEADER_BYTES + code_len;
    return CORE_OK;
}

core_err_t cycle_image_header_read(const uint8_t *hdr, size_t cap, cycle_image_header_t *h)
{
    if (!hdr || !h)
        return CORE_ERR_NULL;
    h->samples = wire_get_u16(hdr + CYCLE_IMAGE_AT_SAMPLES);
    h->max_raw = wire_get_u16(hdr + CYCLE_IMAGE_AT_MAX_RAW);
    h->code_bytes = wire_get_u16(hdr + CYCLE_IMAGE_AT_CODE_BYTES);
    h->crc = wire_get_u16(hdr + CYCLE_IMAGE_AT_CRC);
    /* every sample takes 3 bits at least and 15 at most (cycle_code.h) */
    if (h->samples < 2u || h->samples >= CYCLE_CODE_NONE || h->max_raw == 0u ||
        h->max_raw > CYCLE_CODE_VALUE_MAX ||
        h->code_bytes < ((uint32_t)h->samples * 3u + 7u) / 8u ||
        h->code_bytes > CYCLE_CODE_MAX_BYTES(h->samples) ||
        (size_t)h->code_bytes + CYCLE_IMAGE_HEADER_BYTES > cap)
        return CORE_ERR_RANGE;
    return CORE_OK;
}
