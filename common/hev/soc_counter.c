/* Integer coulomb counter: exact nano-coulomb accumulation, offset calibration, clamp to [0, Q_T].
 */
#include "common/hev/soc_counter.h"

#include "common/base/fix_math.h"

core_err_t soc_counter_validate(const soc_counter_params_t *p)
{
    if (!p)
        return CORE_ERR_NULL;
    if (p->capacity_mah == 0 || p->capacity_mah > SOC_COUNTER_MAX_CAPACITY_MAH ||
        p->charge_eff_q16 == 0 || p->calibration_samples == 0 || p->calibration_samples > 1000)
        return CORE_ERR_PARAM;
    return CORE_OK;
}

static int32_t clamp_ppm(int32_t soc_ppm, uint8_t *flags)
{
    if (soc_ppm < 0) {
        *flags |= SOC_FLAG_EMPTY;
        return 0;
    }
    if (soc_ppm > SOC_PPM_FULL) {
        *flags |= SOC_FLAG_FULL;
        return SOC_PPM_FULL;
    }
    return soc_ppm;
}

core_err_t soc_counter_init(soc_counter_state_t *s, const soc_counter_params_t *p, int32_t soc0_ppm)
{
    core_err_t err = soc_counter_validate(p);
    if (err != CORE_OK)
        return err;
    if (!s)
        return CORE_ERR_NULL;
    s->flags = 0;
    s->soc_ppm = clamp_ppm(soc0_ppm, &s->flags);
    s->rem_nc = 0;
    s->nc_per_ppm = (int32_t)(p->capacity_mah * 3600UL); /* Q_T / 1e6 in nC, exact */
    s->carry_ppm = INT32_MAX / s->nc_per_ppm;            /* >= 5 */
    s->carry_nc = s->carry_ppm * s->nc_per_ppm;
    s->offset_ma = 0;
    s->cal_sum_ma = 0;
    s->cal_count = 0;
    return CORE_OK;
}

bool soc_counter_calibrate(soc_counter_state_t *s, const soc_counter_params_t *p,
                           int32_t raw_current_ma)
{
    if (s->flags & SOC_FLAG_CALIBRATED)
        return true;
    if (raw_current_ma > SOC_COUNTER_MAX_CURRENT_MA)
        raw_current_ma = SOC_COUNTER_MAX_CURRENT_MA;
    if (raw_current_ma < -SOC_COUNTER_MAX_CURRENT_MA)
        raw_current_ma = -SOC_COUNTER_MAX_CURRENT_MA;
    s->cal_sum_ma += raw_current_ma; /* <= 1000 samples x 1e5 mA: fits int32 */
    s->cal_count++;
    if (s->cal_count < p->calibration_samples)
        return false;
    int32_t n = (int32_t)s->cal_count;
    /* rounded mean */
    s->offset_ma = (s->cal_sum_ma >= 0 ? s->cal_sum_ma + n / 2 : s->cal_sum_ma - n / 2) / n;
    s->flags |= SOC_FLAG_CALIBRATED;
    return true;
}

/* floor(x / d) for 0 <= x < 2^31, 0 < d < 2^30 by shift and subtract, starting at the highest
 * multiple needed: log2(x / d) + 1 rounds (1-2 at a 10 ms sample of a few amps, at most 20 for the
 * documented range), exact, about 15 AVR cycles a round instead of ~650 for a 32-bit division. */
static uint32_t udiv_small(uint32_t x, uint32_t d)
{
    uint32_t q = 0, bit = 1;
    while (d <= (x >> 1)) {
        d <<= 1;
        bit <<= 1;
    }
    while (bit) {
        if (x >= d) {
            x -= d;
            q |= bit;
        }
        d >>= 1;
        bit >>= 1;
    }
    return q;
}

#ifndef SOC_COUNTER_SHORT_DIVISION_ONLY
#define SOC_COUNTER_SHORT_DIVISION_ONLY 0
#endif

