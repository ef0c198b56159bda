/* Drive-cycle trace code (see cycle_code.h): the Rice code of the second differences and its
 * forward-decoding cursor. */
#include "common/vehicle/cycle_code.h"

#include "common/base/rom.h"

#if !CYCLE_CODE_EXTERNAL_READ
#define cycle_code_read_u8 rom_read_u8
#endif

#define CC_EMPTY 0x80u /* bits with only the marker left */

typedef struct {
    uint8_t *out;
    size_t cap, len;
    uint8_t acc, used; /* bits of the byte being filled */
} cc_writer_t;

static int cc_put(cc_writer_t *w, uint8_t value, uint8_t nbits)
{
    while (nbits--) {
        w->acc = (uint8_t)(w->acc << 1 | ((value >> nbits) & 1u));
        if (++w->used == 8u) {
            if (w->len >= w->cap)
                return -1;
            w->out[w->len++] = w->acc;
            w->acc = 0;
            w->used = 0;
        }
    }
    return 0;
}

core_err_t cycle_code_encode(const uint16_t *v, uint16_t n, uint8_t *out, size_t cap, size_t *len,
                             uint16_t *bad)
{
    if (!v || !out || !len || !bad)
        return CORE_ERR_NULL;
    if (n < 2)
        return CORE_ERR_EMPTY;
    cc_writer_t w = {out, cap, 0, 0, 0};
    int32_t prev = 0, slope = 0;
    for (uint16_t i = 0; i < n; i++) {
        int32_t d1 = (int32_t)v[i] - prev;
        int32_t d2 = d1 - slope;
        if (v[i] > CYCLE_CODE_VALUE_MAX || d2 < CYCLE_CODE_D2_MIN || d2 > CYCLE_CODE_D2_MAX) {
            *bad = i;
            return CORE_ERR_RANGE;
        }
        uint8_t z = (uint8_t)(d2 >= 0 ? 2 * d2 : -2 * d2 - 1);
        uint8_t q = (uint8_t)(z >> CYCLE_CODE_RICE_BITS);
        int e = 0;
        if (q < CYCLE_CODE_ESCAPE_ONES) {
            e |= cc_put(&w, (uint8_t)(0xFFu << 1), (uint8_t)(q + 1u)); /* q ones, a zero */
            e |= cc_put(&w, z, CYCLE_CODE_RICE_BITS);
        } else {
            e |= cc_put(&w, 0xFFu, CYCLE_CODE_ESCAPE_ONES);
            e |= cc_put(&w, z, CYCLE_CODE_ESCAPE_BITS);
        }
        if (e)
            return CORE_ERR_OVERFLOW;
        prev = v[i];
        slope = d1;
    }
    if (w.used && cc_put(&w, 0, (uint8_t)(8u - w.used)) != 0)
        return CORE_ERR_OVERFLOW;
    *len = w.len;
    return CORE_OK;
}

void cycle_code_init(cycle_code_t *c, const uint8_t *code, uint16_t count)
{
    c->code = code;
    c->next = code;
    c->count = count;
    c->index = CYCLE_CODE_NONE;
    c->last = 0; /* none read yet: differs from index, so cycle_code_ahead() waits */
    c->value = 0;
    c->prev = 0;
    c->slope = 0;
    c->bits = CC_EMPTY;
}

/* Decodes the sample after the cursor's: the bits one at a time, MSB first, from bytes kept with a
 * marker 1-bit below their unread bits (the reader in registers). */
static void cc_next(cycle_code_t *c)
{
    const uint8_t *next = c->next;
    uint8_t bits = c->bits;
    uint8_t q = 0; /* leading one-bits */
    uint8_t z = 0;
    uint8_t n = 0; /* bits of z still to read (0: reading the ones) */
    for (;;) {
        uint8_t bit;
        if (bits == CC_EMPTY) {
            uint8_t b = cycle_code_read_u8(next++);
            bit = b >> 7;
            bits = (uint8_t)(b << 1 | 1u);
        } else {
            bit = bits >> 7;
            bits = (uint8_t)(bits << 1);
        }
        if (n) {
            z = (uint8_t)(z << 1 | bit);
            if (--n == 0)
                break;
        } else if (!bit) { /* the Rice code's low bits follow */
            z = q;
            n = CYCLE_CODE_RICE_BITS;
        } else if (++q == CYCLE_CODE_ESCAPE_ONES) /* the escape: z follows whole */
            n = CYCLE_CODE_ESCAPE_BITS;
    }
    c->next = next;
    c->bits = bits;
    int16_t d2 = (int16_t)(z >> 1);
    c->slope = (int16_t)(c->slope + (z & 1u ? -d2 - 1 : d2));
    c->prev = c->value;
    c->value = (int16_t)(c->value + c->slope);
    c->index++; /* CYCLE_CODE_NONE + 1 = 0 */
}

uint16_t cycle_code_sample(cycle_code_t *c, uint16_t i)
{
    if (i >= c->count)
        i = (uint16_t)(c->count - 1u);
    c->last = i;
    if (i == c->index)
        return (uint16_t)c->value;
    if ((uint16_t)(i + 1u) == c->index)
        return (uint16_t)c->prev;
    if (i < c->index) /* an earlier sample, or none decoded yet: from the start */
        cycle_code_init(c, c->code, c->count), c->last = i;
    do
        cc_next(c);
    while (c->index != i);
    return (uint16_t)c->value;
}

void cycle_code_ahead(cycle_code_t *c)
{
    if (c->index == c->last && (uint16_t)(c->index + 1u) < c->count)
        cc_next(c);
}
