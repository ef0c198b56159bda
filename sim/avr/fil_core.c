/* simavr core set-up for firmware-in-the-loop (see fil_core.h). */
#include "sim/avr/fil_core.h"

#include <fcntl.h>
#include <gelf.h>
#include <libelf.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <avr_extint.h>
#include <sim_io.h>
#include <avr_uart.h>
#include <sim_elf.h>

static void no_sleep(avr_t *avr, avr_cycle_count_t how_long)
{
    (void)avr;
    (void)how_long;
}

static void quiet_logger(avr_t *avr, const int level, const char *fmt, va_list ap)
{
    (void)avr;
    if (level <= LOG_ERROR) {
        fprintf(stderr, "simavr: ");
        vfprintf(stderr, fmt, ap);
    }
}

void fil_quiet_logs(void)
{
    avr_global_logger_set(quiet_logger);
}

int fil_core_load(fil_core_t *c, const char *name, const char *elf_path, char *err, size_t err_len)
{
    memset(c, 0, sizeof *c); /* P9: fw zeroed before elf_read_firmware */
    snprintf(c->name, sizeof c->name, "%s", name);
    if (access(elf_path, R_OK) != 0) {
        snprintf(err, (size_t)err_len, "%s: cannot read firmware %s", name, elf_path);
        return -1;
    }
    c->have_fw = true; /* what a failed read allocated is freed too */
    if (elf_read_firmware(elf_path, &c->fw) != 0) {
        snprintf(err, (size_t)err_len, "%s: cannot read firmware %s", name, elf_path);
        fil_core_free(c);
        return -1;
    }
    c->avr = avr_make_mcu_by_name("atmega328p");
    if (!c->avr) {
        snprintf(err, (size_t)err_len, "simavr has no atmega328p");
        fil_core_free(c);
        return -1;
    }
    avr_init(c->avr);
    c->avr->frequency = FIL_F_CPU_HZ; /* P1: the ELF has no .mmcu section */
    c->avr->vcc = 5000;               /* P2 */
    c->avr->avcc = 5000;
    c->avr->aref = 5000;
    avr_load_firmware(c->avr, &c->fw);
    c->avr->sleep = no_sleep; /* P3: run as fast as possible */
    uint32_t flags = 0;       /* P4: no poll-sleep, no stdio echo */
    avr_ioctl(c->avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
    fil_core_after_reset(c);
    return 0;
}

/* What elf_read_firmware allocated (simavr 1.6 has no function for it): flash and data image,
 * EEPROM, fuse and lock sections, the symbol table. */
static void free_firmware(elf_firmware_t *fw)
{
    free(fw->flash);
    free(fw->eeprom);
    free(fw->fuse);
    free(fw->lockbits);
#if ELF_SYMBOLS
    for (uint32_t i = 0; fw->symbol && i < fw->symbolcount; i++)
        free(fw->symbol[i]);
    free(fw->symbol);
#endif
    memset(fw, 0, sizeof *fw);
}

void fil_core_after_reset(fil_core_t *c)
{
    /* simavr 1.6 polls a low INT0/INT1 pin every cycle in "strict" low-level mode (the reset
     * default ISC = 00), even with the interrupt masked: 55 % of the run time when the VCU's
     * drive-enable output PD2 is low. Edge modes (the speed board) are unaffected. */
    avr_extint_set_strict_lvl_trig(c->avr, 0, 0);
    avr_extint_set_strict_lvl_trig(c->avr, 1, 0);
}

/* The IRQs avr_terminate leaves behind (simavr 1.6 frees only the IO modules' own): the blocks
 * avr_iomem_getirq allocated for IO registers, then every IRQ still in the core's pool (those
 * built into the core: interrupt vectors, the interrupt table) for its name and notify hooks;
 * last the pool's table. avr_free_irq clears the IRQ's slot in its pool. */
static void free_core_irqs(avr_t *avr)
{
    for (int i = 0; i < MAX_IOs; i++)
        if (avr->io[i].irq) {
            avr_free_irq(avr->io[i].irq, AVR_IOMEM_IRQ_ALL + 1);
            avr->io[i].irq = NULL;
        }
    avr_irq_pool_t *pool = &avr->irq_pool;
    for (int i = 0; i < pool->count; i++) {
        avr_irq_t *irq = pool->irq[i];
        if (!irq) /* freed already (its slot is cleared) */
            continue;
        irq->flags &= (uint8_t)~IRQ_FLAG_ALLOC; /* part of a block: its name and hooks only */
        avr_free_irq(irq, 1);
    }
    free(pool->irq);
    pool->irq = NULL;
}

void fil_core_free(fil_core_t *c)
{
    if (c->avr) {
        /* avr_terminate frees the IO modules (their IRQs and hooks), flash and SRAM, but not
         * the core avr_core_allocate made, nor the IRQs outside the modules */
        avr_terminate(c->avr);
        free_core_irqs(c->avr);
        free(c->avr);
        c->avr = NULL;
    }
    if (c->have_fw) {
        free_firmware(&c->fw);
        c->have_fw = false;
    }
}

avr_irq_t *fil_core_irq(fil_core_t *c, uint32_t ctl, int index, char *err, size_t err_len)
{
    avr_irq_t *irq = avr_io_getirq(c->avr, ctl, index);
    if (!irq)
        snprintf(err, (size_t)err_len, "%s: simavr IRQ %08x/%d not found", c->name, ctl, index);
    return irq;
}

static Elf *open_elf(const char *path, int *fd)
{
    if (elf_version(EV_CURRENT) == EV_NONE)
        return NULL;
    *fd = open(path, O_RDONLY);
    if (*fd < 0)
        return NULL;
    Elf *e = elf_begin(*fd, ELF_C_READ, NULL);
    if (!e)
        close(*fd);
    return e;
}

int fil_elf_symbol(const char *elf_path, const char *name, uint32_t *addr, uint32_t *size)
{
    int fd;
    Elf *e = open_elf(elf_path, &fd);
    if (!e)
        return -1;
    int rc = -1;
    Elf_Scn *scn = NULL;
    while (rc != 0 && (scn = elf_nextscn(e, scn)) != NULL) {
        GElf_Shdr sh;
        if (!gelf_getshdr(scn, &sh) || sh.sh_type != SHT_SYMTAB)
            continue;
        Elf_Data *d = elf_getdata(scn, NULL);
        size_t n = sh.sh_entsize ? sh.sh_size / sh.sh_entsize : 0;
        for (size_t i = 0; d && i < n; i++) {
            GElf_Sym s;
            if (!gelf_getsym(d, (int)i, &s))
                continue;
            const char *nm = elf_strptr(e, sh.sh_link, s.st_name);
            if (nm && strcmp(nm, name) == 0) {
                uint32_t a = (uint32_t)s.st_value;
                *addr = a >= 0x800000u ? a - 0x800000u : a;
                if (size)
                    *size = (uint32_t)s.st_size;
                rc = 0;
                break;
            }
        }
    }
    elf_end(e);
    close(fd);
    return rc;
}

int fil_elf_read_flash(const char *elf_path, uint32_t addr, uint8_t *out, uint32_t n)
{
    int fd;
    Elf *e = open_elf(elf_path, &fd);
    if (!e)
        return -1;
    int rc = -1;
    size_t phnum = 0;
    elf_getphdrnum(e, &phnum);
    for (size_t i = 0; i < phnum && rc != 0; i++) {
        GElf_Phdr ph;
        if (!gelf_getphdr(e, (int)i, &ph) || ph.p_type != PT_LOAD)
            continue;
        if (ph.p_paddr <= addr && addr + n <= ph.p_paddr + ph.p_filesz) {
            if (pread(fd, out, n, (off_t)(ph.p_offset + (addr - ph.p_paddr))) == (ssize_t)n)
                rc = 0;
        }
    }
    elf_end(e);
    close(fd);
    return rc;
}

int fil_elf_read_eeprom(const char *elf_path, uint32_t sym_addr, uint8_t *out, uint32_t n)
{
    /* avr-gcc links .eeprom at 0x810000; fil_elf_symbol() takes 0x800000 off every address above
     * it, and the load segment has the linked address */
    return fil_elf_read_flash(elf_path, sym_addr + 0x800000u, out, n);
}
