/* Arduino Uno (ATmega328P, 16 MHz): capability flags, clocks and the test point; the pin map is
 * boards/uno/pins.h. docs/wiring.md. */
#ifndef BOARD_H
#define BOARD_H

#include <avr/io.h>

#include "boards/uno/pins.h"

#define BOARD_NAME "uno"
#define BOARD_F_CPU_HZ 16000000UL

/* Capabilities: code tests these, never the board name. */
#define BOARD_HAS_UART 1
#define BOARD_HAS_I2C_MASTER 1
#define BOARD_HAS_I2C_SLAVE 1
#define BOARD_HAS_ADC 1
#define BOARD_HAS_SERVO 2        /* servo channels on Timer1 (OC1A, OC1B) */
#define BOARD_HAS_FAST_PWM 1     /* Timer2 phase-correct 31.4 kHz on OC2A */
#define BOARD_HAS_HALL_CAPTURE 3 /* ICP1 + INT0 + INT1 */
#define BOARD_HAS_WATCHDOG 1
#define BOARD_HAS_EEPROM 1024
#define BOARD_HAS_TEST_POINT 1
#define BOARD_HAS_GEAR_JUMPERS 1
#define BOARD_HAS_LED 1

/* The I/O registers of a port letter of pins.h ('B', 'C', 'D'): PINx, DDRx and PORTx of
 * consecutive ports are 3 addresses apart on the ATmega328P. Constant expressions. */
#define BOARD_PIN_REG(letter) (&PINB + 3 * ((letter) - 'B'))
#define BOARD_DDR_REG(letter) (&DDRB + 3 * ((letter) - 'B'))
#define BOARD_PORT_REG(letter) (&PORTB + 3 * ((letter) - 'B'))

/* The test point (D12 = PB4) as a single sbi/cbi instruction (2 cycles), so the timed window
 * around the control step holds nothing but the step. */
#define BOARD_TEST_POINT_SET(on)                                                                   \
    ((on) ? (*BOARD_PORT_REG(BOARD_PIN_TEST_POINT_PORT) |=                                         \
             (uint8_t)(1u << BOARD_PIN_TEST_POINT_BIT))                                            \
          : (*BOARD_PORT_REG(BOARD_PIN_TEST_POINT_PORT) &=                                         \
             (uint8_t) ~(1u << BOARD_PIN_TEST_POINT_BIT)))

#define HAL_TIMER_HZ BOARD_TIMER1_HZ /* Timer1 at clk/8: 2 MHz counts (0.5 us) */
#define BOARD_TICK_COUNTS ((uint16_t)(HAL_TIMER_HZ / 100u)) /* 20,000 counts: the 10 ms tick */
#define HAL_UART_BAUD                                                                              \
    115200UL /* U2X, UBRR 16: 117,647 baud (+2.1 %), what the Uno's 16U2 expects */
#define HAL_ADC_VREF_MV BOARD_ADC_VREF_MV /* AVcc */

#endif
