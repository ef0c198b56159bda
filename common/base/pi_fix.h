/* Fixed-point PI controller of the VCU step: the algorithm of pi_ctrl (feed-forward, limits,
 * conditional-integration anti-windup, bumpless reset) on integers with 8 fractional bits. */
#ifndef PI_FIX_H
#define PI_FIX_H

#include <stdbool.h>
#include <stdint.h>

#include "common/base/core_error.h"
#include "common/base/fix_math.h"
#include "common/base/pi_ctrl.h"

#define PI_FIX_ERROR_MAX 32767 /* errors are clipped to +-this (in error units) */

typedef struct {
    fix_q16_t kp_q8;    /* kp x 256, output units per error unit */
    fix_q16_t ki_dt_q8; /* ki x period x 256 */
    int32_t out_min_q8; /* limits x 256 */
    int32_t out_max_q8;
} pi_fix_params_t;

typedef struct {
    int32_t integral_q8; /* integrator contribution to the output x 256 */
    bool saturated;      /* last output was clipped */
} pi_fix_state_t;

/* Derives f from the float PI p whose error and output are in other units: a fixed error unit is
 * 1/err_per_unit of p's (1000 for mm/s against m/s), a fixed output unit 1/out_per_unit of p's
 * (1000 for mA against A). CORE_ERR_PARAM when a gain x 256 is above 65535 (it could overflow) or
 * a limit beyond +-2^23 output units. */
core_err_t pi_fix_from_float(pi_fix_params_t *f, const pi_params_t *p, float err_per_unit,
                             float out_per_unit, uint32_t period_us);
/* Gains from kp and ki (per s) given x1000, for a PI whose error and output share one unit (a
 * speed trim): integers only (the firmware's settings). kp_x1000 <= 100,000, ki_x1000 x period_us
 * < 2^32. kp within 0.5 LSB of Q16; ki x dt within 1 LSB plus 4e-6 relative (its 2^24 / 1e9 is
 * taken as 1 + 4833 / 2^16 after a shift by 6). */
void pi_fix_set_gains_x1000(pi_fix_params_t *f, int32_t kp_x1000, int32_t ki_x1000,
                            uint32_t period_us);
/* Bumpless reset (as pi_reset()); inline: the VCU calls it every step at rest. */
static inline void pi_fix_reset(pi_fix_state_t *s, const pi_fix_params_t *p, int32_t output_now,
                                int32_t feedforward)
{
    int32_t u = fix_clamp_i32(output_now * 256, p->out_min_q8, p->out_max_q8);
    s->integral_q8 = fix_clamp_i32(u - feedforward * 256, p->out_min_q8, p->out_max_q8);
    s->saturated = false;
}
/* One step; error and feed-forward in the fixed units; returns the output rounded to them. Inline:
 * in the VCU step it then needs no register saves of its own (about 100 AVR cycles a call). */
static inline FIX_ALWAYS_INLINE int32_t pi_fix_step(pi_fix_state_t *s, const pi_fix_params_t *p,
                                                    int32_t error, int32_t feedforward)
{
    /* clipped to +-PI_FIX_ERROR_MAX (x gain < 2^31): one range test in the usual case */
    if ((uint32_t)error + PI_FIX_ERROR_MAX > 2u * PI_FIX_ERROR_MAX)
        error = error < 0 ? -PI_FIX_ERROR_MAX : PI_FIX_ERROR_MAX;
    /* the two products first (inline: |error| < 2^15), then the limits */
    int32_t i_term = fix_q16_apply_i16(p->ki_dt_q8, (int16_t)error);
    int32_t ff_p = fix_q16_apply_i16(p->kp_q8, (int16_t)error) + feedforward * 256;
    int32_t lo = p->out_min_q8, hi = p->out_max_q8;
    int32_t integral = s->integral_q8;
    int32_t proposed = fix_clamp_i32(integral + i_term, lo, hi);
    int32_t u = ff_p + proposed;
    /* integrate only if that does not push further into the limit */
    if (u > hi ? proposed > integral : (u < lo && proposed < integral))
        u = ff_p + integral;
    else
        s->integral_q8 = proposed;
    bool sat = true;
    if (u > hi)
        u = hi;
    else if (u < lo)
        u = lo;
    else
        sat = false;
    s->saturated = sat;
    return (u + 128) >> 8; /* arithmetic shift: rounds halves up */
}

#endif
