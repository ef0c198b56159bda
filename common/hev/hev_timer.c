/* Saturating millisecond timers of the HEV strategies and the VCU: us to ms without a division. */
#include "common/hev/hev_timer.h"

uint32_t hev_ms_from_us(uint32_t us)
{
    if (us < 65536UL) {
        uint32_t prod = (uint32_t)((uint16_t)us >> 3) * 8389u; /* < 2^27 */
        return (uint16_t)(prod >> 16) >> 4; /* >> 20 as a word move and 4 shifts */
    }
    return us / 1000u;
}

uint32_t hev_timer_add_ms(uint32_t t_ms, uint32_t add_ms)
{
    uint32_t t = t_ms + add_ms;
    return t < t_ms ? UINT32_MAX : t;
}
