/* VCU firmware: the drive cycle in the EEPROM (see cycle_nv.h). */
#include "firmware/vcu/cycle_nv.h"

#include <stdint.h>

#include "firmware/vcu/app.h"
#include "boards/hal_nv.h"
#include "common/base/crc.h"
#include "common/link/msg_wire.h"
#include "common/vehicle/cycle_image.h"

#define CYCLE_NV_CODE_ADDR (FW_NV_CYCLE_ADDR + CYCLE_IMAGE_HEADER_BYTES)

/* common/vehicle/cycle_code's byte source (CYCLE_CODE_EXTERNAL_READ): the code's "pointers" are
 * EEPROM addresses. */
uint8_t cycle_code_read_u8(const uint8_t *p)
{
    return hal_nv_read_u8((uint16_t)(uintptr_t)p);
}

/* Sample i in 0.1 mph: the cursor decodes forward (the step reads one sample a second, ahead). */
static uint16_t read_code_raw(void *ctx, uint32_t index)
{
    return cycle_code_sample((cycle_code_t *)ctx, (uint16_t)index);
}

core_err_t cycle_nv_table(vcu_ref_table_t *t, cycle_code_t *cursor, uint16_t max_mmps)
{
    /* the header as common/vehicle/cycle_image.h has it: whole when its CRC is right (what the
     * host's cycle_image_build() wrote, so its fields are in range) and its code fits the area */
    uint8_t hdr[CYCLE_IMAGE_HEADER_BYTES];
    hal_nv_read(FW_NV_CYCLE_ADDR, hdr, sizeof hdr);
    uint16_t samples = wire_get_u16(hdr + CYCLE_IMAGE_AT_SAMPLES);
    uint16_t max_raw = wire_get_u16(hdr + CYCLE_IMAGE_AT_MAX_RAW);
    uint16_t code_bytes = wire_get_u16(hdr + CYCLE_IMAGE_AT_CODE_BYTES);
    core_err_t e = CORE_ERR_RANGE;
    if (code_bytes <= FW_NV_CYCLE_BYTES - CYCLE_IMAGE_HEADER_BYTES) {
        uint16_t crc = crc16(hdr, CYCLE_IMAGE_AT_CRC); /* cycle_image_crc() over the EEPROM */
        for (uint16_t i = 0; i < code_bytes; i++)
            crc = crc16_update(crc, hal_nv_read_u8(CYCLE_NV_CODE_ADDR + i));
        if (crc == wire_get_u16(hdr + CYCLE_IMAGE_AT_CRC))
            e = CORE_OK;
    }
    if (e != CORE_OK)
        samples = 2, max_raw = CYCLE_CODE_VALUE_MAX;
    /* starts at the step's first read; scaled by the maximum in the header: the boot reads no
     * sample (the host's replay, sim/avr/fil_conform.c, finds the same maximum by reading them) */
    cycle_code_attach(cursor, (const uint8_t *)(uintptr_t)CYCLE_NV_CODE_ADDR, samples);
    if (vcu_ref_table_init_max(t, read_code_raw, cursor, samples, max_raw, max_mmps) != CORE_OK)
        e = CORE_ERR_RANGE; /* fewer than 2 samples or all of them 0 (not the host's image) */
    return e;
}
