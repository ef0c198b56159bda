/* Conformance replay (see fil_conform.h): the cycle table from the ELF, the host vcu_step() against
 * each AVR step record. */
#include "sim/avr/fil_conform.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim/avr/fil_core.h"
#include "common/link/msg_trace.h"
#include "common/hev/settings_vcu.h"

#define FIL_MPS_PER_DECIMPH 0.044704f /* as firmware/vcu/cycle_pgm.c */

/* Sample index in 0.1 mph: 10 bits of a 5-byte group of four (as firmware/vcu/cycle_pgm.c). */
static uint16_t read_packed_raw(const void *ctx, uint32_t index)
{
    const uint8_t *g = (const uint8_t *)ctx + (index / 4u) * 5u;
    unsigned k = index % 4u;
    return (uint16_t)(((uint16_t)g[k + 1] << 8 | g[k]) >> (2u * k)) & 0x3FFu;
}

static float read_packed(const void *ctx, uint32_t index)
{
    return (float)read_packed_raw(ctx, index) * FIL_MPS_PER_DECIMPH;
}

static int load_cycle(fil_conform_t *c, const char *elf, char *err, size_t err_len)
{
    uint32_t addr, size, n_addr;
    uint8_t nb[2];
    if (fil_elf_symbol(elf, "fw_udds_packed", &addr, &size) != 0 ||
        fil_elf_symbol(elf, "fw_udds_samples", &n_addr, NULL) != 0 ||
        fil_elf_read_flash(elf, n_addr, nb, 2) != 0) {
        snprintf(err, (size_t)err_len, "vcu.elf: no fw_udds_packed/fw_udds_samples");
        return -1;
    }
    c->cycle_packed = calloc(1, size + 2);
    if (!c->cycle_packed || fil_elf_read_flash(elf, addr, c->cycle_packed, size) != 0) {
        snprintf(err, (size_t)err_len, "vcu.elf: cannot read the cycle table");
        return -1;
    }
    uint16_t n = (uint16_t)(nb[0] | nb[1] << 8);
    if (drive_cycle_init_reader(&c->cycle, read_packed, c->cycle_packed, n, 1.0f) != CORE_OK ||
        drive_cycle_scale_to_max(&c->cycle, 10.0f * 0.44704f) != CORE_OK) {
        snprintf(err, (size_t)err_len, "vcu.elf: bad cycle table");
        return -1;
    }
    /* the integer table the firmware's step reads, derived by the same integer operations */
    if (vcu_ref_table_init(&c->ref_table, read_packed_raw, c->cycle_packed, n,
                           VCU_SCALED_UDDS_MAX_MMPS) != CORE_OK) {
        snprintf(err, (size_t)err_len, "vcu.elf: bad cycle table");
        return -1;
    }
    return 0;
}

/* The coefficients of the settings, reading the cycle tables above. */
static core_err_t compile(fil_conform_t *c, const settings_t *settings)
{
    core_err_t e = settings_to_vcu_coef(settings, &c->coef);
    c->coef.cycle = &c->cycle;
    c->coef.ref_table = &c->ref_table;
    return e;
}

int fil_conform_load(fil_conform_t *c, const char *vcu_elf, const settings_t *settings, char *err,
                     size_t err_len)
{
    if (load_cycle(c, vcu_elf, err, err_len) != 0)
        return -1;
    if (compile(c, settings) != CORE_OK) {
        snprintf(err, (size_t)err_len, "settings do not give valid VCU parameters");
        return -1;
    }
    uint32_t size;
    if (fil_elf_symbol(vcu_elf, "fw_trace", &c->trace_addr, &size) != 0 ||
        size != MSG_TRACE_BYTES) {
        snprintf(err, (size_t)err_len, "vcu.elf: no fw_trace[%u]", MSG_TRACE_BYTES);
        return -1;
    }
    return 0;
}

void fil_conform_step(fil_conform_t *c, const settings_t *settings, uint32_t step, uint32_t dt_us,
                      const vcu_inputs_t *in, const vcu_outputs_t *avr_out, fil_summary_t *s)
{
    if (step == 1 || !c->host_init) {
        compile(c, settings);
        /* SOC_0 from the rested voltage: the firmware takes its first tick's measurement too */
        vcu_init(&c->host, &c->coef, settings->value[SET_SOC_INIT_PERMILLE] * 1000,
                 in->pack_voltage_mv);
        c->host_init = true;
        if (step != 1)
            s->conf_gaps++;
    }
    vcu_outputs_t h;
    memset(&h, 0, sizeof h);
    vcu_step(&c->host, &c->coef, in, dt_us, &h);
    s->conf_steps++;
    bool discrete =
        h.motor_enable == avr_out->motor_enable && h.engine_ignition == avr_out->engine_ignition &&
        h.starter_on == avr_out->starter_on && h.engine_state == avr_out->engine_state &&
        h.strategy_phase == avr_out->strategy_phase && h.flags == avr_out->flags &&
        h.soc_ppm == avr_out->soc_ppm;
    bool exact = discrete && h.motor_speed_cmd_rpm == avr_out->motor_speed_cmd_rpm &&
                 h.throttle_permille == avr_out->throttle_permille &&
                 h.generator_duty_permille == avr_out->generator_duty_permille &&
                 h.generator_current_cmd_ma == avr_out->generator_current_cmd_ma &&
                 h.ref_speed_mmps == avr_out->ref_speed_mmps;
    if (!discrete)
        s->conf_discrete_mismatch++;
    if (exact)
        s->conf_bitexact++;
    s->conf_max_motor_rpm = fmax(
        s->conf_max_motor_rpm, fabs((double)h.motor_speed_cmd_rpm - avr_out->motor_speed_cmd_rpm));
    s->conf_max_throttle =
        fmax(s->conf_max_throttle,
             fabs(((double)h.throttle_permille - avr_out->throttle_permille) * 1e-3));
    s->conf_max_duty =
        fmax(s->conf_max_duty,
             fabs(((double)h.generator_duty_permille - avr_out->generator_duty_permille) * 1e-3));
    s->conf_max_ref_mps = fmax(s->conf_max_ref_mps,
                               fabs(((double)h.ref_speed_mmps - avr_out->ref_speed_mmps) * 1e-3));
    int32_t ds = h.soc_ppm - avr_out->soc_ppm;
    if (ds < 0)
        ds = -ds;
    if (ds > s->conf_max_soc_ppm)
        s->conf_max_soc_ppm = ds;
}

void fil_conform_free(fil_conform_t *c)
{
    free(c->cycle_packed);
    c->cycle_packed = NULL;
}
