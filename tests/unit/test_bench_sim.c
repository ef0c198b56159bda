/* Tests of the simulated bench with the supervisor (host/bench/supervisor + sim/): forward
 * simulation against the backward calculator, duality of the two modes, braking-model limits, the
 * energy ledger's closure, the driver model, a 1 ms period. Short UDDS segments keep it quick. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "common/vehicle/backward.h"
#include "host/files/cycle_file.h"
#include "host/bench/driver_model.h"
#include "host/bench/driver_replay.h"
#include "host/files/plant_file.h"
#include "host/bench/bench_loop.h"
#include "host/bench/sim_bench.h"
#include "host/sink/bench_trace_sink.h"
#include "host/sink/sample_buffer.h"
#include "host/files/vehicle_file.h"

#define SEGMENT_S 300.0 /* UDDS 0-300 s: the first hills, stops, a 90 km/h peak */

typedef struct {
    vehicle_params_t v;
    bench_plant_params_t plant;
    cycle_data_t cycle;
    bench_sample_t *rows; /* every tick's sample */
    struct {
        size_t rows;
        uint64_t ticks;
        double friction_j;
        bench_plant_outputs_t final;
        bench_plant_counts_t counts;
    } res;
} run_t;

static void load(run_t *r, const char *bench)
{
    char err[512];
    memset(r, 0, sizeof *r);
    if (vehicle_load(bench, &r->v, err, sizeof err))
        fail_msg("%s", err);
    if (plant_file_load(bench, &r->v, &r->plant, err, sizeof err))
        fail_msg("%s", err);
    if (cycle_load("udds", &r->cycle, err, sizeof err))
        fail_msg("%s", err);
}

static void run(run_t *r, sup_mode_t mode, bool brake, double period_s, double duration_s,
                driver_if_t driver)
{
    char err[512];
    size_t cap = (size_t)(duration_s / period_s) + 4;
    uint32_t period_us = (uint32_t)llround(period_s * 1e6);
    sample_buffer_t buf;
    assert_int_equal(sample_buffer_init(&buf, cap), 0);
    sample_sink_t sink = sample_buffer_bind(&buf);
    sim_bench_t *sb = malloc(sizeof *sb);
    assert_non_null(sb);
    if (sim_bench_create(sb, &r->plant, period_us, err, sizeof err))
        fail_msg("sim_bench_create: %s", err);
    supervisor_params_t sp = {.mode = mode,
                              .braking_model = brake,
                              .period_us = period_us,
                              .period_s = (float)period_s,
                              .vehicle = &r->v,
                              .cycle = &r->cycle.cycle,
                              .driver = driver,
                              .dm_torque_max_nm = r->v.motor_peak_torque_nm,
                              .torque_feedforward = true};
    bench_loop_config_t lc = {.sup = &sp,
                              .dm = &sb->dm,
                              .dyno = &sb->dyno,
                              .clock = &sb->clock,
                              .meter = &sb->meter,
                              .sink = &sink,
                              .duration_us = (uint64_t)llround(duration_s * 1e6),
                              .record_every = 1};
    bench_loop_result_t lr;
    if (bench_loop_run(&lc, &lr, err, sizeof err))
        fail_msg("bench_loop_run: %s", err);
    assert_int_equal(buf.dropped, 0);
    r->rows = calloc(buf.count, sizeof *r->rows);
    assert_non_null(r->rows);
    for (size_t i = 0; i < buf.count; i++)
        r->rows[i] = buf.items[i].u.bench;
    r->res.rows = buf.count;
    r->res.ticks = lr.ticks;
    r->res.friction_j = lr.friction_j;
    r->res.final = lr.last.meter;
    bench_plant_counts(&sb->plant, &r->res.counts);
    sim_bench_destroy(sb);
    free(sb);
    sample_buffer_free(&buf);
    for (size_t i = 0; i < r->res.rows; i++) {
        assert_true(isfinite(r->rows[i].sup.dm_torque_nm));
        assert_true(isfinite(r->rows[i].meter.dc_power_w));
    }
}

