/* The watchdog mark through a bootloader that clears MCUSR (as optiboot does): the VCU image in
 * simavr, hung by TEST_HANG. */
/* usage: wdt_behind_bootloader VCU.ELF VECTOR6_ADDR CAUSE_ADDR [clear]
 *   VECTOR6_ADDR: byte address of __vector_6 (WDT_vect); CAUSE_ADDR: SRAM address of hal_wdt_mcusr
 *   (both from avr-nm). With "clear", MCUSR is zeroed at every reset before the image's boot code
 *   runs, as optiboot does. Prints one line per reset and "cause 0xNN" at the end; exit 0 when the
 *   run went as planned (the WDT ISR ran before the reset). tests/cli/boards_wdt.sh runs it. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim_avr.h"
#include "sim_elf.h"
#include "avr_uart.h"

#include "common/link/frame.h"
#include "common/link/msg_serial.h"

#define MCUSR_ADDR 0x54
#define F_HZ 16000000UL

static void quiet(avr_t *avr, const int level, const char *fmt, va_list ap)
{
    (void)avr, (void)level, (void)fmt, (void)ap;
}

static void no_sleep(avr_t *avr, avr_cycle_count_t how_long)
{
    (void)avr, (void)how_long;
}

int main(int argc, char **argv)
{
    if (argc < 4)
        return fprintf(stderr, "usage: %s VCU.ELF VECTOR6_ADDR CAUSE_ADDR [clear]\n", argv[0]), 2;
    unsigned long vec = strtoul(argv[2], NULL, 0), cause_addr = strtoul(argv[3], NULL, 0);
    int clear = argc > 4 && !strcmp(argv[4], "clear");
    if (vec == 0 || vec >= 0x8000 || cause_addr < 0x100 || cause_addr >= 0x900)
        return fprintf(stderr,
                       "%s: VECTOR6_ADDR is a flash byte address, CAUSE_ADDR an SRAM address "
                       "(0x100..0x8ff)\n",
                       argv[0]),
               2;
    avr_global_logger_set(quiet);
    elf_firmware_t fw;
    memset(&fw, 0, sizeof fw);
    if (elf_read_firmware(argv[1], &fw) != 0)
        return fprintf(stderr, "cannot read %s\n", argv[1]), 2;
    avr_t *avr = avr_make_mcu_by_name("atmega328p");
    if (!avr)
        return 2;
    avr_init(avr);
    avr->frequency = F_HZ;
    avr->vcc = avr->avcc = avr->aref = 5000;
    avr_load_firmware(avr, &fw);
    avr->sleep = no_sleep;
    uint32_t flags = 0;
    avr_ioctl(avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
    avr_irq_t *rx = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
    if (!rx)
        return fprintf(stderr, "no UART IRQ\n"), 2;
    const avr_cycle_count_t hang_at = F_HZ / 2, end = F_HZ * 3 / 2;
    int hung = 0, isr_seen = 0, resets = 0;
    avr_cycle_count_t isr_cycle = 0;
    uint16_t last_pc = 0;
    while (avr->cycle < end) {
        if (!hung && avr->cycle >= hang_at) {
            uint8_t buf[FRAME_MAX_BYTES], p[1] = {0xA5};
            size_t n = frame_encode(buf, sizeof buf, MSG_TEST_HANG, 0, p, 1);
            for (size_t i = 0; i < n; i++)
                avr_raise_irq(rx, buf[i]);
            hung = 1;
        }
        int st = avr_run(avr);
        if (st == cpu_Done || st == cpu_Crashed)
            return fprintf(stderr, "the core stopped (%d)\n", st), 1;
        if (avr->pc == vec && !isr_seen && hung) {
            isr_seen = 1;
            isr_cycle = avr->cycle;
            printf("WDT_vect at %.1f ms after the hang\n",
                   (double)(avr->cycle - hang_at) * 1e3 / F_HZ);
        }
        if (avr->pc == 0 && last_pc != 0) { /* a reset: the bootloader would run here */
            resets++;
            printf("reset at %.1f ms after the hang (%.1f ms after WDT_vect), MCUSR 0x%02x%s\n",
                   (double)(avr->cycle - hang_at) * 1e3 / F_HZ,
                   isr_seen ? (double)(avr->cycle - isr_cycle) * 1e3 / F_HZ : -1.0,
                   avr->data[MCUSR_ADDR], clear ? ", cleared (bootloader)" : "");
            if (clear)
                avr->data[MCUSR_ADDR] = 0;
        }
        last_pc = (uint16_t)avr->pc;
    }
    printf("cause 0x%02x\n", avr->data[cause_addr]);
    avr_terminate(avr);
    return isr_seen && resets == 1 ? 0 : 1;
}
