/* HAL seam: servo-type pulse outputs (1-2 ms) and a fast PWM output (converter). */
#ifndef HAL_PWM_H
#define HAL_PWM_H

#include <stdint.h>

#define HAL_SERVO_MIN_US 1000u
#define HAL_SERVO_MAX_US 2000u
/* Servo channels need hal_time_init(HAL_TIME_SERVO_FRAME); pulses repeat every tick. */
void hal_servo_set_us(uint8_t channel, uint16_t pulse_us); /* clamped to [MIN, MAX] */
void hal_fast_pwm_init(void);
void hal_fast_pwm_set_permille(uint16_t duty_permille); /* 0..1000 */

#endif