/* trace.csv of a run, through the trace sink */
static int write_trace(const char *path, const char *title, const run_t *r, char *err, size_t n)
{
    bench_trace_sink_t t;
    if (bench_trace_sink_open(&t, path, title, err, n))
        return -1;
    sample_sink_t s = bench_trace_sink_bind(&t);
    for (size_t i = 0; i < r->res.rows; i++) {
        sample_t x = {.kind = SAMPLE_BENCH};
        x.u.bench = r->rows[i];
        s.put(s.ctx, &x);
    }
    return s.close(s.ctx, err, n);
}

static void unload(run_t *r)
{
    free(r->rows);
    cycle_free(&r->cycle);
}

/* least squares y = m x + c */
static void linfit(const double *x, const double *y, size_t n, double *m, double *c)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (size_t i = 0; i < n; i++) {
        sx += x[i];
        sy += y[i];
        sxx += x[i] * x[i];
        sxy += x[i] * y[i];
    }
    double vx = sxx - sx * sx / (double)n;
    *m = vx > 0 ? (sxy - sx * sy / (double)n) / vx : 0.0;
    *c = (sy - *m * sx) / (double)n;
}

/* SPEC 5: forward simulation vs the backward calculator. The DM torque of each 1 s interval
 * (mean of the 10 ms samples) against backward_step's: the fit of (sim - backward) against
 * backward has |slope| < 0.02 and |offset| < 0.3 N m. */
static void test_forward_vs_backward(void **state)
{
    (void)state;
    run_t r;
    load(&r, "bench_a");
    run(&r, SUP_MODE_DRIVE_CYCLE, false, 0.01, SEGMENT_S, (driver_if_t){0});
    size_t n = (size_t)SEGMENT_S;
    double *x = calloc(n, sizeof *x), *y = calloc(n, sizeof *y);
    size_t k = 0;
    for (size_t s = 0; s < n; s++) {
        float v0 = drive_cycle_speed_mps(&r.cycle.cycle, (float)s);
        float v1 = drive_cycle_speed_mps(&r.cycle.cycle, (float)s + 1.0f);
        backward_step_t b;
        backward_step(&r.v, (float)s, v0, v1, 1.0f, &b);
        double sum = 0.0;
        for (size_t i = s * 100; i < s * 100 + 100; i++)
            sum += r.rows[i].sup.dm_torque_nm;
        /* skip intervals where the trace starts from rest: the bench needs the first tens of
         * ms to break away, the quasi-static calculation does not */
        if (v0 <= 0.0f)
            continue;
        x[k] = b.dm_torque_nm;
        y[k] = sum / 100.0 - b.dm_torque_nm;
        k++;
    }
    double m, c;
    linfit(x, y, k, &m, &c);
    print_message("forward vs backward DM torque: %zu intervals, slope %.4f, offset %.4f N m\n", k,
                  m, c);
    assert_true(k > 200);
    assert_true(fabs(m) < 0.02);
    assert_true(fabs(c) < 0.3);
    free(x);
    free(y);
    unload(&r);
}

/* SPEC 3.2 duality: the DM torque recorded in drive-cycle mode, replayed as the driver-mode
 * command, reproduces the speed trace (rms < 0.02 m/s, max < 0.1 m/s) and the dyno torque
 * (rms of the difference < 1 N m, i.e. about 1 % of the 90 N m range). */
