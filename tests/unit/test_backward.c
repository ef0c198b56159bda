/* Unit tests of common/vehicle/backward and backward_run: battery, kinetic, grade and friction
 * energies against closed forms, the ledger's closure step by step, brake policies, edge cases. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "common/base/units.h"
#include "common/vehicle/backward_run.h"

#define MAX_SAMPLES 256

/* Relative tolerance of the closed-form energy checks: one-second float steps summed with
 * compensation, float road-load and efficiency arithmetic (observed errors are ~1e-6). */
#define REL_TOL 1e-4

/* The project's 1,500 kg compact EV (vehicle_defaults), finalised; fails the test if invalid. */
static vehicle_params_t ev(void)
{
    vehicle_params_t v;
    vehicle_defaults(&v);
    assert_int_equal(vehicle_finalize(&v), CORE_OK);
    return v;
}

/* The same car with a lossless chain and no rolling or air resistance: only inertia and grade. */
static vehicle_params_t ideal(brake_policy_t policy, float grade_rad)
{
    vehicle_params_t v;
    vehicle_defaults(&v);
    v.drivetrain_eff = 1.0f;
    v.motor_eff = 1.0f;
    v.road.rolling_coeff = 0.0f;
    v.road.drag_area_m2 = 0.0f;
    v.brake.policy = policy;
    v.grade_rad = grade_rad;
    assert_int_equal(vehicle_finalize(&v), CORE_OK);
    return v;
}

typedef struct {
    float speed_mps[MAX_SAMPLES];
    uint32_t n;
    drive_cycle_t cycle;
} trace_t;

/* Appends speeds ramping linearly from the last sample to `to_mps` over `seconds` 1 s samples. */
static void ramp(trace_t *t, float to_mps, uint32_t seconds)
{
    float from = t->n ? t->speed_mps[t->n - 1] : to_mps;
    if (!t->n)
        t->speed_mps[t->n++] = from;
    for (uint32_t i = 1; i <= seconds; i++) {
        assert_true(t->n < MAX_SAMPLES);
        t->speed_mps[t->n++] = from + (to_mps - from) * (float)i / (float)seconds;
    }
}

/* `seconds` 1 s intervals at a constant speed. */
static void hold(trace_t *t, float speed_mps, uint32_t seconds)
{
    t->n = 0;
    ramp(t, speed_mps, 0);
    ramp(t, speed_mps, seconds);
}

static const drive_cycle_t *cycle_of(trace_t *t)
{
    assert_int_equal(drive_cycle_init_array(&t->cycle, NULL, t->speed_mps, t->n, 1.0f), CORE_OK);
    return &t->cycle;
}

/* Accel 0 -> 20 m/s at 2 m/s^2, 5 s at 20 m/s, brake 20 -> 0 at 2 m/s^2, 3 s at rest. */
static void accel_cruise_brake(trace_t *t)
{
    t->n = 0;
    ramp(t, 0.0f, 0);
    ramp(t, 20.0f, 10);
    ramp(t, 20.0f, 5);
    ramp(t, 0.0f, 10);
    ramp(t, 0.0f, 3);
}

/* Per-step checks done in the callback: signs, the step's own energy balance, wheel work. */
typedef struct {
    const vehicle_params_t *v;
    uint32_t steps;
    uint32_t bad_sign;    /* friction < 0, or friction without the braking model */
    uint32_t bad_balance; /* battery != sinks + dKE/dt */
    double wheel_j;       /* integral of wheel_force x speed */
    double dm_j;          /* integral of dm_power */
    float dm_max, dm_min;
} watch_t;

