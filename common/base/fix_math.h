/* Fixed-point arithmetic of the VCU control step: Q16 gains, 16 x 16 products and a short
 * division. The ATmega328P has an 8x8 multiplier and no divider: a float multiply costs about 154
 * cycles and a 32-bit division about 650 (docs/firmware.md has the figures). */
#ifndef FIX_MATH_H
#define FIX_MATH_H

#include <stdint.h>

#include "common/base/core_error.h"

#if defined(__GNUC__)
#define FIX_ALWAYS_INLINE __attribute__((always_inline))
#define FIX_NOINLINE __attribute__((noinline))
#else
#define FIX_ALWAYS_INLINE
#define FIX_NOINLINE
#endif

/* A constant non-negative gain x 65536 (0 .. 65535.99998, absolute resolution 2^-16): every
 * coefficient of the step is one, derived from the float parameters outside it. */
typedef uint32_t fix_q16_t;

/* value in [0, 65535.99]: the nearest Q16 gain; CORE_ERR_PARAM when negative, too large or not
 * finite. */
core_err_t fix_q16_from_float(fix_q16_t *g, float value);
/* round(x g) (halves away from zero); |x| < 2^16 takes two 16 x 16 -> 32 products, larger |x| four.
 * |x g| must be below 2^31. */
int32_t fix_q16_apply(fix_q16_t g, int32_t x);

/* round(x g) for 0 <= x < 2^16, inline (the hot products of the step; fix_q16_apply() takes any
 * x). x g_hi + round(x g_lo / 2^16): on the AVR eight MULs in one block, four for a gain below 1
 * (about 45 / 27 cycles): byte 0 of x g_lo cannot carry into byte 1, so only its high byte is
 * kept (in the result's low byte until the rounding), and the rounding bit is bit 7 of byte 1. r1
 * is the zero register again after every product pair. */
#define FIX_Q16_U16_ASM                                                                            \
    "mul  %A[x], %A[gl]\n\t"                                                                       \
    "mov  %A[r], r1\n\t"                                                                           \
    "mul  %B[x], %B[gl]\n\t"                                                                       \
    "movw %A[t], r0\n\t"                                                                           \
    "mul  %A[x], %B[gl]\n\t"                                                                       \
    "add  %A[r], r0\n\t"                                                                           \
    "adc  %A[t], r1\n\t"                                                                           \
    "clr  __zero_reg__\n\t"                                                                        \
    "adc  %B[t], __zero_reg__\n\t"                                                                 \
    "mul  %B[x], %A[gl]\n\t"                                                                       \
    "add  %A[r], r0\n\t"                                                                           \
    "adc  %A[t], r1\n\t"                                                                           \
    "clr  __zero_reg__\n\t"                                                                        \
    "adc  %B[t], __zero_reg__\n\t"                                                                 \
    "lsl  %A[r]\n\t"                                                                               \
    "adc  %A[t], __zero_reg__\n\t"                                                                 \
    "adc  %B[t], __zero_reg__\n\t"                                                                 \
    "cp   %A[gh], __zero_reg__\n\t" /* a gain below 1: the rounded x g_lo / 2^16 is all */         \
    "cpc  %B[gh], __zero_reg__\n\t"                                                                \
    "brne 1f\n\t"                                                                                  \
    "movw %A[r], %A[t]\n\t"                                                                        \
    "clr  %C[r]\n\t"                                                                               \
    "clr  %D[r]\n\t"                                                                               \
    "rjmp 2f\n"                                                                                    \
    "1:\n\t"                                                                                       \
    "mul  %A[x], %A[gh]\n\t"                                                                       \
    "movw %A[r], r0\n\t"                                                                           \
    "mul  %B[x], %B[gh]\n\t"                                                                       \
    "movw %C[r], r0\n\t"                                                                           \
    "mul  %A[x], %B[gh]\n\t"                                                                       \
    "add  %B[r], r0\n\t"                                                                           \
    "adc  %C[r], r1\n\t"                                                                           \
    "clr  __zero_reg__\n\t"                                                                        \
    "adc  %D[r], __zero_reg__\n\t"                                                                 \
    "mul  %B[x], %A[gh]\n\t"                                                                       \
    "add  %B[r], r0\n\t"                                                                           \
    "adc  %C[r], r1\n\t"                                                                           \
    "clr  __zero_reg__\n\t"                                                                        \
    "adc  %D[r], __zero_reg__\n\t"                                                                 \
    "add  %A[r], %A[t]\n\t"                                                                        \
    "adc  %B[r], %B[t]\n\t"                                                                        \
    "adc  %C[r], __zero_reg__\n\t"                                                                 \
    "adc  %D[r], __zero_reg__\n"                                                                   \
    "2:"