static void test_duality(void **state)
{
    (void)state;
    run_t a, b;
    load(&a, "bench_a");
    run(&a, SUP_MODE_DRIVE_CYCLE, false, 0.01, SEGMENT_S, (driver_if_t){0});
    char path[] = "/tmp/hevlab_duality_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    char err[512];
    assert_int_equal(write_trace(path, "duality", &a, err, sizeof err), 0);
    driver_replay_t rep;
    if (driver_replay_load(&rep, path, "dm_torque_nm", err, sizeof err))
        fail_msg("%s", err);
    driver_if_t drv;
    driver_replay_bind(&rep, &drv);
    load(&b, "bench_a");
    run(&b, SUP_MODE_DRIVER, false, 0.01, SEGMENT_S, drv);
    assert_int_equal(a.res.rows, b.res.rows);
    double e2 = 0, emax = 0, t2 = 0;
    for (size_t i = 0; i < a.res.rows; i++) {
        double e = b.rows[i].speed_mps - a.rows[i].speed_mps;
        double d = b.rows[i].sup.dyno_torque_nm - a.rows[i].sup.dyno_torque_nm;
        e2 += e * e;
        t2 += d * d;
        emax = fabs(e) > emax ? fabs(e) : emax;
    }
    double n = (double)a.res.rows;
    print_message("duality: speed rms %.4f max %.4f m/s, dyno torque rms %.3f N m\n", sqrt(e2 / n),
                  emax, sqrt(t2 / n));
    assert_true(sqrt(e2 / n) < 0.02);
    assert_true(emax < 0.1);
    assert_true(sqrt(t2 / n) < 1.0);
    driver_replay_free(&rep);
    unlink(path);
    unload(&a);
    unload(&b);
}

/* SPEC 3.3 with the braking model (bench B): the DM torque never goes below the regen limit,
 * the commanded regen is zero at or below the cut-off speed, and there the DC source never
 * takes energy back (no regeneration); friction braking happens. Also the ledger's closure:
 * DC energy = dyno work + losses + stored energy within 1 % of the consumed energy. */
static void test_braking_model(void **state)
{
    (void)state;
    run_t r;
    load(&r, "bench_b");
    run(&r, SUP_MODE_DRIVE_CYCLE, true, 0.01, SEGMENT_S, (driver_if_t){0});
    const brake_params_t *bp = &r.v.brake;
    size_t low_braking = 0;
    for (size_t i = 0; i < r.res.rows; i++) {
        const bench_sample_t *w = &r.rows[i];
        assert_true(w->sup.dm_torque_nm >= bp->regen_limit_nm - 1e-3f);
        assert_true(w->meter.torque_dm_ref_nm >= bp->regen_limit_nm - 1e-9);
        if (fabsf(w->sup.omega_dm_radps) <= bp->regen_cutoff_radps) {
            assert_true(w->sup.regen_torque_nm == 0.0f);
            assert_true(w->meter.dc_power_w >= 0.0);
            if (w->sup.friction_motor_nm > 0.0f)
                low_braking++;
        }
    }
    assert_true(low_braking > 10);
    assert_true(r.res.friction_j > 1000.0);
    const bench_plant_outputs_t *o = &r.res.final;
    double net = o->dc_positive_j + o->dc_negative_j;
    double out = o->dyno_absorbed_j + o->pmsm_copper_j + o->inverter_j + o->viscous_j +
                 o->damping_j + o->stored_j;
    print_message("closure residual %.4f %% of consumed\n", 100.0 * (net - out) / o->dc_positive_j);
    assert_true(fabs(net - out) < 0.01 * o->dc_positive_j);
    unload(&r);
}

/* Without the braking model the DM regenerates below the limit too (the source's comparison),
 * and no friction energy is booked. */
static void test_no_braking_model(void **state)
{
    (void)state;
    run_t r;
    load(&r, "bench_b");
    run(&r, SUP_MODE_DRIVE_CYCLE, false, 0.01, SEGMENT_S, (driver_if_t){0});
    float mn = 0.0f;
    for (size_t i = 0; i < r.res.rows; i++)
        mn = fminf(mn, r.rows[i].sup.dm_torque_nm);
    assert_true(mn < r.v.brake.regen_limit_nm);
    assert_true(r.res.friction_j == 0.0);
    unload(&r);
}

/* The driver model follows the cycle in driver mode (with the braking model: brake pedal ->
 * the same split): rms speed error < 0.15 m/s, within the EPA band everywhere. */
