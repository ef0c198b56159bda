/* Simulated CiA 402 drive: the state machine, the dead-man and one plant command per tick. */
#include "host/bench/sim_drive.h"

#include <math.h>

static uint64_t plant_us(const sim_drive_t *d)
{
    return (uint64_t)llround(d->plant->t_s * 1e6);
}

/* What the plant is asked for: the master's command while operation is enabled, else the
 * power stage is off (torque mode, 0 N m: the machine coasts). */
static void apply(sim_drive_t *d)
{
    plant_drive_cmd_t pc = *bench_plant_command_of(d->plant, d->id);
    if (d->powered) {
        plant_mode_t mode = d->cmd.mode == DRIVE_MODE_SPEED ? PLANT_MODE_SPEED : PLANT_MODE_TORQUE;
        pc.mode = mode;
        pc.reference = d->cmd.reference;
        pc.reference_rate = d->cmd.reference_rate;
        pc.torque_ff_nm = d->cmd.torque_ff_nm;
        pc.torque_min_nm = d->cmd.torque_min_nm;
        pc.torque_max_nm = d->cmd.torque_max_nm;
    } else {
        pc.mode = PLANT_MODE_TORQUE;
        pc.reference = 0.0;
        pc.reference_rate = 0.0;
        pc.torque_ff_nm = 0.0;
    }
    bench_plant_command(d->plant, d->id, &pc);
}

static void enter(sim_drive_t *d, drive_state_t s)
{
    d->state = s;
    bool was = d->powered;
    d->powered = s == DRIVE_STATE_ENABLED;
    if (was && !d->powered)
        apply(d); /* power stage off now; otherwise the next command applies */
}

static void react(sim_drive_t *d, drive_state_t s, uint64_t now_us, bool fault)
{
    enter(d, s);
    d->reaction_end_us = now_us + SIM_DRIVE_REACTION_US;
    d->fault_pending = fault;
}

/* CiA 402 transitions for one request (the numbers are the standard's transition numbers). */
static void transition(sim_drive_t *d, drive_request_t r, uint64_t now_us)
{
    drive_state_t s = d->state;
    switch (r) {
    case DRIVE_REQ_DISABLE: /* 7, 9, 10, 12 */
        if (s != DRIVE_STATE_FAULT && s != DRIVE_STATE_FAULT_REACTION)
            enter(d, DRIVE_STATE_SWITCH_ON_DISABLED);
        break;
    case DRIVE_REQ_SHUTDOWN: /* 2, 6, 8 */
        if (s == DRIVE_STATE_SWITCH_ON_DISABLED || s == DRIVE_STATE_SWITCHED_ON ||
            s == DRIVE_STATE_ENABLED)
            enter(d, DRIVE_STATE_READY);
        break;
    case DRIVE_REQ_SWITCH_ON: /* 3, 5 */
        if (s == DRIVE_STATE_READY || s == DRIVE_STATE_ENABLED)
            enter(d, DRIVE_STATE_SWITCHED_ON);
        break;
    case DRIVE_REQ_ENABLE: /* 3 + 4, 4 */
        if (s == DRIVE_STATE_READY || s == DRIVE_STATE_SWITCHED_ON)
            enter(d, DRIVE_STATE_ENABLED);
        break;
    case DRIVE_REQ_QUICK_STOP: /* 11; 7 and 10 from the states without power */
        if (s == DRIVE_STATE_ENABLED)
            react(d, DRIVE_STATE_QUICK_STOP, now_us, false);
        else if (s == DRIVE_STATE_READY || s == DRIVE_STATE_SWITCHED_ON)
            enter(d, DRIVE_STATE_SWITCH_ON_DISABLED);
        break;
    case DRIVE_REQ_FAULT_RESET: /* 15 */
        if (s == DRIVE_STATE_FAULT) {
            d->fault_code = 0;
            enter(d, DRIVE_STATE_SWITCH_ON_DISABLED);
        }
        break;
    }
}

static drive_err_t sd_command(void *ctx, uint64_t now_us, const drive_command_t *c)
{
    sim_drive_t *d = ctx;
    if (!isfinite(c->reference) || !isfinite(c->reference_rate) || !isfinite(c->torque_ff_nm) ||
        !(c->torque_min_nm <= c->torque_max_nm) || (unsigned)c->request > DRIVE_REQ_FAULT_RESET ||
        (c->mode != DRIVE_MODE_TORQUE && c->mode != DRIVE_MODE_SPEED))
        return DRIVE_ERR_INVALID;
    (void)now_us; /* the drive keeps its own time: the plant's */
    d->last_command_us = plant_us(d);
    d->cmd = *c;
    transition(d, c->request, d->last_command_us);
    if (d->powered)
        apply(d);
    return DRIVE_OK;
}

static drive_err_t sd_read(void *ctx, uint64_t now_us, drive_feedback_t *out)
{
    sim_drive_t *d = ctx;
    (void)now_us;
    out->speed_radps = (float)bench_plant_speed_radps(d->plant, d->id);
    out->torque_nm = (float)bench_plant_torque_nm(d->plant, d->id);
    /* one shaft: the DM-end angle for both machines (the twist is below a milliradian) */
    out->position_rad = bench_plant_angle_dm_rad(d->plant);
    out->state = d->state;
    out->fault_code = d->fault_code;
    out->sample_us = plant_us(d);
    return DRIVE_OK;
}

void sim_drive_bind(sim_drive_t *d, bench_plant_t *plant, plant_drive_id_t id, drive_if_t *out)
{
    *d = (sim_drive_t){.plant = plant,
                       .id = id,
                       .state = DRIVE_STATE_SWITCH_ON_DISABLED,
                       .deadman_us = SIM_DRIVE_DEADMAN_US};
    const plant_drive_cmd_t *pc = bench_plant_command_of(plant, id);
    d->cmd = (drive_command_t){.request = DRIVE_REQ_DISABLE,
                               .mode = DRIVE_MODE_TORQUE,
                               .torque_min_nm = (float)pc->torque_min_nm,
                               .torque_max_nm = (float)pc->torque_max_nm};
    d->last_command_us = plant_us(d);
    *out = (drive_if_t){.ctx = d,
                        .name = id == PLANT_DRIVE_DM ? "sim-pmsm" : "sim-dcm",
                        .read = sd_read,
                        .command = sd_command};
}

void sim_drive_watch(sim_drive_t *d, uint64_t t_us)
{
    if (d->state == DRIVE_STATE_ENABLED && t_us - d->last_command_us > d->deadman_us) {
        d->deadman_trips++;
        d->fault_code = SIM_DRIVE_FAULT_RPDO_TIMEOUT;
        react(d, DRIVE_STATE_QUICK_STOP, t_us, true);
    }
    if ((d->state == DRIVE_STATE_QUICK_STOP || d->state == DRIVE_STATE_FAULT_REACTION) &&
        t_us >= d->reaction_end_us)
        enter(d, d->fault_pending ? DRIVE_STATE_FAULT : DRIVE_STATE_SWITCH_ON_DISABLED);
}
