/* A simulated CiA 402 drive on the bus: CANopen slave over one simulated drive of the bench. */
#include "host/canopen/co_sim_cia402.h"

#include <math.h>
#include <stdio.h>

#include "host/canopen/co_pdo_layout.h"

static const co_od_entry_t drive_entries[] = {
    {.index = 0x603F, .type = CO_T_U16, .access = CO_RO, .mappable = true, .name = "Error code"},
    {.index = 0x6040, .type = CO_T_U16, .access = CO_RW, .mappable = true, .name = "Controlword"},
    {.index = 0x6041,
     .type = CO_T_U16,
     .access = CO_RO,
     .mappable = true,
     .name = "Statusword",
     .value = 0x0240},
    {.index = 0x6007,
     .type = CO_T_I16,
     .access = CO_RW,
     .name = "Abort connection option code",
     .value = CIA402_ABORT_FAULT},
    {.index = 0x605A,
     .type = CO_T_I16,
     .access = CO_RW,
     .name = "Quick stop option code",
     .value = CIA402_QUICK_STOP_RAMP_DISABLE},
    {.index = 0x6060,
     .type = CO_T_I8,
     .access = CO_RW,
     .mappable = true,
     .name = "Modes of operation",
     .value = CIA402_MODE_CST},
    {.index = 0x6061,
     .type = CO_T_I8,
     .access = CO_RO,
     .mappable = true,
     .name = "Modes of operation display",
     .value = CIA402_MODE_CST},
    {.index = 0x6064,
     .type = CO_T_I32,
     .access = CO_RO,
     .mappable = true,
     .name = "Position actual value"},
    {.index = 0x606C,
     .type = CO_T_I32,
     .access = CO_RO,
     .mappable = true,
     .name = "Velocity actual value"},
    {.index = 0x6071, .type = CO_T_I16, .access = CO_RW, .mappable = true, .name = "Target torque"},
    {.index = 0x6076, .type = CO_T_U32, .access = CO_RO, .name = "Motor rated torque"},
    {.index = 0x6077,
     .type = CO_T_I16,
     .access = CO_RO,
     .mappable = true,
     .name = "Torque actual value"},
    {.index = 0x60B2, .type = CO_T_I16, .access = CO_RW, .mappable = true, .name = "Torque offset"},
    {.index = 0x60E0,
     .type = CO_T_U16,
     .access = CO_RW,
     .mappable = true,
     .name = "Positive torque limit value",
     .value = 3000},
    {.index = 0x60E1,
     .type = CO_T_U16,
     .access = CO_RW,
     .mappable = true,
     .name = "Negative torque limit value",
     .value = 3000},
    {.index = 0x60FF,
     .type = CO_T_I32,
     .access = CO_RW,
     .mappable = true,
     .name = "Target velocity"},
    /* CiA 402 0x6502: bit 2 profile velocity, 3 profile torque, 8 csv, 9 cst */
    {.index = 0x6502,
     .type = CO_T_U32,
     .access = CO_RO,
     .name = "Supported drive modes",
     .value = (1u << 2) | (1u << 3) | (1u << 8) | (1u << 9)},
    {.index = CO_SIM_OBJ_REFERENCE_RATE,
     .type = CO_T_I32,
     .access = CO_RW,
     .mappable = true,
     .name = "Reference rate (hevlab)"},
    {.index = CO_SIM_OBJ_VELOCITY_UNIT,
     .type = CO_T_U32,
     .access = CO_RO,
     .name = "Velocity unit in micro-rad/s (hevlab)"},
    {.index = CO_SIM_OBJ_INCREMENTS,
     .type = CO_T_U32,
     .access = CO_RO,
     .name = "Position increments per revolution (hevlab)"},
};

const co_od_entry_t *co_sim_cia402_entries(unsigned *n)
{
    *n = (unsigned)(sizeof drive_entries / sizeof drive_entries[0]);
    return drive_entries;
}

static float nm(const co_sim_cia402_t *d, uint16_t index)
{
    return cia402_nm_from_permille(&d->scale, (int16_t)co_slave_get(&d->node, index, 0));
}

