/* Fixed-point gains and division (see fix_math.h). */
#include "common/base/fix_math.h"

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

/* |x| < 2^16 in fix_q16_apply(): the product in call-clobbered registers beside the arguments
 * (g r22-r25, x r18-r19), so that the function saves no register. */
static inline FIX_ALWAYS_INLINE uint32_t q16_apply_u16(fix_q16_t g, uint16_t x)
{
#if defined(__AVR_HAVE_MUL__)
    uint16_t gl = (uint16_t)g, gh = (uint16_t)(g >> 16);
    register uint32_t r __asm__("r18");
    register uint16_t t __asm__("r26");
    register uint16_t xz __asm__("r30") = x;
    __asm__(FIX_Q16_U16_ASM : [r] "=&r"(r), [t] "=&r"(t) : [x] "r"(xz), [gl] "r"(gl), [gh] "r"(gh));
    return r;
#else
    return fix_q16_apply_u16(g, x);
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

/* On the AVR a restoring division with a 16-bit remainder: the
 * leading quotient bytes that are zero are skipped whole (byte moves), then one pass of about 14
 * cycles per quotient bit, so a quotient below 2^16 (every division of the step) costs about
 * 16 x 14 cycles instead of the ~650 of the 32-bit __udivmodsi4. */
FIX_NOINLINE uint32_t fix_udiv32_16(uint32_t n, uint16_t d)
{
#if defined(__AVR__)
    uint16_t r = 0;
    uint8_t bits = 32;
    if ((uint16_t)(n >> 16) < d) { /* the quotient has at most 16 bits */
        r = (uint16_t)(n >> 16);
        n <<= 16;
        bits = 16;
    }
    while (bits > 8u && r < 256u) { /* another zero quotient byte: shift a byte in */
        uint16_t t = (uint16_t)(r << 8 | (uint8_t)(n >> 24));
        if (t >= d)
            break;
        r = t;
        n <<= 8;
        bits = (uint8_t)(bits - 8u);
    }
    n = fix_udiv_passes(n, r, d, bits);
    return n;
#else
    return n / d;
#endif
}

/* den (0 counts as 1) and num halved together until den has 16 bits */
static uint16_t halve_to_16(uint32_t *num, uint32_t den)
{
    if (den == 0u)
        den = 1u;
    while (den > 0xFFFFu) {
        den >>= 1;
        *num >>= 1;
    }
    return (uint16_t)den;
}

int32_t fix_div(int32_t num, uint32_t den)
{
    bool neg = num < 0;
    uint32_t un = neg ? 0u - (uint32_t)num : (uint32_t)num;
    uint16_t d = halve_to_16(&un, den);
    uint32_t q = fix_udiv32_16(un + (d >> 1), d); /* un <= 2^31: no overflow */
    return neg ? -(int32_t)q : (int32_t)q;
}

uint16_t fix_div_sat16(uint32_t num, uint32_t den)
{
    uint16_t d = halve_to_16(&num, den);
    num = num > 0xFFFFFFFFu - (d >> 1) ? 0xFFFFFFFFu : num + (d >> 1); /* rounding, no wrap */
    return (uint16_t)(num >> 16) >= d ? 65535u : fix_udiv_short(num, d);
}
