/* Hall signal source of the FIL run: three pulse trains into the speed core's capture pins, edges
 * exactly timed. */
#ifndef FIL_HALL_H
#define FIL_HALL_H

#include <stddef.h>
#include <stdbool.h>
#include <stdint.h>

#include <sim_avr.h>
#include <sim_irq.h>

#include "sim/avr/fil_core.h"

#define FIL_HALL_CHANNELS 3 /* motor (ICP1), engine (INT0), generator (INT1): boards/uno/pins.h */

typedef struct {
    avr_t *avr;     /* the speed core */
    avr_irq_t *pin; /* the Hall input pin's IRQ */
    char port;      /* 'B' or 'D' */
    uint8_t bit;
    uint8_t *ext;     /* the port's declared external levels (shared by the channels of a port) */
    uint8_t ext_mask; /* the Hall pins of that port */
    double hz;        /* pulse frequency now */
    double phase;     /* progress to the next edge, 0..1 (half periods) */
    avr_cycle_count_t last; /* speed-core cycle of the last update */
    bool level;
} fil_hall_ch_t;

typedef struct {
    fil_hall_ch_t ch[FIL_HALL_CHANNELS];
    uint8_t ext_b, ext_d; /* external levels of the Hall pins on ports B and D */
} fil_hall_t;

/* Finds the pins on the speed core, drives them low and starts the edge timers. Returns 0, or -1
 * with a reason in err. */
int fil_hall_init(fil_hall_t *h, fil_core_t *spd, char *err, size_t err_len);
/* The plant's pulse frequencies (motor, engine, generator), Hz: followed within 1 ms. */
void fil_hall_set_hz(fil_hall_t *h, const double hz[FIL_HALL_CHANNELS]);
/* After a reset of the speed core (which cancels its cycle timers and forgets external levels). */
void fil_hall_after_reset(fil_hall_t *h);

#endif