static void test_driver_model(void **state)
{
    (void)state;
    run_t r;
    load(&r, "bench_b");
    driver_model_t dm;
    assert_int_equal(driver_model_init(&dm, &r.v, &r.cycle.cycle, 2.0f, r.v.motor_peak_torque_nm),
                     0);
    driver_if_t drv;
    driver_model_bind(&dm, &drv);
    run(&r, SUP_MODE_DRIVER, true, 0.01, SEGMENT_S, drv);
    double e2 = 0, emax = 0;
    for (size_t i = 0; i < r.res.rows; i++) {
        double e = r.rows[i].speed_mps - r.rows[i].sup.speed_ref_mps;
        e2 += e * e;
        emax = fabs(e) > emax ? fabs(e) : emax;
        assert_true(r.rows[i].sup.dm_torque_nm >= r.v.brake.regen_limit_nm - 0.5f);
    }
    print_message("driver model: rms %.4f max %.4f m/s\n", sqrt(e2 / r.res.rows), emax);
    assert_true(sqrt(e2 / r.res.rows) < 0.15);
    assert_true(emax < 0.89);
    assert_true(r.res.friction_j > 0.0);
    unload(&r);
}

/* A 1 ms control period works (60 s): the same energy as at 10 ms within 0.5 %, rms speed
 * error < 0.01 m/s. The maximum error is larger than at 10 ms only because 1 ms sampling sees
 * the shaft's 120 Hz torsional ring after the torque steps at drive-away (< 0.6 m/s, < 10 ms). */
static void test_period_1ms(void **state)
{
    (void)state;
    run_t r, q;
    load(&r, "bench_a");
    run(&r, SUP_MODE_DRIVE_CYCLE, false, 0.001, 60.0, (driver_if_t){0});
    load(&q, "bench_a");
    run(&q, SUP_MODE_DRIVE_CYCLE, false, 0.01, 60.0, (driver_if_t){0});
    assert_int_equal(r.res.ticks, 60000);
    double emax = 0, e2 = 0, t_at = 0;
    for (size_t i = 0; i < r.res.rows; i++) {
        double e = fabs(r.rows[i].speed_mps - r.rows[i].sup.speed_ref_mps);
        e2 += e * e;
        if (e > emax) {
            emax = e;
            t_at = r.rows[i].sup.t_s;
        }
    }
    double rms = sqrt(e2 / (double)r.res.rows);
    double c1 = r.res.final.dc_positive_j, c10 = q.res.final.dc_positive_j;
    print_message("1 ms period: rms %.4f, max %.4f m/s at t = %.3f s; consumed %.1f vs %.1f J\n",
                  rms, emax, t_at, c1, c10);
    assert_true(rms < 0.01);
    assert_true(emax < 0.6);
    assert_true(fabs(c1 - c10) < 0.005 * c10);
    unload(&r);
    unload(&q);
}

/* Deterministic cost: CVODE steps per 10 ms tick over the segment (a regression gate on
 * counts, never on wall-clock time). */
static void test_solver_cost(void **state)
{
    (void)state;
    run_t r;
    load(&r, "bench_a");
    run(&r, SUP_MODE_DRIVE_CYCLE, false, 0.01, SEGMENT_S, (driver_if_t){0});
    double per_tick = (double)r.res.counts.steps / (double)r.res.ticks;
    double rhs_per_tick = (double)r.res.counts.rhs_evals / (double)r.res.ticks;
    print_message("CVODE %.2f steps and %.2f RHS evaluations per tick\n", per_tick, rhs_per_tick);
    assert_true(per_tick < 4.0);
    assert_true(rhs_per_tick < 5.0);
    unload(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_forward_vs_backward), cmocka_unit_test(test_duality),
        cmocka_unit_test(test_braking_model),       cmocka_unit_test(test_no_braking_model),
        cmocka_unit_test(test_driver_model),        cmocka_unit_test(test_period_1ms),
        cmocka_unit_test(test_solver_cost),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
