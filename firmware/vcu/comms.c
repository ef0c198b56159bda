/* VCU firmware: PC serial link (frames in, commands, ACKs, telemetry out). Main loop only. */
#include "firmware/vcu/app.h"
#include "boards/hal_uart.h"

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

static uint16_t u16_sat(int32_t v)
{
    return (uint16_t)(v < 0 ? 0 : (v > 65535 ? 65535 : v));
}

void comms_send_telemetry(vcu_app_t *a)
{
    msg_telemetry_t t;
    t.time_ms = a->now_ms;
    t.run_time_ms = a->vcu.time_ms;
    t.mode = a->mode;
    t.run_state = a->run_state;
    t.config = (uint8_t)a->settings.value[SET_CONFIG];
    t.outputs = a->outputs;
    t.fault_flags = a->faults;
    t.ref_speed_mmps = u16_sat(a->out.ref_speed_mmps);
    t.speed_mmps = u16_sat(hev_mmps_from_motor_rpm(&a->coef.drivetrain, a->in.motor_speed_rpm));
    t.motor_rpm = a->link.report.motor_rpm;
    t.engine_rpm = a->link.report.engine_rpm;
    t.generator_rpm = a->link.report.generator_rpm;
    t.pack_mv = (uint16_t)a->in.pack_voltage_mv;
    int32_t ma = a->in.pack_current_ma;
    t.pack_current_ma = (int16_t)(ma > 32767 ? 32767 : (ma < -32768 ? -32768 : ma));
    t.soc_ppm = (uint32_t)a->out.soc_ppm;
    t.motor_speed_cmd_rpm = a->motor_cmd_rpm;
    t.throttle_permille = a->throttle_permille;
    t.gen_duty_permille = a->gen_duty_permille;
    t.step_cycles = a->step_cycles;
    t.step_cycles_max = a->step_cycles_max;
    uint32_t bad = a->rx.stats.crc_errors + a->rx.stats.length_errors + a->unknown_ids;
    t.rx_bad_frames = (uint16_t)(bad > 65535u ? 65535u : bad);
    t.i2c_errors = a->link.errors;
    uint8_t p[MSG_TELEMETRY_LEN];
    send(a, MSG_TELEMETRY, p, msg_pack_telemetry(p, &t));
}

static bool idle(const vcu_app_t *a)
{
    return a->run_state != MSG_RUN_RUNNING;
}

/* Sets up to two parameters; everything or nothing (the settings are restored on an error). */
static int8_t set_params(vcu_app_t *a, uint8_t id0, int32_t v0, uint8_t id1, int32_t v1)
{
    if (!idle(a) && id0 != SET_TELEM_PERIOD_MS)
        return MSG_ACK_BAD_STATE;
    if (!settings_range(id0, 0) || !settings_range(id1, 0))
        return MSG_ACK_BAD_VALUE;
    int32_t old0 = a->settings.value[id0], old1 = a->settings.value[id1];
    int8_t st = MSG_ACK_OK;
    if (settings_set(&a->settings, id0, v0) != CORE_OK ||
        settings_set(&a->settings, id1, v1) != CORE_OK ||
        settings_validate(&a->settings) != CORE_OK || app_apply_settings(a) != CORE_OK) {
        a->settings.value[id1] = old1;
        a->settings.value[id0] = old0;
        app_apply_settings(a);
        st = MSG_ACK_BAD_VALUE;
    }
    return st;
}

static int8_t set_param(vcu_app_t *a, uint8_t id, int32_t value)
{
    return set_params(a, id, value, id, value);
}

static void handle(vcu_app_t *a, const frame_t *f)
{
    if (MSG_ID_VERSION(f->id) != MSG_PROTOCOL_VERSION || (f->id & 0x80u)) {
        a->unknown_ids++; /* another protocol version, or a VCU->PC id echoed back */
        return;
    }
    a->last_rx_ms = a->now_ms;
    int8_t st = MSG_ACK_OK;
    msg_u8_t u8;
    msg_param_t prm;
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
    case MSG_SET_MODE:
        if (!msg_unpack_u8(f->payload, f->len, &u8) || u8.value >= MSG_MODE_COUNT)
            st = MSG_ACK_BAD_VALUE;
        else
            st = set_param(a, SET_MODE, u8.value);
        break;
    case MSG_SET_CONFIG:
        if (!msg_unpack_u8(f->payload, f->len, &u8))
            st = MSG_ACK_BAD_LENGTH;
        else
            st = set_param(a, SET_CONFIG, u8.value);
        break;
    case MSG_SET_SOC_WINDOW: {
        msg_soc_window_t w;
        if (!msg_unpack_soc_window(f->payload, f->len, &w))
            st = MSG_ACK_BAD_VALUE;
        else
            st = set_params(a, SET_SOC_LOW_PERMILLE, w.soc_low_permille, SET_SOC_HIGH_PERMILLE,
                            w.soc_high_permille);
        break;
    }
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
    case MSG_SET_CYCLE:
        if (!msg_unpack_u8(f->payload, f->len, &u8))
            st = MSG_ACK_BAD_LENGTH;
        else
            st = set_param(a, SET_CYCLE_ID, u8.value);
        break;
    case MSG_TELEM_RATE: {
        msg_telem_rate_t r;
        if (!msg_unpack_telem_rate(f->payload, f->len, &r))
            st = MSG_ACK_BAD_VALUE;
        else
            st = set_param(a, SET_TELEM_PERIOD_MS, r.period_ms);
        break;
    }
    case MSG_PARAM_GET:
        if (!msg_unpack_param(f->payload, f->len, &prm) || !settings_range(prm.param_id, 0)) {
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
            st = set_param(a, prm.param_id, prm.value);
        break;
    case MSG_PARAM_SAVE:
        if (!idle(a))
            st = MSG_ACK_BAD_STATE;
        else
            app_save_settings(a);
        break;
    case MSG_PARAM_DEFAULTS:
        if (!idle(a)) {
            st = MSG_ACK_BAD_STATE;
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
            a->last_io_ms = a->now_ms;
            return; /* streamed at 100 Hz: no ACK (telemetry shows the applied values) */
        }
        break;
    }
    case MSG_HELLO:
        comms_send_info(a);
        return;
    case MSG_TEST_HANG:
        if (msg_unpack_u8(f->payload, f->len, &u8) && u8.value == 0xA5u) {
            a->hang = true;
            return;
        }
        st = MSG_ACK_BAD_VALUE;
        break;
    default:
        st = MSG_ACK_UNKNOWN;
        a->unknown_ids++;
        break;
    }
    ack(a, f->id, st);
}

void comms_poll(vcu_app_t *a)
{
    uint8_t b;
    frame_t f;
    while (hal_uart_getc(&b)) {
        frame_decoder_push(&a->rx, b);
        while (frame_decoder_poll(&a->rx, &f))
            handle(a, &f);
    }
}
