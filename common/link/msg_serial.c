/* PC <-> VCU serial messages v1: explicit little-endian pack/unpack with length and range checks.
 */
#include "common/link/msg_serial.h"

#include <string.h>

#include "common/link/msg_wire.h"

uint8_t msg_pack_telemetry(uint8_t *p, const msg_telemetry_t *m)
{
    wire_put_u32(p + MSG_TELEM_AT_TIME_MS, m->time_ms);
    wire_put_u32(p + MSG_TELEM_AT_RUN_TIME_MS, m->run_time_ms);
    p[MSG_TELEM_AT_MODE] = m->mode;
    p[MSG_TELEM_AT_RUN_STATE] = m->run_state;
    p[MSG_TELEM_AT_CONFIG] = m->config;
    p[MSG_TELEM_AT_OUTPUTS] = m->outputs;
    wire_put_u16(p + MSG_TELEM_AT_FAULT_FLAGS, m->fault_flags);
    wire_put_u16(p + MSG_TELEM_AT_REF_SPEED, m->ref_speed_mmps);
    wire_put_u16(p + MSG_TELEM_AT_SPEED, m->speed_mmps);
    wire_put_u16(p + MSG_TELEM_AT_MOTOR_RPM, m->motor_rpm);
    wire_put_u16(p + MSG_TELEM_AT_ENGINE_RPM, m->engine_rpm);
    wire_put_u16(p + MSG_TELEM_AT_GENERATOR_RPM, m->generator_rpm);
    wire_put_u16(p + MSG_TELEM_AT_PACK_MV, m->pack_mv);
    wire_put_i16(p + MSG_TELEM_AT_PACK_CURRENT, m->pack_current_ma);
    wire_put_u32(p + MSG_TELEM_AT_SOC_PPM, m->soc_ppm);
    wire_put_u16(p + MSG_TELEM_AT_MOTOR_CMD, m->motor_speed_cmd_rpm);
    wire_put_u16(p + MSG_TELEM_AT_THROTTLE, m->throttle_permille);
    wire_put_u16(p + MSG_TELEM_AT_GEN_DUTY, m->gen_duty_permille);
    wire_put_u16(p + MSG_TELEM_AT_STEP_CYCLES, m->step_cycles);
    wire_put_u16(p + MSG_TELEM_AT_STEP_CYCLES_MAX, m->step_cycles_max);
    wire_put_u16(p + MSG_TELEM_AT_RX_BAD, m->rx_bad_frames);
    wire_put_u16(p + MSG_TELEM_AT_I2C_ERRORS, m->i2c_errors);
    return MSG_TELEMETRY_LEN;
}

bool msg_unpack_telemetry(const uint8_t *p, uint8_t len, msg_telemetry_t *m)
{
    if (len != MSG_TELEMETRY_LEN)
        return false;
    m->time_ms = wire_get_u32(p + MSG_TELEM_AT_TIME_MS);
    m->run_time_ms = wire_get_u32(p + MSG_TELEM_AT_RUN_TIME_MS);
    m->mode = p[MSG_TELEM_AT_MODE];
    m->run_state = p[MSG_TELEM_AT_RUN_STATE];
    m->config = p[MSG_TELEM_AT_CONFIG];
    m->outputs = p[MSG_TELEM_AT_OUTPUTS];
    m->fault_flags = wire_get_u16(p + MSG_TELEM_AT_FAULT_FLAGS);
    m->ref_speed_mmps = wire_get_u16(p + MSG_TELEM_AT_REF_SPEED);
    m->speed_mmps = wire_get_u16(p + MSG_TELEM_AT_SPEED);
    m->motor_rpm = wire_get_u16(p + MSG_TELEM_AT_MOTOR_RPM);
    m->engine_rpm = wire_get_u16(p + MSG_TELEM_AT_ENGINE_RPM);
    m->generator_rpm = wire_get_u16(p + MSG_TELEM_AT_GENERATOR_RPM);
    m->pack_mv = wire_get_u16(p + MSG_TELEM_AT_PACK_MV);
    m->pack_current_ma = wire_get_i16(p + MSG_TELEM_AT_PACK_CURRENT);
    m->soc_ppm = wire_get_u32(p + MSG_TELEM_AT_SOC_PPM);
    m->motor_speed_cmd_rpm = wire_get_u16(p + MSG_TELEM_AT_MOTOR_CMD);
    m->throttle_permille = wire_get_u16(p + MSG_TELEM_AT_THROTTLE);
    m->gen_duty_permille = wire_get_u16(p + MSG_TELEM_AT_GEN_DUTY);
    m->step_cycles = wire_get_u16(p + MSG_TELEM_AT_STEP_CYCLES);
    m->step_cycles_max = wire_get_u16(p + MSG_TELEM_AT_STEP_CYCLES_MAX);
    m->rx_bad_frames = wire_get_u16(p + MSG_TELEM_AT_RX_BAD);
    m->i2c_errors = wire_get_u16(p + MSG_TELEM_AT_I2C_ERRORS);
    return m->mode < MSG_MODE_COUNT && m->config < MSG_CONFIG_COUNT &&
           m->run_state <= MSG_RUN_DONE && m->soc_ppm <= 1000000u;
}

uint8_t msg_pack_soc_window(uint8_t *p, const msg_soc_window_t *m)
{
    wire_put_u16(p, m->soc_low_permille);
    wire_put_u16(p + 2, m->soc_high_permille);
    return MSG_SOC_WINDOW_LEN;
}

