/* simavr core set-up for firmware-in-the-loop: load an unmodified ELF, quiet, unpaced, symbol
 * lookup. */
#ifndef FIL_CORE_H
#define FIL_CORE_H

#include <stddef.h>
#include <stdbool.h>
#include <stdint.h>

#include <sim_avr.h>
#include <sim_elf.h>
#include <sim_irq.h>

#define FIL_F_CPU_HZ 16000000u

typedef struct {
    avr_t *avr;
    elf_firmware_t fw; /* the ELF image simavr read (its symbols may back the core's trace) */
    bool have_fw;
    char name[16];
} fil_core_t;

/* Loads path into a new ATmega328P at 16 MHz, 5 V supplies, no-op sleep (P1-P4 of the notes),
 * UART flags cleared. Returns 0, or -1 with a reason in err and nothing left allocated. */
int fil_core_load(fil_core_t *c, const char *name, const char *elf_path, char *err, size_t err_len);
/* Frees the core and the ELF image; a second call, or one after a failed load (which frees what
 * it had allocated), does nothing. simavr 1.6 has no counterpart of elf_read_firmware, and its
 * avr_terminate leaves the core itself and its IRQ pool allocated: all three are freed here. */
void fil_core_free(fil_core_t *c);
/* Settings simavr's reset of a core forgets (re-apply after a watchdog reset). */
void fil_core_after_reset(fil_core_t *c);
/* IRQ lookup that fails loudly (a wrong ctl returns NULL silently in simavr). */
avr_irq_t *fil_core_irq(fil_core_t *c, uint32_t ctl, int index, char *err, size_t err_len);
/* Address and size of an ELF symbol (data symbols: SRAM address without the 0x800000 offset;
 * text symbols: flash byte address). Returns 0, or -1 if absent. */
int fil_elf_symbol(const char *elf_path, const char *name, uint32_t *addr, uint32_t *size);
/* Copies n bytes of flash (text symbol) from the ELF file. Returns 0 or -1. */
int fil_elf_read_flash(const char *elf_path, uint32_t addr, uint8_t *out, uint32_t n);
/* Copies n bytes of the EEPROM image (the .eeprom section) from the ELF file, from the address
 * fil_elf_symbol() gives for an object in it. Returns 0 or -1. */
int fil_elf_read_eeprom(const char *elf_path, uint32_t sym_addr, uint8_t *out, uint32_t n);
/* Silences simavr's global logger (the ELF loader prints "Loaded N .text" otherwise). */
void fil_quiet_logs(void);

#endif
