/* HAL seam: non-volatile byte storage (EEPROM on the Uno). */
#ifndef HAL_NV_H
#define HAL_NV_H

#include <stdint.h>

void hal_nv_read(uint16_t addr, uint8_t *buf, uint16_t n);
uint8_t hal_nv_read_u8(uint16_t addr);
/* Writes only the bytes that differ (EEPROM wear); blocks about 3.4 ms per changed byte, the last
 * one included. */
void hal_nv_write(uint16_t addr, const uint8_t *buf, uint16_t n);

#endif
