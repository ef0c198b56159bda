/* Unit tests of the drive-cycle trace code (common/vehicle/cycle_code): the UDDS of
 * data/cycles/udds.csv through the encoder and the cursor (forward, backward, random, with the
 * firmware's look-ahead), the code's range limits and its refusals. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "tests/unit/udds_decimph.h"

#include "common/vehicle/cycle_code.h"

#define UDDS_CSV "data/cycles/udds.csv"
#define MAX_N 4096u

static uint16_t v[MAX_N];
static uint8_t code[CYCLE_CODE_MAX_BYTES(MAX_N)];

/* The UDDS in whole 0.1 mph (tests/unit/udds_decimph.h). */
static uint16_t load_udds(void)
{
    return udds_decimph(v, MAX_N);
}

static void udds_round_trips_every_sample(void **state)
{
    (void)state;
    uint16_t n = load_udds();
    assert_int_equal(n, 1370);
    size_t len;
    uint16_t bad;
    assert_int_equal(cycle_code_encode(v, n, code, sizeof code, &len, &bad), CORE_OK);
    /* the table the firmware carries: 766 B (10-bit packing took 1,713 B) */
    assert_int_equal(len, 766);
    cycle_code_t c;
    cycle_code_init(&c, code, n);
    for (uint16_t i = 0; i < n; i++)
        assert_int_equal(cycle_code_sample(&c, i), v[i]);
    assert_true(c.next == code + len); /* every byte used, none beyond */
    assert_int_equal(cycle_code_sample(&c, (uint16_t)(n + 5u)), v[n - 1]); /* beyond: the last */
    for (uint16_t i = n; i-- > 0;) /* backward: the cached one before, else from the start */
        assert_int_equal(cycle_code_sample(&c, i), v[i]);
    for (uint32_t k = 0; k < 5000u; k++) { /* jumps both ways: a stride prime to n */
        uint16_t i = (uint16_t)(k * 787u % n);
        assert_int_equal(cycle_code_sample(&c, i), v[i]);
    }
}

/* A cursor attached (cycle_code_attach(): no decoding state) starts itself at its first read: then
 * and after every later read it is field for field the cursor cycle_code_init() gives, read the
 * same way; cycle_code_ahead() before the first read decodes nothing. */
static void attached_cursor_is_an_initialised_one(void **state)
{
    (void)state;
    uint16_t n = load_udds();
    size_t len;
    uint16_t bad;
    assert_int_equal(cycle_code_encode(v, n, code, sizeof code, &len, &bad), CORE_OK);
    static const uint16_t first[] = {0, 7, 1369};
    for (size_t f = 0; f < sizeof first / sizeof first[0]; f++) {
        cycle_code_t a, b;
        memset(&a, 0x5A, sizeof a); /* whatever was there before */
        cycle_code_attach(&a, code, n);
        cycle_code_ahead(&a);
        assert_int_equal(a.index, CYCLE_CODE_NONE);
        cycle_code_init(&b, code, n);
        for (uint16_t i = first[f]; i < n; i = (uint16_t)(i + 1u)) {
            assert_int_equal(cycle_code_sample(&a, i), v[i]);
            assert_int_equal(cycle_code_sample(&b, i), v[i]);
            assert_true(a.code == b.code && a.next == b.next && a.count == b.count &&
                        a.index == b.index && a.last == b.last && a.value == b.value &&
                        a.prev == b.prev && a.slope == b.slope && a.bits == b.bits);
            cycle_code_ahead(&a);
            cycle_code_ahead(&b);
        }
    }
}

/* The VCU's pattern: samples 0 and 1 while stopped, then one sample a second ahead, the main loop
 * calling cycle_code_ahead() between steps: every read after the first two finds its sample
 * decoded (no decoding inside the read), and the look-ahead never runs away. */
static void lookahead_decodes_one_sample_ahead(void **state)
{
    (void)state;
    uint16_t n = load_udds();
    size_t len;
    uint16_t bad;
    assert_int_equal(cycle_code_encode(v, n, code, sizeof code, &len, &bad), CORE_OK);
    cycle_code_t c;
    cycle_code_init(&c, code, n);
    cycle_code_ahead(&c); /* nothing read yet: nothing decoded */
    assert_int_equal(c.index, CYCLE_CODE_NONE);
    assert_int_equal(cycle_code_sample(&c, 0), v[0]);
    assert_int_equal(cycle_code_sample(&c, 1), v[1]);
    for (uint16_t i = 2; i < n; i++) {
        for (int k = 0; k < 3; k++) /* several main-loop passes between two reads */
            cycle_code_ahead(&c);
        assert_int_equal(c.index, i); /* exactly one sample ahead of the last read */
        cycle_code_t before = c;
        assert_int_equal(cycle_code_sample(&c, i), v[i]);
        assert_true(c.next == before.next && c.bits == before.bits); /* a hit: nothing decoded */
        assert_int_equal(cycle_code_sample(&c, (uint16_t)(i - 1u)), v[i - 1]); /* the one before */
        assert_int_equal(cycle_code_sample(&c, i), v[i]);
    }
    cycle_code_ahead(&c); /* at the end: stays on the last sample */
    assert_int_equal(c.index, n - 1u);
    assert_int_equal(cycle_code_sample(&c, (uint16_t)(n - 1u)), v[n - 1]);
}

