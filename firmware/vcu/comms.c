/* VCU firmware: PC serial link (frames in, commands, ACKs, telemetry out). Main loop only. */
#include <stddef.h>
#include <string.h>

#include "firmware/vcu/app.h"
#include "boards/hal_flash.h"
#include "boards/hal_uart.h"
#include "common/link/msg_wire.h"

static void send(vcu_app_t *a, uint8_t id, const uint8_t *payload, uint8_t len)
{
    uint8_t buf[FRAME_MAX_BYTES];
    size_t n = frame_encode(buf, sizeof buf, id, a->tx_seq, payload, len);
    if (n > 0 && hal_uart_write(buf, (uint8_t)n))
        a->tx_seq++; /* the sequence counts frames actually queued: the PC sees every gap */
}

static void ack(vcu_app_t *a, uint8_t id, int8_t status)
{
    uint8_t p[MSG_ACK_LEN];
    msg_ack_t m = {id, status};
    send(a, MSG_ACK, p, msg_pack_ack(p, &m));
}

void comms_send_info(vcu_app_t *a)
{
    uint8_t p[MSG_INFO_LEN];
    extern uint8_t fw_reset_cause;
    msg_info_t m = {MSG_PROTOCOL_VERSION, FW_ROLE_VCU, fw_reset_cause, a->settings_status,
                    FW_VERSION};
    send(a, MSG_INFO, p, msg_pack_info(p, &m));
}

__attribute__((noinline)) static uint16_t u16_sat(int32_t v)
{
    return (uint16_t)(v < 0 ? 0 : (v > 65535 ? 65535 : v));
}

#if !defined(__BYTE_ORDER__) || __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "the telemetry copies little-endian fields byte for byte (the wire is little-endian)"
#endif
#define APP_OFF(field) offsetof(vcu_app_t, field)
FW_ASSERT(mode_run_state, APP_OFF(run_state) == APP_OFF(mode) + 1u);
FW_ASSERT(speeds, APP_OFF(link.report.engine_rpm) == APP_OFF(link.report.motor_rpm) + 2u &&
                      APP_OFF(link.report.generator_rpm) == APP_OFF(link.report.motor_rpm) + 4u);
FW_ASSERT(setpoints, APP_OFF(throttle_permille) == APP_OFF(motor_cmd_rpm) + 2u &&
                         APP_OFF(gen_duty_permille) == APP_OFF(motor_cmd_rpm) + 4u);
FW_ASSERT(cycles, APP_OFF(step_cycles_max) == APP_OFF(step_cycles) + 2u);
/* and on the wire (the entries of several fields below) */
FW_ASSERT(wire_runs, MSG_TELEM_AT_RUN_STATE == MSG_TELEM_AT_MODE + 1u &&
                         MSG_TELEM_AT_GENERATOR_RPM == MSG_TELEM_AT_MOTOR_RPM + 4u &&
                         MSG_TELEM_AT_ENGINE_RPM == MSG_TELEM_AT_MOTOR_RPM + 2u &&
                         MSG_TELEM_AT_GEN_DUTY == MSG_TELEM_AT_MOTOR_CMD + 4u &&
                         MSG_TELEM_AT_THROTTLE == MSG_TELEM_AT_MOTOR_CMD + 2u &&
                         MSG_TELEM_AT_STEP_CYCLES_MAX == MSG_TELEM_AT_STEP_CYCLES + 2u);

/* The telemetry fields that are copies of application fields (msg_telemetry_t's wire layout,
 * common/link/msg_serial.c): wire offset, offset in vcu_app_t, bytes. A field list in flash and
 * one copy loop instead of a store per byte (the AVR and the wire are both little-endian, so the
 * bytes of a value are its wire_put_*); adjacent fields of both sides in one entry. */
