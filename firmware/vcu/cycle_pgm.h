/* VCU firmware: drive cycles stored in flash (boards/hal_flash.h). */
#ifndef FW_CYCLE_PGM_H
#define FW_CYCLE_PGM_H

#include <stdint.h>

#include "common/base/core_error.h"
#include "common/hev/vcu.h"
#include "common/vehicle/cycle_code.h"

/* The UDDS (1 Hz) as the VCU's integer reference, scaled so that its maximum is max_mmps, read
 * through cursor (decoding the flash table; t keeps a pointer to it). */
core_err_t cycle_pgm_udds_table(vcu_ref_table_t *t, cycle_code_t *cursor, uint16_t max_mmps);
/* Its length: the run ends there. */
uint32_t cycle_pgm_udds_duration_ms(void);

#endif