/* The code's limits: the escape at both ends of the second difference, the largest value, the
 * shortest and longest Rice codes. */
static void range_limits_round_trip(void **state)
{
    (void)state;
    uint16_t n = 0;
    v[n++] = 63;                   /* d2 63 (v[-1] = v[-2] = 0): the escape, z = 126 */
    v[n++] = 62;                   /* d2 -64, z = 127 */
    v[n++] = 0;                    /* d2 -61 */
    v[n++] = 0;                    /* d2 62 */
    for (int i = 0; i < 32; i++) { /* up by 31 a sample: d2 31 once, then 0 */
        v[n] = (uint16_t)(v[n - 1] + 31u);
        n++;
    }
    v[n++] = 1023;                 /* the largest value (992 + 31) */
    for (int i = 0; i < 17; i++) { /* down by 31 a sample: d2 -62 once, then 0 (to 496) */
        v[n] = (uint16_t)(v[n - 1] - 31u);
        n++;
    }
    v[n] = v[n - 1]; /* d2 31: slope 0 */
    n++;
    for (int z = 0; z < 32; z++) { /* every z below the escape once, each undone at once */
        int d2 = z & 1 ? -(z >> 1) - 1 : z >> 1;
        v[n] = (uint16_t)(v[n - 1] + d2); /* d2, slope d2 */
        n++;
        v[n] = v[n - 1]; /* -d2, slope 0 */
        n++;
    }
    size_t len;
    uint16_t bad;
    assert_int_equal(cycle_code_encode(v, n, code, sizeof code, &len, &bad), CORE_OK);
    assert_true(len <= CYCLE_CODE_MAX_BYTES(n));
    cycle_code_t c;
    cycle_code_init(&c, code, n);
    for (uint16_t i = 0; i < n; i++)
        assert_int_equal(cycle_code_sample(&c, i), v[i]);
    /* all escapes: the worst case fits CYCLE_CODE_MAX_BYTES exactly */
    for (uint16_t i = 0; i < 8; i++)
        v[i] = i & 1 ? 0 : 16; /* d2 16, -32, 32, -32, ...: z >= 32 */
    assert_int_equal(cycle_code_encode(v, 8, code, CYCLE_CODE_MAX_BYTES(8), &len, &bad), CORE_OK);
    cycle_code_init(&c, code, 8);
    for (uint16_t i = 0; i < 8; i++)
        assert_int_equal(cycle_code_sample(&c, i), v[i]);
}

static void refusals(void **state)
{
    (void)state;
    size_t len = 99;
    uint16_t bad = 0;
    uint16_t w[4] = {0, 10, 20, 30};
    assert_int_equal(cycle_code_encode(NULL, 4, code, sizeof code, &len, &bad), CORE_ERR_NULL);
    assert_int_equal(cycle_code_encode(w, 4, NULL, sizeof code, &len, &bad), CORE_ERR_NULL);
    assert_int_equal(cycle_code_encode(w, 1, code, sizeof code, &len, &bad), CORE_ERR_EMPTY);
    assert_int_equal(cycle_code_encode(w, 4, code, 0, &len, &bad), CORE_ERR_OVERFLOW);
    assert_int_equal(len, 99); /* untouched on a refusal */
    w[2] = 1024;               /* above 10 bits */
    assert_int_equal(cycle_code_encode(w, 4, code, sizeof code, &len, &bad), CORE_ERR_RANGE);
    assert_int_equal(bad, 2);
    w[2] = 84; /* d2 = 84 - 20 - 10 = 64: one above the escape's range */
    assert_int_equal(cycle_code_encode(w, 4, code, sizeof code, &len, &bad), CORE_ERR_RANGE);
    assert_int_equal(bad, 2);
    w[2] = 83; /* 63: fits; then d2 of sample 3 = (30 - 83) - 63 = -116 */
    assert_int_equal(cycle_code_encode(w, 4, code, sizeof code, &len, &bad), CORE_ERR_RANGE);
    assert_int_equal(bad, 3);
    uint16_t first[2] = {64, 64}; /* the first sample's d2 is the sample itself */
    assert_int_equal(cycle_code_encode(first, 2, code, sizeof code, &len, &bad), CORE_ERR_RANGE);
    assert_int_equal(bad, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(udds_round_trips_every_sample),
        cmocka_unit_test(lookahead_decodes_one_sample_ahead),
        cmocka_unit_test(attached_cursor_is_an_initialised_one),
        cmocka_unit_test(range_limits_round_trip),
        cmocka_unit_test(refusals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
