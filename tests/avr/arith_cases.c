/* The cases of arith_cases.h: integers only, the same on every target (no float, no libc). */
#include "tests/avr/arith_cases.h"

#include "common/base/fix_math.h"
#include "common/hev/soc_counter.h"

typedef struct {
    uint32_t hash;
    uint32_t count;
    uint32_t rng;
} arith_t;

static uint32_t next(arith_t *a) /* xorshift32 */
{
    uint32_t x = a->rng;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    a->rng = x;
    return x;
}

static void put(arith_t *a, uint32_t v) /* FNV-1a, the four bytes little-endian */
{
    for (uint8_t i = 0; i < 4u; i++) {
        a->hash = (a->hash ^ (uint8_t)(v >> (8u * i))) * 16777619u;
    }
    a->count++;
}

/* a value of 1..32 significant bits, each width equally likely */
static uint32_t log_value(arith_t *a)
{
    uint8_t bits = (uint8_t)(next(a) % 32u + 1u);
    uint32_t v = next(a);
    return bits >= 32u ? v : (v & ((1ul << bits) - 1u)) | (1ul << (bits - 1u));
}

static uint8_t width(uint32_t v)
{
    uint8_t w = 0;
    while (v) {
        w++;
        v >>= 1;
    }
    return w;
}

static void q16_case(arith_t *a, fix_q16_t g, int32_t x)
{
    put(a, (uint32_t)fix_q16_apply(g, x));
}

/* soc_counter_unwrap() (assembly on the AVR) on rem + dq, when that sum overflows int32: the
 * remainder and the SOC after it */
static void unwrap_case(arith_t *a, soc_counter_state_t *st, int32_t rem, int32_t dq)
{
    int32_t sum = (int32_t)((uint32_t)rem + (uint32_t)dq);
    if (((rem ^ sum) & (dq ^ sum)) >= 0)
        return; /* no overflow: not a case */
    st->soc_ppm = 500000;
    st->rem_nc = sum;
    soc_counter_unwrap(st);
    put(a, (uint32_t)st->rem_nc);
    put(a, (uint32_t)st->soc_ppm);
}

uint32_t arith_cases_hash(uint16_t n, uint32_t *count)
{
    arith_t a = {2166136261u, 0, 0x9E3779B9u};
    static const uint32_t edge_d[] = {1u,     2u,     3u,     255u,   256u,
                                      32767u, 32768u, 32769u, 65534u, 65535u};
    static const uint32_t edge_n[] = {0u,          1u,          65535u,     65536u,
                                      0x7FFFFFFFu, 0x80000000u, 0xFFFFFFFFu};
    for (uint8_t i = 0; i < sizeof edge_d / sizeof edge_d[0]; i++)
        for (uint8_t j = 0; j < sizeof edge_n / sizeof edge_n[0]; j++) {
            put(&a, fix_udiv32_16(edge_n[j], (uint16_t)edge_d[i]));
            put(&a, (uint32_t)fix_div((int32_t)(edge_n[j] >> 1), edge_d[i]));
            put(&a, (uint32_t)fix_div(-(int32_t)(edge_n[j] >> 1), edge_d[i] << 8));
            uint32_t nb =
                (edge_n[j] & 0xFFFFu) | ((uint32_t)(edge_d[i] - 1u) << 16); /* quotient < 2^16 */
            put(&a, fix_udiv_short(nb, (uint16_t)edge_d[i]));
            /* quotient < 2^10: the largest, and the edge numerators below it */
            put(&a, fix_udiv_q10(1023u * edge_d[i] + edge_d[i] - 1u, (uint16_t)edge_d[i]));
            put(&a, fix_udiv_q10(edge_n[j] % (edge_d[i] << 10), (uint16_t)edge_d[i]));
            put(&a, fix_div_sat16(edge_n[j], edge_d[i] << (i & 7u)));
            put(&a, fix_q16_apply_u16(edge_n[j], (uint16_t)edge_d[i]));
            put(&a, (uint32_t)fix_q16_apply_i16(
                        edge_n[j],
                        (int16_t)(edge_d[i] == 32768u ? -32767 : -(int32_t)(edge_d[i] & 0x7FFFu))));
        }
    /* the coulomb counter's early carry on four capacities (1 mAh to the largest: one chunk or
     * two), samples up to the largest (|i| dt <= 2e9 nC), both signs */
    static const uint32_t caps_mah[] = {1u, 100u, 1200u, SOC_COUNTER_MAX_CAPACITY_MAH};
    soc_counter_state_t st[sizeof caps_mah / sizeof caps_mah[0]];
    for (uint8_t c = 0; c < sizeof caps_mah / sizeof caps_mah[0]; c++) {
        soc_counter_params_t p = {
            .capacity_mah = caps_mah[c], .charge_eff_q16 = 65535, .calibration_samples = 1};
        soc_counter_init(&st[c], &p, 500000);
        static const int32_t edge_dq[] = {1, 2, 1000, 2000000000};
        for (uint8_t j = 0; j < sizeof edge_dq / sizeof edge_dq[0]; j++) {
            unwrap_case(&a, &st[c], INT32_MAX, edge_dq[j]);
            unwrap_case(&a, &st[c], INT32_MAX - edge_dq[j] + 1, edge_dq[j]);
            unwrap_case(&a, &st[c], INT32_MIN, -edge_dq[j]);
            unwrap_case(&a, &st[c], INT32_MIN + edge_dq[j] - 1, -edge_dq[j]);
        }
    }
    for (uint16_t k = 0; k < n; k++) {
        uint32_t r = next(&a), s = next(&a);
        /* a remainder near a limit and a sample of the same sign */
        uint8_t c = (uint8_t)(r & 3u);
        int32_t dq = (int32_t)(s % 2000000000u) + 1;
        int32_t rem = (int32_t)(INT32_MAX - (int32_t)(r % (uint32_t)dq));
        unwrap_case(&a, &st[c], rem, dq);
        unwrap_case(&a, &st[c], -rem - 1, -dq);
        put(&a, fix_umul16((uint16_t)r, (uint16_t)(r >> 16)));
        /* Q16 gain x value with |x g| < 2^46 (the documented |x g / 2^16| < 2^31 with margin) */
        fix_q16_t g = log_value(&a);
        uint8_t gw = width(g), sh = (uint8_t)(gw > 15u ? gw - 15u : 0u);
        q16_case(&a, g, (int32_t)s >> sh);
        put(&a, fix_q16_apply_u16(g, (uint16_t)r));
        put(&a, (uint32_t)fix_q16_apply_i16(g, (int16_t)((int32_t)(r & 0xFFFFu) - 32767 > 32767
                                                             ? 32767
                                                             : (int32_t)(r & 0xFFFFu) - 32767)));
        /* divisions: divisor of any width for fix_div, 1..65535 for the short ones */
        uint32_t den = log_value(&a);
        put(&a, (uint32_t)fix_div((int32_t)s >> (r % 31u), den));
        uint16_t d16 = (uint16_t)(log_value(&a) & 0xFFFFu);
        d16 = d16 ? d16 : 1u;
        put(&a, fix_udiv32_16(next(&a) >> (s % 32u), d16));
        uint32_t nb = (r & 0xFFFFu) | ((uint32_t)(s % d16) << 16);
        put(&a, fix_udiv_short(nb, d16));
        put(&a, fix_udiv_q10((r % 1024u) * d16 + s % d16, d16));
        put(&a, fix_div_sat16(r >> 1, den));
    }
    *count = a.count;
    return a.hash;
}
