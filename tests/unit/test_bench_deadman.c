/* The simulated CiA 402 drives: the state machine, the dead-man (quick stop, then a fault that
 * needs a reset) when the master stops sending commands, and what the bench loop makes of an
 * unreachable drive and of a drive fault. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "host/bench/bench_loop.h"
#include "host/bench/sim_bench.h"
#include "host/files/cycle_file.h"
#include "host/files/vehicle_file.h"
#include "host/sink/sample_buffer.h"

#include <string.h>

#define PERIOD_US 10000u

static drive_command_t cmd(drive_request_t r, drive_mode_t m, float ref)
{
    return (drive_command_t){.request = r,
                             .mode = m,
                             .reference = ref,
                             .torque_min_nm = -100.0f,
                             .torque_max_nm = 100.0f};
}

static drive_state_t state_of(const drive_if_t *d, uint64_t t_us)
{
    drive_feedback_t f;
    assert_int_equal(d->read(d->ctx, t_us, &f), DRIVE_OK);
    return f.state;
}

static void make(sim_bench_t *sb)
{
    bench_plant_params_t p;
    bench_plant_defaults(&p);
    char err[256];
    assert_int_equal(sim_bench_create(sb, &p, PERIOD_US, err, sizeof err), 0);
}

/* CiA 402 transitions 2, 3, 4 (and the shortcut 2 + 3 + 4 refused: enable from switch on
 * disabled does nothing), 5, 8, 11 and 15; torque only in operation enabled. */
static void state_machine(void **state)
{
    (void)state;
    static sim_bench_t sb;
    make(&sb);
    const drive_if_t *dm = &sb.dm;
    assert_int_equal(state_of(dm, 0), DRIVE_STATE_SWITCH_ON_DISABLED);
    assert_int_equal(dm->command(dm->ctx, 0,
                                 &(drive_command_t){.request = DRIVE_REQ_ENABLE,
                                                    .torque_min_nm = -1,
                                                    .torque_max_nm = 1}),
                     DRIVE_OK);
    assert_int_equal(state_of(dm, 0), DRIVE_STATE_SWITCH_ON_DISABLED);
    drive_state_t path[] = {DRIVE_STATE_READY, DRIVE_STATE_SWITCHED_ON, DRIVE_STATE_ENABLED};
    for (int i = 0; i < 3; i++) {
        drive_request_t r = drive_request_towards_enabled(state_of(dm, 0));
        drive_command_t c = cmd(r, DRIVE_MODE_TORQUE, 20.0f);
        assert_int_equal(dm->command(dm->ctx, 0, &c), DRIVE_OK);
        assert_int_equal(state_of(dm, 0), path[i]);
    }
    /* enabled: 20 N m into the free shaft accelerates it */
    char err[256];
    drive_command_t run = cmd(DRIVE_REQ_ENABLE, DRIVE_MODE_TORQUE, 20.0f);
    for (uint64_t t = PERIOD_US; t <= 20 * PERIOD_US; t += PERIOD_US) {
        assert_int_equal(sb.clock.wait_until(sb.clock.ctx, t, err, sizeof err), 0);
        assert_int_equal(dm->command(dm->ctx, t, &run), DRIVE_OK);
    }
    drive_feedback_t f;
    dm->read(dm->ctx, 0, &f);
    assert_true(f.speed_radps > 1.0f);
    assert_true(fabsf(f.torque_nm - 20.0f) < 1.0f);
    assert_int_equal(f.sample_us, 20 * PERIOD_US);
    /* a malformed command is refused and changes nothing */
    drive_command_t bad = run;
    bad.reference = NAN;
    assert_int_equal(dm->command(dm->ctx, 0, &bad), DRIVE_ERR_INVALID);
    bad = run;
    bad.torque_min_nm = 5.0f, bad.torque_max_nm = -5.0f;
    assert_int_equal(dm->command(dm->ctx, 0, &bad), DRIVE_ERR_INVALID);
    assert_int_equal(state_of(dm, 0), DRIVE_STATE_ENABLED);
    /* requested quick stop: zero torque, then switch on disabled after the reaction time */
    drive_command_t qs = cmd(DRIVE_REQ_QUICK_STOP, DRIVE_MODE_TORQUE, 20.0f);
    uint64_t t0 = 20 * PERIOD_US;
    assert_int_equal(dm->command(dm->ctx, t0, &qs), DRIVE_OK);
    assert_int_equal(state_of(dm, t0), DRIVE_STATE_QUICK_STOP);
    assert_int_equal(sb.clock.wait_until(sb.clock.ctx, t0 + PERIOD_US, err, sizeof err), 0);
    dm->read(dm->ctx, 0, &f);
    assert_true(fabsf(f.torque_nm) < 0.5f);
    for (uint64_t t = t0 + 2 * PERIOD_US; t <= t0 + SIM_DRIVE_REACTION_US + PERIOD_US;
         t += PERIOD_US)
        assert_int_equal(sb.clock.wait_until(sb.clock.ctx, t, err, sizeof err), 0);
    assert_int_equal(state_of(dm, 0), DRIVE_STATE_SWITCH_ON_DISABLED);
    assert_int_equal(f.fault_code, 0);
    sim_bench_destroy(&sb);
}

