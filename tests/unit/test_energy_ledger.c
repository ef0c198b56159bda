/* Unit tests of common/vehicle/energy_ledger: compensated sums, the consumed / recovered split,
 * the Wh table's signs, and the closure residual against hand-built power histories. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "common/vehicle/energy_ledger.h"

/* An hour at 1 kHz of 1 W (1 mJ a step) sums to 3,600 J. The compensated sum stays within 1e-6
 * relative; the plain float sum of the same terms is off by more than 1e-4 relative (checked, so
 * the test shows the compensation is doing the work and would fail without it). */
static void ksum_keeps_an_hour_at_1khz(void **state)
{
    (void)state;
    ksum_t k = {0};
    float plain = 0.0f;
    for (uint32_t i = 0; i < 3600000u; i++) {
        ksum_add(&k, 1e-3f);
        plain += 1e-3f;
    }
    double expect = 3600000.0 * (double)1e-3f; /* the float term, summed exactly */
    assert_float_equal(k.sum, expect, 1e-6 * expect);
    assert_true(fabs((double)plain - expect) > 1e-4 * expect);
}

/* The ledger's clock over an hour of 1 ms steps: 3,600 s within 1e-6 relative (a plain float
 * sum of the same steps ends at 3,530 s). */
static void elapsed_time_over_an_hour_at_1khz(void **state)
{
    (void)state;
    energy_ledger_t l;
    ledger_init(&l, 0.0f);
    ledger_powers_t p = {.battery_power_w = 1.0f};
    for (uint32_t i = 0; i < 3600000u; i++)
        ledger_step(&l, &p, 0.0f, 1e-3f);
    double expect = 3600000.0 * (double)1e-3f;
    assert_float_equal(l.elapsed_s.sum, expect, 1e-6 * expect);
    assert_float_equal(l.consumed_j.sum, expect, 1e-6 * expect);
}

/* After init every accumulator is zero, the kinetic start is kept, the table reads zero and the
 * residual is zero; a zero-length step (dt = 0) changes no energy. */
static void init_and_zero_length_step(void **state)
{
    (void)state;
    energy_ledger_t l;
    ledger_init(&l, 1234.5f);
    assert_true(l.kinetic_start_j == 1234.5f && l.kinetic_j == 1234.5f);
    assert_true(l.elapsed_s.sum == 0.0f);
    assert_true(ledger_consumed_wh(&l) == 0.0f && ledger_recovered_wh(&l) == 0.0f);
    assert_true(ledger_net_wh(&l) == 0.0f && ledger_friction_wh(&l) == 0.0f);
    assert_true(ledger_closure_residual_j(&l) == 0.0f);
    ledger_powers_t p = {.battery_power_w = 5000.0f,
                         .friction_power_w = 100.0f,
                         .rolling_power_w = 200.0f,
                         .aero_power_w = 300.0f,
                         .grade_power_w = 400.0f,
                         .loss_power_w = 500.0f,
                         .aux_power_w = 600.0f};
    ledger_step(&l, &p, 1234.5f, 0.0f);
    assert_true(l.consumed_j.sum == 0.0f && l.recovered_j.sum == 0.0f);
    assert_true(l.friction_j.sum == 0.0f && l.rolling_j.sum == 0.0f && l.aux_j.sum == 0.0f);
    assert_true(ledger_closure_residual_j(&l) == 0.0f);
}

/* +1,000 W for 10 s then -500 W for 4 s at 10 ms: consumed 10,000 J = 2.7778 Wh, recovered
 * -2,000 J = -0.5556 Wh, net 8,000 J; recovered never positive, consumed never negative
 * (tolerance 1e-5 relative: 1,400 compensated float terms). */
static void consumed_and_recovered_split_by_sign(void **state)
{
    (void)state;
    energy_ledger_t l;
    ledger_init(&l, 0.0f);
    ledger_powers_t drive = {.battery_power_w = 1000.0f};
    ledger_powers_t regen = {.battery_power_w = -500.0f};
    for (int i = 0; i < 1000; i++)
        ledger_step(&l, &drive, 0.0f, 0.01f);
    for (int i = 0; i < 400; i++) {
        ledger_step(&l, &regen, 0.0f, 0.01f);
        assert_true(l.recovered_j.sum <= 0.0f);
        assert_true(l.consumed_j.sum >= 0.0f);
    }
    assert_float_equal(l.consumed_j.sum, 10000.0, 1e-5 * 10000.0);
    assert_float_equal(l.recovered_j.sum, -2000.0, 1e-5 * 2000.0);
    assert_float_equal(ledger_consumed_wh(&l), 10000.0 / 3600.0, 1e-5 * 10000.0 / 3600.0);
    assert_float_equal(ledger_recovered_wh(&l), -2000.0 / 3600.0, 1e-5 * 2000.0 / 3600.0);
    assert_float_equal(ledger_net_wh(&l), 8000.0 / 3600.0, 1e-5 * 8000.0 / 3600.0);
    assert_float_equal(ledger_net_wh(&l), ledger_consumed_wh(&l) + ledger_recovered_wh(&l), 1e-6);
    assert_float_equal(l.elapsed_s.sum, 14.0, 1e-6 * 14.0);
}