static void watch_step(const backward_step_t *s, void *user)
{
    watch_t *w = user;
    const ledger_powers_t *p = &s->powers;
    if (p->friction_power_w < 0.0f || s->brake.friction_front_wheel_nm < 0.0f ||
        s->brake.friction_rear_wheel_nm < 0.0f || s->brake.regen_torque_nm > 0.0f)
        w->bad_sign++;
    if (w->v->brake.policy == BRAKE_POLICY_ALL_REGEN && p->friction_power_w != 0.0f)
        w->bad_sign++;
    /* Kinetic power over the interval at constant acceleration: J_ew a v / r^2. */
    float r = w->v->wheel_radius_m;
    double dke_w = (double)w->v->inertia_wheel_kgm2 * s->accel_mps2 * s->speed_mps / (r * r);
    double sinks = (double)p->rolling_power_w + p->aero_power_w + p->grade_power_w +
                   p->friction_power_w + p->loss_power_w + p->aux_power_w + dke_w;
    double scale = fabs(sinks) + fabs((double)p->battery_power_w) + fabs(dke_w) + 1.0;
    if (fabs((double)p->battery_power_w - sinks) > 1e-5 * scale)
        w->bad_balance++;
    w->wheel_j += (double)s->wheel_force_n * s->speed_mps; /* dt = 1 s */
    w->dm_j += s->dm_power_w;
    if (w->steps == 0 || s->dm_torque_nm > w->dm_max)
        w->dm_max = s->dm_torque_nm;
    if (w->steps == 0 || s->dm_torque_nm < w->dm_min)
        w->dm_min = s->dm_torque_nm;
    w->steps++;
}

static backward_summary_t run(const vehicle_params_t *v, trace_t *t, watch_t *w)
{
    backward_summary_t s;
    *w = (watch_t){.v = v};
    backward_run(v, cycle_of(t), watch_step, w, &s);
    assert_int_equal(w->steps, s.steps);
    assert_int_equal(w->bad_sign, 0);
    assert_int_equal(w->bad_balance, 0);
    return s;
}

/* Constant speed on a flat road: battery energy = F_R(v) x distance / (eta eta_m eta_dis), the
 * rolling term f_r m g x distance, the aero term 0.5 rho CdA v^2 x distance (REL_TOL each); no
 * recovery, no friction, no kinetic change. An auxiliary load adds exactly P_aux T / eta_dis. */
static void constant_speed_flat_road(void **state)
{
    (void)state;
    trace_t t;
    hold(&t, 20.0f, 99); /* 99 s at 20 m/s: 1,980 m */
    vehicle_params_t v = ev();
    v.battery_discharge_eff = 0.97f;
    assert_int_equal(vehicle_finalize(&v), CORE_OK);
    watch_t w;
    backward_summary_t s = run(&v, &t, &w);
    double d = 1980.0, rolling_n = 1500.0 * 9.81 * 0.01, aero_n = 0.5 * 1.22 * 0.6 * 20.0 * 20.0;
    double e_batt = (rolling_n + aero_n) * d / (0.95 * 0.90 * 0.97);
    assert_float_equal(s.distance_m, d, 1e-5 * d);
    assert_float_equal(s.ledger.rolling_j.sum, rolling_n * d, REL_TOL * rolling_n * d);
    assert_float_equal(s.ledger.aero_j.sum, aero_n * d, REL_TOL * aero_n * d);
    assert_float_equal(s.ledger.consumed_j.sum, e_batt, REL_TOL * e_batt);
    assert_true(s.ledger.recovered_j.sum == 0.0f);
    assert_true(s.ledger.friction_j.sum == 0.0f);
    assert_true(s.ledger.grade_j.sum == 0.0f);
    assert_float_equal(s.ledger.kinetic_j - s.ledger.kinetic_start_j, 0.0, 1e-6);
    /* The wheels deliver the road work, no more (REL_TOL). */
    assert_float_equal(w.wheel_j, (rolling_n + aero_n) * d, REL_TOL * (rolling_n + aero_n) * d);

    v.aux_power_w = 300.0f;
    assert_int_equal(vehicle_finalize(&v), CORE_OK);
    backward_summary_t a = run(&v, &t, &w);
    assert_float_equal(a.ledger.consumed_j.sum - s.ledger.consumed_j.sum, 300.0 * 99.0 / 0.97,
                       REL_TOL * e_batt);
    assert_float_equal(a.ledger.aux_j.sum, 300.0 * 99.0, REL_TOL * 300.0 * 99.0);
    assert_float_equal(ledger_closure_residual_j(&a.ledger), 0.0,
                       REL_TOL * a.ledger.consumed_j.sum);
}

/* Pure inertia (lossless chain, no road load, all-regen): accelerating to 20 m/s draws the kinetic
 * energy 0.5 delta m v^2 = 360,000 J (delta = 1.2 at G = 8), braking to rest returns all of it,
 * net 0 (REL_TOL of the consumed energy). Stopped at cruise, the ledger holds exactly that
 * kinetic energy. */
