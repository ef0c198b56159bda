/* Uno Hall capture, both edges: motor on ICP1 (exact Timer1 capture), engine on INT0, generator on
 * INT1 (TCNT1 read). */
#include <avr/interrupt.h>
#include <avr/io.h>

#include "boards/uno/board.h"
#include "boards/hal_hall.h"

/* hal_time.c, free-running mode */
extern volatile uint16_t hal_time_overflows;
extern volatile uint8_t hal_time_tick_pending;
extern volatile uint32_t hal_time_ticks;

/* The 10 ms tick of hal_time.c's free-running mode (the mode the Hall capture needs, so the handler
 * is here: an image without the capture, the VCU, does not carry it): OCR1A advances by 20,000
 * counts. Measured worst case in simavr: 76 cycles. */
ISR(TIMER1_COMPA_vect)
{
    OCR1A += BOARD_TICK_COUNTS;
    hal_time_ticks++;
    if (hal_time_tick_pending < 255u)
        hal_time_tick_pending++;
}

static volatile uint16_t hall_count[HAL_HALL_CHANNELS];
static volatile uint32_t hall_last[HAL_HALL_CHANNELS];

/* 32-bit timestamp from a 16-bit Timer1 value taken inside an ISR (interrupts off). */
static uint32_t extend(uint16_t t16)
{
    uint16_t ovf = hal_time_overflows;
    if ((TIFR1 & (1 << TOV1)) && t16 < 0x8000u)
        ovf++; /* the overflow happened before t16 was latched but is not yet counted */
    return ((uint32_t)ovf << 16) | t16;
}

#if BOARD_PIN_HALL_ENGINE_PORT != BOARD_PIN_HALL_GEN_PORT
#error "engine and generator Hall inputs are set up together"
#endif

void hal_hall_init(void)
{
    /* inputs with pull-up (open-collector sensors); ICP1, INT0 and INT1 are these pins */
    *BOARD_DDR_REG(BOARD_PIN_HALL_MOTOR_PORT) &= (uint8_t) ~(1 << BOARD_PIN_HALL_MOTOR_BIT);
    *BOARD_DDR_REG(BOARD_PIN_HALL_ENGINE_PORT) &=
        (uint8_t) ~((1 << BOARD_PIN_HALL_ENGINE_BIT) | (1 << BOARD_PIN_HALL_GEN_BIT));
    *BOARD_PORT_REG(BOARD_PIN_HALL_MOTOR_PORT) |= (1 << BOARD_PIN_HALL_MOTOR_BIT);
    *BOARD_PORT_REG(BOARD_PIN_HALL_ENGINE_PORT) |=
        (1 << BOARD_PIN_HALL_ENGINE_BIT) | (1 << BOARD_PIN_HALL_GEN_BIT);
    TCCR1B |= (1 << ICNC1) | (1 << ICES1); /* noise canceller, rising edge first */
    TIFR1 = (1 << ICF1);
    TIMSK1 |= (1 << ICIE1);
    EICRA = (1 << ISC00) | (1 << ISC10); /* any logical change: both edges */
    EIFR = (1 << INTF0) | (1 << INTF1);
    EIMSK = (1 << INT0) | (1 << INT1);
}

#define HALL_MIN_EDGE_COUNTS                                                                       \
    20u /* 10 us: closer edges are noise or the flag an ICES1 change may set */

/* Motor Hall edge (input capture), then the other edge is armed: both edges count (twice the
 * resolution at low speed). The datasheet's "clear ICF1 after changing ICES1" is replaced by the
 * 10 us minimum spacing: simavr 1.6 loses a pending TOV1 when TIFR1 is written (the overflow
 * count then misses wraps), see docs/firmware.md. Measured worst case in simavr: 185 cycles. */
ISR(TIMER1_CAPT_vect)
{
    uint32_t t = extend(ICR1);
    TCCR1B ^= (1 << ICES1);
    if (hall_count[0] != 0 && t - hall_last[0] < HALL_MIN_EDGE_COUNTS)
        return;
    hall_last[0] = t;
    hall_count[0]++;
}

/* Engine Hall edge (either). Measured worst case in simavr: 133 cycles. */
ISR(INT0_vect)
{
    hall_last[1] = extend(TCNT1);
    hall_count[1]++;
}

/* Generator Hall edge (either). Measured worst case in simavr: 133 cycles. */
ISR(INT1_vect)
{
    hall_last[2] = extend(TCNT1);
    hall_count[2]++;
}

void hal_hall_snapshot(uint8_t channel, uint16_t *count, uint32_t *last_edge, uint32_t *now)
{
    uint8_t sreg = SREG;
    cli();
    *count = hall_count[channel];
    *last_edge = hall_last[channel];
    *now = extend(TCNT1);
    SREG = sreg;
}
