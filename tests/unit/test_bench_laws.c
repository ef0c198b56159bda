/* Unit tests of common/vehicle/bench_laws and common/vehicle/backward: SPEC 3.1/3.2 closed forms,
 * zero-speed rule, driver-mode integrator, and ledger closure on a synthetic trapezoid speed
 * profile. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "common/vehicle/backward_run.h"
#include "common/vehicle/bench_laws.h"
#include "host/files/vehicle_file.h"

static vehicle_params_t load(const char *name)
{
    vehicle_params_t v;
    char err[512];
    if (vehicle_load(name, &v, err, sizeof err) != 0) {
        print_error("%s\n", err);
        fail();
    }
    return v;
}

static void dyno_law_closed_form(void **state)
{
    (void)state;
    vehicle_params_t v = load("bench_a");
    const bench_params_t *b = &v.bench;
    float tr = 30.0f, w = 200.0f, dw = 5.0f;
    float eta_g = 0.9f * 2.3f;
    float expect = tr / eta_g - (0.0086f + 0.0133f) * w + (33.029f / (eta_g * 2.3f) - 0.038f) * dw;
    assert_float_equal(bench_dyno_torque_drive_cycle_nm(b, tr, w, dw, 10.0f), expect, 1e-3);
    assert_float_equal(bench_dm_torque_expected_nm(b, tr, dw),
                       33.029f / (eta_g * 2.3f) * dw + tr / eta_g, 1e-3);
    /* Zero-speed rule: reference at rest and not accelerating -> exactly zero. */
    assert_true(bench_dyno_torque_drive_cycle_nm(b, 12.0f, 0.0f, 0.0f, 0.0f) == 0.0f);
    /* The DM's shaft balance with this dyno torque gives the expected DM torque:
     * T_DM = J_rot dw + (B_DM + B_Dyno) w + T_Dyno. */
    float t_dm = 0.038f * dw + (0.0086f + 0.0133f) * w + expect;
    assert_float_equal(t_dm, bench_dm_torque_expected_nm(b, tr, dw), 1e-3);
}

static void driver_integrator_no_roll_back(void **state)
{
    (void)state;
    vehicle_params_t v = load("bench_a");
    bench_vehicle_state_t s = {0};
    /* Brake hard at rest: stays at zero. */
    for (int i = 0; i < 100; i++)
        bench_vehicle_step(&s, &v.bench, 0.0f, 0.0f, 500.0f, 0.01f);
    assert_true(s.omega_motor_radps == 0.0f);
    /* Constant torque from rest, no load: w_m = G^2 eta T t / J_ew. */
    for (int i = 0; i < 100; i++)
        bench_vehicle_step(&s, &v.bench, 20.0f, 0.0f, 0.0f, 0.01f);
    assert_float_equal(s.omega_motor_radps, 2.3 * 2.3 * 0.9 * 20.0 * 1.0 / 33.029, 1e-3);
    /* Braking through zero stops at zero, never negative. */
    for (int i = 0; i < 1000; i++)
        bench_vehicle_step(&s, &v.bench, -50.0f, 0.0f, 0.0f, 0.01f);
    assert_true(s.omega_motor_radps == 0.0f);
}

static void driver_integrator_reproduces_trace(void **state)
{
    (void)state;
    /* Feeding T_DM_expected of a known trace to the integrator reproduces the trace (the
     * duality of SPEC 3.2 in closed form): v(t) = 2 t for 5 s. */
    vehicle_params_t v = load("bench_a");
    bench_vehicle_state_t s = {0};
    float dt = 0.001f;
    for (int i = 0; i < 5000; i++) {
        float t = (float)i * dt;
        float speed = 2.0f * (t + 0.5f * dt);
        road_load_forces_t f = road_load_forces(&v.road, speed, 0.0f, 0.0f);
        float tr = f.total_n * v.wheel_radius_m;
        float dw = 2.3f * 2.0f / 0.28f;
        float tdm = bench_dm_torque_expected_nm(&v.bench, tr, dw);
        bench_vehicle_step(&s, &v.bench, tdm, tr, 0.0f, dt);
    }
    float speed_end = bench_vehicle_mps_from_motor_radps(&v.bench, s.omega_motor_radps);
    assert_float_equal(speed_end, 10.0, 1e-3);
}

