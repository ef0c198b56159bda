/* Uno EEPROM through avr-libc (update = write only changed bytes). */
#include <avr/eeprom.h>

#include "boards/hal_nv.h"

void hal_nv_read(uint16_t addr, uint8_t *buf, uint16_t n)
{
    eeprom_read_block(buf, (const void *)(uintptr_t)addr, n);
}

void hal_nv_write(uint16_t addr, const uint8_t *buf, uint16_t n)
{
    eeprom_update_block(buf, (void *)(uintptr_t)addr, n);
}