bool msg_unpack_soc_window(const uint8_t *p, uint8_t len, msg_soc_window_t *m)
{
    if (len != MSG_SOC_WINDOW_LEN)
        return false;
    m->soc_low_permille = wire_get_u16(p);
    m->soc_high_permille = wire_get_u16(p + 2);
    return m->soc_low_permille < m->soc_high_permille && m->soc_high_permille <= 1000u;
}

uint8_t msg_pack_driver_speed(uint8_t *p, const msg_driver_speed_t *m)
{
    wire_put_u16(p, m->speed_mmps);
    return MSG_DRIVER_SPEED_LEN;
}

bool msg_unpack_driver_speed(const uint8_t *p, uint8_t len, msg_driver_speed_t *m)
{
    if (len != MSG_DRIVER_SPEED_LEN)
        return false;
    m->speed_mmps = wire_get_u16(p);
    return m->speed_mmps <= 10000u;
}

uint8_t msg_pack_telem_rate(uint8_t *p, const msg_telem_rate_t *m)
{
    wire_put_u16(p, m->period_ms);
    return MSG_TELEM_RATE_LEN;
}

bool msg_unpack_telem_rate(const uint8_t *p, uint8_t len, msg_telem_rate_t *m)
{
    if (len != MSG_TELEM_RATE_LEN)
        return false;
    m->period_ms = wire_get_u16(p);
    return m->period_ms == 0 ||
           (m->period_ms >= 10u && m->period_ms % 10u == 0 && m->period_ms <= 60000u);
}

uint8_t msg_pack_param(uint8_t *p, const msg_param_t *m)
{
    p[0] = m->param_id;
    wire_put_i32(p + 1, m->value);
    return MSG_PARAM_LEN;
}

bool msg_unpack_param(const uint8_t *p, uint8_t len, msg_param_t *m)
{
    if (len != MSG_PARAM_LEN)
        return false;
    m->param_id = p[0];
    m->value = wire_get_i32(p + 1);
    return true;
}

uint8_t msg_pack_cycle_write(uint8_t *p, const msg_cycle_write_t *m)
{
    uint8_t n = m->n > MSG_CYCLE_CHUNK_MAX ? MSG_CYCLE_CHUNK_MAX : m->n;
    wire_put_u16(p, m->offset);
    memcpy(p + 2, m->data, n);
    return (uint8_t)(2u + n);
}

bool msg_unpack_cycle_write(const uint8_t *p, uint8_t len, msg_cycle_write_t *m)
{
    if (len < MSG_CYCLE_WRITE_MIN_LEN || len > 2u + MSG_CYCLE_CHUNK_MAX)
        return false;
    m->offset = wire_get_u16(p);
    m->n = (uint8_t)(len - 2u);
    memcpy(m->data, p + 2, m->n);
    return true;
}

uint8_t msg_pack_io_setpoint(uint8_t *p, const msg_io_setpoint_t *m)
{
    wire_put_u16(p, m->motor_speed_cmd_rpm);
    wire_put_u16(p + 2, m->throttle_permille);
    wire_put_u16(p + 4, m->gen_duty_permille);
    p[6] = m->flags;
    return MSG_IO_SETPOINT_LEN;
}

bool msg_unpack_io_setpoint(const uint8_t *p, uint8_t len, msg_io_setpoint_t *m)
{
    if (len != MSG_IO_SETPOINT_LEN)
        return false;
    m->motor_speed_cmd_rpm = wire_get_u16(p);
    m->throttle_permille = wire_get_u16(p + 2);
    m->gen_duty_permille = wire_get_u16(p + 4);
    m->flags = p[6];
    return m->motor_speed_cmd_rpm <= 18000u && m->throttle_permille <= 1000u &&
           m->gen_duty_permille <= 1000u &&
           (m->flags & (uint8_t) ~(MSG_IO_STARTER | MSG_IO_RUN | MSG_IO_DRIVE)) == 0;
}

uint8_t msg_pack_ack(uint8_t *p, const msg_ack_t *m)
{
    p[0] = m->acked_id;
    p[1] = (uint8_t)m->status;
    return MSG_ACK_LEN;
}

bool msg_unpack_ack(const uint8_t *p, uint8_t len, msg_ack_t *m)
{
    if (len != MSG_ACK_LEN)
        return false;
    m->acked_id = p[0];
    m->status = (int8_t)p[1];
    return true;
}

uint8_t msg_pack_info(uint8_t *p, const msg_info_t *m)
{
    p[0] = m->protocol_version;
    p[1] = m->board_role;
    p[2] = m->reset_cause;
    p[3] = m->settings_status;
    wire_put_u16(p + 4, m->fw_version);
    return MSG_INFO_LEN;
}

bool msg_unpack_info(const uint8_t *p, uint8_t len, msg_info_t *m)
{
    if (len != MSG_INFO_LEN)
        return false;
    m->protocol_version = p[0];
    m->board_role = p[1];
    m->reset_cause = p[2];
    m->settings_status = p[3];
    m->fw_version = wire_get_u16(p + 4);
    return true;
}

bool msg_unpack_u8(const uint8_t *p, uint8_t len, msg_u8_t *m)
{
    if (len != MSG_U8_LEN)
        return false;
    m->value = p[0];
    return true;
}
