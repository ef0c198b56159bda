/* HAL seam: watchdog and reset cause. */
#ifndef HAL_WDT_H
#define HAL_WDT_H

#include <stdint.h>

#define HAL_RESET_POWER_ON 0x01u
#define HAL_RESET_EXTERNAL 0x02u
#define HAL_RESET_BROWN_OUT 0x04u
#define HAL_RESET_WATCHDOG 0x08u
/* Reset cause flags captured at boot (before main). HAL_RESET_WATCHDOG is reliable behind a
 * bootloader that clears the reset flags (the Uno's optiboot): the board marks a watchdog
 * time-out itself; the other flags then read 0 (docs/firmware.md). */
uint8_t hal_reset_cause(void);
void hal_wdt_start(void); /* about 120 ms timeout (plus 16 ms from the time-out to the reset) */
void hal_wdt_kick(void);

#endif