static void refresh(co_sim_cia402_t *d, uint64_t now_us, bool event)
{
    drive_feedback_t fb = {0};
    d->drive->read(d->drive->ctx, now_us, &fb);
    cia402_state_t st = (cia402_state_t)fb.state;
    uint16_t code = fb.fault_code;
    if (d->latched) {
        /* the drive's own quick stop runs first; then it holds fault until a fault reset */
        st = fb.state == DRIVE_STATE_QUICK_STOP ? CIA402_FAULT_REACTION : CIA402_FAULT;
        code = d->latched_code;
    }
    co_slave_t *s = &d->node;
    uint16_t sw = cia402_statusword_of(st);
    co_slave_set(s, 0x6041, 0, sw);
    co_slave_set(s, 0x603F, 0, code);
    co_slave_set(s, 0x6077, 0, (uint16_t)cia402_permille_from_nm(&d->scale, fb.torque_nm));
    co_slave_set(s, 0x606C, 0, (uint32_t)cia402_velocity_from_radps(&d->scale, fb.speed_radps));
    double inc = fb.position_rad / (2.0 * M_PI) * (double)d->scale.increments_per_rev;
    co_slave_set(s, 0x6064, 0, (uint32_t)(int64_t)llround(fmod(inc, 4294967296.0)));
    co_slave_set(s, 0x6061, 0, co_slave_get(s, 0x6060, 0));
    if (code && code != d->last_code) {
        co_slave_emcy(s, code, now_us); /* a new fault: its EMCY */
        d->emcys_sent++;
    }
    d->last_code = code;
    if (event && sw != d->last_sw)
        co_slave_send_event_tpdos(s);
    d->last_sw = sw;
    d->last_state = fb.state;
}

static void on_sync(void *ctx, co_slave_t *s, uint64_t now_us)
{
    co_sim_cia402_t *d = ctx;
    (void)s;
    if (d->inject_fault_us && now_us >= d->inject_fault_us && !d->latched) {
        drive_command_t qs = {.request = DRIVE_REQ_QUICK_STOP,
                              .mode = DRIVE_MODE_TORQUE,
                              .torque_min_nm = -d->scale.rated_torque_nm,
                              .torque_max_nm = d->scale.rated_torque_nm};
        d->drive->command(d->drive->ctx, now_us, &qs);
        d->latched = true;
        d->latched_code = CO_SIM_FAULT_INJECTED;
        d->inject_fault_us = 0;
    }
    refresh(d, now_us, false);
}

static void on_rpdo(void *ctx, co_slave_t *s, uint8_t n, uint64_t now_us)
{
    co_sim_cia402_t *d = ctx;
    if (n != CO_PDO_COMMIT_RPDO)
        return; /* the other RPDOs only store their objects; RPDO1 commits the tick */
    uint16_t cw = (uint16_t)co_slave_get(s, 0x6040, 0);
    cia402_command_t c = cia402_command_from_controlword(cw, d->prev_cw);
    d->prev_cw = cw;
    if (d->latched) {
        if (c != CIA402_CMD_FAULT_RESET)
            return; /* held in fault: nothing but a fault reset is taken */
        d->latched = false;
        d->latched_code = 0; /* fault -> switch on disabled; the drive's own fault resets too */
    }
    int8_t mode = (int8_t)co_slave_get(s, 0x6060, 0);
    bool speed = mode == CIA402_MODE_CSV || mode == CIA402_MODE_PROFILE_VELOCITY;
    int32_t rate = (int32_t)co_slave_get(s, CO_SIM_OBJ_REFERENCE_RATE, 0);
    drive_command_t cmd = {
        .request = (drive_request_t)c,
        .mode = speed ? DRIVE_MODE_SPEED : DRIVE_MODE_TORQUE,
        .reference =
            speed ? cia402_radps_from_velocity(&d->scale, (int32_t)co_slave_get(s, 0x60FF, 0))
                  : nm(d, 0x6071),
        .reference_rate = speed ? (float)rate * d->scale.velocity_unit_radps
                                : (float)rate * d->scale.rated_torque_nm / 1000.0f,
        .torque_ff_nm = nm(d, 0x60B2),
        .torque_min_nm =
            -(float)(uint16_t)co_slave_get(s, 0x60E1, 0) * d->scale.rated_torque_nm / 1000.0f,
        .torque_max_nm =
            (float)(uint16_t)co_slave_get(s, 0x60E0, 0) * d->scale.rated_torque_nm / 1000.0f,
    };
    d->drive->command(d->drive->ctx, now_us, &cmd);
    refresh(d, now_us, true);
}

