/* Drive-cycle trace code: 1 Hz samples of 0..1023 (the firmware's UDDS in 0.1 mph) as a Rice code
 * of their second differences, decoded forward by a cursor. The code is read with rom_read_u8()
 * (flash on the AVR), or, built with CYCLE_CODE_EXTERNAL_READ=1, with the user's
 * cycle_code_read_u8() (the VCU firmware: its EEPROM, firmware/vcu/cycle_nv.c); the FIL replay
 * decodes the same bytes from the ELF with this code. */
#ifndef CYCLE_CODE_H
#define CYCLE_CODE_H

#include <stddef.h>
#include <stdint.h>

#include "common/base/core_error.h"

/* Sample i's second difference d2 = v[i] - 2 v[i-1] + v[i-2] (v[-1] = v[-2] = 0), zigzag-mapped
 * (0, -1, 1, -2, ... -> 0, 1, 2, 3, ...) to z: z < 32 is z >> 2 one-bits, a zero-bit and z's low
 * two bits; z >= 32 is eight one-bits (the escape) and z in seven bits. Bits MSB first; the last
 * byte is padded with zero-bits. */
#define CYCLE_CODE_RICE_BITS 2u
#define CYCLE_CODE_ESCAPE_ONES 8u
#define CYCLE_CODE_ESCAPE_BITS 7u
#define CYCLE_CODE_D2_MIN (-64) /* z <= 127 */
#define CYCLE_CODE_D2_MAX 63
#define CYCLE_CODE_VALUE_MAX 1023u
/* worst case: every sample escaped, 15 bits */
#define CYCLE_CODE_MAX_BYTES(n) (((size_t)(n)*15u + 7u) / 8u)

#define CYCLE_CODE_NONE 0xFFFFu /* index before the first sample */

/* The cursor: the last sample decoded (index), the one before it, the first difference and the
 * unread bits; the last sample asked for. */
typedef struct {
    const uint8_t *code; /* the code's first byte (flash on the AVR) */
    const uint8_t *next; /* next byte to load */
    uint16_t count;      /* samples (1 .. CYCLE_CODE_NONE - 1) */
    uint16_t index;      /* of value; CYCLE_CODE_NONE before the first sample */
    uint16_t last;       /* the sample cycle_code_sample() returned last */
    int16_t value;       /* sample index */
    int16_t prev;        /* sample index - 1 */
    int16_t slope;       /* value - prev */
    uint8_t bits;        /* unread bits of the last byte loaded, MSB first, then a 1-bit */
} cycle_code_t;

#if CYCLE_CODE_EXTERNAL_READ
/* The byte at p (the user's address space), defined by the user. */
uint8_t cycle_code_read_u8(const uint8_t *p);
#endif

/* Encodes v[0..n) (n >= 2, each <= CYCLE_CODE_VALUE_MAX, |d2| within CYCLE_CODE_D2_MIN..MAX) into
 * out[0..cap); *len = bytes written. CORE_ERR_RANGE with *bad = the first sample out of range;
 * CORE_ERR_OVERFLOW when cap is too small (CYCLE_CODE_MAX_BYTES(n) always suffices). */
core_err_t cycle_code_encode(const uint16_t *v, uint16_t n, uint8_t *out, size_t cap, size_t *len,
                             uint16_t *bad);
/* A cursor at the start of code (count samples, >= 1). */
void cycle_code_init(cycle_code_t *c, const uint8_t *code, uint16_t count);
/* A cursor on code that starts itself: the first cycle_code_sample() (whichever sample) runs
 * cycle_code_init() on it, so the cursor then is what cycle_code_init() and that read make it, and
 * cycle_code_ahead() before that read decodes nothing. For a caller that reads before anything
 * else (the VCU's boot: 38 B less flash than cycle_code_init() inline there). */
static inline void cycle_code_attach(cycle_code_t *c, const uint8_t *code, uint16_t count)
{
    c->code = code;
    c->count = count;
    c->index = CYCLE_CODE_NONE; /* before every sample: the read starts from the code */
    c->last = 0;                /* not the index: cycle_code_ahead() waits */
}
/* Sample i (< count; a larger i reads the last sample): the two cached ones (the cursor's and the
 * one before) at once, a later one by decoding forward, an earlier one by decoding from the start
 * again. */
uint16_t cycle_code_sample(cycle_code_t *c, uint16_t i);
/* Decodes the sample after the one read last, when the cursor is not there yet (and there is one):
 * a caller reading forward calls it between reads (the VCU firmware: in its main loop, after the
 * control step), so the next read finds its sample decoded. Changes no sample's value. */
void cycle_code_ahead(cycle_code_t *c);

#endif
