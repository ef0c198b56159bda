/* Byte record of one VCU step (see msg_trace.h). */
#include "msg_trace.h"

#include <string.h>

#include "msg_wire.h"

static void put_f(uint8_t *p, float v)
{
    uint32_t u;
    memcpy(&u, &v, 4);
    wire_put_u32(p, u);
}

static float get_f(const uint8_t *p)
{
    uint32_t u = wire_get_u32(p);
    float v;
    memcpy(&v, &u, 4);
    return v;
}

void msg_trace_pack(uint8_t *r, uint32_t step, uint32_t dt_us, const vcu_inputs_t *in,
                    const vcu_outputs_t *out)
{
    wire_put_u32(r + 0, step);
    wire_put_u32(r + 4, dt_us);
    put_f(r + 8, in->ref_speed_mps);
    put_f(r + 12, in->dial_frac);
    put_f(r + 16, in->motor_speed_rpm);
    put_f(r + 20, in->engine_speed_rpm);
    put_f(r + 24, in->generator_speed_rpm);
    wire_put_i32(r + 28, in->pack_voltage_mv);
    wire_put_i32(r + 32, in->pack_current_ma);
    r[36] = in->run ? 1u : 0u;
    put_f(r + 37, out->motor_speed_cmd_rpm);
    r[41] = (uint8_t)((out->engine_ignition ? 1u : 0u) | (out->starter_on ? 2u : 0u) |
                      (out->motor_enable ? 4u : 0u));
    r[42] = 0;
    put_f(r + 43, out->throttle_frac);
    put_f(r + 47, out->generator_duty);
    put_f(r + 51, out->generator_current_cmd_a);
    put_f(r + 55, out->ref_speed_mps);
    wire_put_i32(r + 59, out->soc_ppm);
    r[63] = out->engine_state;
    r[64] = out->strategy_phase;
    wire_put_u16(r + 65, out->flags);
}

void msg_trace_unpack(const uint8_t *r, uint32_t *step, uint32_t *dt_us, vcu_inputs_t *in,
                      vcu_outputs_t *out)
{
    *step = wire_get_u32(r + 0);
    *dt_us = wire_get_u32(r + 4);
    in->ref_speed_mps = get_f(r + 8);
    in->dial_frac = get_f(r + 12);
    in->motor_speed_rpm = get_f(r + 16);
    in->engine_speed_rpm = get_f(r + 20);
    in->generator_speed_rpm = get_f(r + 24);
    in->pack_voltage_mv = wire_get_i32(r + 28);
    in->pack_current_ma = wire_get_i32(r + 32);
    in->run = r[36] != 0;
    out->motor_speed_cmd_rpm = get_f(r + 37);
    out->engine_ignition = (r[41] & 1u) != 0;
    out->starter_on = (r[41] & 2u) != 0;
    out->motor_enable = (r[41] & 4u) != 0;
    out->throttle_frac = get_f(r + 43);
    out->generator_duty = get_f(r + 47);
    out->generator_current_cmd_a = get_f(r + 51);
    out->ref_speed_mps = get_f(r + 55);
    out->soc_ppm = wire_get_i32(r + 59);
    out->engine_state = r[63];
    out->strategy_phase = r[64];
    out->flags = wire_get_u16(r + 65);
}