static void on_comm_lost(void *ctx, co_slave_t *s, uint16_t code, uint64_t now_us)
{
    co_sim_cia402_t *d = ctx;
    int16_t option = (int16_t)co_slave_get(s, 0x6007, 0);
    drive_feedback_t fb = {0};
    d->drive->read(d->drive->ctx, now_us, &fb);
    d->comm_losses++;
    if (option == CIA402_ABORT_NO_ACTION || fb.state == DRIVE_STATE_FAULT)
        return;
    bool powered = fb.state == DRIVE_STATE_ENABLED;
    drive_command_t cmd = {.request = option == CIA402_ABORT_DISABLE_VOLTAGE ? DRIVE_REQ_DISABLE
                                                                             : DRIVE_REQ_QUICK_STOP,
                           .mode = DRIVE_MODE_TORQUE,
                           .torque_min_nm = -d->scale.rated_torque_nm,
                           .torque_max_nm = d->scale.rated_torque_nm};
    d->drive->command(d->drive->ctx, now_us, &cmd);
    if (option == CIA402_ABORT_FAULT && powered) {
        d->latched = true;
        d->latched_code = code;
    }
    if (powered && option != CIA402_ABORT_FAULT) {
        co_slave_emcy(s, code, now_us);
        d->emcys_sent++;
    }
    refresh(d, now_us, true); /* the fault's EMCY goes out from here */
}

int co_sim_cia402_init(co_sim_cia402_t *d, can_bus_t *bus, uint8_t node_id, const char *name,
                       const drive_if_t *drive, const cia402_scale_t *scale, char *err,
                       size_t err_len)
{
    *d = (co_sim_cia402_t){.drive = drive, .scale = *scale};
    co_slave_app_t app = {
        .ctx = d, .on_sync = on_sync, .on_rpdo = on_rpdo, .on_comm_lost = on_comm_lost};
    unsigned n;
    const co_od_entry_t *e = co_sim_cia402_entries(&n);
    /* device type 0x1000: CiA 402 (0x0192) servo drive */
    if (co_slave_init(&d->node, bus, node_id, 0x00020192u, name, e, n, &app)) {
        snprintf(err, err_len, "simulated drive %s: object dictionary too large", name);
        return -1;
    }
    co_slave_t *s = &d->node;
    co_slave_set(s, 0x6076, 0, (uint32_t)lroundf(scale->rated_torque_nm * 1000.0f));
    co_slave_set(s, CO_SIM_OBJ_VELOCITY_UNIT, 0,
                 (uint32_t)lroundf(scale->velocity_unit_radps * 1e6f));
    co_slave_set(s, CO_SIM_OBJ_INCREMENTS, 0, (uint32_t)lroundf(scale->increments_per_rev));
    for (uint8_t k = 1; k <= CO_PDO_DRIVE_RPDOS; k++)
        co_slave_default_pdo(s, false, k, CANOPEN_PDO_TT_EVENT, co_pdo_drive_rpdo(k));
    for (uint8_t k = 1; k <= CO_PDO_DRIVE_TPDOS; k++)
        co_slave_default_pdo(s, true, k,
                             k == CO_PDO_EVENT_TPDO ? CANOPEN_PDO_TT_EVENT : CANOPEN_PDO_TT_SYNC,
                             co_pdo_drive_tpdo(k));
    d->last_sw = (uint16_t)co_slave_get(s, 0x6041, 0);
    return 0;
}
