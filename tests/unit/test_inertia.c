/* Unit tests of common/vehicle/inertia: SPEC 2.2 closed forms and the source's bench A value. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "common/vehicle/inertia.h"

static void bench_a_jew_is_33_029(void **state)
{
    (void)state;
    float delta = inertia_mass_factor_empirical(2.3f);
    assert_float_equal(delta, 1.0f + 0.04f + 0.0025f * 2.3f * 2.3f, 1e-6);
    float jew = inertia_wheel_side_kgm2(400.0f, delta, 0.28f);
    /* Source lists 33.029 kg m^2: agree to 4 significant digits (33.03). */
    assert_float_equal(jew, 33.029f, 0.0005);
}

static void bench_b_jew_computed_differs_from_listed(void **state)
{
    (void)state;
    float jew = inertia_wheel_side_kgm2(600.0f, inertia_mass_factor_empirical(2.6f), 0.28f);
    assert_float_equal(jew, 49.717f, 0.01); /* SPEC 3.4: about 49.7, not the listed 33.029 */
}

static void motor_side_divides_by_g_squared(void **state)
{
    (void)state;
    assert_float_equal(inertia_motor_side_kgm2(33.029f, 2.3f), 33.029f / 5.29f, 1e-5);
}

static void explicit_form_reduces_to_one_without_rotating_parts(void **state)
{
    (void)state;
    assert_float_equal(inertia_mass_factor_explicit(1000.0f, 0.3f, 0.0f, 0.0f, 8.0f), 1.0f, 1e-7);
    /* I_w = 3.6 kg m^2 on a 1000 kg car with r = 0.3 m adds 3.6 / 90 = 0.04; motor 0.0225 at
     * G = 8 adds 64 * 0.0225 / 90 = 0.016. */
    assert_float_equal(inertia_mass_factor_explicit(1000.0f, 0.3f, 3.6f, 0.0225f, 8.0f), 1.056f,
                       1e-5);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(bench_a_jew_is_33_029),
        cmocka_unit_test(bench_b_jew_computed_differs_from_listed),
        cmocka_unit_test(motor_side_divides_by_g_squared),
        cmocka_unit_test(explicit_form_reduces_to_one_without_rotating_parts),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