static inline FIX_ALWAYS_INLINE uint32_t fix_q16_apply_u16(fix_q16_t g, uint16_t x)
{
    uint16_t gl = (uint16_t)g, gh = (uint16_t)(g >> 16);
#if defined(__AVR_HAVE_MUL__)
    uint32_t r;
    uint16_t t;
    __asm__(FIX_Q16_U16_ASM : [r] "=&r"(r), [t] "=&r"(t) : [x] "r"(x), [gl] "r"(gl), [gh] "r"(gh));
    return r;
#else
    return (uint32_t)x * gh + (((uint32_t)x * gl + 0x8000u) >> 16);
#endif
}

/* round(x g) for |x| <= 32767 (halves away from zero), inline. */
static inline FIX_ALWAYS_INLINE int32_t fix_q16_apply_i16(fix_q16_t g, int16_t x)
{
    uint32_t r = fix_q16_apply_u16(g, (uint16_t)(x < 0 ? -x : x));
    return x < 0 ? -(int32_t)r : (int32_t)r;
}

/* fix_q16_apply() for |x| < 2^16, inline: the product of |x| with the sign put back (as
 * fix_q16_apply() does for these x). */
static inline FIX_ALWAYS_INLINE int32_t fix_q16_apply_i17(fix_q16_t g, int32_t x)
{
    uint32_t r = fix_q16_apply_u16(g, (uint16_t)(x < 0 ? -x : x));
    return x < 0 ? -(int32_t)r : (int32_t)r;
}

/* fix_q16_apply() with its usual case inline: 0 <= x < 2^16 takes fix_q16_apply_u16() (the same
 * product), any other x the call; the same result for every x. For the step's hot products whose
 * operand is almost always small and positive (no call, no argument moves). */
static inline FIX_ALWAYS_INLINE int32_t fix_q16_apply_fast(fix_q16_t g, int32_t x)
{
    if (((uint32_t)x >> 16) == 0u)
        return (int32_t)fix_q16_apply_u16(g, (uint16_t)x);
    return fix_q16_apply(g, x);
}

/* num / den rounded to the nearest (halves away from zero), den >= 1 (0 counts as 1). Exact for
 * den < 2^16; a larger den is halved, and num with it, until it has 16 bits (relative error below
 * 2^-15 then). About 280 AVR cycles for a quotient below 2^16 (a shift-and-subtract division with
 * a 16-bit remainder: no 32-bit division routine). */
int32_t fix_div(int32_t num, uint32_t den);
/* floor(n / d), d >= 1, exact (fix_div's division). */
uint32_t fix_udiv32_16(uint32_t n, uint16_t d);
/* num / den rounded (halves up) for num >= 0, with fix_div()'s arithmetic (den halved, and num
 * with it, until it has 16 bits), saturated at 65535: a short division only (a quotient the
 * caller clips anyway, like the throttle's). */
uint16_t fix_div_sat16(uint32_t num, uint32_t den);

/* The test and subtraction of one pass of the restoring division, after the shift of the quotient
 * register n (%[n]) into the remainder r (%[r]); loops on %[bits] (fix_udiv_passes, fix_udiv_q10).
 */
#define FIX_UDIV_PASS_ASM                                                                          \
    "brcs 2f\n\t"                                                                                  \
    "cp   %A[r], %A[d]\n\t"                                                                        \
    "cpc  %B[r], %B[d]\n\t"                                                                        \
    "brcs 3f\n"                                                                                    \
    "2:\n\t"                                                                                       \
    "sub  %A[r], %A[d]\n\t"                                                                        \
    "sbc  %B[r], %B[d]\n\t"                                                                        \
    "inc  %A[n]\n"                                                                                 \
    "3:\n\t"                                                                                       \
    "dec  %[bits]\n\t"                                                                             \
    "brne 1b"

/* The passes of the restoring division: n shifts left through the remainder r (< d), each
 * quotient bit enters n's low bit (r >= 2^16 after the shift means r > d: subtract); about 14
 * AVR cycles a pass. bits >= 1. (Host builds divide.) */
#if defined(__AVR__)
static inline FIX_ALWAYS_INLINE uint32_t fix_udiv_passes(uint32_t n, uint16_t r, uint16_t d,
                                                         uint8_t bits)
{
    __asm__("1:\n\t"
            "lsl  %A[n]\n\t"
            "rol  %B[n]\n\t"
            "rol  %C[n]\n\t"
            "rol  %D[n]\n\t"
            "rol  %A[r]\n\t"
            "rol  %B[r]\n\t" FIX_UDIV_PASS_ASM
            : [n] "+r"(n), [r] "+r"(r), [bits] "+r"(bits)
            : [d] "r"(d));
    return n;
}
#endif

/* floor(n / d) for a quotient known to fit 16 bits (n < d 2^16, d >= 1): the 16 passes of the
 * division with no skipping, inline (about 240 AVR cycles; the shifts are word moves). */