static void acceleration_and_regen_kinetic_energy(void **state)
{
    (void)state;
    vehicle_params_t v = ideal(BRAKE_POLICY_ALL_REGEN, 0.0f);
    double ke = 0.5 * 1.2 * 1500.0 * 20.0 * 20.0;
    assert_float_equal(backward_kinetic_j(&v, 20.0f), ke, 1e-6 * ke);
    trace_t t;
    accel_cruise_brake(&t);
    watch_t w;
    backward_summary_t s = run(&v, &t, &w);
    assert_float_equal(s.ledger.consumed_j.sum, ke, REL_TOL * ke);
    assert_float_equal(s.ledger.recovered_j.sum, -ke, REL_TOL * ke);
    assert_float_equal(ledger_net_wh(&s.ledger), 0.0, REL_TOL * ke / 3600.0);
    assert_true(s.ledger.friction_j.sum == 0.0f);
    assert_float_equal(w.wheel_j, 0.0, REL_TOL * ke); /* the wheels gave back what they took */

    trace_t up = t;
    up.n = 16; /* to the end of the cruise */
    backward_summary_t m = run(&v, &up, &w);
    assert_float_equal(m.ledger.kinetic_j - m.ledger.kinetic_start_j, ke, 1e-5 * ke);
    assert_float_equal(m.ledger.consumed_j.sum, ke, REL_TOL * ke);
    assert_float_equal(ledger_closure_residual_j(&m.ledger), 0.0, REL_TOL * ke);
}

/* The same manoeuvre through the efficiency chain (eta 0.95, eta_m 0.90, battery 0.97 / 0.96).
 * Source law (T_w = eta G T_DM both ways): drawn KE / (eta eta_m eta_dis), returned
 * KE eta_m eta_chg / eta, and the driveline "loss" is negative while regenerating. Physical law
 * (the default): returned KE eta eta_m eta_chg, every stage's loss >= 0 in every step. The ledger
 * closes in both (REL_TOL of consumed). */
static void kinetic_energy_through_the_efficiency_chain(void **state)
{
    (void)state;
    for (int physical = 0; physical <= 1; physical++) {
        vehicle_params_t v = ideal(BRAKE_POLICY_ALL_REGEN, 0.0f);
        v.drivetrain_law = physical ? DRIVETRAIN_LAW_PHYSICAL : DRIVETRAIN_LAW_SOURCE;
        v.drivetrain_eff = 0.95f;
        v.motor_eff = 0.90f;
        v.battery_discharge_eff = 0.97f;
        v.battery_charge_eff = 0.96f;
        assert_int_equal(vehicle_finalize(&v), CORE_OK);
        trace_t t;
        accel_cruise_brake(&t);
        watch_t w;
        backward_summary_t s = run(&v, &t, &w);
        double ke = 0.5 * 1.2 * 1500.0 * 20.0 * 20.0;
        double in = ke / (0.95 * 0.90 * 0.97);
        double out = physical ? -ke * 0.95 * 0.90 * 0.96 : -ke * 0.90 * 0.96 / 0.95;
        assert_float_equal(s.ledger.consumed_j.sum, in, REL_TOL * in);
        assert_float_equal(s.ledger.recovered_j.sum, out, REL_TOL * -out);
        assert_float_equal(s.ledger.loss_j.sum, in + out, REL_TOL * in);
        assert_float_equal(ledger_closure_residual_j(&s.ledger), 0.0, REL_TOL * in);
        if (physical) {
            assert_true(s.ledger.driveline_loss_j.sum > 0.0f);
            /* (1 - eta) of what goes in, (1/eta - 1) of what comes back to the motor */
            double dl = ke / 0.95 * 0.05 + ke * 0.95 * (1.0 / 0.95 - 1.0);
            assert_float_equal(s.ledger.driveline_loss_j.sum, dl, 1e-3 * dl);
        } else {
            assert_true(s.ledger.driveline_loss_j.sum < 0.0f); /* the source's law creates energy */
        }
    }
}

/* Losses never negative under the physical law: every step of a braked, graded, windy run has
 * battery, motor and driveline losses >= 0, with the constant and the table (output axis). */
