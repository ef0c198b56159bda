/* Uno digital outputs (LED D13, test point D12, starter D4, ignition D8, drive enable D2) and gear jumpers (D5-D7). */
#include <avr/io.h>

#include "boards/uno/board.h"
#include "boards/hal_gpio.h"

typedef struct {
    volatile uint8_t *port;
    volatile uint8_t *ddr;
    uint8_t bit;
} pin_t;

static const pin_t outs[HAL_OUT_COUNT] = {
    [HAL_OUT_LED] = {&PORTB, &DDRB, PB5},
    [HAL_OUT_TEST_POINT] = {&PORTB, &DDRB, PB4},
    [HAL_OUT_STARTER] = {&PORTD, &DDRD, PD4},
    [HAL_OUT_IGNITION] = {&PORTB, &DDRB, PB0},
    [HAL_OUT_DRIVE_ENABLE] = {&PORTD, &DDRD, PD2},
};
static const uint8_t in_bits[HAL_IN_COUNT] = {PD5, PD6, PD7};

void hal_gpio_init(void)
{
    /* LED and test point always; starter and ignition are configured on first use, so the
     * speed board (Hall input on PB0) never drives them */
    DDRB |= (1 << PB5) | (1 << PB4);
    PORTB &= (uint8_t)~((1 << PB5) | (1 << PB4));
    DDRD &= (uint8_t)~((1 << PD5) | (1 << PD6) | (1 << PD7));
    PORTD |= (1 << PD5) | (1 << PD6) | (1 << PD7); /* pull-ups: fitted jumper reads low */
}

void hal_out_set(hal_out_t o, bool on)
{
    const pin_t *p = &outs[o];
    if (on)
        *p->port |= (uint8_t)(1u << p->bit);
    else
        *p->port &= (uint8_t)~(1u << p->bit);
    *p->ddr |= (uint8_t)(1u << p->bit);
}

void hal_out_toggle(hal_out_t o)
{
    const pin_t *p = &outs[o];
    *p->port ^= (uint8_t)(1u << p->bit);
}

bool hal_in_get(hal_in_t i)
{
    return (PIND & (1u << in_bits[i])) == 0;
}
