/* A CiA 402 drive on the CANopen bus behind the drive seam: RPDOs out, TPDOs of the last SYNC in.
 */
#include "host/canopen/cia402_drive.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "common/link/canopen_pdo.h"
#include "host/canopen/co_pdo_layout.h"

void cia402_drive_init(cia402_drive_t *d, co_master_t *m, uint8_t node, const char *name,
                       const cia402_scale_t *scale)
{
    memset(d, 0, sizeof *d);
    d->m = m;
    d->node = node;
    snprintf(d->name, sizeof d->name, "%s", name);
    d->scale = *scale;
    d->rpdo = co_pdo_drive_rpdo(1); /* the defaults; cia402_drive_bind sets the bench file's */
    d->tpdo = co_pdo_drive_tpdo(1);
    for (uint8_t k = 1; k <= CO_PDO_DRIVE_RPDOS; k++)
        d->rpdo_cob[k - 1] = canopen_cob_rpdo(k, node);
    d->statusword = cia402_statusword_of(CIA402_NOT_READY);
    d->tpdo_misses_max = CIA402_DRIVE_TPDO_MISSES_MAX;
}

/* The objects of a TPDO, by index (the map says where each one is). */
static void decode_entry(cia402_drive_t *d, uint16_t index, uint32_t v)
{
    switch (index) {
    case CIA402_OBJ_STATUSWORD:
        d->statusword = (uint16_t)v;
        break;
    case CIA402_OBJ_TORQUE_ACTUAL:
        d->torque_permille = (int16_t)v;
        break;
    case CIA402_OBJ_VELOCITY_ACTUAL:
        d->velocity = (int32_t)v;
        break;
    case CIA402_OBJ_POSITION_ACTUAL:
        d->position_inc = (int32_t)v;
        if (d->position_init)
            d->position_rad +=
                (double)(int32_t)((uint32_t)d->position_inc - (uint32_t)d->position_prev) *
                (2.0 * M_PI) / (double)d->scale.increments_per_rev;
        else
            d->position_rad =
                (double)d->position_inc * (2.0 * M_PI) / (double)d->scale.increments_per_rev;
        d->position_prev = d->position_inc;
        d->position_init = true;
        break;
    case CIA402_OBJ_ERROR_CODE:
        d->error_code = (uint16_t)v;
        break;
    case CIA402_OBJ_MODES_DISPLAY:
        d->mode_display = (int8_t)v;
        break;
    default:
        break; /* mapped for a logger or tool: not the master's */
    }
}

static void on_pdo(void *ctx, unsigned pdo, const canopen_msg_t *msg, uint64_t now_us)
{
    cia402_drive_t *d = ctx;
    (void)now_us;
    uint32_t v[CANOPEN_PDO_ENTRIES_MAX];
    const canopen_pdo_map_t *map = pdo >= 1 && pdo <= CO_PDO_DRIVE_TPDOS ? &d->tpdo[pdo - 1] : NULL;
    if (!map || !map->count || canopen_pdo_unpack(map, msg, v)) {
        d->bad_pdos++;
        d->m->malformed++;
        return;
    }
    if (pdo <= 2 && d->window_end_ns > 0 && d->m->rx_ns > d->window_end_ns) {
        d->tpdo_outside_window++; /* after the synchronous window: no SYNC's sample */
        return;
    }
    for (unsigned k = 0; k < map->count; k++)
        decode_entry(d, map->entry[k].index, v[k]);
    if (pdo == 2)
        d->tpdo2_sync = d->sync_no;
    if (pdo == 1) {
        if (d->got_tpdo1 && d->tpdo1_sync == d->sync_no)
            return; /* a duplicate */
        d->tpdo1_sync = d->sync_no;
        d->got_tpdo1 = true;
        d->misses_in_row = 0;
        float t_nm = cia402_nm_from_permille(&d->scale, d->torque_permille);
        if (d->torque_trip_nm > 0.0f && d->m->running && fabsf(t_nm) > d->torque_trip_nm)
            co_master_trip(d->m, d->sample_us, CIA402_DRIVE_FAULT_EXCESS_TORQUE,
                           "excess torque: %s at %.1f N m (limit %.1f N m)", d->name, (double)t_nm,
                           (double)d->torque_trip_nm);
        if (d->speed_limit_radps > 0.0f && d->m->running &&
            fabsf(cia402_radps_from_velocity(&d->scale, d->velocity)) > d->speed_limit_radps)
            co_master_trip(d->m, d->sample_us, CIA402_DRIVE_FAULT_OVERSPEED,
                           "overspeed: %s at %.0f rpm (limit %.0f rpm)", d->name,
                           (double)cia402_radps_from_velocity(&d->scale, d->velocity) * 30.0 / M_PI,
                           (double)d->speed_limit_radps * 30.0 / M_PI);
    }
}

