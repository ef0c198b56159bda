/* Unit tests of common/base/pi_ctrl: proportional/integral action, limits, anti-windup, bumpless.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "common/base/pi_ctrl.h"

static const pi_params_t P = {.kp = 2.0f, .ki_ps = 10.0f, .out_min = -5.0f, .out_max = 5.0f};

static void integrates_and_adds_feedforward(void **state)
{
    (void)state;
    pi_state_t s = {0};
    float u = pi_step(&s, &P, 0.1f, 1.0f, 0.01f);
    assert_float_equal(u, 1.0 + 0.2 + 10.0 * 0.1 * 0.01, 1e-6);
    for (int i = 0; i < 99; i++)
        u = pi_step(&s, &P, 0.1f, 1.0f, 0.01f);
    assert_float_equal(s.integral, 1.0, 1e-5); /* 10 * 0.1 * 1 s */
    assert_float_equal(u, 2.2, 1e-5);
}

static void anti_windup(void **state)
{
    (void)state;
    pi_state_t s = {0};
    /* Saturate hard for 10 s. */
    for (int i = 0; i < 1000; i++)
        pi_step(&s, &P, 100.0f, 0.0f, 0.01f);
    assert_true(s.saturated);
    assert_true(s.integral <= P.out_max);
    /* Reverse the error: the output must leave the limit at once (no wound-up integral to
     * unwind), i.e. within one step the output is below the limit. */
    float u = pi_step(&s, &P, -1.0f, 0.0f, 0.01f);
    assert_true(u < P.out_max);
    /* Without conditional integration the integral would be 10 * 100 * 10 = 10,000. */
    assert_true(s.integral <= 5.0f);
}

static void bumpless_reset(void **state)
{
    (void)state;
    pi_state_t s = {0};
    pi_reset(&s, &P, 3.0f, 0.5f);
    float u = pi_step(&s, &P, 0.0f, 0.5f, 0.01f);
    assert_float_equal(u, 3.0, 1e-6);
    pi_reset(&s, &P, 99.0f, 0.0f); /* clipped to the limit */
    assert_float_equal(pi_step(&s, &P, 0.0f, 0.0f, 0.01f), 5.0, 1e-6);
}

static void limits_and_validation(void **state)
{
    (void)state;
    pi_state_t s = {0};
    assert_float_equal(pi_step(&s, &P, -100.0f, 0.0f, 0.01f), -5.0, 0);
    pi_params_t bad = {.kp = 1.0f, .ki_ps = 1.0f, .out_min = 1.0f, .out_max = -1.0f};
    assert_int_equal(pi_validate(&bad), CORE_ERR_PARAM);
    assert_int_equal(pi_validate(&P), CORE_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(integrates_and_adds_feedforward),
        cmocka_unit_test(anti_windup),
        cmocka_unit_test(bumpless_reset),
        cmocka_unit_test(limits_and_validation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