static inline FIX_ALWAYS_INLINE uint16_t fix_udiv_short(uint32_t n, uint16_t d)
{
#if defined(__AVR__)
    return (uint16_t)fix_udiv_passes(n << 16, (uint16_t)(n >> 16), d, 16);
#else
    return (uint16_t)(n / d);
#endif
}

/* floor(n / d) for a quotient known to fit 10 bits (n < d 2^10, d >= 1; the converter duty in per
 * mille): 10 passes on a 16-bit quotient register instead of fix_udiv_short()'s 16 on 32 bits,
 * the same result. The remainder and quotient registers start as n << 6 (n < 2^26: r = n >> 10,
 * q = the low 10 bits of n on top): n's bytes moved up by one and shifted right twice, no mask;
 * the passes unrolled (about 115 AVR cycles instead of 135 with the loop, for 160 B more). */
#define FIX_UDIV_Q10_PASS(k)                                                                       \
    "lsl  %A[q]\n\t"                                                                               \
    "rol  %B[q]\n\t"                                                                               \
    "rol  %A[r]\n\t"                                                                               \
    "rol  %B[r]\n\t"                                                                               \
    "brcs 4" k "f\n\t"                                                                             \
    "cp   %A[r], %A[d]\n\t"                                                                        \
    "cpc  %B[r], %B[d]\n\t"                                                                        \
    "brcs 5" k "f\n"                                                                               \
    "4" k ":\n\t"                                                                                  \
    "sub  %A[r], %A[d]\n\t"                                                                        \
    "sbc  %B[r], %B[d]\n\t"                                                                        \
    "inc  %A[q]\n"                                                                                 \
    "5" k ":\n\t"

static inline FIX_ALWAYS_INLINE uint16_t fix_udiv_q10(uint32_t n, uint16_t d)
{
#if defined(__AVR__)
    uint16_t r, q;
    uint8_t t;
    __asm__("clr  %A[q]\n\t" /* r:q:t = n << 8 (5 bytes, t < 4), then >> 2 */
            "mov  %B[q], %A[x]\n\t"
            "mov  %A[r], %B[x]\n\t"
            "mov  %B[r], %C[x]\n\t"
            "mov  %[t], %D[x]\n\t"
            "lsr  %[t]\n\t"
            "ror  %B[r]\n\t"
            "ror  %A[r]\n\t"
            "ror  %B[q]\n\t"
            "ror  %A[q]\n\t"
            "lsr  %[t]\n\t"
            "ror  %B[r]\n\t"
            "ror  %A[r]\n\t"
            "ror  %B[q]\n\t"
            "ror  %A[q]\n" FIX_UDIV_Q10_PASS("0") FIX_UDIV_Q10_PASS("1") FIX_UDIV_Q10_PASS("2")
                FIX_UDIV_Q10_PASS("3") FIX_UDIV_Q10_PASS("4") FIX_UDIV_Q10_PASS("5")
                    FIX_UDIV_Q10_PASS("6") FIX_UDIV_Q10_PASS("7") FIX_UDIV_Q10_PASS("8")
                        FIX_UDIV_Q10_PASS("9")
            : [r] "=&r"(r), [q] "=&r"(q), [t] "=&r"(t)
            : [x] "r"(n), [d] "r"(d));
    return q;
#else
    return (uint16_t)(n / d);
#endif
}

/* a b, 16 x 16 -> 32 bits. avr-gcc 5.4 only emits its widening multiply for operands it sees as
 * 16-bit from the start (not for halves cut out of 32-bit values): it calls the 32 x 32 __mulsi3
 * (about 60 cycles) instead. On cores with MUL the product is four MULs (about 20 cycles). */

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

/* The nearest integer (halves away from zero), for deriving the step's integers from floats. */
static inline int32_t fix_round_i32(float x)
{
    return (int32_t)(x < 0.0f ? x - 0.5f : x + 0.5f);
}

/* x >> 4 (arithmetic, as gcc shifts a negative int32 on every target): avr-gcc -Os shifts by a
 * constant in a loop of one-bit shifts (about 29 cycles for 4 bits), this is the four unrolled
 * (16). */
#define FIX_ASR1_I32_ASM "asr  %D0\n\tror  %C0\n\tror  %B0\n\tror  %A0\n\t" /* x >>= 1 */
static inline FIX_ALWAYS_INLINE int32_t fix_asr4_i32(int32_t x)
{
#if defined(__AVR__)
    __asm__(FIX_ASR1_I32_ASM FIX_ASR1_I32_ASM FIX_ASR1_I32_ASM FIX_ASR1_I32_ASM : "+r"(x));
    return x;
#else
    return x >> 4;
#endif
}

static inline int32_t fix_clamp_i32(int32_t x, int32_t lo, int32_t hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

#endif
