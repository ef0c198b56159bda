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
#include "common/vehicle/cycle_image.h"

/* Sample index in 0.1 mph through the cursor (as firmware/vcu/cycle_nv.c). */
static uint16_t read_code_raw(void *ctx, uint32_t index)
{
    return cycle_code_sample((cycle_code_t *)ctx, (uint16_t)index);
}

static float read_decoded(const void *ctx, uint32_t index)
{
    return (float)((const uint16_t *)ctx)[index] * (float)CYCLE_IMAGE_MPS_PER_RAW; /* 0.1 mph */
}

/* The drive cycle the VCU runs: image (bytes of common/vehicle/cycle_image.h, which the harness
 * writes into the EEPROM), or when image is NULL the one in vcu.elf's .eeprom section (fw_nv_image,
 * which an ISP programmer or simavr's loader puts in the EEPROM). Either sits at fw_nv_cycle_at. */
static int load_cycle(fil_conform_t *c, const char *elf, const uint8_t *image, size_t image_bytes,
                      char *err, size_t err_len)
{
    uint32_t addr, size, at;
    if (fil_elf_symbol(elf, "fw_nv_image", &addr, &size) != 0 ||
        fil_elf_symbol(elf, "fw_nv_cycle_at", &at, NULL) != 0 ||
        at + CYCLE_IMAGE_HEADER_BYTES > size || at >= FIL_EEPROM_BYTES) {
        snprintf(err, (size_t)err_len,
                 "vcu.elf: no drive-cycle image (fw_nv_image, fw_nv_cycle_at)");
        return -1;
    }
    c->cycle_at = at;
    uint8_t *elf_img = NULL; /* the ELF's image, read only when none is given */
    if (!image) {
        image_bytes = size - at;
        elf_img = malloc(size);
        if (!elf_img || fil_elf_read_eeprom(elf, addr, elf_img, size) != 0) {
            free(elf_img);
            snprintf(err, (size_t)err_len, "vcu.elf: cannot read the .eeprom section");
            return -1;
        }
        image = elf_img + at;
    } else if (image_bytes < CYCLE_IMAGE_HEADER_BYTES || image_bytes > FIL_EEPROM_BYTES - at) {
        snprintf(err, (size_t)err_len,
                 "the drive-cycle image (%zu B) is no header or does not fit the EEPROM",
                 image_bytes);
        return -1;
    }
    cycle_image_header_t h;
    const uint8_t *code = image + CYCLE_IMAGE_HEADER_BYTES;
    if (cycle_image_header_read(image, image_bytes, &h) != CORE_OK ||
        cycle_image_crc(image, code, h.code_bytes) != h.crc) {
        snprintf(err, (size_t)err_len, "%s: the drive-cycle image is not whole",
                 elf_img ? "vcu.elf" : "--cycle");
        free(elf_img);
        return -1;
    }
    uint16_t n = h.samples;
    /* zero bytes past the end: a corrupt table cannot read beyond the buffer (15 bits a sample) */
    c->cycle_code = calloc(1, CYCLE_CODE_MAX_BYTES(n));
    c->cycle_raw = calloc(n, sizeof *c->cycle_raw);
    if (!c->cycle_code || !c->cycle_raw) {
        free(elf_img);
        snprintf(err, (size_t)err_len, "vcu.elf: out of memory for the cycle table");
        return -1;
    }
    memcpy(c->cycle_code, code, h.code_bytes);
    free(elf_img);
    cycle_code_init(&c->cycle_cursor, c->cycle_code, n);
    for (uint16_t i = 0; i < n; i++) {
        c->cycle_raw[i] = cycle_code_sample(&c->cycle_cursor, i);
        if (c->cycle_raw[i] > CYCLE_CODE_VALUE_MAX) {
            snprintf(err, (size_t)err_len, "vcu.elf: drive-cycle image: sample %u decodes to %d",
                     (unsigned)i, (int16_t)c->cycle_raw[i]);
            return -1;
        }
    }
    if (drive_cycle_init_reader(&c->cycle, read_decoded, c->cycle_raw, n, 1.0f) != CORE_OK ||
        drive_cycle_scale_to_max(&c->cycle, 10.0f * 0.44704f) != CORE_OK) {
        snprintf(err, (size_t)err_len, "vcu.elf: bad cycle table");
        return -1;
    }
    /* the integer table the firmware's step reads, derived by the same integer operations */
    if (vcu_ref_table_init(&c->ref_table, read_code_raw, &c->cycle_cursor, n,
                           VCU_SCALED_UDDS_MAX_MMPS) != CORE_OK) {
        snprintf(err, (size_t)err_len, "vcu.elf: bad cycle table");
        return -1;
    }
    /* the firmware scales by the maximum in the image's header, not by reading every sample: it
     * must be theirs */
    uint16_t max_raw = 0;
    for (uint16_t i = 0; i < n; i++)
        max_raw = c->cycle_raw[i] > max_raw ? c->cycle_raw[i] : max_raw;
    if (h.max_raw != max_raw) {
        snprintf(err, (size_t)err_len,
                 "vcu.elf: the cycle image's maximum is %u, the largest of the %u samples is %u",
                 (unsigned)h.max_raw, (unsigned)n, (unsigned)max_raw);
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

int fil_conform_load(fil_conform_t *c, const char *vcu_elf, const settings_t *settings,
                     const uint8_t *cycle_image, size_t cycle_image_bytes, char *err,
                     size_t err_len)
{
    if (load_cycle(c, vcu_elf, cycle_image, cycle_image_bytes, err, err_len) != 0)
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
    free(c->cycle_code);
    free(c->cycle_raw);
    c->cycle_code = NULL;
    c->cycle_raw = NULL;
}
