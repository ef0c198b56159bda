/* The results of a sweep: DIR/results.csv (one row per recorded case) and DIR/summary.json. */
#ifndef SWEEP_TABLE_H
#define SWEEP_TABLE_H

#include <stdbool.h>
#include <stddef.h>

#include "host/sweep/sweep_cases.h"
#include "host/sweep/sweep_record.h"

typedef struct {
    size_t cases; /* in the sweep file */
    size_t ok, failed;
    size_t started; /* started, no result yet (running, or stopped mid-case) */
    size_t missing; /* no result (started ones included) */
} sweep_counts_t;

/* Counts the cases of the plan against the records. */
void sweep_table_count(const sweep_plan_t *pl, const sweep_records_t *rs, sweep_counts_t *n);

/* Writes DIR/results.csv: columns case, id, status, cycle, every varied parameter (file order),
 * every figure (first seen in case order), error; one row per case with a result, in case
 * order, so that any engine gives the same table for the same records; and DIR/summary.json:
 * the counts and, per figure, min / max / mean over the ok cases with the ids of the extremes.
 * Both through a temporary file and a rename. 0, or -1 with err. */
int sweep_table_write(const sweep_plan_t *pl, const sweep_records_t *rs, const char *dir,
                      sweep_counts_t *n, char *err, size_t err_len);

#endif
