/* The supervisory controller of the bench: drive-cycle mode and driver mode (SPEC 3.1-3.3). */
#include "host/bench/supervisor.h"

#include <math.h>

#include "common/vehicle/bench_laws.h"
#include "common/vehicle/road_load.h"
#include "common/base/units.h"

/* A torque command that moves more than this between ticks is sent without a rate (a step). */
#define SUP_TORQUE_STEP_NM 2.0f

static float road_torque_wheel_nm(const vehicle_params_t *v, float speed_mps, bool at_rest)
{
    if (at_rest)
        return 0.0f; /* zero-speed rule (SPEC 2.1) */
    return vehicle_road_force_n(v, speed_mps) * v->wheel_radius_m;
}

/* Extrapolating first-order hold for a torque command: rate = last change per period. */
static float torque_rate(float now_nm, float last_nm, float period_s, bool first)
{
    float d = now_nm - last_nm;
    if (first || fabsf(d) > SUP_TORQUE_STEP_NM)
        return 0.0f;
    return d / period_s;
}

int supervisor_init(supervisor_state_t *s, const supervisor_params_t *p, const drive_if_t *dm,
                    const drive_if_t *dyno)
{
    *s = (supervisor_state_t){0};
    if (!p->vehicle || !(p->period_s > 0.0f) || !(p->dm_torque_max_nm > 0.0f))
        return -1;
    if (p->mode == SUP_MODE_DRIVE_CYCLE && !p->cycle)
        return -1;
    if (p->mode == SUP_MODE_DRIVER && !p->driver.demand_nm)
        return -1;
    s->brake = p->vehicle->brake;
    s->brake.policy = p->braking_model ? BRAKE_POLICY_SPLIT : BRAKE_POLICY_ALL_REGEN;
    if (brake_validate(&s->brake) != CORE_OK)
        return -1;
    s->first = true;
    bool dc = p->mode == SUP_MODE_DRIVE_CYCLE;
    int rc = dm->set_mode(dm->ctx, dc ? DRIVE_MODE_SPEED : DRIVE_MODE_TORQUE);
    rc |= dyno->set_mode(dyno->ctx, dc ? DRIVE_MODE_TORQUE : DRIVE_MODE_SPEED);
    rc |= dm->set_torque_limits(dm->ctx, -p->dm_torque_max_nm, p->dm_torque_max_nm);
    rc |= dm->set_reference(dm->ctx, 0.0f, 0.0f);
    rc |= dyno->set_reference(dyno->ctx, 0.0f, 0.0f);
    rc |= dm->set_torque_feedforward(dm->ctx, 0.0f);
    rc |= dyno->set_torque_feedforward(dyno->ctx, 0.0f);
    s->vehicle.omega_motor_radps = dm->speed_radps(dm->ctx);
    return rc ? -1 : 0;
}

static int tick_drive_cycle(supervisor_state_t *s, const supervisor_params_t *p,
                            const drive_if_t *dm, const drive_if_t *dyno, supervisor_sample_t *o)
{
    const vehicle_params_t *v = p->vehicle;
    const bench_params_t *b = &v->bench;
    float v_ref = drive_cycle_speed_mps(p->cycle, o->t_s);
    float a_ref = drive_cycle_accel_mps2(p->cycle, o->t_s);
    float dw_ref = b->gear_ratio * a_ref / b->wheel_radius_m;
    o->speed_ref_mps = v_ref;
    o->omega_ref_radps = bench_motor_radps_from_vehicle_mps(b, v_ref);
    o->vehicle_speed_mps = bench_vehicle_mps_from_motor_radps(b, o->omega_dm_radps);
    float t_r = road_torque_wheel_nm(v, v_ref, v_ref <= 0.0f && a_ref <= 0.0f);
    o->road_torque_wheel_nm = t_r;
    float needed = bench_dm_torque_expected_nm(b, t_r, dw_ref);
    brake_split_t br = brake_split(&s->brake, needed, o->omega_dm_radps);
    o->demand_nm = needed;
    o->dm_torque_ref_nm = br.active ? br.regen_torque_nm : needed;
    o->regen_torque_nm = br.active ? br.regen_torque_nm : 0.0f;
    o->friction_front_wheel_nm = br.friction_front_wheel_nm;
    o->friction_rear_wheel_nm = br.friction_rear_wheel_nm;
    o->friction_motor_nm = br.friction_motor_nm;
    float dyno_nm = bench_dyno_torque_drive_cycle_nm(b, t_r, o->omega_dm_radps, dw_ref, v_ref) +
                    br.friction_motor_nm;
    o->dyno_torque_ref_nm = dyno_nm;
    /* With the braking model the DM may never regenerate beyond the regen limit (a hard
     * torque window on the drive); the low-speed fade is in the split (feed-forward and the
     * dyno's friction share), so below the cut-off the DM only corrects residual speed error. */
    float lo = -p->dm_torque_max_nm;
    if (p->braking_model && s->brake.regen_limit_nm > lo)
        lo = s->brake.regen_limit_nm;
    int rc = dm->set_torque_limits(dm->ctx, lo, p->dm_torque_max_nm);
    rc |= dm->set_reference(dm->ctx, o->omega_ref_radps, dw_ref);
    if (p->torque_feedforward)
        rc |= dm->set_torque_feedforward(dm->ctx, o->dm_torque_ref_nm);
    float cmd = -dyno_nm; /* the dyno drive takes motoring-positive torque */
    rc |= dyno->set_reference(dyno->ctx, cmd,
                              torque_rate(cmd, s->last_dyno_cmd_nm, p->period_s, s->first));
    s->last_dyno_cmd_nm = cmd;
    return rc;
}