typedef struct {
    uint8_t wire;
    uint16_t app;
    uint8_t n;
} telem_copy_t;
static const telem_copy_t telem_copy[] HAL_FLASH_CONST = {
    {MSG_TELEM_AT_TIME_MS, APP_OFF(now_ms), 4},                  /* time_ms */
    {MSG_TELEM_AT_RUN_TIME_MS, APP_OFF(vcu.time_ms), 4},         /* run_time_ms */
    {MSG_TELEM_AT_MODE, APP_OFF(mode), 2},                       /* mode, run_state */
    {MSG_TELEM_AT_OUTPUTS, APP_OFF(outputs), 1},                 /* outputs */
    {MSG_TELEM_AT_FAULT_FLAGS, APP_OFF(faults), 2},              /* fault_flags */
    {MSG_TELEM_AT_MOTOR_RPM, APP_OFF(link.report.motor_rpm), 6}, /* motor, engine, generator rpm */
    {MSG_TELEM_AT_SOC_PPM, APP_OFF(out.soc_ppm), 4},             /* soc_ppm (>= 0) */
    {MSG_TELEM_AT_MOTOR_CMD, APP_OFF(motor_cmd_rpm),
     6}, /* motor command, throttle, converter duty */
    {MSG_TELEM_AT_STEP_CYCLES, APP_OFF(step_cycles), 4}, /* step_cycles, step_cycles_max */
    {MSG_TELEM_AT_I2C_ERRORS, APP_OFF(link.errors), 2},  /* i2c_errors */
};

void comms_send_telemetry(vcu_app_t *a)
{
    uint8_t p[MSG_TELEMETRY_LEN];
    for (uint8_t i = 0; i < sizeof telem_copy / sizeof telem_copy[0]; i++) {
        telem_copy_t c;
        hal_flash_copy(&c, &telem_copy[i], sizeof c);
        memcpy(p + c.wire, (const uint8_t *)a + c.app, c.n);
    }
    p[MSG_TELEM_AT_CONFIG] = (uint8_t)a->settings.value[SET_CONFIG];
    wire_put_u16(p + MSG_TELEM_AT_REF_SPEED, u16_sat(a->out.ref_speed_mmps));
    wire_put_u16(p + MSG_TELEM_AT_SPEED,
                 u16_sat(hev_mmps_from_motor_rpm(&a->coef.drivetrain, a->in.motor_speed_rpm)));
    wire_put_u16(p + MSG_TELEM_AT_PACK_MV, (uint16_t)a->in.pack_voltage_mv);
    int32_t ma = a->in.pack_current_ma;
    wire_put_i16(p + MSG_TELEM_AT_PACK_CURRENT,
                 (int16_t)(ma > 32767 ? 32767 : (ma < -32768 ? -32768 : ma)));
    uint32_t bad = a->rx.stats.crc_errors + a->rx.stats.length_errors + a->unknown_ids;
    wire_put_u16(p + MSG_TELEM_AT_RX_BAD, (uint16_t)(bad > 65535u ? 65535u : bad));
    send(a, MSG_TELEMETRY, p, MSG_TELEMETRY_LEN);
}

static bool idle(const vcu_app_t *a)
{
    return a->run_state != MSG_RUN_RUNNING;
}

/* Sets up to two parameters; everything or nothing (the settings are restored on an error). The
 * cross-parameter check covers every range too: an id below SETTINGS_COUNT is all that is needed
 * before the values go in (what settings_set() would refuse, settings_validate() refuses). */
__attribute__((noinline)) static int8_t set_params(vcu_app_t *a, uint8_t id0, int32_t v0,
                                                   uint8_t id1, int32_t v1)
{
    if (!idle(a) && id0 != SET_TELEM_PERIOD_MS)
        return MSG_ACK_BAD_STATE;
    if (id0 >= SETTINGS_COUNT || id1 >= SETTINGS_COUNT)
        return MSG_ACK_BAD_VALUE;
    int32_t *p0 = &a->settings.value[id0], *p1 = &a->settings.value[id1];
    int32_t old0 = *p0, old1 = *p1;
    *p0 = v0;
    *p1 = v1;
    /* app_apply_settings() validates first (settings_apply_vcu_coef()): on an error it returns
     * before the mode and the VCU change, and the restore below applies the old settings again
     * over the coefficients it copied (what a separate settings_validate() first left) */
    if (app_apply_settings(a) != CORE_OK) {
        *p1 = old1;
        *p0 = old0;
        app_apply_settings(a);
        return MSG_ACK_BAD_VALUE;
    }
    return MSG_ACK_OK;
}

