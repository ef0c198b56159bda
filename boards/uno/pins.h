/* Arduino Uno pin map and analog scaling, pure (no avr-libc): the board HAL, the firmware and the
 * FIL harness (sim/avr) include it. */
#ifndef BOARDS_UNO_PINS_H
#define BOARDS_UNO_PINS_H

/* docs/wiring.md is this table; keep the two equal.
 *  Arduino  AVR   VCU board (I2C master, USB serial)      speed board (I2C slave)
 *  D0/D1    PD0/1 USB serial RX/TX (115200 8N1)           (serial, unused)
 *  D2       PD2   motor drive enable (high = enabled)     engine Hall (INT0, both edges)
 *  D3       PD3   -                                       generator Hall (INT1, both edges)
 *  D4       PD4   starter relay (high = crank)            -
 *  D5       PD5   jumper: ring coupling fitted (to GND)   -
 *  D6       PD6   jumper: ring gear locked (to GND)       -
 *  D7       PD7   jumper: sun gear locked (to GND)        -
 *  D8       PB0   ignition enable (low = engine kill)     motor Hall (ICP1, both edges)
 *  D9       PB1   throttle servo (OC1A, 1-2 ms @ 100 Hz)  -
 *  D10      PB2   motor drive command (OC1B, 1-2 ms)      -
 *  D11      PB3   generator DC/DC PWM (OC2A, 31.4 kHz)    -
 *  D12      PB4   test point (high during control step)   test point (high during update)
 *  D13      PB5   status LED                              status LED
 *  A0       PC0   pack voltage (divider 1:2)              -
 *  A1       PC1   pack current (ACS712-30A, 66 mV/A)      -
 *  A2       PC2   driver dial (potentiometer 0-5 V)       -
 *  A4/A5    PC4/5 I2C SDA/SCL (master, 100 kHz)           I2C SDA/SCL (slave 0x10)
 *
 * A digital pin is its port letter ('B', 'C', 'D') and bit. Unused pins are inputs with pull-up. */

/* both roles */
#define BOARD_PIN_LED_PORT 'B' /* D13 */
#define BOARD_PIN_LED_BIT 5
#define BOARD_PIN_TEST_POINT_PORT 'B' /* D12 */
#define BOARD_PIN_TEST_POINT_BIT 4

/* VCU board: outputs */
#define BOARD_PIN_DRIVE_ENABLE_PORT 'D' /* D2 */
#define BOARD_PIN_DRIVE_ENABLE_BIT 2
#define BOARD_PIN_STARTER_PORT 'D' /* D4 */
#define BOARD_PIN_STARTER_BIT 4
#define BOARD_PIN_IGNITION_PORT 'B' /* D8 */
#define BOARD_PIN_IGNITION_BIT 0
#define BOARD_PIN_THROTTLE_SERVO_PORT 'B' /* D9 = OC1A */
#define BOARD_PIN_THROTTLE_SERVO_BIT 1
#define BOARD_PIN_MOTOR_SERVO_PORT 'B' /* D10 = OC1B */
#define BOARD_PIN_MOTOR_SERVO_BIT 2
#define BOARD_PIN_GEN_PWM_PORT 'B' /* D11 = OC2A */
#define BOARD_PIN_GEN_PWM_BIT 3
/* VCU board: gear-lock jumpers (fitted = pin pulled to GND), all on port D */
#define BOARD_PIN_JUMPER_PORT 'D'
#define BOARD_PIN_JUMPER_RING_COUPLED_BIT 5 /* D5 */
#define BOARD_PIN_JUMPER_RING_LOCKED_BIT 6  /* D6 */
#define BOARD_PIN_JUMPER_SUN_LOCKED_BIT 7   /* D7 */

/* speed board: Hall inputs (the capture hardware fixes these pins) */
#define BOARD_PIN_HALL_MOTOR_PORT 'B' /* D8 = ICP1 */
#define BOARD_PIN_HALL_MOTOR_BIT 0
#define BOARD_PIN_HALL_ENGINE_PORT 'D' /* D2 = INT0 */
#define BOARD_PIN_HALL_ENGINE_BIT 2
#define BOARD_PIN_HALL_GEN_PORT 'D' /* D3 = INT1 */
#define BOARD_PIN_HALL_GEN_BIT 3

/* ---- VCU board: analog inputs (ADC channel = An) ----------------------------------------------
 */
#define BOARD_ADC_PACK_VOLTAGE 0
#define BOARD_ADC_PACK_CURRENT 1
#define BOARD_ADC_DIAL 2
#define BOARD_ADC_VREF_MV                                                                          \
    5000u /* AVcc: full scale of every channel (the dial's 5 V = full speed) */

/* Analog front ends: pin_mv <-> what the sensor measures */
#define BOARD_PACK_DIVIDER_NUM 2 /* pack_mv = pin_mv * NUM / DEN */
#define BOARD_PACK_DIVIDER_DEN 1
#define BOARD_CURRENT_ZERO_MV 2500 /* current sensor output at 0 A */
#define BOARD_CURRENT_UV_PER_MA 66 /* 66 mV/A = 66 uV/mA; output rises with charging current */

/* ---- VCU board: servo-pulse and PWM outputs
 * ------------------------------------------------------ */
#define BOARD_TIMER1_HZ                                                                            \
    2000000UL /* Timer1 at clk/8: servo pulse widths (OCR1A/B) and Hall timestamps */
#define BOARD_SERVO_THROTTLE 0            /* servo channel 0 = OC1A (D9) */
#define BOARD_SERVO_MOTOR 1               /* servo channel 1 = OC1B (D10) */
#define BOARD_THROTTLE_IDLE_US 1000u      /* throttle servo pulse at idle (0 permille) ... */
#define BOARD_THROTTLE_US_PER_PERMILLE 1u /* ... plus this per permille (2,000 us = full) */
#define BOARD_MOTOR_CMD_ZERO_US 1000u     /* motor drive command pulse for 0 rpm ... */
#define BOARD_MOTOR_CMD_RPM_PER_US 18u    /* ... plus 1 us per this many rpm ... */
#define BOARD_MOTOR_CMD_MAX_RPM 18000u    /* ... up to this (2,000 us) */
#define BOARD_GEN_PWM_TOP 255u /* converter PWM (OC2A, phase-correct): duty = OCR2A / TOP */

#endif