void cia402_drive_on_sync(cia402_drive_t *d, uint64_t sync_no, uint64_t t_us)
{
    if (d->sync_no > 0 && d->tpdo1_sync != d->sync_no) {
        d->tpdo_missed++;
        if (++d->misses_in_row > d->misses_in_row_max)
            d->misses_in_row_max = d->misses_in_row;
        if (d->misses_in_row >= d->tpdo_misses_max && !d->comm_fault && d->m->running) {
            d->comm_fault = true;
            d->comm_code = CIA402_DRIVE_FAULT_TPDO_TIMEOUT;
            co_master_trip(d->m, t_us, CIA402_DRIVE_FAULT_TPDO_TIMEOUT,
                           "TPDO timeout: no TPDO1 from %s (node %u) for %u SYNCs (%llu TPDOs "
                           "so far received outside the SYNC window)",
                           d->name, d->node, d->misses_in_row,
                           (unsigned long long)d->tpdo_outside_window);
        }
    }
    d->sync_no = sync_no;
    d->sample_us = t_us;
}

bool cia402_drive_fresh(const cia402_drive_t *d)
{
    /* both synchronous TPDOs of this SYNC (TPDO2 carries the position the friction energy
     * comes from), unless the bench file leaves TPDO2 unmapped */
    return d->tpdo1_sync == d->sync_no && d->got_tpdo1 &&
           (d->tpdo[1].count == 0 || d->tpdo2_sync == d->sync_no);
}

float cia402_drive_limit_torque(cia402_drive_t *d, float want_nm, uint64_t now_us)
{
    float t = want_nm;
    if (d->torque_limit_nm > 0.0f && fabsf(t) > d->torque_limit_nm) {
        t = copysignf(d->torque_limit_nm, t);
        d->torque_clamped++;
    }
    if (d->torque_rate_nmps > 0.0f) {
        /* from the last command (the drives start at 0 N m) by at most rate x elapsed time */
        float dt = d->commanded && now_us > d->last_command_us
                       ? (float)(now_us - d->last_command_us) * 1e-6f
                       : 0.0f;
        float step = d->torque_rate_nmps * dt, from = d->commanded ? d->last_torque_nm : 0.0f;
        if (t > from + step || t < from - step) {
            t = t > from ? from + step : from - step;
            d->torque_rate_limited++;
        }
    }
    d->last_torque_nm = t;
    d->last_command_us = now_us;
    d->commanded = true;
    return t;
}

static drive_err_t cd_read(void *ctx, uint64_t now_us, drive_feedback_t *out)
{
    cia402_drive_t *d = ctx;
    (void)now_us;
    out->speed_radps = cia402_radps_from_velocity(&d->scale, d->velocity);
    out->torque_nm = cia402_nm_from_permille(&d->scale, d->torque_permille);
    out->position_rad = d->position_rad;
    cia402_state_t st = cia402_state_from_statusword(d->statusword);
    out->state = st == CIA402_STATE_INVALID ? DRIVE_STATE_NOT_READY : (drive_state_t)st;
    out->fault_code = d->error_code;
    out->sample_us = d->sample_us;
    if (d->m->tripped || d->comm_fault) {
        /* the guard tripped (this drive, the other one, the bus): fault for the supervisor */
        out->state = DRIVE_STATE_FAULT;
        out->fault_code = d->comm_fault ? d->comm_code : d->m->trip_code;
    }
    return DRIVE_OK;
}

/* The values the master sends, by object (the RPDO maps say which PDO carries each). */
typedef struct {
    uint16_t cw;
    int16_t torque, offset;
    int32_t velocity, rate;
    int8_t mode;
    uint16_t lim_pos, lim_neg;
} rpdo_values_t;

static uint32_t rpdo_value(const rpdo_values_t *r, uint16_t index)
{
    switch (index) {
    case CIA402_OBJ_CONTROLWORD:
        return r->cw;
    case CIA402_OBJ_TARGET_TORQUE:
        return (uint16_t)r->torque;
    case CIA402_OBJ_TARGET_VELOCITY:
        return (uint32_t)r->velocity;
    case CIA402_OBJ_TORQUE_OFFSET:
        return (uint16_t)r->offset;
    case 0x2100u: /* hevlab's reference rate (co_sim_cia402.h) */
        return (uint32_t)r->rate;
    case CIA402_OBJ_MODES:
        return (uint8_t)r->mode;
    case CIA402_OBJ_POS_TORQUE_LIMIT:
        return r->lim_pos;
    case CIA402_OBJ_NEG_TORQUE_LIMIT:
        return r->lim_neg;
    default:
        return 0u; /* co_net_check_roles allows no other object in an RPDO */
    }
}

static void build_pdo(const cia402_drive_t *d, uint8_t n, const rpdo_values_t *r,
                      canopen_msg_t *msg)
{
    const canopen_pdo_map_t *map = &d->rpdo[n - 1];
    uint32_t v[CANOPEN_PDO_ENTRIES_MAX];
    for (unsigned k = 0; k < map->count; k++)
        v[k] = rpdo_value(r, map->entry[k].index);
    *msg = (canopen_msg_t){.cob_id = d->rpdo_cob[n - 1]};
    canopen_pdo_pack(map, v, msg);
}

