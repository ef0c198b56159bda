/* Sample sinks: the SPSC ring (order, full = dropped and counted, wrap-around), the threaded sink
 * (all delivered in order when the consumer keeps up; a stalled consumer never blocks the
 * producer and its losses are counted), the fan-out (one failing sink does not starve others). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <time.h>

#include <cmocka.h>

#include "host/sink/sample_buffer.h"
#include "host/sink/sample_ring.h"
#include "host/sink/sink_thread.h"

static sample_t tagged(uint64_t k)
{
    sample_t s = {.kind = SAMPLE_BENCH};
    s.u.bench.tick = k;
    s.u.bench.friction_j = -(double)k;
    return s;
}

static void ring_order_and_overflow(void **state)
{
    (void)state;
    sample_ring_t r;
    assert_int_equal(sample_ring_init(&r, 3), -1); /* not a power of two */
    assert_int_equal(sample_ring_init(&r, 8), 0);
    sample_t out;
    assert_false(sample_ring_pop(&r, &out));
    uint64_t next_in = 0, next_out = 0;
    /* 1,000 rounds of 5 in / 5 out wrap the 32-bit indices' low bits many times */
    for (int round = 0; round < 1000; round++) {
        for (int i = 0; i < 5; i++) {
            sample_t s = tagged(next_in++);
            assert_true(sample_ring_push(&r, &s));
        }
        assert_int_equal(sample_ring_count(&r), 5);
        for (int i = 0; i < 5; i++) {
            assert_true(sample_ring_pop(&r, &out));
            assert_int_equal(out.u.bench.tick, next_out);
            assert_true(out.u.bench.friction_j == -(double)next_out);
            next_out++;
        }
    }
    for (int i = 0; i < 8; i++) {
        sample_t s = tagged(100 + (uint64_t)i);
        assert_true(sample_ring_push(&r, &s));
    }
    sample_t s = tagged(999);
    assert_false(sample_ring_push(&r, &s));
    assert_false(sample_ring_push(&r, &s));
    assert_int_equal(r.dropped, 2);
    assert_true(sample_ring_pop(&r, &out));
    assert_int_equal(out.u.bench.tick, 100); /* the oldest is kept, the newest dropped */
    sample_ring_free(&r);
}

static void thread_delivers_in_order(void **state)
{
    (void)state;
    sample_buffer_t buf;
    assert_int_equal(sample_buffer_init(&buf, 20000), 0);
    sample_sink_t down = sample_buffer_bind(&buf);
    sink_thread_t t;
    char err[128];
    assert_int_equal(sink_thread_start(&t, 1u << 14, &down, err, sizeof err), 0);
    sample_sink_t s = sink_thread_bind(&t);
    for (uint64_t k = 0; k < 20000; k++) {
        sample_t x = tagged(k);
        assert_int_equal(s.put(s.ctx, &x), 0);
        if (k % 1000 == 999) { /* a producer at a pace the consumer can follow */
            struct timespec ts = {0, 2000000};
            nanosleep(&ts, NULL);
        }
    }
    assert_int_equal(s.close(s.ctx, err, sizeof err), 0);
    assert_int_equal(sink_thread_dropped(&t), 0);
    assert_int_equal(buf.count, 20000);
    for (size_t i = 0; i < buf.count; i++)
        assert_int_equal(buf.items[i].u.bench.tick, i);
    sink_thread_free(&t);
    sample_buffer_free(&buf);
}

/* A consumer stuck in a slow write: puts return at once; what did not fit is counted. */
typedef struct {
    uint64_t got;
} slow_t;

static int slow_put(void *ctx, const sample_t *s)
{
    (void)s;
    slow_t *w = ctx;
    w->got++;
    struct timespec ts = {0, 1000000}; /* 1 ms per sample */
    nanosleep(&ts, NULL);
    return 0;
}

static void stalled_consumer_drops(void **state)
{
    (void)state;
    slow_t w = {0};
    sample_sink_t down = {.ctx = &w, .name = "slow", .put = slow_put};
    sink_thread_t t;
    char err[128];
    assert_int_equal(sink_thread_start(&t, 64, &down, err, sizeof err), 0);
    sample_sink_t s = sink_thread_bind(&t);
    const uint64_t n = 5000;
    for (uint64_t k = 0; k < n; k++) {
        sample_t x = tagged(k);
        s.put(s.ctx, &x);
    }
    assert_int_equal(s.close(s.ctx, err, sizeof err), 0);
    uint64_t dropped = sink_thread_dropped(&t);
    print_message("stalled consumer: %llu delivered, %llu dropped of %llu\n",
                  (unsigned long long)w.got, (unsigned long long)dropped, (unsigned long long)n);
    assert_true(dropped > 0);
    assert_int_equal(w.got + dropped, n); /* nothing lost without being counted */
    sink_thread_free(&t);
}

static int failing_put(void *ctx, const sample_t *s)
{
    (void)s;
    (*(int *)ctx)++;
    return -1;
}

static void fan_out_isolates_failures(void **state)
{
    (void)state;
    int calls = 0;
    sample_sink_t bad = {.ctx = &calls, .name = "bad", .put = failing_put};
    sample_buffer_t buf;
    assert_int_equal(sample_buffer_init(&buf, 10), 0);
    sample_sink_t good = sample_buffer_bind(&buf);
    sink_fan_t fan;
    sink_fan_init(&fan);
    assert_int_equal(sink_fan_add(&fan, &bad), 0);
    assert_int_equal(sink_fan_add(&fan, &good), 0);
    sample_sink_t f = sink_fan_bind(&fan);
    for (uint64_t k = 0; k < 12; k++) {
        sample_t x = tagged(k);
        f.put(f.ctx, &x);
    }
    assert_int_equal(calls, 1);      /* the failed sink is not called again */
    assert_int_equal(buf.count, 10); /* the good one got every sample that fitted */
    assert_int_equal(buf.dropped, 2);
    for (int i = 0; i < SINK_FAN_MAX - 2; i++)
        assert_int_equal(sink_fan_add(&fan, &good), 0);
    assert_int_equal(sink_fan_add(&fan, &good), -1);
    sample_buffer_free(&buf);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(ring_order_and_overflow),
        cmocka_unit_test(thread_delivers_in_order),
        cmocka_unit_test(stalled_consumer_drops),
        cmocka_unit_test(fan_out_isolates_failures),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
