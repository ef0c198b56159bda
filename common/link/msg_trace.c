/* Byte record of one VCU step (see msg_trace.h). */
#include "common/link/msg_trace.h"

#include "common/link/msg_wire.h"

void msg_trace_pack(uint8_t *r, uint32_t step, uint32_t dt_us, const vcu_inputs_t *in,
                    const vcu_outputs_t *out)
{
    wire_put_u32(r + 0, step);
    wire_put_u32(r + 4, dt_us);
    wire_put_i32(r + 8, in->ref_speed_mmps);
    wire_put_u16(r + 12, in->dial_permille);
    wire_put_u16(r + 14, in->motor_speed_rpm);
    wire_put_u16(r + 16, in->engine_speed_rpm);
    wire_put_u16(r + 18, in->generator_speed_rpm);
    wire_put_i32(r + 20, in->pack_voltage_mv);
    wire_put_i32(r + 24, in->pack_current_ma);
    r[28] = in->run ? 1u : 0u;
    wire_put_u16(r + 29, out->motor_speed_cmd_rpm);
    r[31] = (uint8_t)((out->engine_ignition ? 1u : 0u) | (out->starter_on ? 2u : 0u) |
                      (out->motor_enable ? 4u : 0u));
    wire_put_u16(r + 32, out->throttle_permille);
    wire_put_u16(r + 34, out->generator_duty_permille);
    wire_put_i32(r + 36, out->generator_current_cmd_ma);
    wire_put_i32(r + 40, out->ref_speed_mmps);
    wire_put_i32(r + 44, out->soc_ppm);
    r[48] = out->engine_state;
    r[49] = out->strategy_phase;
    wire_put_u16(r + 50, out->flags);
}

void msg_trace_unpack(const uint8_t *r, uint32_t *step, uint32_t *dt_us, vcu_inputs_t *in,
                      vcu_outputs_t *out)
{
    *step = wire_get_u32(r + 0);
    *dt_us = wire_get_u32(r + 4);
    in->ref_speed_mmps = wire_get_i32(r + 8);
    in->dial_permille = wire_get_u16(r + 12);
    in->motor_speed_rpm = wire_get_u16(r + 14);
    in->engine_speed_rpm = wire_get_u16(r + 16);
    in->generator_speed_rpm = wire_get_u16(r + 18);
    in->pack_voltage_mv = wire_get_i32(r + 20);
    in->pack_current_ma = wire_get_i32(r + 24);
    in->run = r[28] != 0;
    out->motor_speed_cmd_rpm = wire_get_u16(r + 29);
    out->engine_ignition = (r[31] & 1u) != 0;
    out->starter_on = (r[31] & 2u) != 0;
    out->motor_enable = (r[31] & 4u) != 0;
    out->throttle_permille = wire_get_u16(r + 32);
    out->generator_duty_permille = wire_get_u16(r + 34);
    out->generator_current_cmd_ma = wire_get_i32(r + 36);
    out->ref_speed_mmps = wire_get_i32(r + 40);
    out->soc_ppm = wire_get_i32(r + 44);
    out->engine_state = r[48];
    out->strategy_phase = r[49];
    out->flags = wire_get_u16(r + 50);
}
