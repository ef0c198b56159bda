/* Uno time base on Timer1 (clk/8): 10 ms tick as servo frame (mode 14) or free-running with OCR1A
 * (its compare handler beside the Hall capture, boards/uno/hal_hall.c). */
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <util/atomic.h>

#include "boards/uno/board.h"
#include "boards/hal_time.h"

volatile uint8_t hal_time_tick_pending; /* ticks not yet taken (saturates at 255) */
volatile uint32_t hal_time_ticks;       /* ticks since boot */
volatile uint16_t hal_time_overflows;   /* free-running mode: Timer1 overflows (for hal_hall) */
static uint8_t time_mode;

void hal_time_init(uint8_t mode)
{
    time_mode = mode;
    TCCR1A = 0;
    TCCR1B = 0;
    TCNT1 = 0;
    if (mode == HAL_TIME_SERVO_FRAME) {
        /* fast PWM, TOP = ICR1 (mode 14), non-inverting OC1A/OC1B; period 10 ms */
        ICR1 = BOARD_TICK_COUNTS - 1u;
        OCR1A = 3000; /* 1.5 ms until the application sets its pulses */
        OCR1B = 3000;
        TCCR1A = (1 << COM1A1) | (1 << COM1B1) | (1 << WGM11);
        TCCR1B = (1 << WGM13) | (1 << WGM12) | (1 << CS11);
        TIMSK1 = (1 << TOIE1);
    } else {
        OCR1A = BOARD_TICK_COUNTS;
        TCCR1B = (1 << CS11); /* normal mode, free-running 0..0xFFFF */
        TIMSK1 = (1 << OCIE1A) | (1 << TOIE1);
    }
}

/* Timer1 overflow: the 10 ms tick in servo-frame mode, the 32-bit time extension in free-running
 * mode. Measured worst case in simavr (hev fil --isr-timing, entry to reti): 73 cycles (VCU), 52
 * (speed). */
ISR(TIMER1_OVF_vect)
{
    if (time_mode == HAL_TIME_SERVO_FRAME) {
        hal_time_ticks++;
        if (hal_time_tick_pending < 255u)
            hal_time_tick_pending++;
    } else {
        hal_time_overflows++;
    }
}

/* The free-running mode's tick (TIMER1_COMPA_vect) is in hal_hall.c: the mode exists for the Hall
 * capture, so only an image with the capture links the handler (not the VCU: servo frame). */

bool hal_tick_take(uint8_t *missed)
{
    uint8_t n;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE)
    {
        n = hal_time_tick_pending;
        hal_time_tick_pending = 0;
    }
    if (missed)
        *missed = n > 1 ? (uint8_t)(n - 1u) : 0;
    return n > 0;
}

uint32_t hal_time_ms(void)
{
    uint32_t t;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE)
    {
        t = hal_time_ticks;
    }
    return t * 10u;
}

uint16_t hal_tick_phase_counts(void)
{
    uint16_t now = TCNT1;
    if (time_mode == HAL_TIME_SERVO_FRAME)
        return now;
    return (uint16_t)(now - (uint16_t)(OCR1A - BOARD_TICK_COUNTS));
}

void hal_idle(void)
{
    set_sleep_mode(SLEEP_MODE_IDLE);
    cli();
    if (hal_time_tick_pending == 0) {
        sleep_enable();
        sei();
        sleep_cpu();
        sleep_disable();
    }
    sei();
}
