/* Unit tests of common/vehicle/brake_split: I curve, regen limit, low-speed fade, friction
 * referral. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "common/vehicle/brake_split.h"
#include "common/base/units.h"

static brake_params_t bench_b(void)
{
    brake_params_t p = {.policy = BRAKE_POLICY_SPLIT,
                        .mass_kg = 600.0f,
                        .gravity_mps2 = 9.81f,
                        .wheelbase_m = 2.2f,
                        .cg_height_m = 0.5f,
                        .cg_to_front_m = 0.95f,
                        .wheel_radius_m = 0.28f,
                        .gear_ratio = 2.6f,
                        .drivetrain_eff = 0.95f,
                        .regen_limit_nm = -50.0f,
                        .regen_cutoff_radps = radps_from_rpm(200.0f),
                        .regen_fade_band_radps = radps_from_rpm(100.0f)};
    return p;
}

static void i_curve_equal_adhesion(void **state)
{
    (void)state;
    brake_params_t p = bench_b();
    float w = 600.0f * 9.81f;
    for (int k = 1; k <= 9; k++) {
        float j = 0.1f * (float)k;
        float ff, fr;
        brake_ideal_split(&p, j, &ff, &fr);
        assert_float_equal(ff + fr, j * w, 1e-3 * j * w);
        /* Dynamic axle loads; both axles use the same adhesion, equal to j. */
        float nf = w * (2.2f - 0.95f + 0.5f * j) / 2.2f;
        float nr = w * (0.95f - 0.5f * j) / 2.2f;
        assert_float_equal(ff / nf, j, 1e-4);
        assert_float_equal(fr / nr, j, 1e-4);
        /* The closed form for F_bf given F_br (SPEC 3.3) agrees. */
        double wl = (double)w * 0.95, hg = 0.5, L = 2.2;
        double ff2 = (wl - sqrt(wl * wl - 4.0 * w * hg * L * fr) - 2.0 * hg * fr) / (2.0 * hg);
        assert_float_equal(ff, ff2, 1e-2 * ff);
    }
}

static void inactive_when_torque_not_negative(void **state)
{
    (void)state;
    brake_params_t p = bench_b();
    brake_split_t b = brake_split(&p, 10.0f, 300.0f);
    assert_false(b.active);
    assert_true(b.regen_torque_nm == 0.0f && b.friction_motor_nm == 0.0f);
    b = brake_split(&p, 0.0f, 300.0f);
    assert_false(b.active);
}

static void regen_limit_and_friction_balance(void **state)
{
    (void)state;
    brake_params_t p = bench_b();
    float omega = radps_from_rpm(2000.0f);
    float eta_g = 0.95f * 2.6f;
    /* Small braking: front share fits under the limit, all regen on the front axle. */
    brake_split_t s = brake_split(&p, -10.0f, omega);
    assert_true(s.active);
    assert_true(s.regen_torque_nm < 0.0f && s.regen_torque_nm >= -10.0f);
    assert_float_equal(s.friction_front_wheel_nm, 0.0, 1e-4);
    /* Heavy braking: regen clipped at -50 N m, front friction takes the rest. */
    brake_split_t h = brake_split(&p, -150.0f, omega);
    assert_float_equal(h.regen_torque_nm, -50.0, 1e-4);
    assert_true(h.friction_front_wheel_nm > 0.0f && h.friction_rear_wheel_nm > 0.0f);
    /* Torque balance at the motor shaft: regen + friction referred = needed. */
    for (float need = -5.0f; need > -200.0f; need -= 15.0f) {
        brake_split_t b = brake_split(&p, need, omega);
        assert_float_equal(b.regen_torque_nm - b.friction_motor_nm, need, 1e-3 * fabsf(need));
        assert_true(b.regen_torque_nm >= -50.0f);
        assert_float_equal(b.friction_motor_nm * eta_g,
                           b.friction_front_wheel_nm + b.friction_rear_wheel_nm, 1e-3);
    }
}

static void fade_below_threshold(void **state)
{
    (void)state;
    brake_params_t p = bench_b();
    assert_float_equal(brake_regen_fade(&p, radps_from_rpm(150.0f)), 0.0, 0);
    assert_float_equal(brake_regen_fade(&p, radps_from_rpm(200.0f)), 0.0, 0);
    assert_float_equal(brake_regen_fade(&p, radps_from_rpm(250.0f)), 0.5, 1e-4);
    assert_float_equal(brake_regen_fade(&p, radps_from_rpm(300.0f)), 1.0, 1e-6);
    /* Standstill: friction only. */
    brake_split_t s = brake_split(&p, -20.0f, 0.0f);
    assert_true(s.regen_torque_nm == 0.0f);
    assert_float_equal(s.friction_motor_nm, 20.0, 1e-3);
    /* Monotone hand-over through the band. */
    float prev = 0.0f;
    for (int rpm = 150; rpm <= 350; rpm += 5) {
        float r = -brake_split(&p, -20.0f, radps_from_rpm((float)rpm)).regen_torque_nm;
        assert_true(r >= prev - 1e-6f);
        prev = r;
    }
}

static void policies_all_regen_and_none(void **state)
{
    (void)state;
    brake_params_t p = bench_b();
    p.policy = BRAKE_POLICY_ALL_REGEN;
    brake_split_t a = brake_split(&p, -120.0f, 10.0f);
    assert_float_equal(a.regen_torque_nm, -120.0, 1e-5);
    assert_float_equal(a.friction_motor_nm, 0.0, 0);
    p.policy = BRAKE_POLICY_NONE;
    brake_split_t n = brake_split(&p, -120.0f, 300.0f);
    assert_float_equal(n.regen_torque_nm, 0.0, 0);
    assert_float_equal(n.friction_motor_nm, 120.0, 1e-3);
}

static void validate(void **state)
{
    (void)state;
    brake_params_t p = bench_b();
    assert_int_equal(brake_validate(&p), CORE_OK);
    p.cg_to_front_m = 3.0f; /* beyond the wheelbase */
    assert_int_equal(brake_validate(&p), CORE_ERR_PARAM);
    p = bench_b();
    p.regen_limit_nm = 10.0f;
    assert_int_equal(brake_validate(&p), CORE_ERR_PARAM);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(i_curve_equal_adhesion),
        cmocka_unit_test(inactive_when_torque_not_negative),
        cmocka_unit_test(regen_limit_and_friction_balance),
        cmocka_unit_test(fade_below_threshold),
        cmocka_unit_test(policies_all_regen_and_none),
        cmocka_unit_test(validate),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
