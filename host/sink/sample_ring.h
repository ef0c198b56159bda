/* Bounded single-producer / single-consumer ring of samples (lock-free, never blocks). */
#ifndef SAMPLE_RING_H
#define SAMPLE_RING_H

#include <stdbool.h>
#include <stdint.h>

#include "host/sink/sample.h"

/* One producer thread (the tick) and one consumer thread. push() and pop() each touch only
 * their own index and read the other's with acquire ordering; slots are published with
 * release ordering, so a popped sample is always whole. */
typedef struct {
    sample_t *slots;
    uint32_t mask;    /* capacity - 1 (capacity a power of two) */
    uint32_t head;    /* next slot to write (producer) */
    uint32_t tail;    /* next slot to read (consumer) */
    uint64_t dropped; /* pushes refused because the ring was full (producer-owned) */
} sample_ring_t;

/* capacity: a power of two >= 2. 0, or -1 (bad capacity, out of memory). */
int sample_ring_init(sample_ring_t *r, uint32_t capacity);
void sample_ring_free(sample_ring_t *r);
/* Producer: copies s in; false (and dropped + 1) when full. */
bool sample_ring_push(sample_ring_t *r, const sample_t *s);
/* Consumer: copies the oldest sample out; false when empty. */
bool sample_ring_pop(sample_ring_t *r, sample_t *out);
/* Samples waiting (either side; a snapshot). */
uint32_t sample_ring_count(const sample_ring_t *r);

#endif
