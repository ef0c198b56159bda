/* Saturating millisecond timer helper shared by the HEV strategies and the VCU sequencer. */
#ifndef HEV_TIMER_H
#define HEV_TIMER_H

#include <stdint.h>

/* t + dt_us rounded down to ms, saturating at UINT32_MAX (never wraps). */
static inline uint32_t hev_timer_add_ms(uint32_t t_ms, uint32_t dt_us)
{
    uint32_t add = dt_us / 1000u;
    return t_ms > UINT32_MAX - add ? UINT32_MAX : t_ms + add;
}

#endif
