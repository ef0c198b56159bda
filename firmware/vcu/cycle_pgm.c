/* VCU firmware: the UDDS trace in flash (generated: 0.1 mph samples in the Rice code of
 * common/vehicle/cycle_code) as the VCU's integer reference table. */
#include "firmware/vcu/cycle_pgm.h"
#include "boards/hal_flash.h"

extern const uint8_t
    fw_udds_code[] HAL_FLASH_CONST; /* build/avr/fw/gen/udds_code.c: 1 Hz, 0.1 mph units */
extern const uint16_t fw_udds_samples HAL_FLASH_CONST;
extern const uint16_t fw_udds_max HAL_FLASH_CONST; /* the largest sample (cycle_pack) */

/* Sample i in 0.1 mph: the cursor decodes forward (the step reads one sample a second, ahead). */
static uint16_t read_code_raw(void *ctx, uint32_t index)
{
    return cycle_code_sample((cycle_code_t *)ctx, (uint16_t)index);
}

core_err_t cycle_pgm_udds_table(vcu_ref_table_t *t, cycle_code_t *cursor, uint16_t max_mmps)
{
    uint16_t n = hal_flash_read_u16(&fw_udds_samples);
    cycle_code_attach(cursor, fw_udds_code, n); /* starts at the step's first read */
    /* scaled by the maximum packed with the table: the boot reads no sample (the host's replay,
     * sim/avr/fil_conform.c, finds the same maximum by reading them all) */
    return vcu_ref_table_init_max(t, read_code_raw, cursor, n, hal_flash_read_u16(&fw_udds_max),
                                  max_mmps);
}

uint32_t cycle_pgm_udds_duration_ms(void)
{
    return ((uint32_t)hal_flash_read_u16(&fw_udds_samples) - 1u) *
           1000u; /* 1 Hz samples, one pass */
}
