/* Uno ADC: interrupt-driven round-robin scan, AVcc reference, 125 kHz ADC clock, per-channel sums.
 */
#include <avr/interrupt.h>
#include <avr/io.h>

#include "boards/uno/board.h"
#include "boards/hal_adc.h"

static volatile uint16_t adc_sum[HAL_ADC_MAX_CHANNELS];
static volatile uint8_t adc_count[HAL_ADC_MAX_CHANNELS];
static uint16_t adc_last_mv[HAL_ADC_MAX_CHANNELS];
static uint8_t adc_order[HAL_ADC_MAX_CHANNELS]; /* the scanned channels, in order */
static uint8_t adc_n;
static volatile uint8_t adc_idx;

void hal_adc_init(uint8_t channel_mask)
{
    adc_n = 0;
    uint8_t m = channel_mask; /* bit c of the mask in bit 0 at round c: no shift by a variable */
    for (uint8_t c = 0; c < HAL_ADC_MAX_CHANNELS; c++, m >>= 1)
        if (m & 1u)
            adc_order[adc_n++] = c;
    if (adc_n == 0)
        return;
    adc_idx = 0;
    DIDR0 = channel_mask & 0x3Fu;
    ADMUX = (uint8_t)((1 << REFS0) | adc_order[0]);
    ADCSRA = (1 << ADEN) | (1 << ADIE) | (1 << ADPS2) | (1 << ADPS1) | (1 << ADPS0) | (1 << ADSC);
}

/* Conversion complete: add to the channel's sum, start the next channel (13 ADC clocks = 104 us
 * per conversion). Measured worst case in simavr (entry to reti): 126 cycles. */
ISR(ADC_vect)
{
    uint16_t v = ADC;
    uint8_t i = adc_idx;
    uint8_t c = adc_order[i];
    if (adc_count[c] < 60u) { /* 60 x 1023 fits uint16 */
        adc_sum[c] += v;
        adc_count[c]++;
    }
    if (++i >= adc_n)
        i = 0;
    adc_idx = i;
    ADMUX = (uint8_t)((1 << REFS0) | adc_order[i]);
    ADCSRA |= (1 << ADSC);
}

uint16_t hal_adc_take_mv(uint8_t channel)
{
    channel &= 7u;
    uint16_t sum;
    uint8_t n;
    uint8_t sreg = SREG;
    cli();
    sum = adc_sum[channel];
    n = adc_count[channel];
    adc_sum[channel] = 0;
    adc_count[channel] = 0;
    SREG = sreg;
    if (n > 0)
        adc_last_mv[channel] = (uint16_t)(((uint32_t)sum * HAL_ADC_VREF_MV + (uint32_t)n * 512u) /
                                          ((uint32_t)n * 1024u));
    return adc_last_mv[channel];
}