static void send_pdo(cia402_drive_t *d, const canopen_msg_t *msg)
{
    if (co_master_send(d->m, msg) == 0)
        d->rpdos_sent++;
}

static drive_err_t cd_command(void *ctx, uint64_t now_us, const drive_command_t *c)
{
    cia402_drive_t *d = ctx;
    if (!isfinite(c->reference) || !isfinite(c->reference_rate) || !isfinite(c->torque_ff_nm) ||
        !(c->torque_min_nm <= c->torque_max_nm) || (unsigned)c->request > DRIVE_REQ_FAULT_RESET)
        return DRIVE_ERR_INVALID;
    drive_command_t cmd = *c;
    if (d->m->tripped || d->comm_fault) {
        /* safe state: quick stop at 0 N m whatever the supervisor asks, at once (no rate
         * limit: the drive's quick-stop reaction 0x605A ramps) */
        cmd.request = DRIVE_REQ_QUICK_STOP;
        cmd.mode = DRIVE_MODE_TORQUE;
        cmd.reference = cmd.reference_rate = cmd.torque_ff_nm = 0.0f;
        d->last_torque_nm = 0.0f;
        d->last_command_us = now_us;
        d->commanded = true;
    } else {
        /* the bench file's torque limit and torque-rate limit on what the master commands */
        float l = d->torque_limit_nm, r = d->torque_rate_nmps;
        if (cmd.mode == DRIVE_MODE_SPEED) {
            cmd.torque_ff_nm = cia402_drive_limit_torque(d, cmd.torque_ff_nm, now_us);
        } else {
            cmd.reference = cia402_drive_limit_torque(d, cmd.reference, now_us);
            if (r > 0.0f)
                cmd.reference_rate = fmaxf(fminf(cmd.reference_rate, r), -r);
        }
        if (l > 0.0f) {
            cmd.torque_max_nm = fminf(fmaxf(cmd.torque_max_nm, -l), l);
            cmd.torque_min_nm = fminf(fmaxf(cmd.torque_min_nm, -l), l);
        }
    }
    bool speed = cmd.mode == DRIVE_MODE_SPEED;
    uint16_t cw = cia402_controlword_of((cia402_command_t)cmd.request);
    if (cmd.request == DRIVE_REQ_FAULT_RESET && (d->last_cw & CIA402_CW_FAULT_RESET))
        cw = CIA402_CW_DISABLE_VOLTAGE; /* bit 7 acts on its rising edge: drop it for a tick */
    float rate_units = speed ? cmd.reference_rate / d->scale.velocity_unit_radps
                             : cmd.reference_rate * 1000.0f / d->scale.rated_torque_nm;
    rate_units = fmaxf(fminf(rate_units, 2.0e9f), -2.0e9f);
    rpdo_values_t r = {
        .cw = cw,
        .torque = speed ? 0 : cia402_permille_from_nm(&d->scale, cmd.reference),
        .velocity = speed ? cia402_velocity_from_radps(&d->scale, cmd.reference) : 0,
        .offset = cia402_permille_from_nm(&d->scale, cmd.torque_ff_nm),
        .rate = (int32_t)lrintf(rate_units),
        .mode = (int8_t)(speed ? CIA402_MODE_CSV : CIA402_MODE_CST),
        .lim_pos = cia402_limit_permille_from_nm(&d->scale, cmd.torque_max_nm),
        .lim_neg = cia402_limit_permille_from_nm(&d->scale, -cmd.torque_min_nm),
    };
    canopen_msg_t msg;
    if (d->rpdo[2].count) {
        build_pdo(d, 3, &r, &msg);
        if (msg.dlc != d->last_rpdo3.dlc || memcmp(msg.data, d->last_rpdo3.data, msg.dlc) ||
            d->ticks % 10u == 0u) {
            send_pdo(d, &msg);
            d->last_rpdo3 = msg;
        }
    }
    if (d->rpdo[1].count) {
        build_pdo(d, 2, &r, &msg);
        send_pdo(d, &msg);
    }
    build_pdo(d, 1, &r, &msg);
    send_pdo(d, &msg); /* last: RPDO1 commits the tick's command at the drive */
    d->last_lim[0] = r.lim_pos;
    d->last_lim[1] = r.lim_neg;
    d->last_cw = cw;
    d->ticks++;
    return DRIVE_OK;
}

int cia402_drive_bind(cia402_drive_t *d, const co_net_node_t *net, drive_if_t *out)
{
    co_master_node_t *slot = co_master_add_node(d->m, d->node, d->name, on_pdo, d);
    if (!slot)
        return -1;
    if (net) {
        d->rpdo = net->rpdo;
        d->tpdo = net->tpdo;
        for (unsigned k = 1; k <= CO_PDO_DRIVE_RPDOS; k++)
            d->rpdo_cob[k - 1] = co_net_cob(net, false, k);
        for (unsigned k = 1; k <= CO_NET_PDOS; k++)
            slot->tpdo_cob[k - 1] = co_net_cob(net, true, k);
    }
    *out = (drive_if_t){.ctx = d, .name = d->name, .read = cd_read, .command = cd_command};
    return 0;
}
