/* Fixed-point gains and reciprocal (see fix_math.h). */
#include "fix_math.h"

#include <stdbool.h>

core_err_t fix_q16_from_float(fix_q16_t *g, float value)
{
    if (!g)
        return CORE_ERR_NULL;
    if (!(value >= 0.0f && value < 65535.99f))
        return CORE_ERR_PARAM;
    *g = (fix_q16_t)(value * 65536.0f + 0.5f);
    return CORE_OK;
}

/* |x| < 2^16: x g_hi + round(x g_lo / 2^16). On the AVR as eight MULs in one block (about 45
 * cycles, in the registers a call may clobber: no saves): byte 0 of x g_lo cannot carry into byte
 * 1, so only its high byte is kept (in the result's low byte until the rounding), and the rounding
 * bit is bit 7 of byte 1. r1 is the zero register again after every product pair. */
static inline FIX_ALWAYS_INLINE uint32_t q16_apply_u16(fix_q16_t g, uint16_t x)
{
    uint16_t gl = (uint16_t)g, gh = (uint16_t)(g >> 16);
#if defined(__AVR_HAVE_MUL__)
    uint32_t r;
    uint16_t t;
    __asm__("mul  %A[x], %A[gl]\n\t"
            "mov  %A[r], r1\n\t"
            "mul  %B[x], %B[gl]\n\t"
            "movw %A[t], r0\n\t"
            "mul  %A[x], %B[gl]\n\t"
            "add  %A[r], r0\n\t"
            "adc  %A[t], r1\n\t"
            "clr  __zero_reg__\n\t"
            "adc  %B[t], __zero_reg__\n\t"
            "mul  %B[x], %A[gl]\n\t"
            "add  %A[r], r0\n\t"
            "adc  %A[t], r1\n\t"
            "clr  __zero_reg__\n\t"
            "adc  %B[t], __zero_reg__\n\t"
            "lsl  %A[r]\n\t"
            "adc  %A[t], __zero_reg__\n\t"
            "adc  %B[t], __zero_reg__\n\t"
            "mul  %A[x], %A[gh]\n\t"
            "movw %A[r], r0\n\t"
            "mul  %B[x], %B[gh]\n\t"
            "movw %C[r], r0\n\t"
            "mul  %A[x], %B[gh]\n\t"
            "add  %B[r], r0\n\t"
            "adc  %C[r], r1\n\t"
            "clr  __zero_reg__\n\t"
            "adc  %D[r], __zero_reg__\n\t"
            "mul  %B[x], %A[gh]\n\t"
            "add  %B[r], r0\n\t"
            "adc  %C[r], r1\n\t"
            "clr  __zero_reg__\n\t"
            "adc  %D[r], __zero_reg__\n\t"
            "add  %A[r], %A[t]\n\t"
            "adc  %B[r], %B[t]\n\t"
            "adc  %C[r], __zero_reg__\n\t"
            "adc  %D[r], __zero_reg__"
            : [r] "=&r"(r), [t] "=&r"(t)
            : [x] "r"(x), [gl] "r"(gl), [gh] "r"(gh));
    return r;
#else
    return (uint32_t)x * gh + (((uint32_t)x * gl + 0x8000u) >> 16);
#endif
}

/* |x| >= 2^16: two more products for the high half */
static FIX_NOINLINE uint32_t q16_apply_u32(fix_q16_t g, uint32_t x)
{
    uint16_t xh = (uint16_t)(x >> 16);
    return q16_apply_u16(g, (uint16_t)x) + (fix_umul16(xh, (uint16_t)(g >> 16)) << 16) +
           fix_umul16(xh, (uint16_t)g);
}

/* |x| >= 2^16, either sign */
static FIX_NOINLINE int32_t q16_apply_wide(fix_q16_t g, int32_t x)
{
    bool neg = x < 0;
    uint32_t r = q16_apply_u32(g, neg ? 0u - (uint32_t)x : (uint32_t)x);
    return neg ? -(int32_t)r : (int32_t)r;
}