static bool short_division(uint32_t d)
{
    return (d & 0xFFu) == 0u && d < 0x1000000ul;
}

bool soc_counter_short_division(const soc_counter_params_t *p)
{
    return short_division(p->capacity_mah * 3600UL);
}

/* floor(x / d) as udiv_small(); a d that is a multiple of 256 below 2^24 (the car's pack: 4,320,000
 * nC a ppm = 256 x 16,875) takes the short division on x / 256 instead: floor(floor(x / 256) /
 * (d / 256)) = floor(x / d), about 150 AVR cycles instead of 270 for the SOC read's quotient. With
 * SOC_COUNTER_SHORT_DIVISION_ONLY (the VCU, whose capacity is one of those) only the short one:
 * about 110 B less flash. */
static uint32_t udiv_ppm(uint32_t x, uint32_t d)
{
    if (SOC_COUNTER_SHORT_DIVISION_ONLY || short_division(d))
        return fix_udiv32_16(x >> 8, (uint16_t)(d >> 8));
    return udiv_small(x, d);
}

/* The whole ppm of rem into soc_ppm; returns the rest, in [0, nc_per_ppm) (|rem| < 2^31). */
static FIX_NOINLINE int32_t carry_ppm(soc_counter_state_t *s, int32_t rem)
{
    if (rem >= 0 && rem < s->nc_per_ppm)
        return rem;
    /* the quotient truncated toward zero, as rem / nc_per_ppm */
    int32_t whole =
        (int32_t)udiv_ppm(rem >= 0 ? (uint32_t)rem : 0u - (uint32_t)rem, (uint32_t)s->nc_per_ppm);
    if (rem < 0)
        whole = -whole;
    s->soc_ppm += whole;
    rem -= whole * s->nc_per_ppm; /* |.| < nc_per_ppm */
    if (rem < 0) {
        rem += s->nc_per_ppm;
        s->soc_ppm--;
    }
    return rem;
}

void soc_counter_normalize(soc_counter_state_t *s)
{
    s->rem_nc = carry_ppm(s, s->rem_nc);
    if (s->soc_ppm < 0) {
        s->soc_ppm = 0;
        s->rem_nc = 0;
        s->flags |= SOC_FLAG_EMPTY;
    } else if (s->soc_ppm >= SOC_PPM_FULL && (s->soc_ppm > SOC_PPM_FULL || s->rem_nc > 0)) {
        s->soc_ppm = SOC_PPM_FULL;
        s->rem_nc = 0;
        s->flags |= SOC_FLAG_FULL;
    }
}

/* rem_nc is rem + dq_nc wrapped to 32 bits, a sum that overflowed int32: the true sum is in
 * [2^31, 2^32) when the wrapped one is negative (it grew past INT32_MAX), in [-2^32, -2^31) when it
 * is not. Whole chunks of carry_nc (carry_ppm ppm, close to 2^31 nC) are moved into soc_ppm until
 * the sum fits, in 32-bit wrapping arithmetic (one chunk at the car's currents, at most 2): the
 * fewest chunks that make it fit, as a carry before the sample would take, no division, and the
 * sum is then small (the next SOC read's division is short). The charge soc_ppm x nc_per_ppm +
 * rem_nc is unchanged, so soc_counter_normalize() gives the same SOC as a carry of every whole
 * ppm. A leaf on the state alone: it saves no registers (the crank's steps overflow every few
 * samples). */