/* The commands that set settings from their payload (MSG_SET_MODE..MSG_TELEM_RATE, but
 * MSG_DRIVER_SPEED), by id - MSG_SET_MODE: the payload's length, the status for another length,
 * the settings set (id0 from the payload's first value, id1 from its second u16 when the two
 * differ). The values are the settings' own: set_params()'s settings_validate() refuses what the
 * messages' unpack functions would (a mode >= MSG_MODE_COUNT, the SOC window's low >= high or
 * high > 1000, a telemetry period not a multiple of 10 or above 30,000 ms), with the same
 * MSG_ACK_BAD_VALUE; a value the unpack function passes and the settings refuse was refused there
 * too. One entry each instead of an unpack and a check in every case. */
typedef struct {
    uint8_t len;
    int8_t len_status;
    uint8_t id0, id1;
} set_cmd_t;
#define SET_CMD_NONE 0xFFu
static const set_cmd_t set_cmds[] HAL_FLASH_CONST = {
    {MSG_U8_LEN, MSG_ACK_BAD_VALUE, SET_MODE, SET_MODE},
    {MSG_U8_LEN, MSG_ACK_BAD_LENGTH, SET_CONFIG, SET_CONFIG},
    {MSG_SOC_WINDOW_LEN, MSG_ACK_BAD_VALUE, SET_SOC_LOW_PERMILLE, SET_SOC_HIGH_PERMILLE},
    {0, 0, SET_CMD_NONE, SET_CMD_NONE}, /* MSG_DRIVER_SPEED */
    {MSG_U8_LEN, MSG_ACK_BAD_LENGTH, SET_CYCLE_ID, SET_CYCLE_ID},
    {MSG_TELEM_RATE_LEN, MSG_ACK_BAD_VALUE, SET_TELEM_PERIOD_MS, SET_TELEM_PERIOD_MS},
};
FW_ASSERT(set_cmd_ids,
          MSG_SET_CONFIG == MSG_SET_MODE + 1u && MSG_SET_SOC_WINDOW == MSG_SET_MODE + 2u &&
              MSG_DRIVER_SPEED == MSG_SET_MODE + 3u && MSG_SET_CYCLE == MSG_SET_MODE + 4u &&
              MSG_TELEM_RATE == MSG_SET_MODE + 5u && MSG_TELEM_RATE_LEN == 2u &&
              MSG_SOC_WINDOW_LEN == 4u && MSG_U8_LEN == 1u);

/* One set command of set_cmds[] (c, from flash): the ACK status */
static int8_t set_cmd(vcu_app_t *a, const set_cmd_t *c, const frame_t *f)
{
    if (f->len != c->len)
        return c->len_status;
    /* a u8, a u16 or two u16 (the SOC window), little-endian */
    uint16_t v0 = f->payload[0], v1 = v0;
    if (c->len >= 2u)
        v1 = v0 = wire_get_u16(f->payload);
    if (c->id1 != c->id0)
        v1 = wire_get_u16(f->payload + 2);
    return set_params(a, c->id0, v0, c->id1, v1);
}

/* One command. The commands that set settings from their payload are set_cmds[]'s; PARAM_SET
 * names its parameter. */
