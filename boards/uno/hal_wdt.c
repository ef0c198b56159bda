/* Uno watchdog: reset cause captured in .init3, watchdog off at boot, 120 ms timeout when started. */
#include <avr/io.h>
#include <avr/wdt.h>

#include "boards/hal_wdt.h"

uint8_t hal_wdt_mcusr __attribute__((section(".noinit")));

/* Runs before main (and before .data/.bss init): a watchdog reset leaves the WDT running at
 * its shortest timeout, so it must be stopped at once. */
void hal_wdt_boot(void) __attribute__((naked, used, section(".init3")));
void hal_wdt_boot(void)
{
    hal_wdt_mcusr = MCUSR;
    MCUSR = 0;
    wdt_disable();
}

uint8_t hal_reset_cause(void)
{
    return hal_wdt_mcusr & 0x0Fu;
}

void hal_wdt_start(void)
{
    wdt_enable(WDTO_120MS);
}

void hal_wdt_kick(void)
{
    wdt_reset();
}
