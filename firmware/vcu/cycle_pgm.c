/* VCU firmware: the UDDS trace in flash (generated, 10-bit packed 0.1 mph samples) as the VCU's
 * integer reference table. */
#include "firmware/vcu/cycle_pgm.h"
#include "boards/hal_flash.h"

extern const uint8_t
    fw_udds_packed[] HAL_FLASH_CONST; /* build/avr/fw/gen/udds_0p1mph.c: 1 Hz, 0.1 mph units */
extern const uint16_t fw_udds_samples HAL_FLASH_CONST;

/* Sample i in 0.1 mph: bits 10(i%4) .. 10(i%4)+9 of the 5-byte little-endian group i/4. */
static uint16_t read_packed_raw(const void *ctx, uint32_t index)
{
    const uint8_t *g = (const uint8_t *)ctx + (index / 4u) * 5u;
    uint8_t k = (uint8_t)(index % 4u);
    uint8_t lo = hal_flash_read_u8(g + k);
    uint8_t hi = hal_flash_read_u8(g + k + 1u);
    return (uint16_t)(((uint16_t)hi << 8 | lo) >> (2u * k)) & 0x3FFu;
}

core_err_t cycle_pgm_udds_table(vcu_ref_table_t *t, uint16_t max_mmps)
{
    return vcu_ref_table_init(t, read_packed_raw, fw_udds_packed,
                              hal_flash_read_u16(&fw_udds_samples), max_mmps);
}

uint32_t cycle_pgm_udds_duration_ms(void)
{
    return ((uint32_t)hal_flash_read_u16(&fw_udds_samples) - 1u) *
           1000u; /* 1 Hz samples, one pass */
}