static void handle(vcu_app_t *a, const frame_t *f)
{
    if (MSG_ID_VERSION(f->id) != MSG_PROTOCOL_VERSION || (f->id & 0x80u))
        goto unknown; /* another protocol version, or a VCU->PC id echoed back: no ACK */
    app_stamp(a, &a->last_rx_ms);
    int8_t st = MSG_ACK_OK;
    msg_u8_t u8;
    msg_param_t prm;
    if (f->id == MSG_TEST_HANG) { /* ahead of the switch: its table then covers ids 1-15 only */
        if (msg_unpack_u8(f->payload, f->len, &u8) && u8.value == 0xA5u) {
            a->hang = true;
            return;
        }
        ack(a, f->id, MSG_ACK_BAD_VALUE);
        return;
    }
    uint8_t k = (uint8_t)(f->id - MSG_SET_MODE);
    if (k < sizeof set_cmds / sizeof set_cmds[0] && k != MSG_DRIVER_SPEED - MSG_SET_MODE) {
        set_cmd_t c;
        hal_flash_copy(&c, &set_cmds[k], sizeof c);
        ack(a, f->id, set_cmd(a, &c, f));
        return;
    }
    switch (f->id) {
    case MSG_HEARTBEAT:
        return; /* no ACK: keeps the dead-man alive */
    case MSG_START:
        if (f->len != 0)
            st = MSG_ACK_BAD_LENGTH;
        else
            app_start(a, &st);
        break;
    case MSG_STOP:
        app_stop(a);
        break;
    case MSG_DRIVER_SPEED: {
        msg_driver_speed_t d;
        if (!msg_unpack_driver_speed(f->payload, f->len, &d)) {
            st = MSG_ACK_BAD_VALUE;
        } else {
            a->driver_speed_mmps = d.speed_mmps;
            a->pc_driver = true;
        }
        break;
    }
    case MSG_PARAM_GET:
        if (!msg_unpack_param(f->payload, f->len, &prm) || prm.param_id >= SETTINGS_COUNT) {
            st = MSG_ACK_BAD_VALUE;
        } else {
            prm.value = a->settings.value[prm.param_id];
            uint8_t p[MSG_PARAM_LEN];
            send(a, MSG_PARAM_VALUE, p, msg_pack_param(p, &prm));
            return;
        }
        break;
    case MSG_PARAM_SET:
        if (!msg_unpack_param(f->payload, f->len, &prm))
            st = MSG_ACK_BAD_LENGTH;
        else
            st = set_params(a, prm.param_id, prm.value, prm.param_id, prm.value);
        break;
    case MSG_PARAM_SAVE:
    case MSG_PARAM_DEFAULTS:
        if (!idle(a)) {
            st = MSG_ACK_BAD_STATE;
        } else if (f->id == MSG_PARAM_SAVE) {
            app_save_settings(a);
        } else {
            settings_defaults(&a->settings);
            app_apply_settings(a);
        }
        break;
    case MSG_IO_SETPOINT: {
        msg_io_setpoint_t io;
        if (!msg_unpack_io_setpoint(f->payload, f->len, &io)) {
            st = MSG_ACK_BAD_VALUE;
        } else if (a->mode != MSG_MODE_IO) {
            st = MSG_ACK_BAD_STATE;
        } else {
            a->io = io;
            app_stamp(a, &a->last_io_ms);
            return; /* streamed at 100 Hz: no ACK (telemetry shows the applied values) */
        }
        break;
    }
    case MSG_HELLO:
        comms_send_info(a);
        return;
    case MSG_CYCLE_WRITE: {
        /* msg_cycle_write_t, written from the payload where it lies (msg_unpack_cycle_write()'s
         * lengths: the offset and 1..MSG_CYCLE_CHUNK_MAX bytes) */
        uint16_t at = wire_get_u16(f->payload);
        uint8_t n = (uint8_t)(f->len - 2u);
        if (f->len < MSG_CYCLE_WRITE_MIN_LEN || n > MSG_CYCLE_CHUNK_MAX) {
            st = MSG_ACK_BAD_LENGTH;
        } else if (at > FW_NV_CYCLE_BYTES - n) { /* n <= 16 here: no wrap */
            st = MSG_ACK_BAD_VALUE;              /* beyond the cycle area */
        } else if (!idle(a)) {
            st = MSG_ACK_BAD_STATE;
        } else {
            app_nv_write(FW_NV_CYCLE_ADDR + at, f->payload + 2, n); /* up to 55 ms */
            if (!app_load_cycle(a) && at == 0)
                st = MSG_ACK_BAD_VALUE; /* the header went in, the image is not whole */
        }
        break;
    }
    default:
        ack(a, f->id, MSG_ACK_UNKNOWN); /* the ACK does not read the count */
        goto unknown;
    }
    ack(a, f->id, st);
    return;
unknown: /* one copy of the 16-bit count's increment */
    a->unknown_ids++;
}

__attribute__((noinline)) void comms_poll(vcu_app_t *a)
{
    uint8_t b;
    frame_t f;
    while (hal_uart_getc(&b)) {
        frame_decoder_push(&a->rx, b);
        while (frame_decoder_poll(&a->rx, &f))
            handle(a, &f);
    }
}
