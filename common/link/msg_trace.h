/* Byte record of one VCU step (inputs, dt, outputs): published by the firmware, read by the FIL
 * harness. */
#ifndef MSG_TRACE_H
#define MSG_TRACE_H

#include <stdint.h>

#include "common/hev/vcu.h"

/* Layout (little-endian integers, so AVR and host agree byte for byte):
 * 0 step u32 | 4 dt_us u32 | 8 inputs (21 B) | 29 outputs (23 B). The firmware writes it after
 * every step; the harness reads it from the simulated SRAM and replays the step on the host. */
#define MSG_TRACE_BYTES 52u

void msg_trace_pack(uint8_t *rec, uint32_t step, uint32_t dt_us, const vcu_inputs_t *in,
                    const vcu_outputs_t *out);
void msg_trace_unpack(const uint8_t *rec, uint32_t *step, uint32_t *dt_us, vcu_inputs_t *in,
                      vcu_outputs_t *out);

#endif
