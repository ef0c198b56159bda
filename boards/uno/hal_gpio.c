/* Uno digital outputs (LED D13, test point D12, starter D4, ignition D8, drive enable D2) and gear
 * jumpers (D5-D7): pins of boards/uno/pins.h. */
#include <avr/io.h>
#include <avr/pgmspace.h>

#include "boards/uno/board.h"
#include "boards/hal_gpio.h"

typedef struct {
    volatile uint8_t *port;
    volatile uint8_t *ddr;
    uint8_t mask; /* 1 << the pin's bit, in the table: no shift by a variable at run time */
} pin_t;

#define PIN(name)                                                                                  \
    {                                                                                              \
        BOARD_PORT_REG(BOARD_PIN_##name##_PORT), BOARD_DDR_REG(BOARD_PIN_##name##_PORT),           \
            (uint8_t)(1u << BOARD_PIN_##name##_BIT)                                                \
    }
/* in flash (25 B of RAM otherwise) */
static const pin_t outs[HAL_OUT_COUNT] PROGMEM = {
    [HAL_OUT_LED] = PIN(LED),
    [HAL_OUT_TEST_POINT] = PIN(TEST_POINT),
    [HAL_OUT_STARTER] = PIN(STARTER),
    [HAL_OUT_IGNITION] = PIN(IGNITION),
    [HAL_OUT_DRIVE_ENABLE] = PIN(DRIVE_ENABLE),
};
#define JUMPERS                                                                                    \
    ((1u << BOARD_PIN_JUMPER_RING_COUPLED_BIT) | (1u << BOARD_PIN_JUMPER_RING_LOCKED_BIT) |        \
     (1u << BOARD_PIN_JUMPER_SUN_LOCKED_BIT))
static const uint8_t in_bits[HAL_IN_COUNT] = {BOARD_PIN_JUMPER_RING_COUPLED_BIT,
                                              BOARD_PIN_JUMPER_RING_LOCKED_BIT,
                                              BOARD_PIN_JUMPER_SUN_LOCKED_BIT};

void hal_gpio_init(void)
{
    /* LED and test point always; starter and ignition are configured on first use, so the
     * speed board (Hall input on PB0) never drives them */
#if BOARD_PIN_LED_PORT != 'B' || BOARD_PIN_TEST_POINT_PORT != 'B'
#error "LED and test point are set up together on port B"
#endif
    DDRB |= (1 << BOARD_PIN_LED_BIT) | (1 << BOARD_PIN_TEST_POINT_BIT);
    PORTB &= (uint8_t) ~((1 << BOARD_PIN_LED_BIT) | (1 << BOARD_PIN_TEST_POINT_BIT));
    *BOARD_DDR_REG(BOARD_PIN_JUMPER_PORT) &= (uint8_t)~JUMPERS;
    *BOARD_PORT_REG(BOARD_PIN_JUMPER_PORT) |= JUMPERS; /* pull-ups: fitted jumper reads low */
}

void hal_out_set(hal_out_t o, bool on)
{
    volatile uint8_t *port = (volatile uint8_t *)pgm_read_word(&outs[o].port);
    volatile uint8_t *ddr = (volatile uint8_t *)pgm_read_word(&outs[o].ddr);
    uint8_t mask = pgm_read_byte(&outs[o].mask);
    if (on)
        *port |= mask;
    else
        *port &= (uint8_t)~mask;
    *ddr |= mask;
}

void hal_out_toggle(hal_out_t o)
{
    volatile uint8_t *port = (volatile uint8_t *)pgm_read_word(&outs[o].port);
    *port ^= pgm_read_byte(&outs[o].mask);
}

bool hal_in_get(hal_in_t i)
{
    return (*BOARD_PIN_REG(BOARD_PIN_JUMPER_PORT) & (1u << in_bits[i])) == 0;
}