static void physical_law_losses_never_negative(void **state)
{
    (void)state;
    for (int table = 0; table <= 1; table++) {
        vehicle_params_t v = ev();
        v.grade_rad = -0.02f;
        v.battery_discharge_eff = 0.97f;
        v.battery_charge_eff = 0.97f;
        if (table) {
            v.eff_table_axis = VEHICLE_EFF_AXIS_OUTPUT;
            v.eff_table_count = 4;
            const float fr[4] = {0.0f, 0.05f, 0.3f, 1.0f}, ef[4] = {0.6f, 0.85f, 0.94f, 0.9f};
            for (int i = 0; i < 4; i++) {
                v.eff_table_power_frac[i] = fr[i];
                v.eff_table_eff[i] = ef[i];
            }
        }
        assert_int_equal(vehicle_finalize(&v), CORE_OK);
        trace_t t;
        accel_cruise_brake(&t);
        for (uint32_t i = 1; i < t.n; i++) {
            backward_step_t st;
            backward_step(&v, (float)(i - 1), t.speed_mps[i - 1], t.speed_mps[i], 1.0f, &st);
            assert_true(st.powers.battery_loss_w >= 0.0f);
            assert_true(st.powers.motor_loss_w >= 0.0f);
            assert_true(st.powers.driveline_loss_w >= 0.0f);
        }
    }
}

/* Regen share: on an all-braking step the regenerated wheel power is the share of the demand
 * (table 0.5 at every speed), the rest friction; the logistic form at 20 mph is
 * 0.98 / (1 + 500 e^(-0.99 x 21)) to 1e-5. */
static void regen_share_limits_regeneration(void **state)
{
    (void)state;
    vehicle_params_t v = ideal(BRAKE_POLICY_REGEN_SHARE, 0.0f);
    v.brake.regen_limit_nm = -1e5f;
    v.brake.regen_cutoff_radps = 0.0f;
    v.brake.regen_fade_band_radps = 0.0f;
    v.brake.share = (regen_share_t){
        .mode = REGEN_SHARE_TABLE, .count = 2, .speed_mps = {0.0f, 40.0f}, .share = {0.5f, 0.5f}};
    assert_int_equal(vehicle_finalize(&v), CORE_OK);
    backward_step_t st;
    backward_step(&v, 0.0f, 20.0f, 18.0f, 1.0f, &st);
    double wheel_w = st.wheel_force_n * st.speed_mps; /* < 0 */
    assert_true(wheel_w < 0.0);
    assert_float_equal(st.dm_power_w, 0.5 * wheel_w, 1e-5 * -wheel_w);
    assert_float_equal(st.powers.friction_power_w, -0.5 * wheel_w, 1e-5 * -wheel_w);
    v.brake.share = (regen_share_t){.mode = REGEN_SHARE_LOGISTIC,
                                    .max_regen = 0.98f,
                                    .regen_a = 500.0f,
                                    .regen_b_per_mph = 0.99f};
    assert_int_equal(vehicle_finalize(&v), CORE_OK);
    double expect = 0.98 / (1.0 + 500.0 * exp(-0.99 * 21.0));
    assert_float_equal(brake_regen_share(&v.brake, 20.0f * 0.44704f), expect, 1e-5);
    assert_float_equal(brake_regen_share(&v.brake, 0.0f), 0.98 / (1.0 + 500.0 * exp(-0.99)), 1e-6);
}

/* Grade at constant speed: climbing 600 m of road at alpha = 0.05 rad costs m g h, h = 600 sin(a)
 * (lossless chain, REL_TOL); descending returns m g h with all-regen; with the brake controller
 * the descent's battery energy + friction = -m g h (what regen does not take is friction). */
