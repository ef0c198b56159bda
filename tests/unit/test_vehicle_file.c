/* Vehicle parameter files: shipped files load with the right derived values; bad files give
 * one clear "file:line: problem" message. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "common/base/units.h"
#include "host/files/vehicle_file.h"

static char err[512];

static const char *write_tmp(const char *text)
{
    static char path[64];
    snprintf(path, sizeof path, "/tmp/hevlab_veh_%d.ini", (int)getpid());
    FILE *f = fopen(path, "w");
    fputs(text, f);
    fclose(f);
    return path;
}

static void expect_error(const char *text, const char *fragment)
{
    vehicle_params_t v;
    const char *path = write_tmp(text);
    int rc = vehicle_load(path, &v, err, sizeof err);
    unlink(path);
    if (rc != -1 || !strstr(err, fragment)) {
        print_error("file <<%s>>: rc %d, message '%s', wanted '%s'\n", text, rc, err, fragment);
        fail();
    }
}

static void shipped_files(void **state)
{
    (void)state;
    vehicle_params_t v;
    assert_int_equal(vehicle_load("bench_a", &v, err, sizeof err), 0);
    assert_float_equal(v.inertia_wheel_kgm2, 33.029, 5e-4);
    assert_float_equal(v.bench.rotor_inertia_kgm2, 0.038, 1e-6);
    assert_float_equal(v.road.drag_area_m2, 0.304, 1e-6);
    assert_int_equal(v.brake.policy, BRAKE_POLICY_ALL_REGEN);
    assert_int_equal(vehicle_load("bench_b", &v, err, sizeof err), 0);
    assert_float_equal(v.inertia_wheel_computed_kgm2, 49.717, 0.01);
    assert_float_equal(v.inertia_wheel_kgm2, 33.029, 1e-4); /* the override of SPEC 3.4 */
    assert_float_equal(v.brake.regen_cutoff_radps, radps_from_rpm(200.0f), 1e-4);
    assert_float_equal(v.brake.regen_limit_nm, -50.0, 0);
    assert_int_equal(vehicle_load("ev_compact", &v, err, sizeof err), 0);
    assert_true(v.explicit_inertia);
    assert_int_equal(v.eff_table_count, 7);
    assert_float_equal(vehicle_motor_eff(&v, 0.2f * 110000.0f), 0.93, 1e-4);
    assert_float_equal(v.battery_charge_eff * v.battery_discharge_eff, 0.95, 1e-5);
    assert_int_equal(vehicle_load("ev_coastdown", &v, err, sizeof err), 0);
    assert_int_equal(v.road.model, ROAD_LOAD_COASTDOWN);
}

static void bad_files(void **state)
{
    (void)state;
    expect_error("[vehicle]\nmass_kg = 400\nmass_kgs = 3\n",
                 ":3: unknown key 'mass_kgs' in [vehicle]");
    expect_error("[vehical]\nmass_kg = 400\n", ":2: unknown section [vehical]");
    expect_error("[vehicle]\nmass_kg = heavy\n", ":2: mass_kg = 'heavy' is not a number");
    expect_error("[vehicle]\nmass_kg = -5\n", ":2: mass_kg is outside its range");
    expect_error("[vehicle]\ndrivetrain_eff = 1.5\n", "drivetrain_eff is outside its range");
    expect_error("[vehicle]\ngear_ratio = 0\n", "gear_ratio is outside its range");
    expect_error("[bench]\ninertia_dm_kgm2 = -0.1\n", "inertia_dm_kgm2 is outside its range");
    expect_error("[road]\ndrag_coeff = 0.3\n", "drag_coeff and road.frontal_area_m2 go together");
    expect_error("[brake]\npolicy = maybe\n", ":2: brake.policy 'maybe' is not split");
    expect_error("[brake]\ncg_to_front_m = 5\nwheelbase_m = 2\n", "inconsistent");
    expect_error("[road]\nmodel = coastdown\n", "coastdown needs");
    expect_error("[motor]\nefficiency_table = 0:0.8 0.5\n", "not frac:eff");
    expect_error("[motor]\nefficiency_table = 0.5:0.8 0.1:0.9\n", "must increase");
    expect_error("[vehicle\nmass_kg = 1\n", ":1: not valid INI syntax");
    expect_error("[vehicle]\nmass_kg = nan\n", "is not a number");
    vehicle_params_t v;
    assert_int_equal(vehicle_load("/nonexistent.ini", &v, err, sizeof err), -1);
    assert_non_null(strstr(err, "cannot open"));
}

static void mass_factor_key(void **state)
{
    (void)state;
    vehicle_params_t v;
    const char *path = write_tmp(
        "[vehicle]\nmass_kg = 1000\nwheel_radius_m = 0.3\n[inertia]\nmass_factor = 1.1\n");
    assert_int_equal(vehicle_load(path, &v, err, sizeof err), 0);
    unlink(path);
    assert_float_equal(v.inertia_wheel_kgm2, 1.1 * 1000 * 0.09, 1e-3);
}

static void plant_sections_are_left_to_their_loader(void **state)
{
    (void)state;
    vehicle_params_t v;
    const char *path = write_tmp("[vehicle]\nmass_kg = 500\n[pmsm]\npole_pairs = 3\n");
    assert_int_equal(vehicle_load(path, &v, err, sizeof err), 0);
    unlink(path);
    assert_float_equal(v.mass_kg, 500.0, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(shipped_files),
        cmocka_unit_test(bad_files),
        cmocka_unit_test(mass_factor_key),
        cmocka_unit_test(plant_sections_are_left_to_their_loader),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
