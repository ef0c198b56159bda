/* Battery state of charge by integer coulomb counting: offset calibration, charge efficiency,
 * clamp. */
#ifndef SOC_COUNTER_H
#define SOC_COUNTER_H

#include <stdbool.h>
#include <stdint.h>

#include "common/base/core_error.h"
#include "common/base/fix_math.h"

/* Sign convention (SPEC 5 plots): current_ma > 0 = charging (battery consuming),
 * current_ma < 0 = discharging. SOC = SOC_0 + (1/Q_T) * integral(eta * i dt), eta = coulombic
 * efficiency on charge only (1 on discharge).
 *
 * Resolution and range: the charge is held exactly, in 32-bit integers only (cheap on the AVR):
 * whole ppm of Q_T (soc_ppm, 0..1,000,000) plus a remainder in nano-coulombs (mA x us, 0 ..
 * nc_per_ppm - 1, nc_per_ppm = capacity_mah x 3600 = 4.32e6 nC for 1.2 Ah). Resolution 1 nC
 * (2.3e-10 of 1.2 Ah). One sample adds current_ma * dt_us nC, which fits int32 for
 * |current_ma| <= SOC_COUNTER_MAX_CURRENT_MA and dt_us <= SOC_COUNTER_MAX_DT_US (larger values
 * are clamped and flagged); capacity up to SOC_COUNTER_MAX_CAPACITY_MAH keeps every intermediate
 * sum inside int32. The charge is kept inside [0, Q_T], so a run of any length neither drifts nor
 * overflows. Charge efficiency is applied in Q16 (resolution 1.5e-5) with 32-bit arithmetic. */
#define SOC_COUNTER_MAX_CURRENT_MA 100000L /* 100 A */
#define SOC_COUNTER_MAX_DT_US 20000UL      /* 20 ms (the VCU runs at 10 ms) */
#define SOC_PPM_FULL 1000000L
#define SOC_COUNTER_MAX_CAPACITY_MAH 100000UL /* 100 Ah */

enum {
    SOC_FLAG_EMPTY = 1u << 0,         /* the SOC tried to go below 0 and was clamped */
    SOC_FLAG_FULL = 1u << 1,          /* the SOC tried to go above 1 and was clamped */
    SOC_FLAG_INPUT_CLAMPED = 1u << 2, /* a sample's current or dt was beyond the documented range */
    SOC_FLAG_CALIBRATED = 1u << 3,    /* the current-sensor offset has been measured at rest */
};

typedef struct {
    uint32_t capacity_mah;        /* Q_T, e.g. 1200 */
    uint16_t charge_eff_q16;      /* coulombic efficiency on charge x 65536 (0.905 -> 59310) */
    uint16_t calibration_samples; /* samples averaged at rest to find the sensor offset (>= 1) */
} soc_counter_params_t;

typedef struct {
    int32_t soc_ppm;    /* whole ppm of Q_T in the pack, 0..1,000,000 */
    int32_t rem_nc;     /* charge beyond soc_ppm, 0..nc_per_ppm - 1 (nano-coulombs) after
                         * soc_counter_normalize(); |.| < 2^31 between (accumulate) */
    int32_t nc_per_ppm; /* capacity_mah x 3600 */
    int32_t offset_ma;  /* current-sensor offset subtracted from every sample */
    int32_t cal_sum_ma; /* calibration accumulator */
    int32_t carry_ppm;  /* floor((2^31 - 1) / nc_per_ppm), >= 5: the early carry of */
    int32_t carry_nc;   /* soc_counter_accumulate(), nc_per_ppm x carry_ppm nC (> 2^30) at once */
    uint16_t cal_count;
    uint8_t flags; /* SOC_FLAG_*, latched until soc_counter_clear_flags() */
} soc_counter_state_t;

core_err_t soc_counter_validate(const soc_counter_params_t *p);
/* Sets SOC to soc0_ppm (clamped to 0..1e6 and flagged) and clears calibration. */
core_err_t soc_counter_init(soc_counter_state_t *s, const soc_counter_params_t *p,
                            int32_t soc0_ppm);
/* Feeds one raw sensor sample taken at rest (true current 0). After calibration_samples samples the
 * mean becomes the offset and SOC_FLAG_CALIBRATED is set. Returns true when calibrated. */
bool soc_counter_calibrate(soc_counter_state_t *s, const soc_counter_params_t *p,
                           int32_t raw_current_ma);
/* Integrates one sample: raw sensor current (offset is subtracted here) held over dt_us
 * (soc_counter_accumulate() then soc_counter_normalize()). */
void soc_counter_step(soc_counter_state_t *s, const soc_counter_params_t *p, int32_t raw_current_ma,
                      uint32_t dt_us);
