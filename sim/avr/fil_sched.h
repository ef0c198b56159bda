/* Two-core lock-step scheduler of the FIL run: which core runs next, the speed board's power, the
 * run clock. */
#ifndef FIL_SCHED_H
#define FIL_SCHED_H

#include <stdbool.h>

#include <sim_avr.h>

#include "sim/avr/fil_core.h"
#include "sim/avr/fil_twi_bridge.h"

typedef struct {
    avr_t *vcu, *spd;         /* the I2C master (VCU) and slave (speed board) cores */
    fil_twi_bridge_t *bridge; /* a master stalled on a TWI read waits for the slave */
    bool spd_off;             /* the speed board is without power: its time passes, nothing runs */
    bool running_seen;        /* the VCU ran its first step after START ... */
    double run0_s;            /* ... at this VCU time */
} fil_sched_t;

void fil_sched_init(fil_sched_t *s, avr_t *vcu, avr_t *spd, fil_twi_bridge_t *bridge);
/* The core to run one instruction next: the one with the lower cycle count, unless the master is
 * stalled (then the slave). NULL when that is the unpowered speed core: its clock was moved past
 * the VCU's instead (a stalled read of the VCU then times out in the bridge). */
avr_t *fil_sched_next(fil_sched_t *s);
/* VCU time since power-on, s. */
double fil_sched_s(const fil_sched_t *s);
/* VCU time since the first running step after START, s; none before it. */
double fil_sched_run_s(const fil_sched_t *s, double none);
/* Marks the first running step (the run clock starts). */
void fil_sched_mark_running(fil_sched_t *s);

#endif
