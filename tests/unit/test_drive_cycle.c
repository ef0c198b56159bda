/* Unit tests of common/vehicle/drive_cycle and common/vehicle/grade_profile. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "common/vehicle/cycle_stats.h"
#include "common/vehicle/drive_cycle.h"
#include "common/vehicle/grade_profile.h"

static const float speeds[] = {0.0f, 2.0f, 6.0f, 6.0f, 0.0f};

static void interpolation_and_segment_slope(void **state)
{
    (void)state;
    drive_cycle_t c;
    assert_int_equal(drive_cycle_init_array(&c, NULL, speeds, 5, 1.0f), CORE_OK);
    assert_float_equal(drive_cycle_pass_s(&c), 4.0, 0);
    assert_float_equal(drive_cycle_speed_mps(&c, 1.5f), 4.0, 1e-6);
    assert_float_equal(drive_cycle_speed_mps(&c, 2.0f), 6.0, 1e-6);
    assert_float_equal(drive_cycle_accel_mps2(&c, 1.5f), 4.0, 1e-6);
    /* At a sample instant the segment that starts there. */
    assert_float_equal(drive_cycle_accel_mps2(&c, 1.0f), 4.0, 1e-6);
    assert_float_equal(drive_cycle_accel_mps2(&c, 2.0f), 0.0, 1e-6);
    assert_float_equal(drive_cycle_accel_mps2(&c, 3.5f), -6.0, 1e-6);
    /* Clamped outside. */
    assert_float_equal(drive_cycle_speed_mps(&c, -1.0f), 0.0, 0);
    assert_float_equal(drive_cycle_speed_mps(&c, 10.0f), 0.0, 0);
    assert_float_equal(drive_cycle_accel_mps2(&c, 10.0f), 0.0, 0);
}

static void nonuniform_times(void **state)
{
    (void)state;
    static const float t[] = {0.0f, 0.5f, 2.0f, 3.0f, 7.0f};
    drive_cycle_t c;
    assert_int_equal(drive_cycle_init_array(&c, t, speeds, 5, 0.0f), CORE_OK);
    assert_float_equal(drive_cycle_speed_mps(&c, 1.25f), 4.0, 1e-6);
    assert_float_equal(drive_cycle_accel_mps2(&c, 0.25f), 4.0, 1e-6);
    static const float bad_t[] = {0.0f, 1.0f, 1.0f, 2.0f, 3.0f};
    assert_int_equal(drive_cycle_init_array(&c, bad_t, speeds, 5, 0.0f), CORE_ERR_ORDER);
    assert_int_equal(drive_cycle_init_array(&c, NULL, speeds, 1, 1.0f), CORE_ERR_EMPTY);
}

static void scaling_and_repetition(void **state)
{
    (void)state;
    drive_cycle_t c;
    drive_cycle_init_array(&c, NULL, speeds, 5, 1.0f);
    assert_int_equal(drive_cycle_scale_to_max(&c, 3.0f), CORE_OK);
    assert_float_equal(drive_cycle_speed_mps(&c, 2.5f), 3.0, 1e-6);
    assert_float_equal(drive_cycle_accel_mps2(&c, 0.5f), 1.0, 1e-6);
    c.repeat_count = 3;
    assert_float_equal(drive_cycle_duration_s(&c), 12.0, 0);
    assert_float_equal(drive_cycle_speed_mps(&c, 5.5f), 1.5 * 2.0 / 2.0 * 1.0 + 0.0,
                       1.0); /* 1.5 scaled */
    assert_float_equal(drive_cycle_speed_mps(&c, 9.5f), drive_cycle_speed_mps(&c, 1.5f), 1e-6);
    assert_int_equal(drive_cycle_total_samples(&c), 13);
    cycle_stats_t s = cycle_stats_compute(&c);
    assert_float_equal(s.duration_s, 12.0, 0);
    /* One pass: trapezoid of speeds 0,1,3,3,0 -> 0.5+2+3+1.5 = 7 m; three passes 21 m. */
    assert_float_equal(s.distance_m, 21.0, 1e-4);
}

static void grade_profile(void **state)
{
    (void)state;
    static const float d[] = {0.0f, 100.0f, 200.0f};
    static const float g[] = {0.0f, 0.04f, -0.02f};
    grade_profile_t p = {.distance_m = d, .grade_rad = g, .count = 3};
    assert_int_equal(grade_profile_validate(&p), CORE_OK);
    assert_float_equal(grade_profile_rad(&p, 50.0f), 0.02, 1e-6);
    assert_float_equal(grade_profile_rad(&p, 150.0f), 0.01, 1e-6);
    assert_float_equal(grade_profile_rad(&p, 500.0f), -0.02, 0);
    grade_profile_t flat = {0};
    assert_float_equal(grade_profile_rad(&flat, 10.0f), 0.0, 0);
    static const float bad_d[] = {0.0f, 0.0f};
    grade_profile_t bad = {.distance_m = bad_d, .grade_rad = g, .count = 2};
    assert_int_equal(grade_profile_validate(&bad), CORE_ERR_ORDER);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(interpolation_and_segment_slope),
        cmocka_unit_test(nonuniform_times),
        cmocka_unit_test(scaling_and_repetition),
        cmocka_unit_test(grade_profile),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