/* Adds one sample's charge to the remainder only (rem_nc may then leave [0, nc_per_ppm); when
 * adding the sample would overflow int32, whole chunks of carry_nc are moved into soc_ppm first, a
 * subtraction each, no division). The charge is the same as with soc_counter_step(): soc_ppm and
 * rem_nc are exact after soc_counter_normalize() as long as the charge stays inside [0, Q_T]
 * between the two (the clamp then applies to the net of the samples, soc_counter_step() clamps each
 * one). For a control step that integrates every sample and reads SOC less often. */
void soc_counter_accumulate(soc_counter_state_t *s, const soc_counter_params_t *p,
                            int32_t raw_current_ma, uint32_t dt_us);
/* The early carry of soc_counter_accumulate() (out of line: it runs only when rem_nc + the sample
 * overflowed int32): rem_nc holds that sum wrapped to 32 bits; whole chunks of carry_nc are moved
 * from it into soc_ppm until it fits. */
void soc_counter_unwrap(soc_counter_state_t *s);

/* x * q16 / 65536 for 0 <= x < 2^31 in 32-bit arithmetic (exact floor) */
static inline FIX_ALWAYS_INLINE int32_t soc_counter_mul_q16(int32_t x, uint16_t q16)
{
    uint32_t ux = (uint32_t)x;
    uint32_t hi = fix_umul16((uint16_t)(ux >> 16), q16); /* <= 32767 x 65535 < 2^31 */
    uint32_t lo = fix_umul16((uint16_t)ux, q16) >> 16;   /* <= 65535 x 65535 < 2^32 */
    return (int32_t)(hi + lo);
}

/* soc_counter_accumulate(), inline: the VCU step's every-step sample then saves no registers of
 * its own (its caller's are saved outside the step). */
static inline FIX_ALWAYS_INLINE void soc_counter_accumulate_inline(soc_counter_state_t *s,
                                                                   const soc_counter_params_t *p,
                                                                   int32_t raw_current_ma,
                                                                   uint32_t dt_us)
{
    int32_t current_ma = raw_current_ma - s->offset_ma;
    if (current_ma > SOC_COUNTER_MAX_CURRENT_MA) {
        current_ma = SOC_COUNTER_MAX_CURRENT_MA;
        s->flags |= SOC_FLAG_INPUT_CLAMPED;
    } else if (current_ma < -SOC_COUNTER_MAX_CURRENT_MA) {
        current_ma = -SOC_COUNTER_MAX_CURRENT_MA;
        s->flags |= SOC_FLAG_INPUT_CLAMPED;
    }
    if (dt_us > SOC_COUNTER_MAX_DT_US) {
        dt_us = SOC_COUNTER_MAX_DT_US;
        s->flags |= SOC_FLAG_INPUT_CLAMPED;
    }
    bool charging = current_ma > 0;
    uint32_t mag_ma = (uint32_t)(charging ? current_ma : -current_ma);
    /* |i| dt <= 1e5 x 2e4 = 2e9 < 2^31: one 16 x 16 product below 65.5 A */
    uint32_t dq = mag_ma < 65536u ? fix_umul16((uint16_t)mag_ma, (uint16_t)dt_us) : mag_ma * dt_us;
    int32_t dq_nc = charging ? soc_counter_mul_q16((int32_t)dq, p->charge_eff_q16) /* on charge */
                             : -(int32_t)dq;
    int32_t rem = s->rem_nc;
    /* the sum in wrapping arithmetic: it overflowed (a long time between reads, or large currents)
     * when both operands' signs differ from its sign; then chunks are carried */
    int32_t sum = (int32_t)((uint32_t)rem + (uint32_t)dq_nc);
    s->rem_nc = sum;
    if (((rem ^ sum) & (dq_nc ^ sum)) < 0)
        soc_counter_unwrap(s);
}

/* Carries the remainder's whole ppm into soc_ppm and clamps the charge to [0, Q_T]. */
void soc_counter_normalize(soc_counter_state_t *s);
/* SOC in ppm (0..1,000,000), rounded to the nearest ppm. */
int32_t soc_counter_soc_ppm(const soc_counter_state_t *s);
void soc_counter_clear_flags(soc_counter_state_t *s);
/* The SOC read's carry of this capacity takes the short division: nc_per_ppm (capacity_mah x
 * 3,600) a multiple of 256 below 2^24 (capacity_mah a multiple of 16 below 4,661 mAh; the car's
 * pack, 1,200 mAh, is). A build with SOC_COUNTER_SHORT_DIVISION_ONLY=1 (the VCU firmware: its
 * capacity is the compiled image's, which firmware/tools/vcu_coef_image.c checks with this) links
 * no other division for it. */
bool soc_counter_short_division(const soc_counter_params_t *p);

#endif
