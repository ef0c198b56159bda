/* Saturating millisecond timer helper shared by the HEV strategies and the VCU sequencer. */
#ifndef HEV_TIMER_H
#define HEV_TIMER_H

#include <stdint.h>

/* floor(us / 1000), exact for every us. Below 65,536 us (every control period) without a
 * division: floor(floor(us / 8) / 125) = floor((us >> 3) x 8389 / 2^20), exact for us >> 3 < 8,192
 * (8389 x 125 - 2^20 = 49 keeps the error below one; tests/unit/test_hev_vcu checks every us below
 * 2,000,000): one 16 x 16 -> 32-bit multiply instead of a 32-bit division (~650 AVR cycles). */
uint32_t hev_ms_from_us(uint32_t us);

/* t_ms + add_ms, saturating at UINT32_MAX (never wraps). */
uint32_t hev_timer_add_ms(uint32_t t_ms, uint32_t add_ms);

#endif
