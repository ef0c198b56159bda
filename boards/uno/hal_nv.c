/* Uno EEPROM through avr-libc (update = write only changed bytes). */
#include <avr/eeprom.h>
#include <avr/io.h>

#include "boards/hal_nv.h"

void hal_nv_read(uint16_t addr, uint8_t *buf, uint16_t n)
{
    eeprom_read_block(buf, (const void *)(uintptr_t)addr, n);
}

/* one byte by the registers (inlined by LTO: avr-libc's eeprom_read_byte is a call); no write is
 * in progress (hal_nv_write() returns when its last byte is written) */
uint8_t hal_nv_read_u8(uint16_t addr)
{
    EEAR = addr;
    EECR |= _BV(EERE);
    return EEDR;
}

void hal_nv_write(uint16_t addr, const uint8_t *buf, uint16_t n)
{
    eeprom_update_block(buf, (void *)(uintptr_t)addr, n);
    eeprom_busy_wait(); /* the last byte's write, before any read */
}
