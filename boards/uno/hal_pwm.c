/* Uno PWM: servo pulses on OC1A/OC1B (Timer1 servo frame), converter PWM on OC2A (Timer2, 31.4
 * kHz). */
#include <avr/io.h>

#include "boards/uno/board.h"
#include "boards/hal_pwm.h"

void hal_servo_set_us(uint8_t channel, uint16_t pulse_us)
{
    if (pulse_us < HAL_SERVO_MIN_US)
        pulse_us = HAL_SERVO_MIN_US;
    if (pulse_us > HAL_SERVO_MAX_US)
        pulse_us = HAL_SERVO_MAX_US;
    uint16_t counts = (uint16_t)(pulse_us * (uint16_t)(HAL_TIMER_HZ / 1000000UL));
    if (channel == 0) { /* OC1A (D9); channel 1 is OC1B (D10) */
        *BOARD_DDR_REG(BOARD_PIN_THROTTLE_SERVO_PORT) |= (1 << BOARD_PIN_THROTTLE_SERVO_BIT);
        OCR1A = counts; /* 16-bit write: the compiler orders high then low byte */
    } else {
        *BOARD_DDR_REG(BOARD_PIN_MOTOR_SERVO_PORT) |= (1 << BOARD_PIN_MOTOR_SERVO_BIT);
        OCR1B = counts;
    }
}

void hal_fast_pwm_init(void)
{
    *BOARD_DDR_REG(BOARD_PIN_GEN_PWM_PORT) |= (1 << BOARD_PIN_GEN_PWM_BIT);
    OCR2A = 0;
    /* phase-correct PWM, TOP 0xFF, no prescaler: 16 MHz / 510 = 31.37 kHz; OC2A non-inverting */
    TCCR2A = (1 << COM2A1) | (1 << WGM20);
    TCCR2B = (1 << CS20);
}

void hal_fast_pwm_set_permille(uint16_t duty_permille)
{
    if (duty_permille > 1000u)
        duty_permille = 1000u;
    OCR2A = (uint8_t)(((uint32_t)duty_permille * BOARD_GEN_PWM_TOP + 500u) / 1000u);
}
