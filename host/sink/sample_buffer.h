/* A sink that keeps samples in a preallocated array (tests, the last-N window of a live view). */
#ifndef SAMPLE_BUFFER_H
#define SAMPLE_BUFFER_H

#include <stddef.h>
#include <stdint.h>

#include "host/sink/sample_sink.h"

typedef struct {
    sample_t *items;
    size_t capacity, count;
    uint64_t dropped; /* samples that found the buffer full */
} sample_buffer_t;

/* 0, or -1 (out of memory). */
int sample_buffer_init(sample_buffer_t *b, size_t capacity);
void sample_buffer_free(sample_buffer_t *b);
sample_sink_t sample_buffer_bind(sample_buffer_t *b);

#endif