/* Friction is accumulated positive and reported negative in Wh (the source's table). */
static void friction_reported_negative(void **state)
{
    (void)state;
    energy_ledger_t l;
    ledger_init(&l, 0.0f);
    ledger_powers_t p = {.friction_power_w = 360.0f};
    for (int i = 0; i < 100; i++)
        ledger_step(&l, &p, 0.0f, 0.1f); /* 10 s x 360 W = 3,600 J = 1 Wh */
    assert_true(l.friction_j.sum > 0.0f);
    assert_float_equal(ledger_friction_wh(&l), -1.0, 1e-5);
}

/* A consistent history: a car accelerates (battery covers the road work, losses and the growth
 * of kinetic energy), cruises, then regenerates (kinetic energy returns through the battery,
 * less losses and friction). Powers chosen so that battery = sum of the sinks + dKE/dt in every
 * step; the residual is then zero within 1e-5 of the consumed energy, and a 1 % error in one
 * term (rolling) shows up in the residual as exactly that term's 1 %. */
static void closure_of_a_consistent_history(void **state)
{
    (void)state;
    energy_ledger_t good, bad;
    float ke = 0.0f;
    ledger_init(&good, ke);
    ledger_init(&bad, ke);
    const float dt = 0.01f;
    float rolling_total = 0.0f;
    for (int i = 0; i < 3000; i++) {
        float dke_w = i < 1000 ? 20000.0f : (i < 2000 ? 0.0f : -15000.0f);
        ledger_powers_t p = {.rolling_power_w = 150.0f,
                             .aero_power_w = 80.0f + 0.1f * (float)i,
                             .grade_power_w = i < 1500 ? 300.0f : -300.0f,
                             .aux_power_w = 50.0f};
        p.friction_power_w = dke_w < 0.0f ? 2000.0f : 0.0f;
        p.loss_power_w = 0.1f * fabsf(dke_w) + 40.0f;
        p.battery_power_w = p.rolling_power_w + p.aero_power_w + p.grade_power_w + p.aux_power_w +
                            p.friction_power_w + p.loss_power_w + dke_w;
        ke += dke_w * dt;
        ledger_step(&good, &p, ke, dt);
        ledger_powers_t q = p;
        q.rolling_power_w *= 1.01f;
        ledger_step(&bad, &q, ke, dt);
        rolling_total += p.rolling_power_w * dt;
    }
    assert_true(good.recovered_j.sum < 0.0f); /* the regen phase did return energy */
    assert_float_equal(good.kinetic_j - good.kinetic_start_j, 20000.0 * 10.0 - 15000.0 * 10.0,
                       1e-4 * 50000.0);
    float tol = 1e-5f * good.consumed_j.sum;
    assert_float_equal(ledger_closure_residual_j(&good), 0.0, tol);
    assert_float_equal(ledger_closure_residual_j(&bad), -0.01 * rolling_total, tol);
    assert_true(fabsf(ledger_closure_residual_j(&bad)) > 10.0f * tol);
}

/* The kinetic term counts only the change: a ledger that starts moving and ends at the same
 * kinetic energy, with no power at all, closes; one that ends slower is short of exactly the
 * kinetic energy given up (the residual is battery - sinks - dKE = +dKE lost). */
static void kinetic_term_is_the_change(void **state)
{
    (void)state;
    energy_ledger_t l;
    ledger_init(&l, 5000.0f);
    ledger_powers_t none = {0};
    ledger_step(&l, &none, 5000.0f, 1.0f);
    assert_true(ledger_closure_residual_j(&l) == 0.0f);
    ledger_step(&l, &none, 3000.0f, 1.0f);
    assert_float_equal(ledger_closure_residual_j(&l), 2000.0, 1e-3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(ksum_keeps_an_hour_at_1khz),
        cmocka_unit_test(elapsed_time_over_an_hour_at_1khz),
        cmocka_unit_test(init_and_zero_length_step),
        cmocka_unit_test(consumed_and_recovered_split_by_sign),
        cmocka_unit_test(friction_reported_negative),
        cmocka_unit_test(closure_of_a_consistent_history),
        cmocka_unit_test(kinetic_term_is_the_change),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