static int tick_driver(supervisor_state_t *s, const supervisor_params_t *p, const drive_if_t *dm,
                       const drive_if_t *dyno, supervisor_sample_t *o)
{
    const vehicle_params_t *v = p->vehicle;
    const bench_params_t *b = &v->bench;
    float w_veh = s->vehicle.omega_motor_radps;
    float v_veh = bench_vehicle_mps_from_motor_radps(b, w_veh);
    o->vehicle_speed_mps = v_veh;
    if (p->cycle) {
        o->speed_ref_mps = drive_cycle_speed_mps(p->cycle, o->t_s);
        o->omega_ref_radps = bench_motor_radps_from_vehicle_mps(b, o->speed_ref_mps);
    }
    float demand = p->driver.demand_nm(p->driver.ctx, o->t_s, p->period_s, v_veh);
    if (!isfinite(demand))
        demand = 0.0f;
    o->demand_nm = demand;
    float tmax = p->dm_torque_max_nm;
    float cmd = demand, friction_wheel = 0.0f;
    if (demand < 0.0f) {
        brake_split_t br = brake_split(&s->brake, demand, w_veh);
        cmd = br.regen_torque_nm;
        friction_wheel = br.friction_front_wheel_nm + br.friction_rear_wheel_nm;
        o->friction_front_wheel_nm = br.friction_front_wheel_nm;
        o->friction_rear_wheel_nm = br.friction_rear_wheel_nm;
    }
    float eta_g = b->drivetrain_eff * b->gear_ratio;
    if (cmd < -tmax) {
        /* beyond what the DM can regenerate the mechanical brakes take the rest */
        o->friction_front_wheel_nm += (-tmax - cmd) * eta_g;
        friction_wheel += (-tmax - cmd) * eta_g;
        cmd = -tmax;
    }
    if (cmd > tmax)
        cmd = tmax;
    o->regen_torque_nm = cmd < 0.0f ? cmd : 0.0f;
    o->friction_motor_nm = friction_wheel / eta_g;
    o->dm_torque_ref_nm = cmd;
    float t_r = road_torque_wheel_nm(v, v_veh, v_veh <= 0.0f && demand <= 0.0f);
    o->road_torque_wheel_nm = t_r;
    float dw = bench_vehicle_step(&s->vehicle, b, cmd, t_r, friction_wheel, p->period_s);
    /* expected dyno torque (the law's value) for the record: T_DM - B w - J_rot dw/dt */
    o->dyno_torque_ref_nm = cmd - (b->viscous_dm_nmsprad + b->viscous_dyno_nmsprad) * w_veh -
                            b->rotor_inertia_kgm2 * dw;
    int rc = dm->set_reference(dm->ctx, cmd, 0.0f);
    rc |= dyno->set_reference(dyno->ctx, w_veh, dw);
    if (p->torque_feedforward)
        rc |= dyno->set_torque_feedforward(dyno->ctx, -o->dyno_torque_ref_nm);
    s->last_dm_cmd_nm = cmd;
    return rc;
}

/* Safe state: both drives in torque mode at 0 N m (re-sent every tick: it also feeds their
 * dead-man, so they stay commanded rather than timing out). */
static int hold_safe(const drive_if_t *dm, const drive_if_t *dyno)
{
    int rc = dm->set_mode(dm->ctx, DRIVE_MODE_TORQUE);
    rc |= dyno->set_mode(dyno->ctx, DRIVE_MODE_TORQUE);
    rc |= dm->set_torque_feedforward(dm->ctx, 0.0f);
    rc |= dyno->set_torque_feedforward(dyno->ctx, 0.0f);
    rc |= dm->set_reference(dm->ctx, 0.0f, 0.0f);
    rc |= dyno->set_reference(dyno->ctx, 0.0f, 0.0f);
    return rc;
}

int supervisor_tick(supervisor_state_t *s, const supervisor_params_t *p, const drive_if_t *dm,
                    const drive_if_t *dyno, float t_s, supervisor_sample_t *out)
{
    *out = (supervisor_sample_t){0};
    out->t_s = t_s;
    out->omega_dm_radps = dm->speed_radps(dm->ctx);
    out->omega_dyno_radps = dyno->speed_radps(dyno->ctx);
    out->dm_torque_nm = dm->torque_nm(dm->ctx);
    out->dyno_torque_nm = -dyno->torque_nm(dyno->ctx);
    float speed_mps = bench_vehicle_mps_from_motor_radps(&p->vehicle->bench, out->omega_dm_radps);
    if (!s->faulted && speed_mps < -SUP_REVERSE_TRIP_MPS) {
        s->faulted = true;
        s->fault_t_s = t_s;
        s->fault_speed_mps = speed_mps;
    }
    if (s->faulted) {
        out->vehicle_speed_mps = speed_mps;
        hold_safe(dm, dyno);
        s->ticks++;
        return SUP_FAULT;
    }
    int rc = p->mode == SUP_MODE_DRIVE_CYCLE ? tick_drive_cycle(s, p, dm, dyno, out)
                                             : tick_driver(s, p, dm, dyno, out);
    s->first = false;
    s->ticks++;
    return rc ? -1 : 0;
}
