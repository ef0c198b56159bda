/* Unit tests of common/hev/hall_speed: constant speed, low speed over several windows, decay,
 * timeout. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "common/hev/hall_speed.h"

static const hall_speed_params_t P = {2000000u, 2, 1000000u}; /* 0.5 us ticks, 2 edges/rev, 0.5 s */

/* simulate edges at a constant rpm, window 10 ms, returns the last estimate */
static float run(hall_speed_state_t *s, double rpm, int windows, double *t_edge, uint16_t *count,
                 uint32_t *t_last, double *t_now)
{
    double period_ticks = rpm > 0 ? 2000000.0 * 60.0 / (rpm * 2.0) : 1e18;
    float v = 0;
    for (int w = 0; w < windows; w++) {
        *t_now += 20000.0;
        while (*t_edge + period_ticks <= *t_now) {
            *t_edge += period_ticks;
            (*count)++;
            *t_last = (uint32_t)(*t_edge);
        }
        v = hall_speed_update(s, &P, *count, *t_last, (uint32_t)*t_now);
    }
    return v;
}

static void test_constant_speeds(void **st)
{
    (void)st;
    const double rpms[] = {100.0, 600.0, 5000.0, 18000.0, 30000.0};
    for (unsigned i = 0; i < 5; i++) {
        hall_speed_state_t s;
        hall_speed_init(&s);
        double te = 0, tn = 0;
        uint16_t c = 0;
        uint32_t tl = 0;
        float v = run(&s, rpms[i], 300, &te, &c, &tl, &tn);
        assert_true(v > rpms[i] * 0.999 && v < rpms[i] * 1.001);
    }
}

static void test_stop_decays_then_zero(void **st)
{
    (void)st;
    hall_speed_state_t s;
    hall_speed_init(&s);
    double te = 0, tn = 0;
    uint16_t c = 0;
    uint32_t tl = 0;
    float v = run(&s, 3000.0, 100, &te, &c, &tl, &tn);
    assert_true(v > 2990.0f);
    /* no more edges */
    float prev = v;
    for (int w = 0; w < 49; w++) {
        tn += 20000.0;
        v = hall_speed_update(&s, &P, c, tl, (uint32_t)tn);
        assert_true(v <= prev);
        prev = v;
    }
    assert_true(v > 0.0f && v < 200.0f);
    tn += 40000.0;
    v = hall_speed_update(&s, &P, c, tl, (uint32_t)tn);
    assert_true(v == 0.0f);
}

static void test_tick_wrap(void **st)
{
    (void)st;
    hall_speed_state_t s;
    hall_speed_init(&s);
    double te = 4294967296.0 - 300000.0, tn = te;
    uint16_t c = 65500;
    uint32_t tl = (uint32_t)te;
    s.last_count = c;
    float v = 0;
    for (int w = 0; w < 50; w++) {
        tn += 20000.0;
        while (te + 20000.0 <= tn) { /* 3000 rpm = 100 edges/s: 20000 ticks */
            te += 20000.0;
            c++;
            tl = (uint32_t)(uint64_t)te;
        }
        v = hall_speed_update(&s, &P, c, tl, (uint32_t)(uint64_t)tn);
    }
    assert_true(v > 2999.0f && v < 3001.0f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_constant_speeds),
        cmocka_unit_test(test_stop_decays_then_zero),
        cmocka_unit_test(test_tick_wrap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
