/* A delay line for frames: FIFO order, each frame due at arrival + delay + jitter draw. */
#include "host/canopen/co_delay.h"

#include <stdlib.h>
#include <string.h>

int co_delay_init(co_delay_t *d, uint32_t delay_us, uint32_t jitter_us, uint32_t seed)
{
    memset(d, 0, sizeof *d);
    d->delay_us = delay_us;
    d->jitter_us = jitter_us;
    d->rng = seed ? seed : 1u;
    if (!co_delay_on(d))
        return 0;
    d->slot = calloc(CO_DELAY_FRAMES, sizeof *d->slot);
    return d->slot ? 0 : -1;
}

void co_delay_free(co_delay_t *d)
{
    free(d->slot);
    d->slot = NULL;
}

bool co_delay_on(const co_delay_t *d)
{
    return d->delay_us > 0 || d->jitter_us > 0;
}

bool co_delay_push(co_delay_t *d, const can_frame_t *f, int64_t now_us)
{
    if (d->count == CO_DELAY_FRAMES) {
        d->overflowed++;
        return false;
    }
    int64_t due = now_us + d->delay_us;
    if (d->jitter_us) {
        d->rng = d->rng * 1664525u + 1013904223u; /* LCG (Numerical Recipes): reproducible */
        due += (int64_t)((uint64_t)(d->rng >> 8) * (d->jitter_us + 1u) >> 24);
    }
    if (due < d->last_due_us)
        due = d->last_due_us; /* never overtakes the frame before it */
    d->last_due_us = due;
    co_delay_slot_t *s = &d->slot[(d->head + d->count) % CO_DELAY_FRAMES];
    s->f = *f;
    s->due_us = due;
    d->count++;
    d->delayed++;
    return true;
}

bool co_delay_pop(co_delay_t *d, int64_t now_us, can_frame_t *out)
{
    if (d->count == 0 || d->slot[d->head].due_us > now_us)
        return false;
    *out = d->slot[d->head].f;
    d->head = (d->head + 1u) % CO_DELAY_FRAMES;
    d->count--;
    return true;
}

int64_t co_delay_next_us(const co_delay_t *d, int64_t now_us)
{
    if (d->count == 0)
        return -1;
    int64_t left = d->slot[d->head].due_us - now_us;
    return left > 0 ? left : 0;
}