static void grade_is_m_g_h(void **state)
{
    (void)state;
    trace_t t;
    hold(&t, 10.0f, 60);
    double mgh = 1500.0 * 9.81 * 600.0 * sin(0.05);
    watch_t w;
    vehicle_params_t up = ideal(BRAKE_POLICY_ALL_REGEN, 0.05f);
    backward_summary_t s = run(&up, &t, &w);
    assert_float_equal(s.ledger.grade_j.sum, mgh, REL_TOL * mgh);
    assert_float_equal(s.ledger.consumed_j.sum, mgh, REL_TOL * mgh);
    assert_true(s.ledger.recovered_j.sum == 0.0f);

    vehicle_params_t down = ideal(BRAKE_POLICY_ALL_REGEN, -0.05f);
    s = run(&down, &t, &w);
    assert_float_equal(s.ledger.grade_j.sum, -mgh, REL_TOL * mgh);
    assert_float_equal(s.ledger.recovered_j.sum, -mgh, REL_TOL * mgh);
    assert_true(s.ledger.consumed_j.sum == 0.0f);

    vehicle_params_t braked = ideal(BRAKE_POLICY_SPLIT, -0.05f);
    s = run(&braked, &t, &w);
    assert_true(s.ledger.friction_j.sum > 0.01 * mgh);  /* the rear axle's share */
    assert_true(s.ledger.recovered_j.sum < -0.5 * mgh); /* the front axle regenerates */
    assert_float_equal(s.ledger.recovered_j.sum - s.ledger.friction_j.sum, -mgh, REL_TOL * mgh);
}

/* Brake controller on vs off on the same trace (default car): friction energy appears only with
 * a braking model (split or friction-only), all-regen recovers most, friction-only recovers
 * nothing; motoring is the same in all three (consumed equal to 1e-6); every ledger closes. On a
 * lossless chain the energies relate exactly: recovered_split = recovered_all + friction_split,
 * friction_none = -recovered_all (REL_TOL). */
static void brake_on_versus_off(void **state)
{
    (void)state;
    trace_t t;
    accel_cruise_brake(&t);
    watch_t w;
    for (int lossless = 0; lossless <= 1; lossless++) {
        backward_summary_t r[3];
        const brake_policy_t policy[3] = {BRAKE_POLICY_ALL_REGEN, BRAKE_POLICY_SPLIT,
                                          BRAKE_POLICY_NONE};
        for (int k = 0; k < 3; k++) {
            vehicle_params_t v = ev();
            if (lossless) {
                v.drivetrain_eff = 1.0f;
                v.motor_eff = 1.0f;
            }
            v.brake.policy = policy[k];
            assert_int_equal(vehicle_finalize(&v), CORE_OK);
            r[k] = run(&v, &t, &w);
            const energy_ledger_t *l = &r[k].ledger;
            assert_true(l->recovered_j.sum <= 0.0f);
            assert_true(l->friction_j.sum >= 0.0f);
            assert_float_equal(ledger_closure_residual_j(l), 0.0, REL_TOL * l->consumed_j.sum);
        }
        const energy_ledger_t *all = &r[0].ledger, *split = &r[1].ledger, *none = &r[2].ledger;
        assert_true(all->friction_j.sum == 0.0f);
        assert_true(split->friction_j.sum > 0.0f);
        assert_true(none->recovered_j.sum == 0.0f);
        assert_true(all->recovered_j.sum < split->recovered_j.sum);
        assert_true(split->friction_j.sum < none->friction_j.sum);
        assert_float_equal(split->consumed_j.sum, all->consumed_j.sum, 1e-6 * all->consumed_j.sum);
        assert_float_equal(none->consumed_j.sum, all->consumed_j.sum, 1e-6 * all->consumed_j.sum);
        if (lossless) {
            double rec = -(double)all->recovered_j.sum;
            assert_float_equal(split->recovered_j.sum, all->recovered_j.sum + split->friction_j.sum,
                               REL_TOL * rec);
            assert_float_equal(none->friction_j.sum, rec, REL_TOL * rec);
        }
        /* With the controller the DM brakes less hard than when it does all the braking. */
        assert_true(r[1].min_dm_torque_nm > r[0].min_dm_torque_nm);
    }
}

/* A stationary cycle (60 s at rest, on a 5 % grade, brake controller on): no torque anywhere, no
 * road work, no friction (the car is held; SPEC 2.1 zero-speed rule). With an auxiliary load the
 * battery supplies exactly P_aux T / eta_dis and the ledger closes. */
