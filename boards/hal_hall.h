/* HAL seam: Hall-sensor edge capture (edge counters and last-edge timestamps per channel). */
#ifndef HAL_HALL_H
#define HAL_HALL_H

#include <stdint.h>

#define HAL_HALL_CHANNELS 3u
/* Needs hal_time_init(HAL_TIME_FREE_RUNNING): timestamps are in that timer's counts (HAL_TIMER_HZ).
 */
void hal_hall_init(void);
/* Consistent snapshot of one channel, and the current time in the same counts. */
void hal_hall_snapshot(uint8_t channel, uint16_t *count, uint32_t *last_edge, uint32_t *now);

#endif
