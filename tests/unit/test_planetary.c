/* Unit tests of common/hev/planetary: Willis identities, lock ratios, ideal torque balance and
 * power. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "common/hev/planetary.h"

static const planetary_params_t G = {.sun_teeth = 14, .ring_teeth = 46};

static void willis_identity_and_inverses(void **state)
{
    (void)state;
    for (float ws = -3000.0f; ws <= 3000.0f; ws += 750.0f)
        for (float wr = -2000.0f; wr <= 2000.0f; wr += 500.0f) {
            float wc = planetary_carrier_speed(&G, ws, wr);
            assert_float_equal(14.0f * ws + 46.0f * wr, 60.0f * wc, 1e-2);
            assert_float_equal(planetary_sun_speed(&G, wc, wr), ws, 1e-2);
            assert_float_equal(planetary_ring_speed(&G, wc, ws), wr, 1e-2);
        }
}

static void lock_ratios(void **state)
{
    (void)state;
    /* ring locked: sun-to-carrier 1 + 46/14 (source: about 4.3:1) */
    assert_float_equal(1.0f / planetary_carrier_per_sun_ring_locked(&G), 1.0f + 46.0f / 14.0f,
                       1e-5);
    assert_float_equal(planetary_carrier_speed(&G, 4285.714f, 0.0f), 1000.0f, 1e-2);
    /* sun locked: carrier = 46/60 ring */
    assert_float_equal(planetary_carrier_per_ring_sun_locked(&G), 46.0f / 60.0f, 1e-6);
    assert_float_equal(planetary_carrier_speed(&G, 0.0f, 600.0f), 460.0f, 1e-3);
}

static void torque_balance_and_power(void **state)
{
    (void)state;
    float ts, tr, tc = 0.6f;
    planetary_torques_from_carrier(&G, tc, &ts, &tr);
    assert_float_equal(ts + tr + tc, 0.0f, 1e-6);      /* static balance */
    assert_float_equal(ts / tr, 14.0f / 46.0f, 1e-6);  /* T_s : T_r = Z_s : Z_r */
    assert_float_equal(tc / ts, -60.0f / 14.0f, 1e-5); /* T_c = -(Z_s + Z_r)/Z_s T_s */
    float ws = 1500.0f, wr = 700.0f, wc = planetary_carrier_speed(&G, ws, wr);
    assert_float_equal(ts * ws + tr * wr + tc * wc, 0.0f, 1e-3); /* ideal gear: no power lost */
}

static void validate_rejects_bad_teeth(void **state)
{
    (void)state;
    planetary_params_t bad = {.sun_teeth = 46, .ring_teeth = 14};
    assert_int_equal(planetary_validate(&bad), CORE_ERR_PARAM);
    planetary_params_t zero = {.sun_teeth = 0, .ring_teeth = 46};
    assert_int_equal(planetary_validate(&zero), CORE_ERR_PARAM);
    assert_int_equal(planetary_validate(&G), CORE_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(willis_identity_and_inverses),
        cmocka_unit_test(lock_ratios),
        cmocka_unit_test(torque_balance_and_power),
        cmocka_unit_test(validate_rejects_bad_teeth),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
