/* Uno flash constants (seam boards/hal_flash.h): avr-libc's PROGMEM and LPM reads
 * (pgm_read_byte/word, memcpy_P). */
#ifndef BOARDS_UNO_HAL_FLASH_H
#define BOARDS_UNO_HAL_FLASH_H

#include <avr/pgmspace.h>
#include <stddef.h>
#include <stdint.h>

#define HAL_FLASH_CONST PROGMEM

static inline __attribute__((always_inline)) uint8_t hal_flash_read_u8(const uint8_t *p)
{
    return pgm_read_byte(p);
}

static inline __attribute__((always_inline)) uint16_t hal_flash_read_u16(const uint16_t *p)
{
    return pgm_read_word(p);
}

static inline __attribute__((always_inline)) void hal_flash_copy(void *dst, const void *src,
                                                                 size_t n)
{
    memcpy_P(dst, src, n);
}

#endif
