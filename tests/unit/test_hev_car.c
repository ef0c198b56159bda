/* Plant tests of sim/hev/hev_car: engine idle and top speed, locks and Willis, sensors, parameter
 * file. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "sim/hev/hev_car.h"
#include "host/files/hev_car_file.h"
#include "host/hev/hev_run.h"

static hev_car_t *make_car(vcu_config_t config, hev_car_params_t *p)
{
    char err[256];
    hev_car_defaults(p);
    hev_car_locks_t locks = hev_run_locks(config);
    hev_car_t *car = hev_car_create(p, &locks, 0.6, err, sizeof err);
    assert_non_null(car);
    return car;
}

static void run_engine(hev_car_t *car, vcu_config_t config, double throttle, double duty,
                       double seconds)
{
    hev_car_inputs_t u = {0};
    u.locks = hev_run_locks(config);
    u.ignition = true;
    char err[256];
    for (int k = 0; k < (int)(seconds * 100); k++) {
        u.starter = k < 100;
        u.throttle_frac = k < 100 ? 0.1 : throttle;
        u.generator_duty = duty;
        assert_int_equal(hev_car_advance(car, &u, 0.01, err, sizeof err), 0);
    }
}

static void engine_idles_near_8000_and_tops_near_30000(void **state)
{
    (void)state;
    hev_car_params_t p;
    hev_car_t *car = make_car(VCU_CONFIG_ELECTRIC, &p);
    run_engine(car, VCU_CONFIG_ELECTRIC, 0.0, 0.0, 6.0);
    const hev_car_outputs_t *o = hev_car_outputs(car);
    assert_true(o->engine_firing);
    assert_true(fabs(o->engine_speed_rpm - 8000.0) < 300.0);
    run_engine(car, VCU_CONFIG_ELECTRIC, 1.0, 0.0, 8.0);
    assert_true(fabs(o->engine_speed_rpm - 30000.0) <
                1500.0); /* clutch engaged, gear set unloaded */
    assert_true(o->fuel_g > 0.0);
    hev_car_destroy(car);
}

static void series_locks_and_willis_in_the_plant(void **state)
{
    (void)state;
    hev_car_params_t p;
    hev_car_t *car = make_car(VCU_CONFIG_SERIES, &p);
    run_engine(car, VCU_CONFIG_SERIES, 0.3, 0.6, 6.0);
    const hev_car_outputs_t *o = hev_car_outputs(car);
    assert_float_equal(o->ring_speed_rpm, 0.0, 1e-9); /* ring locked */
    assert_float_equal(o->generator_speed_rpm, o->carrier_speed_rpm * 60.0 / 14.0,
                       1e-6 * o->generator_speed_rpm);
    assert_true(o->generator_current_a < -0.5); /* generating */
    assert_true(o->battery_current_a > 0.5);    /* charging */
    /* the clutch is locked up: engine = 2.5 x carrier within the slip band */
    assert_true(fabs(o->engine_speed_rpm - 2.5 * o->carrier_speed_rpm) < 200.0);
    hev_car_destroy(car);
    car = make_car(VCU_CONFIG_PARALLEL, &p);
    run_engine(car, VCU_CONFIG_PARALLEL, 0.0, 0.0, 2.0);
    assert_float_equal(hev_car_outputs(car)->generator_speed_rpm, 0.0, 1e-9); /* sun locked */
    hev_car_destroy(car);
}

static void sensors_are_deterministic_and_offset(void **state)
{
    (void)state;
    hev_car_params_t p;
    hev_car_t *a = make_car(VCU_CONFIG_ELECTRIC, &p), *b = make_car(VCU_CONFIG_ELECTRIC, &p);
    hev_car_inputs_t u = {0};
    char err[256];
    long sum = 0;
    for (int k = 0; k < 1000; k++) {
        hev_car_advance(a, &u, 0.01, err, sizeof err);
        hev_car_advance(b, &u, 0.01, err, sizeof err);
        assert_int_equal(hev_car_outputs(a)->current_sensor_ma,
                         hev_car_outputs(b)->current_sensor_ma);
        sum += hev_car_outputs(a)->current_sensor_ma;
    }
    assert_true(fabs(sum / 1000.0 - p.sensors.current_offset_ma) <
                10.0); /* true current 0 at rest */
    hev_car_destroy(a);
    hev_car_destroy(b);
}

static void car_ini_equals_the_defaults(void **state)
{
    (void)state;
    hev_car_params_t d, f;
    vcu_params_t vd, vf;
    hev_car_defaults(&d);
    hev_car_defaults(&f);
    vcu_defaults(&vd, VCU_CONFIG_SPLIT);
    vcu_defaults(&vf, VCU_CONFIG_SPLIT);
    char err[512];
    assert_int_equal(hev_car_file_load("data/hev/car.ini", &f, &vf, err, sizeof err), 0);
    const sunrealtype *x = (const sunrealtype *)&d, *y = (const sunrealtype *)&f;
    for (size_t i = 0; i < offsetof(hev_car_params_t, battery) / sizeof(sunrealtype); i++)
        assert_true(fabs(x[i] - y[i]) <= 1e-9 * fabs(x[i]));
    assert_true(fabs(d.battery.resistance_scale - f.battery.resistance_scale) < 1e-6);
    assert_int_equal(vd.thermostat.soc_low_ppm, vf.thermostat.soc_low_ppm);
    assert_int_equal(vd.split.cs_soc_ppm, vf.split.cs_soc_ppm);
    assert_float_equal(vd.follower.base_motor_speed_rpm, vf.follower.base_motor_speed_rpm, 0.0);
}

static void bad_parameter_files_name_file_and_line(void **state)
{
    (void)state;
    const char *cases[][2] = {
        {"[motor]\nkt_nm_per_a = fast\n", ":2: not a number"},
        {"[motor]\n\nmax_power_w = -5\n", ":3: value of 'max_power_w' is outside"},
        {"[engine]\nturbo = 1\n", ":2: unknown key 'turbo'"},
        {"[warp]\nx = 1\n", ":2: unknown section 'warp'"},
        {"[gear\n", ":1: not valid INI syntax"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char path[] = "/tmp/hev_car_badXXXXXX";
        int fd = mkstemp(path);
        assert_true(fd >= 0);
        FILE *f = fdopen(fd, "w");
        fputs(cases[i][0], f);
        fclose(f);
        hev_car_params_t p;
        vcu_params_t v;
        hev_car_defaults(&p);
        vcu_defaults(&v, VCU_CONFIG_SERIES);
        char err[512];
        assert_int_equal(hev_car_file_load(path, &p, &v, err, sizeof err), -1);
        assert_non_null(strstr(err, path));
        if (!strstr(err, cases[i][1]))
            fail_msg("'%s' lacks '%s'", err, cases[i][1]);
        remove(path);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(engine_idles_near_8000_and_tops_near_30000),
        cmocka_unit_test(series_locks_and_willis_in_the_plant),
        cmocka_unit_test(sensors_are_deterministic_and_offset),
        cmocka_unit_test(car_ini_equals_the_defaults),
        cmocka_unit_test(bad_parameter_files_name_file_and_line),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
