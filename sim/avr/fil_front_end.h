/* VCU board front end of the FIL run: actuator registers and pins -> plant inputs, plant sensors ->
 * ADC pins, gear-lock jumpers. */
#ifndef FIL_FRONT_END_H
#define FIL_FRONT_END_H

#include <stddef.h>
#include <sim_avr.h>
#include <sim_irq.h>

#include "sim/avr/fil_core.h"
#include "sim/hev/hev_car.h"

typedef struct {
    avr_t *avr;           /* the VCU core */
    avr_irq_t *adc[3];    /* pack voltage, pack current, dial (channels of boards/uno/pins.h) */
    avr_irq_t *jumper[3]; /* ring coupled, ring locked, sun locked */
} fil_front_end_t;

/* Finds the ADC and jumper IRQs on the VCU core. Returns 0, or -1 with a reason in err. */
int fil_front_end_init(fil_front_end_t *fe, fil_core_t *vcu, char *err, size_t err_len);
/* The plant's actuator inputs as the VCU drives them: servo pulse widths (OCR1A/OCR1B), converter
 * duty (OCR2A), starter, ignition and drive-enable pins. Sets every field but locks. */
void fil_front_end_actuators(const fil_front_end_t *fe, hev_car_inputs_t *u);
/* The sensors' pin voltages: pack voltage through the divider, the current sensor's output. */
void fil_front_end_sensors(const fil_front_end_t *fe, const hev_car_outputs_t *o);
/* Before the first plant step: pack voltage, the current sensor at 0 A, dial at 0. */
void fil_front_end_rest(const fil_front_end_t *fe, const hev_car_outputs_t *o);
/* The driver dial at a share of its travel (clamped to 0..1). */
void fil_front_end_dial(const fil_front_end_t *fe, double frac);
/* Gear-lock jumpers fitted as the locks are (also after a reset: simavr forgets external levels).
 */
void fil_front_end_jumpers(const fil_front_end_t *fe, const hev_car_locks_t *locks);

#endif
