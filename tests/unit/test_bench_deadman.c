/* The simulated drives' dead-man: when the master stops sending references the drives drop to
 * zero torque within the dead-man time and stay there (the bench coasts to a stop). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "host/bench/sim_drive.h"

static void master_dies_drives_go_safe(void **state)
{
    (void)state;
    bench_plant_params_t p;
    bench_plant_defaults(&p);
    bench_plant_t bp;
    char err[256];
    assert_int_equal(bench_plant_create(&bp, &p, 0.0, 0.0, err, sizeof err), 0);
    sim_drive_t dm_sim, dyno_sim;
    drive_if_t dm, dyno;
    sim_drive_bind(&dm_sim, &bp, PLANT_DRIVE_DM, &dm);
    sim_drive_bind(&dyno_sim, &bp, PLANT_DRIVE_DYNO, &dyno);
    assert_int_equal(dm.set_mode(dm.ctx, DRIVE_MODE_SPEED), 0);
    assert_int_equal(dyno.set_mode(dyno.ctx, DRIVE_MODE_TORQUE), 0);
    dm.set_torque_limits(dm.ctx, -100.0f, 100.0f);
    /* 1 s of a healthy master at 10 ms: DM to 200 rad/s against 10 N m of dyno load. */
    double t = 0.0;
    for (int k = 0; k < 100; k++) {
        t = 0.01 * k;
        assert_false(sim_drive_watch(&dm_sim, t));
        assert_false(sim_drive_watch(&dyno_sim, t));
        assert_int_equal(dm.set_reference(dm.ctx, 200.0f, 0.0f), 0);
        assert_int_equal(dyno.set_reference(dyno.ctx, -10.0f, 0.0f), 0);
        assert_int_equal(bench_plant_advance(&bp, t + 0.01, err, sizeof err), 0);
    }
    assert_true(fabs(dm.speed_radps(dm.ctx) - 200.0f) < 5.0f);
    assert_true(dm.torque_nm(dm.ctx) > 5.0f);
    /* The master dies at t = 1 s: nothing but the plant clock goes on. */
    double last_ref = t;
    double tripped_at = -1.0;
    for (int k = 101; k < 200; k++) {
        t = 0.01 * k;
        bool tripped_dm = sim_drive_watch(&dm_sim, t);
        sim_drive_watch(&dyno_sim, t);
        if (tripped_dm && tripped_at < 0)
            tripped_at = t;
        assert_int_equal(bench_plant_advance(&bp, t + 0.01, err, sizeof err), 0);
    }
    assert_true(tripped_at > last_ref + SIM_DRIVE_DEADMAN_S - 1e-9);
    assert_true(tripped_at <= last_ref + SIM_DRIVE_DEADMAN_S + 0.0101);
    assert_true(dyno_sim.tripped);
    /* Safe state: both machines at zero torque, the bench coasting down, commands refused. */
    assert_true(fabs(dm.torque_nm(dm.ctx)) < 0.5f);
    assert_true(fabs(dyno.torque_nm(dyno.ctx)) < 0.5f);
    assert_int_equal(dm.set_reference(dm.ctx, 200.0f, 0.0f), -1);
    assert_int_equal(dm.set_mode(dm.ctx, DRIVE_MODE_SPEED), -1);
    bench_plant_destroy(&bp);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(master_dies_drives_go_safe),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