static const float trapezoid[] = {0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 8, 8, 8, 8, 8, 6, 4, 2, 0, 0};

static void ledger_closes_on_trapezoid(void **state)
{
    (void)state;
    const char *names[] = {"bench_a", "bench_b", "ev_compact", "ev_coastdown"};
    for (int k = 0; k < 4; k++) {
        vehicle_params_t v = load(names[k]);
        drive_cycle_t c;
        drive_cycle_init_array(&c, NULL, trapezoid, sizeof trapezoid / sizeof trapezoid[0], 1.0f);
        backward_summary_t s;
        backward_run(&v, &c, NULL, NULL, &s);
        const energy_ledger_t *l = &s.ledger;
        /* Kinetic energy in equals kinetic energy out: starts and ends at rest. */
        assert_float_equal(l->kinetic_j - l->kinetic_start_j, 0.0, 1e-6);
        float in_j = l->consumed_j.sum + l->recovered_j.sum;
        float out_j = l->rolling_j.sum + l->aero_j.sum + l->grade_j.sum + l->friction_j.sum +
                      l->loss_j.sum + l->aux_j.sum;
        assert_float_equal(in_j, out_j, 1e-4 * l->consumed_j.sum);
        assert_float_equal(ledger_closure_residual_j(l), 0.0, 1e-4 * l->consumed_j.sum);
        /* Rolling work = f_r m g x distance for the physical model (distance 88 m here). */
        if (v.road.model == ROAD_LOAD_PHYSICAL)
            assert_float_equal(l->rolling_j.sum, v.road.rolling_coeff * v.mass_kg * 9.81f * 88.0f,
                               1e-3 * l->rolling_j.sum);
        assert_float_equal(s.distance_m, 88.0, 1e-3);
    }
}

static void mid_trace_kinetic_energy_is_stored(void **state)
{
    (void)state;
    /* Stop the trapezoid at cruise: battery energy = road work + losses + 0.5 J_ew w^2. */
    vehicle_params_t v = load("bench_a");
    drive_cycle_t c;
    drive_cycle_init_array(&c, NULL, trapezoid, 12, 1.0f);
    backward_summary_t s;
    backward_run(&v, &c, NULL, NULL, &s);
    float ke = 0.5f * 33.029f * (8.0f / 0.28f) * (8.0f / 0.28f);
    assert_float_equal(s.ledger.kinetic_j - s.ledger.kinetic_start_j, ke, 1e-3 * ke);
    assert_float_equal(ledger_closure_residual_j(&s.ledger), 0.0, 1e-4 * s.ledger.consumed_j.sum);
}

static void braking_controller_in_backward_run(void **state)
{
    (void)state;
    vehicle_params_t v = load("bench_b");
    drive_cycle_t c;
    drive_cycle_init_array(&c, NULL, trapezoid, sizeof trapezoid / sizeof trapezoid[0], 1.0f);
    backward_summary_t with;
    backward_run(&v, &c, NULL, NULL, &with);
    assert_true(with.min_dm_torque_nm >= -50.0f - 1e-4f);
    assert_true(ledger_friction_wh(&with.ledger) < 0.0f);
    v.brake.policy = BRAKE_POLICY_ALL_REGEN;
    backward_summary_t without;
    backward_run(&v, &c, NULL, NULL, &without);
    assert_true(ledger_friction_wh(&without.ledger) == 0.0f);
    /* Without the braking model the DM recovers more (SPEC 3.3). */
    assert_true(ledger_recovered_wh(&without.ledger) < ledger_recovered_wh(&with.ledger));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(dyno_law_closed_form),
        cmocka_unit_test(driver_integrator_no_roll_back),
        cmocka_unit_test(driver_integrator_reproduces_trace),
        cmocka_unit_test(ledger_closes_on_trapezoid),
        cmocka_unit_test(mid_trace_kinetic_energy_is_stored),
        cmocka_unit_test(braking_controller_in_backward_run),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
