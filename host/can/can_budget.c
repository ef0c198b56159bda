/* CAN bus budget: frame bits (nominal, worst-case stuffing), load of one period's frames. */
#include "host/can/can_budget.h"

#include <stdio.h>

can_frame_bits_t can_budget_frame_bits(bool extended, unsigned dlc)
{
    unsigned g = extended ? 54u : 34u;
    if (dlc > 8)
        dlc = 8;
    can_frame_bits_t b;
    b.nominal_bits = g + 8 * dlc + 13;
    b.worst_bits = b.nominal_bits + (g + 8 * dlc - 1) / 4;
    return b;
}

int can_budget_compute(const can_budget_frame_t *frames, size_t n, const can_budget_params_t *p,
                       can_budget_t *out, char *err, size_t errlen)
{
    if (p->bitrate_bps < 10000 || p->bitrate_bps > 1000000) {
        snprintf(err, errlen, "bit rate %u bit/s is outside 10000..1000000 (classic CAN)",
                 (unsigned)p->bitrate_bps);
        return -1;
    }
    if (p->period_us < 1 || p->period_us > 10000000) {
        snprintf(err, errlen, "period %u us is outside 1 us..10 s", (unsigned)p->period_us);
        return -1;
    }
    if (!(p->ceiling_frac > 0.0 && p->ceiling_frac <= 1.0)) {
        snprintf(err, errlen, "ceiling %g %% is outside 0..100 %%", p->ceiling_frac * 100.0);
        return -1;
    }
    can_budget_t b = {0};
    for (size_t i = 0; i < n; i++) {
        if (frames[i].dlc > 8) {
            snprintf(err, errlen, "frame %s: dlc %u is above 8", frames[i].name, frames[i].dlc);
            return -1;
        }
        can_frame_bits_t fb = can_budget_frame_bits(frames[i].extended, frames[i].dlc);
        b.frames += frames[i].count;
        b.nominal_bits += frames[i].count * fb.nominal_bits;
        b.worst_bits += frames[i].count * fb.worst_bits;
    }
    double bit_us = 1e6 / (double)p->bitrate_bps;
    b.nominal_us = b.nominal_bits * bit_us;
    b.worst_us = b.worst_bits * bit_us;
    b.nominal_load_frac = b.nominal_us / (double)p->period_us;
    b.worst_load_frac = b.worst_us / (double)p->period_us;
    b.fits = b.worst_load_frac <= p->ceiling_frac;
    *out = b;
    return 0;
}

size_t can_budget_bench_frames(unsigned drives, can_budget_frame_t out[3])
{
    out[0] = (can_budget_frame_t){"SYNC", 1, false, 0};
    out[1] = (can_budget_frame_t){"RPDO (controlword + target)", drives, false, 8};
    out[2] = (can_budget_frame_t){"TPDO (statusword + actuals)", drives, false, 8};
    return 3;
}
