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

/* floor(x / d) as udiv_small(); a d that is a multiple of 256 below 2^24 (the car's pack: 4,320,000
 * nC a ppm = 256 x 16,875) takes the short division on x / 256 instead: floor(floor(x / 256) /
 * (d / 256)) = floor(x / d), about 150 AVR cycles instead of 270 for the SOC read's quotient. */
static uint32_t udiv_ppm(uint32_t x, uint32_t d)
{
    if ((d & 0xFFu) == 0u && d < 0x1000000ul)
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

/* rem + dq_nc when that sum would overflow int32: whole chunks of carry_nc (carry_ppm ppm, close
 * to 2^31 nC) of rem moved into soc_ppm until it fits, a subtraction each (one when |dq_nc| is
 * below the chunk, as at the car's currents; at most 2), no division, and the sum is then small
 * (the next SOC read's division is short). The charge soc_ppm x nc_per_ppm + rem_nc is unchanged,
 * so soc_counter_normalize() gives the same SOC as a carry of every whole ppm. */
FIX_NOINLINE int32_t soc_counter_carry_fit(soc_counter_state_t *s, int32_t rem, int32_t dq_nc)
{
    int32_t chunk_nc = s->carry_nc, chunk_ppm = s->carry_ppm;
    if (rem < 0) { /* rem has the sample's sign: chunks against it */
        chunk_nc = -chunk_nc;
        chunk_ppm = -chunk_ppm;
    }
    do {
        rem -= chunk_nc;
        s->soc_ppm += chunk_ppm;
    } while (dq_nc >= 0 ? rem > INT32_MAX - dq_nc : rem < INT32_MIN - dq_nc);
    return rem + dq_nc;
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