static void master_dies_drives_go_safe(void **state)
{
    (void)state;
    static sim_bench_t sb;
    make(&sb);
    const drive_if_t *dm = &sb.dm, *dyno = &sb.dyno;
    for (int i = 0; i < 3; i++) {
        drive_command_t a =
            cmd(drive_request_towards_enabled(state_of(dm, 0)), DRIVE_MODE_SPEED, 0);
        drive_command_t b =
            cmd(drive_request_towards_enabled(state_of(dyno, 0)), DRIVE_MODE_TORQUE, 0);
        dm->command(dm->ctx, 0, &a);
        dyno->command(dyno->ctx, 0, &b);
    }
    assert_int_equal(state_of(dm, 0), DRIVE_STATE_ENABLED);
    assert_int_equal(state_of(dyno, 0), DRIVE_STATE_ENABLED);
    /* 1 s of a healthy master at 10 ms: DM to 200 rad/s against 10 N m of dyno load. */
    char err[256];
    drive_command_t a = cmd(DRIVE_REQ_ENABLE, DRIVE_MODE_SPEED, 200.0f);
    drive_command_t b = cmd(DRIVE_REQ_ENABLE, DRIVE_MODE_TORQUE, -10.0f);
    uint64_t t = 0;
    for (int k = 0; k < 100; k++) {
        t = (uint64_t)k * PERIOD_US;
        assert_int_equal(sb.clock.wait_until(sb.clock.ctx, t, err, sizeof err), 0);
        assert_int_equal(state_of(dm, t), DRIVE_STATE_ENABLED);
        dm->command(dm->ctx, t, &a);
        dyno->command(dyno->ctx, t, &b);
    }
    drive_feedback_t f;
    dm->read(dm->ctx, t, &f);
    assert_true(fabsf(f.speed_radps - 200.0f) < 5.0f);
    assert_true(f.torque_nm > 5.0f);
    /* The master dies at t = 0.99 s: nothing but the plant clock goes on. */
    uint64_t last_cmd = t, quick_at = 0, fault_at = 0;
    for (int k = 100; k < 200; k++) {
        t = (uint64_t)k * PERIOD_US;
        assert_int_equal(sb.clock.wait_until(sb.clock.ctx, t, err, sizeof err), 0);
        drive_state_t s = state_of(dm, t);
        if (s == DRIVE_STATE_QUICK_STOP && !quick_at)
            quick_at = t;
        if (s == DRIVE_STATE_FAULT && !fault_at)
            fault_at = t;
    }
    assert_true(quick_at > last_cmd + SIM_DRIVE_DEADMAN_US);
    assert_true(quick_at <= last_cmd + SIM_DRIVE_DEADMAN_US + PERIOD_US);
    assert_true(fault_at >= quick_at + SIM_DRIVE_REACTION_US);
    assert_true(fault_at <= quick_at + SIM_DRIVE_REACTION_US + PERIOD_US);
    assert_int_equal(state_of(dyno, t), DRIVE_STATE_FAULT);
    /* Safe state: both machines at zero torque, the bench coasting down; an enable is ignored
     * until a fault reset, and the error code says why (RPDO timeout). */
    dm->read(dm->ctx, t, &f);
    assert_true(fabsf(f.torque_nm) < 0.5f);
    assert_int_equal(f.fault_code, SIM_DRIVE_FAULT_RPDO_TIMEOUT);
    dyno->read(dyno->ctx, t, &f);
    assert_true(fabsf(f.torque_nm) < 0.5f);
    dm->command(dm->ctx, t, &a);
    assert_int_equal(state_of(dm, t), DRIVE_STATE_FAULT);
    drive_command_t reset = cmd(DRIVE_REQ_FAULT_RESET, DRIVE_MODE_SPEED, 0.0f);
    dm->command(dm->ctx, t, &reset);
    dm->read(dm->ctx, t, &f);
    assert_int_equal(f.state, DRIVE_STATE_SWITCH_ON_DISABLED);
    assert_int_equal(f.fault_code, 0);
    assert_int_equal(sb.dm_sim.deadman_trips, 1);
    sim_bench_destroy(&sb);
}

/* A drive between the loop and a simulated one that, from a given time on, either fails its
 * reads (unreachable) or silently stops passing commands on (a master whose RPDOs are lost). */
typedef struct {
    const drive_if_t *inner;
    uint64_t from_us;
    bool fail_reads;
    uint64_t dropped;
} flaky_t;

