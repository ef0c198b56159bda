/* Unit tests of host/files/hil_limits_file: the [hil] section of a bench file (the safety limits
 * and guard thresholds of bench run): defaults, every key, other sections left to their loaders,
 * bad values refused with file:line and the key; the vehicle loader skips [hil]. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "host/files/hil_limits_file.h"
#include "host/files/vehicle_file.h"

static char err[600];
static char path[128];

static void write_tmp(const char *text)
{
    snprintf(path, sizeof path, "/tmp/hil-limits-ut-%d.ini", (int)getpid());
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static void test_defaults_and_keys(void **st)
{
    (void)st;
    hil_limits_t l;
    assert_int_equal(hil_limits_load("bench_a", &l, err, sizeof err), 0);
    hil_limits_t d = hil_limits_defaults();
    assert_memory_equal(&l, &d, sizeof l);
    assert_float_equal(d.dm_torque_rate_nmps, 10000.0, 0.0);
    assert_int_equal(d.tpdo_timeout_syncs, 2);
    assert_float_equal(d.sync_window_pct, 50.0, 0.0);
    write_tmp("[bench]\ninertia_dm_kgm2 = 0.016\n"
              "[HIL]\ndm_torque_rate_nm_per_s = 2500\ndyno_torque_rate_nm_per_s = 0\n"
              "torque_trip_margin_pct = 20\nspeed_trip_margin_pct = 5\ntpdo_timeout_syncs = 4\n"
              "sync_window_pct = 70\ntrace_miss_max = 100\n[pmsm]\ntorque_max_nm = 110\n");
    assert_int_equal(hil_limits_load(path, &l, err, sizeof err), 0);
    assert_float_equal(l.dm_torque_rate_nmps, 2500.0, 0.0);
    assert_float_equal(l.dyno_torque_rate_nmps, 0.0, 0.0);
    assert_float_equal(l.torque_trip_margin_pct, 20.0, 0.0);
    assert_float_equal(l.speed_trip_margin_pct, 5.0, 0.0);
    assert_int_equal(l.tpdo_timeout_syncs, 4);
    assert_float_equal(l.sync_window_pct, 70.0, 0.0);
    assert_int_equal(l.trace_miss_max, 100);
    /* the vehicle loader leaves [hil] to this one */
    vehicle_params_t v;
    assert_int_equal(vehicle_load(path, &v, err, sizeof err), 0);
    unlink(path);
}

static void refused(const char *text, const char *want)
{
    write_tmp(text);
    hil_limits_t l = hil_limits_defaults(), before = l;
    assert_int_equal(hil_limits_load(path, &l, err, sizeof err), -1);
    if (!strstr(err, want))
        fail_msg("'%s' does not say '%s'", err, want);
    assert_non_null(strstr(err, path));
    assert_memory_equal(&l, &before, sizeof l); /* nothing half-loaded */
    unlink(path);
}

static void test_bad_values(void **st)
{
    (void)st;
    refused("[bench]\nx = 1\n[hil]\ntpdo_timeout_syncs = 0\n", ":4: ");
    refused("[hil]\ntpdo_timeout_syncs = 11\n", "tpdo_timeout_syncs");
    refused("[hil]\ntpdo_timeout_syncs = 2.5\n", "tpdo_timeout_syncs");
    refused("[hil]\nsync_window_pct = 95\n", "sync_window_pct");
    refused("[hil]\ndm_torque_rate_nm_per_s = fast\n", "dm_torque_rate_nm_per_s");
    refused("[hil]\ndm_torque_rate_nm_per_s = -1\n", "dm_torque_rate_nm_per_s");
    refused("[hil]\ntrace_miss_max = -3\n", "trace_miss_max");
    refused("[hil]\ntorque_rate = 100\n", "torque_rate");
    hil_limits_t l;
    assert_int_equal(hil_limits_load("/nonexistent/bench.ini", &l, err, sizeof err), -1);
    assert_non_null(strstr(err, "/nonexistent/bench.ini"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_and_keys),
        cmocka_unit_test(test_bad_values),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
