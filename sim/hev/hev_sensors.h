/* Sensors the VCU boards see: current sensor (offset, noise, ADC step), pack voltage, Hall pulses.
 */
#ifndef HEV_SENSORS_H
#define HEV_SENSORS_H

#include <stdint.h>

#include <sundials/sundials_types.h>

typedef struct {
    sunrealtype current_offset_ma; /* sensor zero offset (calibrated out at rest by the VCU) */
    sunrealtype current_noise_ma;  /* uniform noise amplitude (+/-) */
    sunrealtype
        current_lsb_ma; /* ADC step of the current channel (ACS712-5A on 10 bits: 26.4 mA) */
    sunrealtype voltage_noise_mv;
    sunrealtype voltage_lsb_mv; /* ADC step of the divided pack voltage (10 V on 10 bits: 9.8 mV) */
    uint32_t seed;              /* PRNG seed (xorshift32); same seed -> same noise */
} hev_sensors_params_t;

typedef struct {
    uint32_t rng;
} hev_sensors_state_t;

void hev_sensors_init(hev_sensors_state_t *s, const hev_sensors_params_t *p);
/* Battery current (A, + = charging) as the board reads it (mA, offset + noise, quantized). */
int32_t hev_sensors_current_ma(hev_sensors_state_t *s, const hev_sensors_params_t *p,
                               sunrealtype current_a);
int32_t hev_sensors_voltage_mv(hev_sensors_state_t *s, const hev_sensors_params_t *p,
                               sunrealtype voltage_v);

#endif