static void stationary_cycle(void **state)
{
    (void)state;
    trace_t t;
    hold(&t, 0.0f, 60);
    vehicle_params_t v = ev();
    v.grade_rad = 0.05f;
    assert_int_equal(vehicle_finalize(&v), CORE_OK);
    watch_t w;
    backward_summary_t s = run(&v, &t, &w);
    assert_int_equal(s.steps, 60);
    assert_float_equal(s.duration_s, 60.0, 1e-6);
    assert_true(s.distance_m == 0.0f);
    assert_true(s.max_dm_torque_nm == 0.0f && s.min_dm_torque_nm == 0.0f);
    assert_true(s.max_dyno_torque_nm == 0.0f && s.min_dyno_torque_nm == 0.0f);
    assert_true(s.ledger.consumed_j.sum == 0.0f && s.ledger.recovered_j.sum == 0.0f);
    assert_true(s.ledger.friction_j.sum == 0.0f && s.ledger.grade_j.sum == 0.0f);
    assert_true(s.ledger.rolling_j.sum == 0.0f);

    v.aux_power_w = 200.0f;
    v.battery_discharge_eff = 0.9f;
    assert_int_equal(vehicle_finalize(&v), CORE_OK);
    s = run(&v, &t, &w);
    assert_float_equal(s.ledger.consumed_j.sum, 200.0 * 60.0 / 0.9, 1e-5 * 200.0 * 60.0 / 0.9);
    assert_float_equal(ledger_closure_residual_j(&s.ledger), 0.0, 1e-5 * s.ledger.consumed_j.sum);
}

/* The shortest run (two samples at rest) is one step of zero distance; one backward_step from
 * rest into motion needs positive torque and draws the kinetic energy it creates. */
static void shortest_run_and_first_step(void **state)
{
    (void)state;
    trace_t t;
    hold(&t, 0.0f, 1);
    vehicle_params_t v = ev();
    watch_t w;
    backward_summary_t s = run(&v, &t, &w);
    assert_int_equal(s.steps, 1);
    assert_true(s.distance_m == 0.0f);
    assert_float_equal(s.duration_s, 1.0, 0.0);

    vehicle_params_t lossless = ideal(BRAKE_POLICY_SPLIT, 0.0f);
    backward_step_t b;
    backward_step(&lossless, 0.0f, 0.0f, 2.0f, 1.0f, &b);
    assert_float_equal(b.speed_mps, 1.0, 0.0);
    assert_float_equal(b.accel_mps2, 2.0, 0.0);
    assert_float_equal(b.omega_motor_radps, 8.0 * 1.0 / 0.3, 1e-4);
    assert_false(b.brake.active);
    assert_true(b.dm_torque_nm > 0.0f);
    double ke = 0.5 * 1.2 * 1500.0 * 2.0 * 2.0;
    assert_float_equal(b.battery_power_w * 1.0f, ke, 1e-5 * ke);
}

/* The run's summary: the extremes equal those seen step by step, the distance is the trapezoid
 * integral, peak-torque steps are counted (accelerating and braking at 2 m/s^2 need
 * J_ew a / (eta G r) = 135 N m with a lossless chain: above a 100 N m peak for 20 of 28 steps),
 * and a trace repeated three times costs three times one pass (1e-5). */
static void summary_limits_and_repetition(void **state)
{
    (void)state;
    trace_t t;
    accel_cruise_brake(&t);
    vehicle_params_t v = ideal(BRAKE_POLICY_ALL_REGEN, 0.0f);
    v.motor_peak_torque_nm = 100.0f;
    assert_int_equal(vehicle_finalize(&v), CORE_OK);
    watch_t w;
    backward_summary_t s = run(&v, &t, &w);
    assert_int_equal(s.steps, t.n - 1);
    assert_true(s.max_dm_torque_nm == w.dm_max && s.min_dm_torque_nm == w.dm_min);
    assert_float_equal(s.max_dm_torque_nm, 135.0, 1e-3 * 135.0);
    assert_float_equal(s.min_dm_torque_nm, -135.0, 1e-3 * 135.0);
    assert_int_equal(s.torque_limited_steps, 20);
    assert_float_equal(s.distance_m, 100.0 + 100.0 + 100.0, 1e-5 * 300.0);
    assert_float_equal(s.duration_s, 28.0, 0.0);

    vehicle_params_t e = ev();
    backward_summary_t one = run(&e, &t, &w);
    t.cycle.repeat_count = 3;
    backward_summary_t three;
    backward_run(&e, &t.cycle, NULL, NULL, &three);
    assert_int_equal(three.steps, 3 * one.steps);
    assert_float_equal(three.duration_s, 3.0 * one.duration_s, 1e-6 * three.duration_s);
    assert_float_equal(three.distance_m, 3.0 * one.distance_m, 1e-5 * three.distance_m);
    assert_float_equal(three.ledger.consumed_j.sum, 3.0 * one.ledger.consumed_j.sum,
                       1e-5 * three.ledger.consumed_j.sum);
    assert_float_equal(three.ledger.friction_j.sum, 3.0 * one.ledger.friction_j.sum,
                       1e-5 * three.ledger.friction_j.sum);
}

