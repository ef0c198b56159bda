/* A sample of either bench as sinks receive it: a tagged union of the two kinds of record. */
#ifndef SAMPLE_H
#define SAMPLE_H

#include "host/bench/bench_sample.h"
#include "sim/hev/hev_record.h"

typedef enum {
    SAMPLE_BENCH = 1, /* the full-scale bench (bench sim, HIL) */
    SAMPLE_HEV = 2,   /* the small car (hev sim, hev fil) */
} sample_kind_t;

typedef struct {
    sample_kind_t kind;
    union {
        bench_sample_t bench;
        hev_run_sample_t hev;
    } u;
} sample_t;

#endif
