/* Constant tables of common/ kept in the AVR's flash: avr-gcc copies const data into RAM unless it
 * is marked for program memory, and then it must be read with LPM. On the host, plain const data.
 * (The firmware's own tables use the board seam boards/hal_flash.h; common/ cannot include it.) */
#ifndef ROM_H
#define ROM_H

#include <stdint.h>

#if defined(__AVR__)
#define ROM_CONST __attribute__((__progmem__))
static inline __attribute__((always_inline)) int16_t rom_read_i16(const int16_t *p)
{
    uint16_t v;
    __asm__("lpm %A0, Z+\n\t"
            "lpm %B0, Z"
            : "=r"(v), "+z"(p));
    return (int16_t)v;
}
static inline __attribute__((always_inline)) uint8_t rom_read_u8(const uint8_t *p)
{
    uint8_t v;
    __asm__("lpm %0, Z" : "=r"(v) : "z"(p));
    return v;
}
#else
#define ROM_CONST
static inline int16_t rom_read_i16(const int16_t *p)
{
    return *p;
}
static inline uint8_t rom_read_u8(const uint8_t *p)
{
    return *p;
}
#endif

#endif
