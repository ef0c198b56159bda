/* Samples into a preallocated array; full means dropped and counted. */
#include "host/sink/sample_buffer.h"

#include <stdlib.h>
#include <string.h>

int sample_buffer_init(sample_buffer_t *b, size_t capacity)
{
    memset(b, 0, sizeof *b);
    b->items = calloc(capacity ? capacity : 1, sizeof *b->items);
    b->capacity = capacity;
    return b->items ? 0 : -1;
}

void sample_buffer_free(sample_buffer_t *b)
{
    free(b->items);
    b->items = NULL;
}

static int buffer_put(void *ctx, const sample_t *s)
{
    sample_buffer_t *b = ctx;
    if (b->count == b->capacity) {
        b->dropped++;
        return 0;
    }
    b->items[b->count++] = *s;
    return 0;
}

sample_sink_t sample_buffer_bind(sample_buffer_t *b)
{
    return (sample_sink_t){.ctx = b, .name = "buffer", .put = buffer_put, .close = NULL};
}
