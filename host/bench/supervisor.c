/* The supervisory controller of the bench: drive-cycle mode and driver mode (SPEC 3.1-3.3). */
#include "host/bench/supervisor.h"

#include <float.h>
#include <stddef.h>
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

const char *sup_status_name(sup_status_t st)
{
    switch (st) {
    case SUP_OK:
        return "ok";
    case SUP_ENABLING:
        return "enabling the drives";
    case SUP_ERR_PARAMS:
        return "invalid supervisor parameters";
    case SUP_ERR_DM_READ:
        return "reading the DM drive failed";
    case SUP_ERR_DYNO_READ:
        return "reading the dyno drive failed";
    case SUP_ERR_DM_COMMAND:
        return "the DM drive refused the command";
    case SUP_ERR_DYNO_COMMAND:
        return "the dyno drive refused the command";
    case SUP_FAULT_REVERSE:
        return "safety stop: the bench ran backwards";
    case SUP_FAULT_DM:
        return "the DM drive left operation enabled";
    case SUP_FAULT_DYNO:
        return "the dyno drive left operation enabled";
    }
    return "unknown status";
}

sup_status_t supervisor_init(supervisor_state_t *s, const supervisor_params_t *p)
{
    *s = (supervisor_state_t){0};
    if (!p->vehicle || !(p->period_s > 0.0f) || p->period_us == 0 || !(p->dm_torque_max_nm > 0.0f))
        return SUP_ERR_PARAMS;
    if (p->mode == SUP_MODE_DRIVE_CYCLE && !p->cycle)
        return SUP_ERR_PARAMS;
    if (p->mode == SUP_MODE_DRIVER && !p->driver.demand_nm)
        return SUP_ERR_PARAMS;
    s->brake = p->vehicle->brake;
    s->brake.policy = p->braking_model ? BRAKE_POLICY_SPLIT : BRAKE_POLICY_ALL_REGEN;
    if (brake_validate(&s->brake) != CORE_OK)
        return SUP_ERR_PARAMS;
    s->first = true;
    return SUP_OK;
}

/* The two commands of a tick, from the mode's defaults: DM window +-peak, dyno none. */
static void default_commands(const supervisor_params_t *p, drive_command_t *dm,
                             drive_command_t *dyno)
{
    bool dc = p->mode == SUP_MODE_DRIVE_CYCLE;
    *dm = (drive_command_t){.request = DRIVE_REQ_ENABLE,
                            .mode = dc ? DRIVE_MODE_SPEED : DRIVE_MODE_TORQUE,
                            .torque_min_nm = -p->dm_torque_max_nm,
                            .torque_max_nm = p->dm_torque_max_nm};
    *dyno = (drive_command_t){.request = DRIVE_REQ_ENABLE,
                              .mode = dc ? DRIVE_MODE_TORQUE : DRIVE_MODE_SPEED,
                              .torque_min_nm = -FLT_MAX,
                              .torque_max_nm = FLT_MAX};
}

static sup_status_t read_both(supervisor_state_t *s, const drive_if_t *dm, const drive_if_t *dyno,
                              uint64_t t_us, drive_feedback_t *fdm, drive_feedback_t *fdyno)
{
    drive_err_t e = dm->read(dm->ctx, t_us, fdm);
    if (e != DRIVE_OK) {
        s->drive_err = e;
        return SUP_ERR_DM_READ;
    }
    e = dyno->read(dyno->ctx, t_us, fdyno);
    if (e != DRIVE_OK) {
        s->drive_err = e;
        return SUP_ERR_DYNO_READ;
    }
    return SUP_OK;
}

static sup_status_t command_both(supervisor_state_t *s, const drive_if_t *dm,
                                 const drive_if_t *dyno, uint64_t t_us, const drive_command_t *cdm,
                                 const drive_command_t *cdyno)
{
    drive_err_t e = dm->command(dm->ctx, t_us, cdm);
    if (e != DRIVE_OK) {
        s->drive_err = e;
        return SUP_ERR_DM_COMMAND;
    }
    e = dyno->command(dyno->ctx, t_us, cdyno);
    if (e != DRIVE_OK) {
        s->drive_err = e;
        return SUP_ERR_DYNO_COMMAND;
    }
    return SUP_OK;
}

sup_status_t supervisor_enable(supervisor_state_t *s, const supervisor_params_t *p,
                               const drive_if_t *dm, const drive_if_t *dyno, uint64_t t_us)
{
    drive_feedback_t fdm, fdyno;
    sup_status_t st = read_both(s, dm, dyno, t_us, &fdm, &fdyno);
    if (st != SUP_OK)
        return st;
    if (fdm.state == DRIVE_STATE_ENABLED && fdyno.state == DRIVE_STATE_ENABLED) {
        s->vehicle.omega_motor_radps = fdm.speed_radps;
        return SUP_OK;
    }
    drive_command_t cdm, cdyno;
    default_commands(p, &cdm, &cdyno);
    cdm.request = drive_request_towards_enabled(fdm.state);
    cdyno.request = drive_request_towards_enabled(fdyno.state);
    st = command_both(s, dm, dyno, t_us, &cdm, &cdyno);
    return st != SUP_OK ? st : SUP_ENABLING;
}

