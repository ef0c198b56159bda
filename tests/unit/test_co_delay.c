/* Unit tests of host/canopen/co_delay, the frame delay line of `drives sim --delay-ms/--jitter-ms`:
 * each frame is due at its arrival + the delay (+ a 0..jitter draw), frames leave in arrival
 * order (never overtaking), a full line refuses and counts, an off line holds nothing. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "host/canopen/co_delay.h"

static can_frame_t frame(unsigned i)
{
    can_frame_t f = {.id = 0x180 + (i & 0x7F), .dlc = 1};
    f.data[0] = (uint8_t)i;
    return f;
}

static void test_fixed_delay(void **st)
{
    (void)st;
    co_delay_t d;
    assert_int_equal(co_delay_init(&d, 0, 0, 1), 0);
    assert_false(co_delay_on(&d));
    co_delay_free(&d);
    assert_int_equal(co_delay_init(&d, 2000, 0, 1), 0);
    assert_true(co_delay_on(&d));
    can_frame_t f = frame(1), out = {0};
    assert_int_equal(co_delay_next_us(&d, 0), -1);
    assert_true(co_delay_push(&d, &f, 1000));
    f = frame(2);
    assert_true(co_delay_push(&d, &f, 1500));
    assert_int_equal(co_delay_next_us(&d, 1000), 2000);
    assert_false(co_delay_pop(&d, 2999, &out));
    assert_true(co_delay_pop(&d, 3000, &out));
    assert_int_equal(out.data[0], 1);
    assert_false(co_delay_pop(&d, 3499, &out));
    assert_int_equal(co_delay_next_us(&d, 3499), 1);
    assert_true(co_delay_pop(&d, 3500, &out));
    assert_int_equal(out.data[0], 2);
    assert_int_equal(co_delay_next_us(&d, 4000), -1);
    co_delay_free(&d);
}

static void test_jitter_keeps_order(void **st)
{
    (void)st;
    co_delay_t d;
    assert_int_equal(co_delay_init(&d, 1000, 3000, 7), 0);
    int64_t lo = INT64_MAX, hi = 0;
    for (unsigned i = 0; i < 1000; i++) {
        can_frame_t f = frame(i);
        assert_true(co_delay_push(&d, &f, (int64_t)i * 5000));
    }
    /* frames 5 ms apart: each due at arrival + 1 ms + a 0..3 ms draw, in order */
    unsigned next = 0;
    int64_t last_due = 0;
    for (int64_t t = 0; t < 6000000 && next < 1000; t += 10) {
        can_frame_t out = {0};
        while (co_delay_pop(&d, t, &out)) {
            assert_int_equal(out.data[0], (uint8_t)next);
            int64_t wait = t - (int64_t)next * 5000;
            assert_true(wait >= 1000);
            lo = wait < lo ? wait : lo;
            hi = wait > hi ? wait : hi;
            assert_true(t >= last_due);
            last_due = t;
            next++;
        }
    }
    assert_int_equal(next, 1000);
    assert_true(lo < 1100);              /* some drew no jitter */
    assert_true(hi > 3500 && hi < 4500); /* ~the full 3 ms drawn, plus the 10 us polling */
    /* frames closer than the jitter: each waits at least the delay and none overtakes */
    for (unsigned i = 0; i < 100; i++) {
        can_frame_t f = frame(i);
        assert_true(co_delay_push(&d, &f, 6000000 + (int64_t)i * 100));
    }
    can_frame_t out = {0};
    for (unsigned i = 0; i < 100; i++) {
        assert_true(co_delay_pop(&d, 7000000, &out));
        assert_int_equal(out.data[0], (uint8_t)i);
    }
    co_delay_free(&d);
}

static void test_full_line(void **st)
{
    (void)st;
    co_delay_t d;
    assert_int_equal(co_delay_init(&d, 5000, 0, 1), 0);
    can_frame_t f = frame(0);
    for (unsigned i = 0; i < CO_DELAY_FRAMES; i++)
        assert_true(co_delay_push(&d, &f, 0));
    assert_false(co_delay_push(&d, &f, 0));
    assert_int_equal(d.overflowed, 1);
    assert_int_equal(d.delayed, CO_DELAY_FRAMES);
    co_delay_free(&d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fixed_delay),
        cmocka_unit_test(test_jitter_keeps_order),
        cmocka_unit_test(test_full_line),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
