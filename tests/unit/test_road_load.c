/* Unit tests of common/vehicle/road_load: closed-form forces, zero-speed rule, wind, grade,
 * coast-down. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "common/vehicle/road_load.h"

static road_load_params_t bench_a(void)
{
    road_load_params_t p = {.model = ROAD_LOAD_PHYSICAL,
                            .mass_kg = 400.0f,
                            .gravity_mps2 = 9.81f,
                            .rolling_coeff = 0.01f,
                            .air_density_kgpm3 = 1.22f,
                            .drag_area_m2 = 0.19f * 1.6f,
                            .zero_speed_band_mps = ROAD_LOAD_ZERO_SPEED_BAND_MPS};
    return p;
}

static void forces_at_20_mps_flat(void **state)
{
    (void)state;
    road_load_params_t p = bench_a();
    road_load_forces_t f = road_load_forces(&p, 20.0f, 0.0f, 0.0f);
    assert_float_equal(f.rolling_n, 400.0 * 9.81 * 0.01, 1e-3);     /* 39.24 N */
    assert_float_equal(f.aero_n, 0.5 * 1.22 * 0.304 * 400.0, 1e-3); /* 74.176 N */
    assert_float_equal(f.grade_n, 0.0, 1e-6);
    assert_float_equal(f.total_n, 39.24 + 74.176, 1e-3);
}

static void grade_and_wind(void **state)
{
    (void)state;
    road_load_params_t p = bench_a();
    float alpha = atanf(0.05f); /* 5 % grade */
    road_load_forces_t f = road_load_forces(&p, 10.0f, alpha, 5.0f);
    assert_float_equal(f.grade_n, 400.0 * 9.81 * sin(atan(0.05)), 1e-3);
    assert_float_equal(f.rolling_n, 400.0 * 9.81 * 0.01 * cos(atan(0.05)), 1e-3);
    assert_float_equal(f.aero_n, 0.5 * 1.22 * 0.304 * 15.0 * 15.0, 1e-3); /* head wind adds */
    /* A tail wind faster than the car pushes it: drag changes sign. */
    road_load_forces_t t = road_load_forces(&p, 5.0f, 0.0f, -8.0f);
    assert_float_equal(t.aero_n, -0.5 * 1.22 * 0.304 * 9.0, 1e-3);
    /* Reverse: rolling and aero oppose the motion. */
    road_load_forces_t r = road_load_forces(&p, -3.0f, 0.0f, 0.0f);
    assert_true(r.rolling_n < 0.0f && r.aero_n < 0.0f);
}

static void zero_speed_rule_and_continuity(void **state)
{
    (void)state;
    road_load_params_t p = bench_a();
    road_load_forces_t f0 = road_load_forces(&p, 0.0f, 0.0f, 0.0f);
    assert_true(f0.total_n == 0.0f); /* exactly zero at rest */
    /* Continuous and monotone through the band: no jump that could make a loop chatter. */
    float prev = road_load_forces(&p, -0.2f, 0.0f, 0.0f).rolling_n;
    float max_step = 0.0f;
    for (int i = -199; i <= 200; i++) {
        float v = 0.001f * (float)i;
        float r = road_load_forces(&p, v, 0.0f, 0.0f).rolling_n;
        assert_true(r >= prev - 1e-6f);
        if (fabsf(r - prev) > max_step)
            max_step = fabsf(r - prev);
        prev = r;
    }
    /* Full rolling force is 39.24 N over a 0.05 m/s band: steps of 1 mm/s change <= 0.8 N. */
    assert_true(max_step <= 39.24f * 0.001f / 0.05f + 1e-3f);
    assert_float_equal(road_load_forces(&p, 0.05f, 0, 0).rolling_n, 39.24, 1e-3);
    assert_float_equal(road_load_forces(&p, 0.025f, 0, 0).rolling_n, 19.62, 1e-3);
}

static void coastdown_abc(void **state)
{
    (void)state;
    road_load_params_t p = {.model = ROAD_LOAD_COASTDOWN,
                            .mass_kg = 1500.0f,
                            .gravity_mps2 = 9.81f,
                            .coast_a_n = 130.0f,
                            .coast_b_nspm = 1.2f,
                            .coast_c_ns2pm2 = 0.42f,
                            .zero_speed_band_mps = ROAD_LOAD_ZERO_SPEED_BAND_MPS};
    assert_int_equal(road_load_validate(&p), CORE_OK);
    assert_float_equal(road_load_forces(&p, 25.0f, 0, 0).total_n, 130.0 + 1.2 * 25 + 0.42 * 625,
                       1e-2);
    assert_true(road_load_forces(&p, 0.0f, 0, 0).total_n == 0.0f);
}

static void validate_rejects_bad_parameters(void **state)
{
    (void)state;
    road_load_params_t p = bench_a();
    p.mass_kg = -1.0f;
    assert_int_equal(road_load_validate(&p), CORE_ERR_PARAM);
    p = bench_a();
    p.rolling_coeff = NAN;
    assert_int_equal(road_load_validate(&p), CORE_ERR_PARAM);
    p = bench_a();
    p.zero_speed_band_mps = 0.0f;
    assert_int_equal(road_load_validate(&p), CORE_ERR_PARAM);
    assert_int_equal(road_load_validate(NULL), CORE_ERR_NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(forces_at_20_mps_flat),           cmocka_unit_test(grade_and_wind),
        cmocka_unit_test(zero_speed_rule_and_continuity),  cmocka_unit_test(coastdown_abc),
        cmocka_unit_test(validate_rejects_bad_parameters),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
