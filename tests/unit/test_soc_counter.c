/* Unit tests of common/hev/soc_counter: exact integral over 1 h, charge efficiency, offset, clamps,
 * bounds. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "common/hev/soc_counter.h"

static const soc_counter_params_t P = {
    .capacity_mah = 1200, .charge_eff_q16 = 59310, .calibration_samples = 50};

/* Synthetic 1-hour profile at 100 Hz: discharge pulses, regen, a sine ripple (mA, + charging). */
static int32_t profile_ma(long k)
{
    double t = k * 0.01;
    double base = (fmod(t, 60.0) < 40.0) ? -900.0 : 400.0;
    return (int32_t)lround(base + 300.0 * sin(t * 0.7) + 50.0 * sin(t * 13.0));
}

static void matches_exact_integral_over_one_hour(void **state)
{
    (void)state;
    soc_counter_state_t s;
    assert_int_equal(soc_counter_init(&s, &P, 800000), CORE_OK);
    double exact_c = 0.8 * 1200 * 3.6;
    for (long k = 0; k < 360000; k++) {
        int32_t i = profile_ma(k);
        exact_c += (i > 0 ? i * (59310.0 / 65536.0) : (double)i) * 1e-3 * 0.01;
        soc_counter_step(&s, &P, i, 10000);
    }
    double soc_exact = exact_c / (1200 * 3.6);
    double soc = soc_counter_soc_ppm(&s) * 1e-6;
    double moved = fabs(soc_exact - 0.8);
    assert_true(moved > 0.1);                            /* the profile really moves the SOC */
    assert_true(fabs(soc - soc_exact) <= 0.001 * moved); /* within 0.1 % of the integral */
    assert_true(fabs(soc - soc_exact) < 2e-6);           /* in fact exact to the ppm rounding */
}

static void charge_efficiency_applies_only_on_charge(void **state)
{
    (void)state;
    soc_counter_state_t s;
    soc_counter_init(&s, &P, 500000);
    for (int k = 0; k < 36000; k++) /* +1.2 A for 360 s = 0.1 C-capacity before efficiency */
        soc_counter_step(&s, &P, 1200, 10000);
    assert_int_equal(soc_counter_soc_ppm(&s), 500000 + 90500); /* 0.1 x 0.905 */
    for (int k = 0; k < 36000; k++)
        soc_counter_step(&s, &P, -1200, 10000);
    assert_int_equal(soc_counter_soc_ppm(&s), 490500);
}

static void offset_calibration_at_rest(void **state)
{
    (void)state;
    soc_counter_state_t s;
    soc_counter_init(&s, &P, 500000);
    bool done = false;
    for (int k = 0; k < 50; k++)
        done = soc_counter_calibrate(&s, &P, 120 + (k % 2 ? 13 : -13));
    assert_true(done);
    assert_int_equal(s.offset_ma, 120);
    assert_true(s.flags & SOC_FLAG_CALIBRATED);
    for (int k = 0; k < 360000; k++) /* an hour of the offset alone: no drift */
        soc_counter_step(&s, &P, 120, 10000);
    assert_int_equal(soc_counter_soc_ppm(&s), 500000);
}

static void clamps_and_flags_outside_zero_one(void **state)
{
    (void)state;
    soc_counter_state_t s;
    soc_counter_init(&s, &P, 10000);
    for (int k = 0; k < 100000; k++)
        soc_counter_step(&s, &P, -5000, 10000);
    assert_int_equal(soc_counter_soc_ppm(&s), 0);
    assert_true(s.flags & SOC_FLAG_EMPTY);
    for (int k = 0; k < 1000; k++) /* recharging starts from 0, not from a negative charge */
        soc_counter_step(&s, &P, 5000, 10000);
    assert_true(soc_counter_soc_ppm(&s) > 0);
    soc_counter_init(&s, &P, 1500000);
    assert_int_equal(soc_counter_soc_ppm(&s), 1000000);
    assert_true(s.flags & SOC_FLAG_FULL);
}