/* What a run is built from rejects what it cannot use: a NULL vehicle, efficiencies outside
 * (0, 1], a massless car, a negative road coefficient, a CG beyond the wheelbase, an efficiency
 * table out of order; a cycle with fewer than two samples, without speeds, with non-increasing
 * times or a zero period. */
static void invalid_inputs_are_errors(void **state)
{
    (void)state;
    assert_int_equal(vehicle_finalize(NULL), CORE_ERR_NULL);
    vehicle_params_t v;
    vehicle_defaults(&v);
    v.drivetrain_eff = 1.2f;
    assert_int_equal(vehicle_finalize(&v), CORE_ERR_PARAM);
    vehicle_defaults(&v);
    v.motor_eff = 0.0f;
    assert_int_equal(vehicle_finalize(&v), CORE_ERR_PARAM);
    vehicle_defaults(&v);
    v.battery_charge_eff = NAN;
    assert_int_equal(vehicle_finalize(&v), CORE_ERR_PARAM);
    vehicle_defaults(&v);
    v.mass_kg = 0.0f;
    assert_int_equal(vehicle_finalize(&v), CORE_ERR_PARAM);
    vehicle_defaults(&v);
    v.road.rolling_coeff = -0.01f;
    assert_int_equal(vehicle_finalize(&v), CORE_ERR_PARAM);
    vehicle_defaults(&v);
    v.brake.cg_to_front_m = v.brake.wheelbase_m;
    assert_int_equal(vehicle_finalize(&v), CORE_ERR_PARAM);
    vehicle_defaults(&v);
    v.eff_table_count = 2;
    v.eff_table_power_frac[0] = 0.5f;
    v.eff_table_power_frac[1] = 0.5f;
    v.eff_table_eff[0] = v.eff_table_eff[1] = 0.9f;
    assert_int_equal(vehicle_finalize(&v), CORE_ERR_ORDER);

    drive_cycle_t c;
    const float speed[3] = {0.0f, 1.0f, 2.0f};
    const float bad_time[3] = {0.0f, 1.0f, 1.0f};
    assert_int_equal(drive_cycle_init_array(&c, NULL, speed, 1, 1.0f), CORE_ERR_EMPTY);
    assert_int_equal(drive_cycle_init_array(&c, NULL, speed, 0, 1.0f), CORE_ERR_EMPTY);
    assert_int_equal(drive_cycle_init_array(&c, NULL, NULL, 3, 1.0f), CORE_ERR_NULL);
    assert_int_equal(drive_cycle_init_array(&c, bad_time, speed, 3, 1.0f), CORE_ERR_ORDER);
    assert_int_equal(drive_cycle_init_array(&c, NULL, speed, 3, 0.0f), CORE_ERR_PARAM);
    assert_int_equal(drive_cycle_init_array(NULL, NULL, speed, 3, 1.0f), CORE_ERR_NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(constant_speed_flat_road),
        cmocka_unit_test(acceleration_and_regen_kinetic_energy),
        cmocka_unit_test(kinetic_energy_through_the_efficiency_chain),
        cmocka_unit_test(physical_law_losses_never_negative),
        cmocka_unit_test(regen_share_limits_regeneration),
        cmocka_unit_test(grade_is_m_g_h),
        cmocka_unit_test(brake_on_versus_off),
        cmocka_unit_test(stationary_cycle),
        cmocka_unit_test(shortest_run_and_first_step),
        cmocka_unit_test(summary_limits_and_repetition),
        cmocka_unit_test(invalid_inputs_are_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
