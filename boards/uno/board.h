/* Arduino Uno (ATmega328P, 16 MHz): pin map with Arduino labels, capability flags, scaling. docs/wiring.md. */
#ifndef BOARD_H
#define BOARD_H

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
/* The test point (D12 = PB4) as a single sbi/cbi instruction (2 cycles), so the timed window
 * around the control step holds nothing but the step. */
#define BOARD_TEST_POINT_SET(on) ((on) ? (PORTB |= (uint8_t)(1u << 4)) : (PORTB &= (uint8_t)~(1u << 4)))
#define BOARD_HAS_GEAR_JUMPERS 1
#define BOARD_HAS_LED 1

/* Timer1 at clk/8: 2 MHz counts (0.5 us). */
#define HAL_TIMER_HZ 2000000UL
#define HAL_UART_BAUD 115200UL /* U2X, UBRR 16: 117,647 baud (+2.1 %), what the Uno's 16U2 expects */
#define HAL_ADC_VREF_MV 5000u  /* AVcc */

/* ---- pin map (both roles share the numbering; unused pins are inputs with pull-up) ----------
 *  Arduino  AVR   VCU board (I2C master, USB serial)      speed board (I2C slave)
 *  D0/D1    PD0/1 USB serial RX/TX (115200 8N1)           (serial, unused)
 *  D2       PD2   motor drive enable (high = enabled)     engine Hall (INT0, rising)
 *  D3       PD3   -                                       generator Hall (INT1, rising)
 *  D4       PD4   starter relay (high = crank)            -
 *  D5       PD5   jumper: ring coupling fitted (to GND)   -
 *  D6       PD6   jumper: ring gear locked (to GND)       -
 *  D7       PD7   jumper: sun gear locked (to GND)        -
 *  D8       PB0   ignition enable (low = engine kill)     motor Hall (ICP1, rising)
 *  D9       PB1   throttle servo (OC1A, 1-2 ms @ 100 Hz)  -
 *  D10      PB2   motor drive command (OC1B, 1-2 ms)      -
 *  D11      PB3   generator DC/DC PWM (OC2A, 31.4 kHz)    -
 *  D12      PB4   test point (high during control step)   test point (high during update)
 *  D13      PB5   status LED                              status LED
 *  A0       PC0   pack voltage (divider 1:2)              -
 *  A1       PC1   pack current (ACS712-30A, 66 mV/A)      -
 *  A2       PC2   driver dial (potentiometer 0-5 V)       -
 *  A4/A5    PC4/5 I2C SDA/SCL (master, 100 kHz)           I2C SDA/SCL (slave 0x10)
 */
#define BOARD_ADC_PACK_VOLTAGE 0
#define BOARD_ADC_PACK_CURRENT 1
#define BOARD_ADC_DIAL 2

/* Analog front ends (defined once here; the FIL harness uses the same numbers). */
#define BOARD_PACK_DIVIDER_NUM 2      /* pack_mv = pin_mv * NUM / DEN */
#define BOARD_PACK_DIVIDER_DEN 1
#define BOARD_CURRENT_ZERO_MV 2500    /* sensor output at 0 A */
#define BOARD_CURRENT_UV_PER_MA 66    /* 66 mV/A = 66 uV/mA; output rises with charging current */

#endif
