/* Conformance replay of the FIL run: the host build of vcu_step() replayed on every AVR step
 * record, required bit-exact. */
#ifndef FIL_CONFORM_H
#define FIL_CONFORM_H

#include <stddef.h>
#include <stdbool.h>
#include <stdint.h>

#include "sim/avr/fil_config.h"
#include "common/hev/settings.h"
#include "common/hev/vcu.h"
#include "common/vehicle/cycle_code.h"
#include "common/vehicle/drive_cycle.h"

typedef struct {
    /* what the firmware runs on: the cycle table read back from its ELF (or the one the run
     * writes into its EEPROM), the coefficients of its settings */
    drive_cycle_t cycle; /* the scaled cycle (float, for the trace's cycle speed and the dial) */
    vcu_ref_table_t ref_table; /* the integer table the step reads, derived as the firmware does */
    uint8_t *cycle_code;       /* the table's bytes (common/vehicle/cycle_code) */
    cycle_code_t cycle_cursor; /* the step's reads decode them as the firmware's do */
    uint16_t *cycle_raw;       /* every sample decoded (0.1 mph), for the float cycle */
    uint32_t cycle_at;         /* the image's EEPROM address (the ELF's fw_nv_cycle_at) */
    vcu_coef_t coef;           /* settings_to_vcu_coef() */
    uint32_t trace_addr;       /* SRAM address of the firmware's step record (fw_trace) */
    /* the replay */
    vcu_state_t host;
    bool host_init;
} fil_conform_t;

/* The EEPROM of the ATmega328P */
#define FIL_EEPROM_BYTES 1024u
/* Reads the cycle table (cycle_image: an image of common/vehicle/cycle_image.h instead of the
 * ELF's; NULL: the ELF's) and fw_trace's address from the VCU's ELF and compiles the settings.
 * Returns 0, or -1 with a reason in err. */
int fil_conform_load(fil_conform_t *c, const char *vcu_elf, const settings_t *settings,
                     const uint8_t *cycle_image, size_t cycle_image_bytes, char *err,
                     size_t err_len);
/* Replays step (the AVR's inputs and outputs of its record) and counts the result into the
 * summary's conf_* fields. The replay starts at step 1 from the same settings and measured pack
 * voltage. */
void fil_conform_step(fil_conform_t *c, const settings_t *settings, uint32_t step, uint32_t dt_us,
                      const vcu_inputs_t *in, const vcu_outputs_t *avr_out, fil_summary_t *s);
void fil_conform_free(fil_conform_t *c);

#endif