FIX_NOINLINE void soc_counter_unwrap(soc_counter_state_t *s)
{
    uint32_t u = (uint32_t)s->rem_nc;
#if defined(__AVR__)
    /* the chunks counted on the remainder (n > 0: taken off, n < 0: added), then moved into
     * soc_ppm, in assembly: avr-gcc 5.4 keeps the C loops' chunk, sum and count in saved
     * registers, or makes the second loop a multiplication */
    int8_t n;
    __asm__("clr  %[n]\n\t"
            "sbrs %D[u], 7\n\t"
            "rjmp 2f\n"
            "1:\n\t" /* the true sum, >= 2^31: chunks off until it is below */
            "sub  %A[u], %A[c]\n\t"
            "sbc  %B[u], %B[c]\n\t"
            "sbc  %C[u], %C[c]\n\t"
            "sbc  %D[u], %D[c]\n\t"
            "inc  %[n]\n\t"
            "sbrc %D[u], 7\n\t"
            "rjmp 1b\n\t"
            "rjmp 3f\n"
            "2:\n\t" /* the true sum, < -2^31: chunks added until it is not */
            "add  %A[u], %A[c]\n\t"
            "adc  %B[u], %B[c]\n\t"
            "adc  %C[u], %C[c]\n\t"
            "adc  %D[u], %D[c]\n\t"
            "dec  %[n]\n\t"
            "sbrs %D[u], 7\n\t"
            "rjmp 2b\n"
            "3:"
            : [u] "+r"(u), [n] "=&r"(n)
            : [c] "r"((uint32_t)s->carry_nc));
    s->rem_nc = (int32_t)u;
    int32_t soc_ppm = s->soc_ppm;
    __asm__("sbrc %[n], 7\n\t" /* the n chunks' ppm into soc_ppm (n != 0) */
            "rjmp 2f\n"
            "1:\n\t"
            "add  %A[p], %A[c]\n\t"
            "adc  %B[p], %B[c]\n\t"
            "adc  %C[p], %C[c]\n\t"
            "adc  %D[p], %D[c]\n\t"
            "dec  %[n]\n\t"
            "brne 1b\n\t"
            "rjmp 3f\n"
            "2:\n\t"
            "sub  %A[p], %A[c]\n\t"
            "sbc  %B[p], %B[c]\n\t"
            "sbc  %C[p], %C[c]\n\t"
            "sbc  %D[p], %D[c]\n\t"
            "inc  %[n]\n\t"
            "brne 2b\n"
            "3:"
            : [p] "+r"(soc_ppm), [n] "+r"(n)
            : [c] "r"(s->carry_ppm));
    s->soc_ppm = soc_ppm;
#else
    if ((int32_t)u < 0) {
        do { /* the true sum, >= 2^31 */
            u -= (uint32_t)s->carry_nc;
            s->soc_ppm += s->carry_ppm;
        } while ((int32_t)u < 0);
    } else {
        do { /* the true sum, < -2^31 */
            u += (uint32_t)s->carry_nc;
            s->soc_ppm -= s->carry_ppm;
        } while ((int32_t)u >= 0);
    }
    s->rem_nc = (int32_t)u;
#endif
}

void soc_counter_accumulate(soc_counter_state_t *s, const soc_counter_params_t *p,
                            int32_t raw_current_ma, uint32_t dt_us)
{
    soc_counter_accumulate_inline(s, p, raw_current_ma, dt_us);
}

void soc_counter_step(soc_counter_state_t *s, const soc_counter_params_t *p, int32_t raw_current_ma,
                      uint32_t dt_us)
{
    soc_counter_accumulate(s, p, raw_current_ma, dt_us);
    soc_counter_normalize(s);
}

int32_t soc_counter_soc_ppm(const soc_counter_state_t *s)
{
    /* nc_per_ppm - nc_per_ppm / 2 = ceil(nc_per_ppm / 2), by a shift (avr-gcc -Os calls __divmodsi4
     * for / 2) */
    return s->soc_ppm +
           (s->rem_nc >= (s->nc_per_ppm + 1) >> 1 && s->soc_ppm < SOC_PPM_FULL ? 1 : 0);
}

void soc_counter_clear_flags(soc_counter_state_t *s)
{
    s->flags &= SOC_FLAG_CALIBRATED;
}