static drive_err_t flaky_read(void *ctx, uint64_t now_us, drive_feedback_t *out)
{
    flaky_t *f = ctx;
    if (f->fail_reads && now_us >= f->from_us)
        return DRIVE_ERR_UNREACHABLE;
    return f->inner->read(f->inner->ctx, now_us, out);
}

static drive_err_t flaky_command(void *ctx, uint64_t now_us, const drive_command_t *c)
{
    flaky_t *f = ctx;
    if (!f->fail_reads && now_us >= f->from_us) {
        f->dropped++;
        return DRIVE_OK; /* lost on the way: the drive never sees it */
    }
    return f->inner->command(f->inner->ctx, now_us, c);
}

static int run_with_flaky_dm(bool fail_reads, bench_loop_result_t *r, char *err, size_t n)
{
    vehicle_params_t v;
    bench_plant_params_t p;
    cycle_data_t c;
    char e[512];
    if (vehicle_load("bench_a", &v, e, sizeof e) || cycle_load("udds", &c, e, sizeof e))
        fail_msg("%s", e);
    bench_plant_defaults(&p);
    static sim_bench_t sb;
    assert_int_equal(sim_bench_create(&sb, &p, PERIOD_US, e, sizeof e), 0);
    flaky_t f = {.inner = &sb.dm, .from_us = 500000, .fail_reads = fail_reads};
    drive_if_t dm = {.ctx = &f, .name = "flaky-dm", .read = flaky_read, .command = flaky_command};
    supervisor_params_t sp = {.mode = SUP_MODE_DRIVE_CYCLE,
                              .period_us = PERIOD_US,
                              .period_s = 0.01f,
                              .vehicle = &v,
                              .cycle = &c.cycle,
                              .dm_torque_max_nm = v.motor_peak_torque_nm,
                              .torque_feedforward = true};
    sample_buffer_t buf;
    assert_int_equal(sample_buffer_init(&buf, 200), 0);
    sample_sink_t sink = sample_buffer_bind(&buf);
    bench_loop_config_t lc = {.sup = &sp,
                              .dm = &dm,
                              .dyno = &sb.dyno,
                              .clock = &sb.clock,
                              .meter = &sb.meter,
                              .sink = &sink,
                              .duration_us = 1500000,
                              .record_every = 1};
    int rc = bench_loop_run(&lc, r, err, n);
    /* the dyno ends disabled by the loop's safe stop */
    drive_feedback_t fb;
    sb.dyno.read(sb.dyno.ctx, 0, &fb);
    assert_int_equal(fb.state, DRIVE_STATE_SWITCH_ON_DISABLED);
    sample_buffer_free(&buf);
    sim_bench_destroy(&sb);
    cycle_free(&c);
    return rc;
}

/* An unreachable drive: the loop stops at once and its message names the drive and the step. */
static void loop_names_the_failing_drive(void **state)
{
    (void)state;
    bench_loop_result_t r;
    char err[512];
    assert_int_equal(run_with_flaky_dm(true, &r, err, sizeof err), -1);
    assert_int_equal(r.end, BENCH_END_ERROR);
    assert_int_equal(r.status, SUP_ERR_DM_READ);
    assert_int_equal(r.end_t_us, 500000);
    assert_non_null(strstr(err, "flaky-dm"));
    assert_non_null(strstr(err, "unreachable"));
    assert_non_null(strstr(err, "t = 0.500 s"));
}

/* Lost commands: the DM's own dead-man trips (quick stop at 0.6 s), the supervisor sees the
 * drive leave operation enabled and ends the run as a fault, keeping the DM's error code. */
static void loop_stops_on_a_drive_fault(void **state)
{
    (void)state;
    bench_loop_result_t r;
    char err[512];
    assert_int_equal(run_with_flaky_dm(false, &r, err, sizeof err), -1);
    assert_int_equal(r.end, BENCH_END_FAULT);
    assert_int_equal(r.status, SUP_FAULT_DM);
    assert_int_equal(r.state.fault_drive_state, DRIVE_STATE_QUICK_STOP);
    assert_int_equal(r.state.fault_code, SIM_DRIVE_FAULT_RPDO_TIMEOUT);
    /* last command that arrived: t = 0.49 s; dead-man 100 ms; seen at the next tick */
    assert_true(r.end_t_us > 490000 + SIM_DRIVE_DEADMAN_US);
    assert_true(r.end_t_us <= 490000 + SIM_DRIVE_DEADMAN_US + PERIOD_US);
    assert_true(r.last.sup.dm.state == DRIVE_STATE_QUICK_STOP);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(state_machine),
        cmocka_unit_test(master_dies_drives_go_safe),
        cmocka_unit_test(loop_names_the_failing_drive),
        cmocka_unit_test(loop_stops_on_a_drive_fault),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