static void tick_drive_cycle(supervisor_state_t *s, const supervisor_params_t *p,
                             supervisor_sample_t *o, drive_command_t *cdm, drive_command_t *cdyno)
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
    cdm->torque_min_nm = lo;
    cdm->reference = o->omega_ref_radps;
    cdm->reference_rate = dw_ref;
    cdm->torque_ff_nm = p->torque_feedforward ? o->dm_torque_ref_nm : 0.0f;
    float cmd = -dyno_nm; /* the dyno drive takes motoring-positive torque */
    cdyno->reference = cmd;
    cdyno->reference_rate = torque_rate(cmd, s->last_dyno_cmd_nm, p->period_s, s->first);
    s->last_dyno_cmd_nm = cmd;
}

static void tick_driver(supervisor_state_t *s, const supervisor_params_t *p, supervisor_sample_t *o,
                        drive_command_t *cdm, drive_command_t *cdyno)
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
    cdm->reference = cmd;
    cdyno->reference = w_veh;
    cdyno->reference_rate = dw;
    cdyno->torque_ff_nm = p->torque_feedforward ? -o->dyno_torque_ref_nm : 0.0f;
    s->last_dm_cmd_nm = cmd;
}

/* Safe state: both drives in torque mode at 0 N m (re-sent every tick: it also feeds their
 * dead-man, so they stay commanded rather than timing out); a drive that faulted is disabled. */
static sup_status_t hold_safe(supervisor_state_t *s, const drive_if_t *dm, const drive_if_t *dyno,
                              uint64_t t_us, drive_request_t dm_req, drive_request_t dyno_req)
{
    drive_command_t cdm = {.request = dm_req,
                           .mode = DRIVE_MODE_TORQUE,
                           .torque_min_nm = -FLT_MAX,
                           .torque_max_nm = FLT_MAX};
    drive_command_t cdyno = cdm;
    cdyno.request = dyno_req;
    return command_both(s, dm, dyno, t_us, &cdm, &cdyno);
}

static void latch(supervisor_state_t *s, sup_status_t fault, uint64_t t_us,
                  const drive_feedback_t *f)
{
    s->fault = fault;
    s->fault_t_us = t_us;
    if (f) {
        s->fault_drive_state = f->state;
        s->fault_code = f->fault_code;
    }
}

sup_status_t supervisor_tick(supervisor_state_t *s, const supervisor_params_t *p,
                             const drive_if_t *dm, const drive_if_t *dyno, uint64_t t_us,
                             supervisor_sample_t *out)
{
    *out = (supervisor_sample_t){0};
    out->t_us = t_us;
    out->t_s = (float)((double)t_us / 1e6);
    sup_status_t st = read_both(s, dm, dyno, t_us, &out->dm, &out->dyno);
    if (st != SUP_OK)
        return st;
    out->omega_dm_radps = out->dm.speed_radps;
    out->omega_dyno_radps = out->dyno.speed_radps;
    out->dm_torque_nm = out->dm.torque_nm;
    out->dyno_torque_nm = -out->dyno.torque_nm;
    float speed_mps = bench_vehicle_mps_from_motor_radps(&p->vehicle->bench, out->omega_dm_radps);
    if (s->fault == SUP_OK) {
        if (out->dm.state != DRIVE_STATE_ENABLED)
            latch(s, SUP_FAULT_DM, t_us, &out->dm);
        else if (out->dyno.state != DRIVE_STATE_ENABLED)
            latch(s, SUP_FAULT_DYNO, t_us, &out->dyno);
        else if (speed_mps < -SUP_REVERSE_TRIP_MPS) {
            latch(s, SUP_FAULT_REVERSE, t_us, NULL);
            s->fault_speed_mps = speed_mps;
        }
    }
    if (s->fault != SUP_OK) {
        out->vehicle_speed_mps = speed_mps;
        s->ticks++;
        st = hold_safe(s, dm, dyno, t_us,
                       s->fault == SUP_FAULT_DM ? DRIVE_REQ_DISABLE : DRIVE_REQ_ENABLE,
                       s->fault == SUP_FAULT_DYNO ? DRIVE_REQ_DISABLE : DRIVE_REQ_ENABLE);
        return st != SUP_OK ? st : s->fault;
    }
    drive_command_t cdm, cdyno;
    default_commands(p, &cdm, &cdyno);
    if (p->mode == SUP_MODE_DRIVE_CYCLE)
        tick_drive_cycle(s, p, out, &cdm, &cdyno);
    else
        tick_driver(s, p, out, &cdm, &cdyno);
    s->first = false;
    s->ticks++;
    return command_both(s, dm, dyno, t_us, &cdm, &cdyno);
}

sup_status_t supervisor_stop(supervisor_state_t *s, const drive_if_t *dm, const drive_if_t *dyno,
                             uint64_t t_us)
{
    return hold_safe(s, dm, dyno, t_us, DRIVE_REQ_DISABLE, DRIVE_REQ_DISABLE);
}
