/* HAL seam: time base and the 10 ms control tick (implemented per board). */
#ifndef HAL_TIME_H
#define HAL_TIME_H

#include <stdbool.h>
#include <stdint.h>

#define HAL_TICK_PERIOD_US 10000u

/* HAL_TIME_SERVO_FRAME: the tick timer also frames the servo pulses (hal_pwm servo channels);
 * otherwise it runs free for input capture (hal_hall). */
#define HAL_TIME_FREE_RUNNING 0u
#define HAL_TIME_SERVO_FRAME 1u
void hal_time_init(uint8_t mode);
/* True once per elapsed tick; *missed (may be NULL) gets the ticks lost since the last take. */
bool hal_tick_take(uint8_t *missed);
uint32_t hal_time_ms(void);
/* Timer counts since the last tick (HAL_TIMER_HZ), to time code inside the 10 ms period. */
uint16_t hal_tick_phase_counts(void);
/* Sleeps until the next interrupt (idle mode: timers, UART, TWI, ADC keep running). */
void hal_idle(void);

#endif
