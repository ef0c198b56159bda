/* Closed-loop tests: the common/ VCU with the CVODE car over the scaled UDDS, per configuration. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "host/files/cycle_file.h"
#include "host/hev/hev_run.h"
#include "common/base/units.h"

/* Stated tracking limits on UDDS scaled to 10 mph (docs/hev-sim.md), the same for every
 * configuration. */
#define RMS_LIMIT_MPS 0.02
#define MAX_LIMIT_MPS 0.10

typedef struct {
    double cs_level, band_lo, band_hi;
    int reached, outside;
    int idle_checked, idle_bad;
    double base_rpm;
} watch_t;

static int watch_soc(void *ctx, const hev_run_sample_t *x)
{
    watch_t *w = ctx;
    if (x->soc_vcu <= w->cs_level)
        w->reached = 1;
    if (w->reached && (x->soc_vcu < w->band_lo || x->soc_vcu > w->band_hi))
        w->outside++;
    if (w->base_rpm > 0 && x->t_s > 10.0 && x->engine_state == 2 &&
        x->motor_rpm < 0.9 * w->base_rpm) {
        w->idle_checked++;
        if (x->throttle != 0.0 || x->engine_rpm < 7000.0 || x->engine_rpm > 9500.0)
            w->idle_bad++;
    }
    return 0;
}

static void run_udds(vcu_config_t config, double soc0, int repeat, double scale_mph,
                     hev_run_sample_fn on_sample, void *ctx, hev_run_summary_t *s)
{
    cycle_data_t d;
    char err[512];
    assert_int_equal(cycle_load("udds", &d, err, sizeof err), 0);
    drive_cycle_scale_to_max(&d.cycle, mps_from_mph((float)scale_mph));
    d.cycle.repeat_count = (uint16_t)repeat;
    hev_run_config_t c;
    hev_run_defaults(&c, config);
    hev_run_sync_drivetrain(&c);
    c.cycle = &d.cycle;
    c.soc0_frac = soc0;
    int rc = hev_run(&c, on_sample, ctx, s, err, sizeof err);
    if (rc != 0)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(rc, 0);
    cycle_free(&d);
}

static void electric_tracks_and_soc_falls(void **state)
{
    (void)state;
    hev_run_summary_t s;
    run_udds(VCU_CONFIG_ELECTRIC, 0.9, 1, 10.0, NULL, NULL, &s);
    assert_true(s.speed_error_rms_mps < RMS_LIMIT_MPS);
    assert_true(s.speed_error_max_mps < MAX_LIMIT_MPS);
    assert_true(s.soc_end < s.soc_start - 0.1);
    assert_true(fabs(s.soc_end - s.true_soc_end) <
                0.01);                           /* the coulomb counter agrees with the plant */
    assert_true(fabs(s.soc_start - 0.9) < 0.02); /* SOC_0 from the rested OCV */
    assert_int_equal(s.engine_starts, 0);
    assert_true(s.fuel_g == 0.0);
    /* energy: the drive's input covers the dyno, rolling and losses; the pack delivered it */
    assert_true(s.motor_j > s.dyno_j + s.rolling_j);
    assert_true(fabs(-s.battery_j - s.motor_j) < 0.05 * s.motor_j);
}

static void series_thermostat_holds_the_window(void **state)
{
    (void)state;
    watch_t w = {.cs_level = 0.40, .band_lo = 0.39, .band_hi = 0.61};
    hev_run_summary_t s;
    run_udds(VCU_CONFIG_SERIES, 0.5, 2, 10.0, watch_soc, &w, &s);
    assert_true(w.reached);
    assert_int_equal(w.outside, 0);
    assert_true(s.engine_starts >= 1 && s.engine_starts <= 4);
    assert_true(s.speed_error_rms_mps < RMS_LIMIT_MPS);
    assert_true(s.speed_error_max_mps < MAX_LIMIT_MPS);
    assert_true(s.fuel_g > 0.0);
}

static void parallel_engine_idles_below_base_speed(void **state)
{
    (void)state;
    watch_t w = {.cs_level = -1, .band_lo = -1, .band_hi = 2, .base_rpm = 5000.0};
    hev_run_summary_t s;
    run_udds(VCU_CONFIG_PARALLEL, 0.6, 1, 10.0, watch_soc, &w, &s);
    assert_true(w.idle_checked > 10000);
    assert_int_equal(w.idle_bad, 0);
    assert_true(s.engine_j > 0.0); /* the engine does supply power above the base speed */
    assert_true(s.speed_error_rms_mps < RMS_LIMIT_MPS);
    assert_true(s.speed_error_max_mps < MAX_LIMIT_MPS);
}

