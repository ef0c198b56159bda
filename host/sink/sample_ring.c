/* SPSC ring with C11-style acquire/release ordering through the GCC/Clang atomic builtins. */
#include "host/sink/sample_ring.h"

#include <stdlib.h>
#include <string.h>

int sample_ring_init(sample_ring_t *r, uint32_t capacity)
{
    memset(r, 0, sizeof *r);
    if (capacity < 2 || (capacity & (capacity - 1)))
        return -1;
    r->slots = malloc((size_t)capacity * sizeof *r->slots);
    if (!r->slots)
        return -1;
    r->mask = capacity - 1;
    return 0;
}

void sample_ring_free(sample_ring_t *r)
{
    free(r->slots);
    r->slots = NULL;
}

bool sample_ring_push(sample_ring_t *r, const sample_t *s)
{
    uint32_t head = r->head; /* only this thread writes it */
    uint32_t tail = __atomic_load_n(&r->tail, __ATOMIC_ACQUIRE);
    if (head - tail > r->mask) {
        r->dropped++;
        return false;
    }
    r->slots[head & r->mask] = *s;
    __atomic_store_n(&r->head, head + 1, __ATOMIC_RELEASE);
    return true;
}

bool sample_ring_pop(sample_ring_t *r, sample_t *out)
{
    uint32_t tail = r->tail; /* only this thread writes it */
    uint32_t head = __atomic_load_n(&r->head, __ATOMIC_ACQUIRE);
    if (head == tail)
        return false;
    *out = r->slots[tail & r->mask];
    __atomic_store_n(&r->tail, tail + 1, __ATOMIC_RELEASE);
    return true;
}

uint32_t sample_ring_count(const sample_ring_t *r)
{
    return __atomic_load_n(&r->head, __ATOMIC_ACQUIRE) -
           __atomic_load_n(&r->tail, __ATOMIC_ACQUIRE);
}
