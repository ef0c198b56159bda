/* Byte record of one VCU step (see msg_trace.h). */
#include "common/link/msg_trace.h"

#include <stddef.h>
#include <string.h>

#include "common/base/rom.h"
#include "common/link/msg_wire.h"

/* The record's integer fields after step and dt_us, in record order: offset in the record, offset
 * in vcu_inputs_t (or in vcu_outputs_t with TRACE_OUT), bytes. One loop over a table (in the AVR's
 * flash) instead of a store per byte. */
typedef struct {
    uint8_t rec, src, n;
} trace_field_t;
#define TRACE_OUT 0x80u
/* the source offsets fit the 7 bits beside TRACE_OUT */
typedef char
    trace_offsets_fit[(sizeof(vcu_inputs_t) <= 0x80u && sizeof(vcu_outputs_t) <= 0x80u) ? 1 : -1];
#define TRACE_IN_F(at, field)                                                                      \
    {                                                                                              \
        at, (uint8_t)offsetof(vcu_inputs_t, field), sizeof(((vcu_inputs_t *)0)->field)             \
    }
#define TRACE_OUT_F(at, field)                                                                     \
    {                                                                                              \
        at, (uint8_t)(TRACE_OUT | offsetof(vcu_outputs_t, field)),                                 \
            sizeof(((vcu_outputs_t *)0)->field)                                                    \
    }
static const trace_field_t trace_fields[] ROM_CONST = {
    TRACE_IN_F(8, ref_speed_mmps),
    TRACE_IN_F(12, dial_permille),
    TRACE_IN_F(14, motor_speed_rpm),
    TRACE_IN_F(16, engine_speed_rpm),
    TRACE_IN_F(18, generator_speed_rpm),
    TRACE_IN_F(20, pack_voltage_mv),
    TRACE_IN_F(24, pack_current_ma),
    TRACE_IN_F(28, run), /* a bool: 0 or 1 */
    TRACE_OUT_F(29, motor_speed_cmd_rpm),
    TRACE_OUT_F(32, throttle_permille),
    TRACE_OUT_F(34, generator_duty_permille),
    TRACE_OUT_F(36, generator_current_cmd_ma),
    TRACE_OUT_F(40, ref_speed_mmps),
    TRACE_OUT_F(44, soc_ppm),
    TRACE_OUT_F(48, engine_state),
    TRACE_OUT_F(49, strategy_phase),
    TRACE_OUT_F(50, flags),
};

void msg_trace_pack(uint8_t *r, uint32_t step, uint32_t dt_us, const vcu_inputs_t *in,
                    const vcu_outputs_t *out)
{
    wire_put_u32(r + 0, step);
    wire_put_u32(r + 4, dt_us);
    /* NOLINTNEXTLINE(bugprone-too-small-loop-variable): 17 fields, an 8-bit AVR counter */
    for (uint8_t i = 0; i < sizeof trace_fields / sizeof trace_fields[0]; i++) {
        const trace_field_t *f = &trace_fields[i];
        uint8_t at = rom_read_u8(&f->rec), src = rom_read_u8(&f->src), n = rom_read_u8(&f->n);
        const uint8_t *p = (src & TRACE_OUT) ? (const uint8_t *)out : (const uint8_t *)in;
        p += src & (uint8_t)~TRACE_OUT;
        if (n == 4) {
            uint32_t v;
            memcpy(&v, p, 4);
            wire_put_u32(r + at, v);
        } else if (n == 2) {
            uint16_t v;
            memcpy(&v, p, 2);
            wire_put_u16(r + at, v);
        } else {
            r[at] = *p;
        }
    }
    r[31] = (uint8_t)((out->engine_ignition ? 1u : 0u) | (out->starter_on ? 2u : 0u) |
                      (out->motor_enable ? 4u : 0u));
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
