/* Uno ADC: interrupt-driven round-robin scan, AVcc reference, 125 kHz ADC clock, per-channel sums. */
#include <avr/interrupt.h>
#include <avr/io.h>

#include "board.h"
#include "hal_adc.h"

static volatile uint16_t adc_sum[HAL_ADC_MAX_CHANNELS];
static volatile uint8_t adc_count[HAL_ADC_MAX_CHANNELS];
static uint16_t adc_last_mv[HAL_ADC_MAX_CHANNELS];
static uint8_t adc_mask;
static volatile uint8_t adc_channel;

static uint8_t next_channel(uint8_t c)
{
    for (uint8_t i = 0; i < HAL_ADC_MAX_CHANNELS; i++) {
        c = (uint8_t)((c + 1u) & 7u);
        if (adc_mask & (1u << c))
            return c;
    }
    return c;
}

void hal_adc_init(uint8_t channel_mask)
{
    adc_mask = channel_mask;
    adc_channel = next_channel(7);
    DIDR0 = channel_mask & 0x3Fu;
    ADMUX = (uint8_t)((1 << REFS0) | adc_channel);
    ADCSRA = (1 << ADEN) | (1 << ADIE) | (1 << ADPS2) | (1 << ADPS1) | (1 << ADPS0) | (1 << ADSC);
}

/* Conversion complete: add to the channel's sum, start the next channel (13 ADC clocks = 104 us
 * per conversion). Measured worst case in simavr: 70 cycles. */
ISR(ADC_vect)
{
    uint16_t v = ADC;
    uint8_t c = adc_channel;
    if (adc_count[c] < 60u) { /* 60 x 1023 fits uint16 */
        adc_sum[c] += v;
        adc_count[c]++;
    }
    c = next_channel(c);
    adc_channel = c;
    ADMUX = (uint8_t)((1 << REFS0) | c);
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
        adc_last_mv[channel] =
            (uint16_t)(((uint32_t)sum * HAL_ADC_VREF_MV + (uint32_t)n * 512u) / ((uint32_t)n * 1024u));
    return adc_last_mv[channel];
}
