/* Unit tests of common/vehicle/motor_map and the output-power axis of the motor efficiency
 * table: bilinear values against hand-computed ones, held edges, quadrants, validation. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "common/vehicle/motor_map.h"
#include "common/vehicle/vehicle.h"

static motor_map_t grid(void)
{
    motor_map_t m = {.speed_count = 2,
                     .torque_count = 3,
                     .speed_radps = {100.0f, 300.0f},
                     .torque_nm = {0.0f, 50.0f, 100.0f},
                     .eff = {{0.70f, 0.80f, 0.90f}, {0.80f, 0.90f, 0.94f}}};
    assert_int_equal(motor_map_validate(&m), CORE_OK);
    return m;
}

/* Inside a cell: e = bilinear of its corners (0.25 of the speed span, 0.5 of the torque span:
 * lo 0.75, hi 0.85 -> 0.775); corners exact; one-quadrant map mirrored for negative torque. */
static void bilinear_inside(void **state)
{
    (void)state;
    motor_map_t m = grid();
    assert_float_equal(motor_map_eff(&m, 150.0f, 25.0f), 0.775, 1e-6);
    assert_float_equal(motor_map_eff(&m, 300.0f, 50.0f), 0.90, 1e-6);
    assert_float_equal(motor_map_eff(&m, -150.0f, -25.0f), 0.775, 1e-6);
}

/* Outside the grid the nearest edge value holds (no extrapolation). */
static void held_at_the_edges(void **state)
{
    (void)state;
    motor_map_t m = grid();
    assert_float_equal(motor_map_eff(&m, 0.0f, 0.0f), 0.70, 1e-6);
    assert_float_equal(motor_map_eff(&m, 1000.0f, 500.0f), 0.94, 1e-6);
    assert_float_equal(motor_map_eff(&m, 50.0f, 75.0f), 0.85, 1e-6);
}

static void validation(void **state)
{
    (void)state;
    motor_map_t m = grid();
    m.torque_nm[2] = 40.0f;
    assert_int_equal(motor_map_validate(&m), CORE_ERR_ORDER);
    m = grid();
    m.eff[1][1] = 1.2f;
    assert_int_equal(motor_map_validate(&m), CORE_ERR_PARAM);
    m = grid();
    m.speed_count = 1;
    assert_int_equal(motor_map_validate(&m), CORE_ERR_PARAM);
}

/* Output axis: motoring at shaft power P uses eff(P); generating at shaft power -P uses the
 * efficiency whose electrical output P_e satisfies P = P_e / eff(P_e): with a table 0:0.8,
 * 1:0.9 (rated 1 kW) and P = 1000/0.9 W that is exactly 0.9; at P = 0.5 kW generating the
 * solution of P = x / (0.8 + 0.1 x) is x = 0.4/0.95 kW, eff 0.8 + 0.1 x / 1 kW. The map, when
 * given, replaces the table. */
static void output_axis_and_map_choice(void **state)
{
    (void)state;
    vehicle_params_t v;
    vehicle_defaults(&v);
    v.motor_rated_power_w = 1000.0f;
    v.eff_table_count = 2;
    v.eff_table_power_frac[0] = 0.0f;
    v.eff_table_power_frac[1] = 1.0f;
    v.eff_table_eff[0] = 0.8f;
    v.eff_table_eff[1] = 0.9f;
    v.eff_table_axis = VEHICLE_EFF_AXIS_OUTPUT;
    assert_int_equal(vehicle_finalize(&v), CORE_OK);
    assert_float_equal(vehicle_motor_eff(&v, 500.0f), 0.85, 1e-6);
    assert_float_equal(vehicle_motor_eff(&v, -1000.0f / 0.9f), 0.9, 1e-6);
    /* on the table's input axis (0 .. 1/0.9) linear: 0.8 + 0.1 x 0.5 x 0.9 = 0.845 */
    assert_float_equal(vehicle_motor_eff(&v, -500.0f), 0.845, 1e-6);
    v.eff_table_axis = VEHICLE_EFF_AXIS_SHAFT;
    assert_int_equal(vehicle_finalize(&v), CORE_OK);
    assert_float_equal(vehicle_motor_eff(&v, -500.0f), 0.85, 1e-6);
    v.motor_map = grid();
    assert_int_equal(vehicle_finalize(&v), CORE_OK);
    assert_float_equal(vehicle_motor_eff_at(&v, 150.0f, 25.0f), 0.775, 1e-6);
    assert_float_equal(vehicle_motor_elec_power_at_w(&v, 150.0f, -25.0f), -3750.0 * 0.775, 1e-3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(bilinear_inside),
        cmocka_unit_test(held_at_the_edges),
        cmocka_unit_test(validation),
        cmocka_unit_test(output_axis_and_map_choice),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
