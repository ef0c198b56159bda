/* Fixed-point gains and reciprocal (see fix_math.h). */
#include "fix_math.h"

#include <stdbool.h>

/* a b, 16 x 16 -> 32 bits. avr-gcc 5.4 only emits its widening multiply for operands it sees as
 * 16-bit from the start (not for halves cut out of 32-bit values): it calls the 32 x 32 __mulsi3
 * (about 60 cycles) instead. On cores with MUL the product is four MULs (about 20 cycles). */
#if defined(__GNUC__)
#define FIX_ALWAYS_INLINE __attribute__((always_inline))
#define FIX_NOINLINE __attribute__((noinline))
#else
#define FIX_ALWAYS_INLINE
#define FIX_NOINLINE
#endif

static inline FIX_ALWAYS_INLINE uint32_t fix_umul16(uint16_t a, uint16_t b)
{
#if defined(__AVR_HAVE_MUL__)
    uint32_t r;
    __asm__("mul  %A1, %A2\n\t"
            "movw %A0, r0\n\t"
            "mul  %B1, %B2\n\t"
            "movw %C0, r0\n\t"
            "mul  %A1, %B2\n\t"
            "add  %B0, r0\n\t"
            "adc  %C0, r1\n\t"
            "clr  __zero_reg__\n\t" /* eor: the carry survives */
            "adc  %D0, __zero_reg__\n\t"
            "mul  %B1, %A2\n\t"
            "add  %B0, r0\n\t"
            "adc  %C0, r1\n\t"
            "clr  __zero_reg__\n\t"
            "adc  %D0, __zero_reg__"
            : "=&r"(r)
            : "r"(a), "r"(b));
    return r;
#else
    return (uint32_t)a * b;
#endif
}

core_err_t fix_q16_from_float(fix_q16_t *g, float value)
{
    if (!g)
        return CORE_ERR_NULL;
    if (!(value >= 0.0f && value < 65535.99f))
        return CORE_ERR_PARAM;
    *g = (fix_q16_t)(value * 65536.0f + 0.5f);
    return CORE_OK;
}

/* |x| < 2^16: round(x g) from two products, in registers the caller need not save */
static FIX_NOINLINE uint32_t q16_apply_u16(fix_q16_t g, uint16_t x)
{
    return fix_umul16(x, (uint16_t)(g >> 16)) + ((fix_umul16(x, (uint16_t)g) + 0x8000u) >> 16);
}

/* |x| >= 2^16: two more products for the high half */
static FIX_NOINLINE uint32_t q16_apply_u32(fix_q16_t g, uint32_t x)
{
    uint16_t xh = (uint16_t)(x >> 16);
    return q16_apply_u16(g, (uint16_t)x) + (fix_umul16(xh, (uint16_t)(g >> 16)) << 16) +
           fix_umul16(xh, (uint16_t)g);
}

int32_t fix_q16_apply(fix_q16_t g, int32_t x)
{
    bool neg = x < 0;
    uint32_t ux = neg ? 0u - (uint32_t)x : (uint32_t)x;
    uint32_t r = ux < 0x10000ul ? q16_apply_u16(g, (uint16_t)ux) : q16_apply_u32(g, ux);
    return neg ? -(int32_t)r : (int32_t)r;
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

/* round(p / 2^sh), halves up */
static uint32_t shr_round_u32(uint32_t p, uint8_t sh)
{
    if (sh == 0)
        return p;
    if (sh > 32u)
        return 0u;
    return (shr_u32(p, (uint8_t)(sh - 1u)) + 1u) >> 1;
}

static int32_t fix_gain_apply(fix_gain_t g, int32_t x)
{
    bool neg = x < 0;
    uint32_t ux = neg ? 0u - (uint32_t)x : (uint32_t)x;
    if (ux < 0x10000ul) { /* the usual case: one 16 x 16 -> 32 product */
        uint32_t r = shr_round_u32(fix_umul16((uint16_t)ux, g.m), g.sh);
        return neg ? -(int32_t)r : (int32_t)r;
    }
    uint32_t hi = fix_umul16((uint16_t)(ux >> 16), g.m); /* two 16 x 16 -> 32 products */
    uint32_t lo = fix_umul16((uint16_t)ux, g.m);
    uint32_t r;
    if (g.sh >= 16u) {
        /* floor(|x| m / 2^16), then the remaining shift with rounding */
        uint32_t t = hi + (lo >> 16);
        uint8_t s = (uint8_t)(g.sh - 16u);
        if (s == 0)
            r = t + ((lo >> 15) & 1u);
        else
            r = (shr_u32(t, (uint8_t)(s - 1u)) + 1u) >> 1;
    } else if (g.sh == 0) {
        r = (hi << 16) + lo;
    } else {
        r = (hi << (16u - g.sh)) + ((shr_u32(lo, (uint8_t)(g.sh - 1u)) + 1u) >> 1);
    }
    return neg ? -(int32_t)r : (int32_t)r;
}

fix_gain_t fix_recip(uint32_t d)
{
    fix_gain_t g = {65535u, 0};
    if (d == 0)
        return g;
    /* d = dn 2^-e with dn in [2^15, 2^16) */
    int8_t e = 0;
    while (d >= 0x10000ul) {
        d >>= 1;
        e--;
    }
    if (d < 0x80u) {
        d <<= 8;
        e = (int8_t)(e + 8);
    }
    while (d < 0x8000ul) {
        d <<= 1;
        e++;
    }
    /* m = 2^31 / dn: seed 2^15 (48/17 - 32/17 D), D = dn / 2^16 (error within 1/17), then
     * m <- m + m (2^31 - dn m) / 2^31 twice (error squared each time) */
    int32_t m = 92521L - (int32_t)(fix_umul16((uint16_t)d, 61681u) >> 16);
    for (uint8_t i = 0; i < 2u; i++) {
        /* m <= 2^16 + small: dn m as 16 x 16 plus dn for the 17th bit */
        uint32_t dm = m >= 65536L ? fix_umul16((uint16_t)d, (uint16_t)(m - 65536L)) + ((uint32_t)d << 16)
                                  : fix_umul16((uint16_t)d, (uint16_t)m);
        int32_t err = (int32_t)(0x80000000ul - dm);
        m += (int32_t)((m * (err >> 15)) >> 16);
    }
    if (m > 65535L)
        m = 65535L;
    g.m = (uint16_t)m;
    g.sh = (uint8_t)(31 - e);
    return g;
}

int32_t fix_div(int32_t num, uint32_t den)
{
    return fix_gain_apply(fix_recip(den), num);
}
