/* Unit tests of the simulated bench plant (sim/): PMSM torque law, current and speed loops,
 * energy closure, rigid shaft, invalid parameters and solver failure. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "sim/bench/bench_plant.h"

static void cmd_torque(bench_plant_t *bp, plant_drive_id_t d, double torque_nm)
{
    plant_drive_cmd_t c = {.mode = PLANT_MODE_TORQUE,
                           .reference = torque_nm,
                           .torque_min_nm = -1e9,
                           .torque_max_nm = 1e9};
    bench_plant_command(bp, d, &c);
}

static void cmd_speed(bench_plant_t *bp, plant_drive_id_t d, double omega_radps, double rate)
{
    plant_drive_cmd_t c = {.mode = PLANT_MODE_SPEED,
                           .reference = omega_radps,
                           .reference_rate = rate,
                           .torque_min_nm = -1e9,
                           .torque_max_nm = 1e9};
    bench_plant_command(bp, d, &c);
}

static void run_to(bench_plant_t *bp, double t_end, double dt)
{
    char err[256];
    while (bp->t_s < t_end - 1e-12) {
        int rc = bench_plant_advance(bp, fmin(bp->t_s + dt, t_end), err, sizeof err);
        if (rc)
            fail_msg("advance failed: %s", err);
    }
}

/* Steady state with the DM in torque mode against the dyno holding 100 rad/s: the air-gap
 * torque is 1.5 p lambda i_q, i_q reaches T_ref / (1.5 p lambda), the shaft carries T - B_DM w. */
static void test_pmsm_steady_torque(void **state)
{
    (void)state;
    bench_plant_params_t p;
    bench_plant_defaults(&p);
    bench_plant_t bp;
    char err[256];
    assert_int_equal(bench_plant_create(&bp, &p, 0.0, 100.0, err, sizeof err), 0);
    cmd_speed(&bp, PLANT_DRIVE_DYNO, 100.0, 0.0);
    cmd_torque(&bp, PLANT_DRIVE_DM, 50.0);
    run_to(&bp, 1.0, 0.01);
    bench_plant_outputs_t o;
    bench_plant_outputs(&bp, &o);
    double kt = 1.5 * p.pmsm.pole_pairs * p.pmsm.flux_wb;
    assert_true(fabs(o.iq_a - 50.0 / kt) < 1e-3 * 50.0 / kt);
    assert_true(fabs(o.torque_dm_nm - kt * o.iq_a) < 1e-9);
    assert_true(fabs(o.id_a) < 0.05); /* i_d = 0 below base speed */
    assert_true(fabs(o.omega_dm_radps - 100.0) < 0.05);
    assert_true(fabs(o.shaft_torque_nm - (50.0 - p.shaft.viscous_dm_nmspr * 100.0)) < 0.05);
    /* DC power = shaft power + copper + inverter losses (+ viscous) in steady state */
    double expect_w =
        50.0 * o.omega_dm_radps + 1.5 * p.pmsm.rs_ohm * o.iq_a * o.iq_a + o.inverter_loss_w;
    assert_true(fabs(o.dc_power_w - expect_w) < 1e-3 * expect_w);
    bench_plant_destroy(&bp);
}

/* A torque step with the rotor held: i_q follows the first-order closed current loop,
 * 63 % at t = 1/w_c (w_c = 2 pi 1 kHz). */
static void test_current_loop_bandwidth(void **state)
{
    (void)state;
    bench_plant_params_t p;
    bench_plant_defaults(&p);
    bench_plant_t bp;
    char err[256];
    assert_int_equal(bench_plant_create(&bp, &p, 0.0, 0.0, err, sizeof err), 0);
    cmd_speed(&bp, PLANT_DRIVE_DYNO, 0.0, 0.0);
    run_to(&bp, 0.01, 0.01);
    cmd_torque(&bp, PLANT_DRIVE_DM, 20.0);
    double tau = 1.0 / pmsm_current_bw_radps(&p.pmsm);
    run_to(&bp, 0.01 + tau, tau);
    bench_plant_outputs_t o;
    bench_plant_outputs(&bp, &o);
    double iq_final = 20.0 / pmsm_torque_constant_nmpa(&p.pmsm);
    double frac = o.iq_a / iq_final;
    assert_true(frac > 0.60 && frac < 0.66);
    run_to(&bp, 0.01 + 10 * tau, tau);
    bench_plant_outputs(&bp, &o);
    assert_true(fabs(o.iq_a / iq_final - 1.0) < 1e-3);
    bench_plant_destroy(&bp);
}

/* Ideal closed speed loop with kp = J w_c, ki = kp w_c/4 on J s: double pole at a = w_c/2,
 * step response y(t) = 1 - exp(-a t) (1 - a t) (overshoot 13.5 % at t = 2/a). */
static double speed_step_ideal(double wc, double t)
{
    double a = 0.5 * wc;
    return 1.0 - exp(-a * t) * (1.0 - a * t);
}