int32_t fix_q16_apply(fix_q16_t g, int32_t x)
{
    uint16_t hi = (uint16_t)((uint32_t)x >> 16); /* the usual cases: |x| < 2^16 */
    if (hi == 0u)
        return (int32_t)q16_apply_u16(g, (uint16_t)x);
    if (hi == 0xFFFFu && (uint16_t)x != 0u)
        return -(int32_t)q16_apply_u16(g, (uint16_t)(0u - (uint16_t)x));
    return q16_apply_wide(g, x); /* nothing live across the call: no saved registers here */
}

/* v >> sh for sh < 64, by bytes then bits: avr-gcc makes a constant byte shift a register move,
 * a variable shift a loop of one bit per pass */
static uint32_t shr_u32(uint32_t v, uint8_t sh)
{
    if (sh >= 32u)
        return 0u;
    if (sh >= 16u) {
        v >>= 16;
        sh = (uint8_t)(sh - 16u);
    }
    if (sh >= 8u) {
        v >>= 8;
        sh = (uint8_t)(sh - 8u);
    }
    return v >> sh;
}

/* x m / 2^sh for a reciprocal (sh >= 16: fix_recip()), rounded, halves away from zero */
static int32_t recip_apply(fix_recip_t g, int32_t x)
{
    bool neg = x < 0;
    uint32_t ux = neg ? 0u - (uint32_t)x : (uint32_t)x;
    uint32_t lo = fix_umul16((uint16_t)ux, g.m); /* two 16 x 16 -> 32 products */
    uint32_t t = fix_umul16((uint16_t)(ux >> 16), g.m) + (lo >> 16); /* floor(|x| m / 2^16) */
    uint8_t s = (uint8_t)(g.sh - 16u);
    uint32_t r = s == 0 ? t + ((uint16_t)lo >> 15) : (shr_u32(t, (uint8_t)(s - 1u)) + 1u) >> 1;
    return neg ? -(int32_t)r : (int32_t)r;
}

fix_recip_t fix_recip(uint32_t d)
{
    fix_recip_t g;
    if (d == 0) /* as 1: the largest gain */
        d = 1;
    /* d = dn 2^-e with dn in [2^15, 2^16) (the step's divisors have 13 to 18 bits: a few passes) */
    int8_t e = 0;
    while (d >= 0x10000ul) {
        d >>= 1;
        e--;
    }
    while (d < 0x8000ul) {
        d <<= 1;
        e++;
    }
    uint16_t dn = (uint16_t)d;
    /* m = 2^31 / dn: seed 2^15 (48/17 - 32/17 D), D = dn / 2^16 (error within 1/17), then twice
     * m <- m + m (2^31 - dn m) / 2^31 (the error squared each time), in 16 x 16 products: the
     * correction's factor (2^31 - dn m) / 2^15 is below 2^12 in magnitude */
    uint32_t m = 92521ul - (fix_umul16(dn, 61681u) >> 16);
    for (uint8_t i = 0; i < 2u; i++) {
        uint16_t m16 = m > 65535ul ? 65535u : (uint16_t)m;
        int32_t err = (int32_t)(0x80000000ul - fix_umul16(dn, m16));
        uint32_t abs_err = err < 0 ? 0u - (uint32_t)err : (uint32_t)err;
        /* abs_err >> 15 without a 15-pass shift loop: the high word doubled plus bit 15 */
        uint16_t mag = (uint16_t)((uint16_t)(abs_err >> 16) * 2u + ((uint16_t)abs_err >> 15));
        uint32_t corr = fix_umul16(m16, mag) >> 16;
        m = err < 0 ? m16 - corr : m16 + corr;
    }
    g.m = m > 65535ul ? 65535u : (uint16_t)m;
    g.sh = (uint8_t)(31 - e);
    return g;
}

int32_t fix_div(int32_t num, uint32_t den)
{
    return recip_apply(fix_recip(den), num);
}
