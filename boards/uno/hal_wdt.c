/* Uno watchdog: interrupt-then-reset mode leaves a mark in .noinit, so a watchdog reset is seen
 * behind optiboot; 120 ms. */
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/wdt.h>

#include "boards/hal_wdt.h"

/* optiboot (the Uno's bootloader) reads and clears MCUSR before it starts the application, so
 * MCUSR alone never shows a watchdog reset on a real Uno. The watchdog runs in interrupt-then-
 * reset mode: its first time-out runs WDT_vect, which leaves HAL_WDT_MARK in .noinit (kept by a
 * reset, not cleared at boot) and resets at once; the boot code below reads and clears it. This
 * works behind any bootloader (optiboot's r2 hand-over of MCUSR exists only in newer builds, not
 * in the one shipped on Unos) and without one (the FIL harness: MCUSR's WDRF as well). */
#define HAL_WDT_MARK 0xD06Bu

uint8_t hal_wdt_mcusr __attribute__((section(".noinit")));
static uint16_t hal_wdt_mark __attribute__((section(".noinit")));

/* Runs before main (and before .data/.bss init): a watchdog reset leaves the WDT running at
 * its shortest timeout, so it must be stopped at once. A power-on leaves random SRAM: the
 * mark matches by chance once in 65,536 power-ons. */
void hal_wdt_boot(void) __attribute__((naked, used, section(".init3")));
void hal_wdt_boot(void)
{
    uint8_t cause = MCUSR;
    MCUSR = 0;
    wdt_disable();
    if (hal_wdt_mark == HAL_WDT_MARK)
        cause |= HAL_RESET_WATCHDOG;
    hal_wdt_mark = 0;
    hal_wdt_mcusr = cause;
}

/* First watchdog time-out (the main loop stopped kicking): the mark, then a reset 16 ms later
 * (the watchdog alone, no interrupt: WDIE is cleared by wdt_enable; simavr 1.6 keeps the 120 ms
 * prescaler here and resets at the next time-out, 128 ms after the mark). Never returns, so it
 * saves nothing (naked); r1 is cleared in case the time-out came in the middle of a multiplication.
 * Runs only on a failure: it costs the control step nothing. A hang with interrupts disabled
 * never runs it: the hardware then resets at the second time-out (240 ms), unmarked. */
ISR(WDT_vect, ISR_NAKED)
{
    __asm__ __volatile__("clr __zero_reg__");
    hal_wdt_mark = HAL_WDT_MARK;
    wdt_enable(WDTO_15MS);
    for (;;) {
    }
}

uint8_t hal_reset_cause(void)
{
    return hal_wdt_mcusr & 0x0Fu;
}

void hal_wdt_start(void)
{
    wdt_enable(WDTO_120MS);
    WDTCSR |= (1 << WDIE); /* interrupt then reset (WDIE needs no timed sequence) */
}

void hal_wdt_kick(void)
{
    wdt_reset();
}
