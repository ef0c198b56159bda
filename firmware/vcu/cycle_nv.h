/* VCU firmware: the drive cycle in the EEPROM (common/vehicle/cycle_image.h), loaded over the
 * serial link (MSG_CYCLE_WRITE; hevlab hev monitor --load-cycle) or with the image's .eep. */
#ifndef FW_CYCLE_NV_H
#define FW_CYCLE_NV_H

#include <stdint.h>

#include "common/base/core_error.h"
#include "common/hev/vcu.h"
#include "common/vehicle/cycle_code.h"

/* The stored cycle as the VCU's integer reference, scaled so that its maximum is max_mmps, read
 * through cursor (decoding the EEPROM; t keeps a pointer to it): CORE_OK when the image is whole
 * (header in range, CRC right). Otherwise CORE_ERR_RANGE, and t is a 2-sample table of whatever
 * the area holds (read only while stopped: drive-cycle mode does not start without a cycle). */
core_err_t cycle_nv_table(vcu_ref_table_t *t, cycle_code_t *cursor, uint16_t max_mmps);

#endif
