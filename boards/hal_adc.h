/* HAL seam: interrupt-driven ADC scan of a set of channels with per-channel accumulation. */
#ifndef HAL_ADC_H
#define HAL_ADC_H

#include <stdint.h>

#define HAL_ADC_MAX_CHANNELS 8u
/* Starts scanning the channels in mask (bit n = ADCn) for ever, AVcc reference. */
void hal_adc_init(uint8_t channel_mask);
/* Mean of the conversions of channel since the previous call, in mV at the pin (0..vref_mv);
 * returns the previous mean when no conversion completed. */
uint16_t hal_adc_take_mv(uint8_t channel);

#endif
