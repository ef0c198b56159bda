/* `hevlab sweep status DIR`: done / running / failed / missing from a sweep's outputs alone. */
#ifndef SWEEP_STATUS_H
#define SWEEP_STATUS_H

#include <stdbool.h>

/* Reads DIR/sweep.ini and DIR/parts, refreshes DIR/results.csv and summary.json, prints the
 * counts (text, or one JSON object), the first failed cases with their errors, and whether a
 * local run (DIR/local.pid) or a Slurm job (DIR/slurm/jobs.txt, squeue) is still active.
 * Exit status: 0 all cases ok, 1 some failed or missing, 2 DIR is not a sweep. */
int sweep_status_run(const char *dir, bool json);

/* True when DIR/local.pid names a live process. */
bool sweep_status_local_active(const char *dir);

#endif