static void check_speed_step(plant_drive_id_t speed_drive, bool rigid)
{
    bench_plant_params_t p;
    bench_plant_defaults(&p);
    p.shaft.rigid = rigid;
    bench_plant_t bp;
    char err[256];
    assert_int_equal(bench_plant_create(&bp, &p, 0.0, 50.0, err, sizeof err), 0);
    plant_drive_id_t other = speed_drive == PLANT_DRIVE_DM ? PLANT_DRIVE_DYNO : PLANT_DRIVE_DM;
    cmd_torque(&bp, other, 0.0);
    cmd_speed(&bp, speed_drive, 50.0, 0.0);
    run_to(&bp, 0.2, 0.01);
    cmd_speed(&bp, speed_drive, 60.0, 0.0); /* 10 rad/s step */
    const speed_loop_params_t *lp = speed_drive == PLANT_DRIVE_DM ? &p.pmsm.loop : &p.dcm.loop;
    double wc = 6.283185307179586 * lp->bandwidth_hz;
    double a = 0.5 * wc;
    double worst = 0.0;
    for (int k = 1; k <= 40; k++) {
        double t = 0.2 + k * 0.25 / a;
        run_to(&bp, t, 0.001);
        double w = speed_drive == PLANT_DRIVE_DM ? bench_plant_speed_radps(&bp, PLANT_DRIVE_DM)
                                                 : bench_plant_speed_radps(&bp, PLANT_DRIVE_DYNO);
        double y = (w - 50.0) / 10.0;
        double e = fabs(y - speed_step_ideal(wc, k * 0.25 / a));
        worst = e > worst ? e : worst;
    }
    /* within 5 % of the step everywhere: the drive meets its stated bandwidth (the viscous
     * friction and the shaft compliance are the only differences from the ideal loop) */
    assert_true(worst < 0.05);
    bench_plant_destroy(&bp);
}

static void test_dm_speed_step(void **state)
{
    (void)state;
    check_speed_step(PLANT_DRIVE_DM, false);
}

static void test_dyno_speed_step(void **state)
{
    (void)state;
    check_speed_step(PLANT_DRIVE_DYNO, false);
}

static void test_rigid_speed_step(void **state)
{
    (void)state;
    check_speed_step(PLANT_DRIVE_DM, true);
}

/* Energy closure of the plant: DC energy = dyno air-gap work + copper + inverter + viscous +
 * shaft damping + stored, over a profile with accelerations, regeneration and torque steps. */
static void test_energy_closure(void **state)
{
    (void)state;
    bench_plant_params_t p;
    bench_plant_defaults(&p);
    bench_plant_t bp;
    char err[256];
    assert_int_equal(bench_plant_create(&bp, &p, 0.0, 0.0, err, sizeof err), 0);
    cmd_torque(&bp, PLANT_DRIVE_DYNO, 0.0);
    for (int k = 0; k < 300; k++) {
        double t = k * 0.01;
        double ref = 150.0 * sin(0.5 * t) * sin(0.5 * t);
        double rate = 150.0 * sin(t) * 0.5;
        cmd_speed(&bp, PLANT_DRIVE_DM, ref, rate);
        cmd_torque(&bp, PLANT_DRIVE_DYNO, (k / 50 % 2) ? 25.0 : -25.0);
        run_to(&bp, t + 0.01, 0.01);
    }
    bench_plant_outputs_t o;
    bench_plant_outputs(&bp, &o);
    double net = o.dc_positive_j + o.dc_negative_j;
    double out =
        o.dyno_absorbed_j + o.pmsm_copper_j + o.inverter_j + o.viscous_j + o.damping_j + o.stored_j;
    assert_true(o.dc_positive_j > 1000.0);
    assert_true(o.dc_negative_j < 0.0);
    assert_true(fabs(net - out) < 1e-3 * o.dc_positive_j);
    bench_plant_destroy(&bp);
}

static void test_invalid_parameters(void **state)
{
    (void)state;
    bench_plant_params_t p;
    bench_plant_t bp;
    char err[256];
    bench_plant_defaults(&p);
    p.shaft.inertia_dm_kgm2 = -0.01;
    assert_int_equal(bench_plant_create(&bp, &p, 0.0, 0.0, err, sizeof err), -1);
    assert_non_null(strstr(err, "shaft.inertia_dm_kgm2"));
    bench_plant_defaults(&p);
    p.pmsm.flux_wb = 0.0;
    assert_int_equal(bench_plant_create(&bp, &p, 0.0, 0.0, err, sizeof err), -1);
    assert_non_null(strstr(err, "pmsm.flux_wb"));
    bench_plant_defaults(&p);
    p.shaft.stiffness_nmpr = 0.0;
    assert_int_equal(bench_plant_create(&bp, &p, 0.0, 0.0, err, sizeof err), -1);
    bench_plant_defaults(&p);
    p.dcm.k_vspr = NAN;
    assert_int_equal(bench_plant_create(&bp, &p, 0.0, 0.0, err, sizeof err), -1);
    assert_non_null(strstr(err, "dcm.k_vspr"));
}

/* A solver that is not allowed enough steps fails with a SUNDIALS message, never hangs, and
 * the plant refuses to continue afterwards. */
static void test_solver_failure(void **state)
{
    (void)state;
    bench_plant_params_t p;
    bench_plant_defaults(&p);
    p.rtol = 1e-11;
    p.atol_current_a = 1e-12;
    p.max_steps_per_interval = 10;
    bench_plant_t bp;
    char err[256];
    assert_int_equal(bench_plant_create(&bp, &p, 0.0, 0.0, err, sizeof err), 0);
    cmd_torque(&bp, PLANT_DRIVE_DYNO, 0.0);
    cmd_torque(&bp, PLANT_DRIVE_DM, 100.0);
    int rc = bench_plant_advance(&bp, 1.0, err, sizeof err);
    assert_int_equal(rc, -1);
    assert_non_null(strstr(err, "SUNDIALS"));
    assert_int_equal(bench_plant_advance(&bp, 2.0, err, sizeof err), -1);
    bench_plant_destroy(&bp);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pmsm_steady_torque), cmocka_unit_test(test_current_loop_bandwidth),
        cmocka_unit_test(test_dm_speed_step),      cmocka_unit_test(test_dyno_speed_step),
        cmocka_unit_test(test_rigid_speed_step),   cmocka_unit_test(test_energy_closure),
        cmocka_unit_test(test_invalid_parameters), cmocka_unit_test(test_solver_failure),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