static void overflow_bounds(void **state)
{
    (void)state;
    /* The largest capacity and the largest sample over 2 h at 100 Hz: exact, no overflow. */
    soc_counter_params_t big = {.capacity_mah = SOC_COUNTER_MAX_CAPACITY_MAH,
                                .charge_eff_q16 = 65535,
                                .calibration_samples = 1};
    soc_counter_state_t s;
    soc_counter_init(&s, &big, 0);
    for (long k = 0; k < 90000;
         k++) /* 100 A for 1,800 s at 20 ms: 50 Ah of 100 Ah, x 65535/65536 */
        soc_counter_step(&s, &big, SOC_COUNTER_MAX_CURRENT_MA, SOC_COUNTER_MAX_DT_US);
    assert_int_equal(soc_counter_soc_ppm(&s), 499992);
    assert_false(s.flags & SOC_FLAG_INPUT_CLAMPED);
    for (long k = 0; k < 630000;
         k++) /* then -100 A at 10 ms for the rest of the 2 h: clamps at 0 */
        soc_counter_step(&s, &big, -SOC_COUNTER_MAX_CURRENT_MA, 10000);
    assert_int_equal(soc_counter_soc_ppm(&s), 0);
    assert_true(s.flags & SOC_FLAG_EMPTY);
    assert_false(s.flags & SOC_FLAG_INPUT_CLAMPED);
    soc_counter_params_t too_big = {.capacity_mah = SOC_COUNTER_MAX_CAPACITY_MAH + 1,
                                    .charge_eff_q16 = 65535,
                                    .calibration_samples = 1};
    assert_int_equal(soc_counter_validate(&too_big), CORE_ERR_PARAM);
    /* beyond the documented per-sample range: clamped and flagged */
    soc_counter_step(&s, &big, 200000, 10000);
    assert_true(s.flags & SOC_FLAG_INPUT_CLAMPED);
    soc_counter_clear_flags(&s);
    soc_counter_step(&s, &big, 1000, 50000);
    assert_true(s.flags & SOC_FLAG_INPUT_CLAMPED);
}

/* Accumulating samples and carrying at a later read gives exactly the state of carrying every
 * sample (soc_ppm and rem_nc equal after each read) while the charge stays inside [0, Q_T]: the
 * 1-hour profile read every 20 samples, the largest samples on the largest capacity and 5 A on
 * 100 mAh and on the car's 1,200 mAh read every 60 (all three with the remainder's early carry in
 * chunks before an int32 overflow). */
static void accumulate_then_normalize_equals_step(void **state)
{
    (void)state;
    soc_counter_params_t caps[] = {
        P,
        {.capacity_mah = SOC_COUNTER_MAX_CAPACITY_MAH,
         .charge_eff_q16 = 65535,
         .calibration_samples = 1},
        {.capacity_mah = 100, .charge_eff_q16 = 65535, .calibration_samples = 1},
        {.capacity_mah = 1200, .charge_eff_q16 = 59310, .calibration_samples = 1}, /* the car's */
    };
    for (unsigned c = 0; c < sizeof caps / sizeof caps[0]; c++) {
        soc_counter_state_t a, b;
        soc_counter_init(&a, &caps[c], 500000);
        soc_counter_init(&b, &caps[c], 500000);
        long early = 0;
        for (long k = 0; k < 200000; k++) {
            int32_t big =
                c == 1 ? SOC_COUNTER_MAX_CURRENT_MA : 5000; /* neither reaches 0 or full */
            int32_t i = c == 0 ? profile_ma(k) : (int32_t)((k / 777) % 2 ? big : -big + 1);
            uint32_t dt = c == 0 ? 10000u : (k % 3 ? SOC_COUNTER_MAX_DT_US : 7777u);
            soc_counter_step(&a, &caps[c], i, dt);
            int32_t before = b.soc_ppm;
            soc_counter_accumulate(&b, &caps[c], i, dt);
            early += b.soc_ppm != before;
            if (k % (c == 0 ? 20 : 60) == 0) { /* the large samples read every 60: early carries */
                soc_counter_normalize(&b);
                if (a.soc_ppm != b.soc_ppm || a.rem_nc != b.rem_nc || a.flags != b.flags)
                    fail_msg("capacity %u mAh, sample %ld: step %d ppm + %d nC, accumulate %d ppm "
                             "+ %d nC",
                             caps[c].capacity_mah, k, a.soc_ppm, a.rem_nc, b.soc_ppm, b.rem_nc);
            }
        }
        if (c > 0)
            assert_true(early > 0); /* the early carry was exercised */
        print_message("capacity %u mAh: equal at every read, %ld early carries\n",
                      caps[c].capacity_mah, early);
    }
}

static void validate(void **state)
{
    (void)state;
    soc_counter_params_t bad = {
        .capacity_mah = 0, .charge_eff_q16 = 59310, .calibration_samples = 50};
    assert_int_equal(soc_counter_validate(&bad), CORE_ERR_PARAM);
    assert_int_equal(soc_counter_validate(NULL), CORE_ERR_NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(matches_exact_integral_over_one_hour),
        cmocka_unit_test(charge_efficiency_applies_only_on_charge),
        cmocka_unit_test(offset_calibration_at_rest),
        cmocka_unit_test(clamps_and_flags_outside_zero_one),
        cmocka_unit_test(overflow_bounds),
        cmocka_unit_test(accumulate_then_normalize_equals_step),
        cmocka_unit_test(validate),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
