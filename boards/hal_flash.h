/* HAL seam: constants kept in program memory (flash) and their reads (inline per board). */
#ifndef HAL_FLASH_H
#define HAL_FLASH_H

#include <stddef.h>
#include <stdint.h>

/* Each board's header boards/<board>/hal_flash.h provides, inline (the reads sit in the control
 * step): HAL_FLASH_CONST                 after the name of a const object defined or declared at
 * file scope: it lives in flash (reads need the functions below) uint8_t hal_flash_read_u8(const
 * uint8_t *p); uint16_t hal_flash_read_u16(const uint16_t *p); void hal_flash_copy(void *dst, const
 * void *src, size_t n);   n bytes from flash to RAM */
#include "boards/uno/hal_flash.h"

#endif
