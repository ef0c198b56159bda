/* Two-core lock-step scheduler (see fil_sched.h): the lower cycle count runs, TWI stalls and
 * power-off honoured. */
#include "sim/avr/fil_sched.h"

#include <stddef.h>

#define SPD_OFF_STEP_CYCLES 160u /* 10 us: how far an unpowered speed core's clock jumps ahead */

void fil_sched_init(fil_sched_t *s, avr_t *vcu, avr_t *spd, fil_twi_bridge_t *bridge)
{
    s->vcu = vcu;
    s->spd = spd;
    s->bridge = bridge;
    s->spd_off = false;
    s->running_seen = false;
    s->run0_s = 0.0;
}

avr_t *fil_sched_next(fil_sched_t *s)
{
    avr_t *a = s->vcu, *b = s->spd;
    bool stalled = fil_twi_bridge_master_stalled(s->bridge);
    avr_t *next = (!stalled && a->cycle <= b->cycle) ? a : b;
    if (next == b && s->spd_off) {
        b->cycle = (a->cycle > b->cycle ? a->cycle : b->cycle) + SPD_OFF_STEP_CYCLES;
        return NULL;
    }
    return next;
}

double fil_sched_s(const fil_sched_t *s)
{
    return (double)s->vcu->cycle / FIL_F_CPU_HZ;
}

double fil_sched_run_s(const fil_sched_t *s, double none)
{
    return s->running_seen ? fil_sched_s(s) - s->run0_s : none;
}

void fil_sched_mark_running(fil_sched_t *s)
{
    if (!s->running_seen) {
        s->running_seen = true;
        s->run0_s = fil_sched_s(s);
    }
}