static void split_sustains_charge_within_two_percent(void **state)
{
    (void)state;
    watch_t w = {.cs_level = 0.50, .band_lo = 0.48, .band_hi = 0.52};
    hev_run_summary_t s;
    run_udds(VCU_CONFIG_SPLIT, 0.6, 2, 10.0, watch_soc, &w, &s);
    assert_true(w.reached);
    assert_int_equal(w.outside, 0);
    assert_true(s.engine_on_s > 100.0);
    assert_true(s.speed_error_rms_mps < RMS_LIMIT_MPS);
    assert_true(s.speed_error_max_mps < MAX_LIMIT_MPS);
}

static void impossible_speed_is_saturated_and_flagged(void **state)
{
    (void)state;
    hev_run_summary_t s;
    run_udds(VCU_CONFIG_ELECTRIC, 0.9, 1, 40.0, NULL, NULL, &s); /* 40 mph: beyond the motor */
    assert_true(s.flags_seen & VCU_FLAG_SPEED_LIMITED);
    assert_true(s.speed_error_max_mps > 1.0);
}

/* After the VCU finds the battery empty (the first sample with VCU_FLAG_BATTERY_EMPTY): whether
 * the flag stays latched, whether the reference the motor command is built from stays 0, when
 * the car is at rest (|v| < STOP_MPS) and whether it moves again. */
#define STOP_MPS 0.01
#define STOP_WITHIN_S 3.0 /* 4.4 m/s to rest takes 1.25 s (the drive brakes to its 0 command) */

typedef struct {
    double t_empty, speed_at_empty, soc_at_empty, t_stopped;
    long unlatched, ref_not_zero, moved_after_stop;
} empty_watch_t;

static int watch_empty(void *ctx, const hev_run_sample_t *x)
{
    empty_watch_t *w = ctx;
    int empty = (x->flags & VCU_FLAG_BATTERY_EMPTY) != 0;
    if (empty && w->t_empty < 0.0) {
        w->t_empty = x->t_s;
        w->speed_at_empty = x->speed_mps;
        w->soc_at_empty = x->soc_vcu;
    }
    if (w->t_empty < 0.0)
        return 0;
    w->unlatched += !empty;
    w->ref_not_zero += x->ref_mps != 0.0;
    if (fabs(x->speed_mps) >= STOP_MPS)
        w->moved_after_stop += w->t_stopped >= 0.0;
    else if (w->t_stopped < 0.0)
        w->t_stopped = x->t_s;
    return 0;
}

/* From SOC_0 8 % the electric car empties its pack on the UDDS while driving: the flag latches at
 * the 2 % empty level (within one 5 Hz SOC read, 0.1 % of SOC) and holds, the reference is 0 from
 * then on, the car (still at > 1 m/s) is at rest within STOP_WITHIN_S and stays there to the end
 * of the cycle, and the true SOC never reaches 0. (The motor command itself is not in the run's
 * samples: tests/unit/test_hev_vcu.c checks that it is 0 in every latched step.) */
static void empty_battery_is_flagged_and_stops_the_car(void **state)
{
    (void)state;
    hev_run_summary_t s;
    empty_watch_t w = {.t_empty = -1.0, .t_stopped = -1.0};
    run_udds(VCU_CONFIG_ELECTRIC, 0.08, 1, 10.0, watch_empty, &w, &s);
    assert_true(s.flags_seen & VCU_FLAG_BATTERY_EMPTY);
    assert_true(w.t_empty > 0.0);
    assert_true(w.soc_at_empty <= 0.020 && w.soc_at_empty > 0.019);
    assert_true(w.speed_at_empty > 1.0);
    assert_int_equal(w.unlatched, 0);
    assert_int_equal(w.ref_not_zero, 0);
    assert_true(w.t_stopped >= w.t_empty);
    assert_true(w.t_stopped - w.t_empty < STOP_WITHIN_S);
    assert_int_equal(w.moved_after_stop, 0);
    assert_true(s.duration_s - w.t_stopped > 100.0); /* "stays at rest" covers a long time */
    assert_true(s.true_soc_min > 0.0); /* the VCU stopped before the pack was exhausted */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(electric_tracks_and_soc_falls),
        cmocka_unit_test(series_thermostat_holds_the_window),
        cmocka_unit_test(parallel_engine_idles_below_base_speed),
        cmocka_unit_test(split_sustains_charge_within_two_percent),
        cmocka_unit_test(impossible_speed_is_saturated_and_flagged),
        cmocka_unit_test(empty_battery_is_flagged_and_stops_the_car),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
