/* trace.csv of a bench run as a sink: one row per sample, units in the names, streamed. */
#ifndef BENCH_TRACE_SINK_H
#define BENCH_TRACE_SINK_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "host/sink/row_writer.h"
#include "host/sink/sample_sink.h"

/* Rows are written whole, at least once a second (row_writer): a killed run leaves a trace of
 * whole rows. */
typedef struct {
    FILE *f;
    row_writer_t writer;
    char path[4096];
    bool have_prev, failed;
    int err_no;
    bench_sample_t prev; /* for the interval-mean DC power */
    unsigned long rows;
} bench_trace_sink_t;

/* Creates path with its comment line and header. 0, or -1 with "path: cannot write (...)". */
int bench_trace_sink_open(bench_trace_sink_t *t, const char *path, const char *title, char *err,
                          size_t err_len);
sample_sink_t bench_trace_sink_bind(bench_trace_sink_t *t);

#endif
