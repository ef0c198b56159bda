/* trace.csv and summary.json of the small car's runs, shared by `hev sim` and `hev fil`. */
#ifndef HEV_TRACE_H
#define HEV_TRACE_H

#include <stdio.h>

#include "host/hev/hev_run.h"
#include "host/sink/row_writer.h"
#include "host/sink/sample_sink.h"
#include "host/util/json_out.h"

/* Rows are written whole, at least once a second (row_writer): a killed run leaves a trace of
 * whole rows (a 4 KiB stdio buffer cut the last one mid-number: -0.2 of -0.250). */
typedef struct {
    FILE *f;
    row_writer_t writer;
    long every; /* write every N-th 10 ms sample */
    long n;
} hev_trace_t;

/* Creates path with its header (units in the names); rows_per_s <= 100. 0, or -1 (errno set). */
int hev_trace_open(hev_trace_t *t, const char *path, double rows_per_s);
/* The row callback of hev_run / fil_run (ctx = hev_trace_t *). */
int hev_trace_row(void *ctx, const hev_run_sample_t *s);
/* Closes; 0, or -1 if a write failed. */
int hev_trace_close(hev_trace_t *t);
/* The trace as a sample sink (SAMPLE_HEV samples; close() = hev_trace_close with a message). */
sample_sink_t hev_trace_sink_bind(hev_trace_t *t);

/* The summary keys common to both runs, into an open JSON object. */
void hev_summary_fields(json_out_t *j, const char *config, const char *cycle, const char *dir,
                        const hev_run_summary_t *s);

#endif
