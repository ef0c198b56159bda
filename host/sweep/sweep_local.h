/* The local engine of a sweep: N worker processes take chunks of the cases to do and record each.
 */
#ifndef SWEEP_LOCAL_H
#define SWEEP_LOCAL_H

#include <signal.h>
#include <stdbool.h>
#include <stddef.h>

#include "host/sweep/sweep_cases.h"

typedef struct {
    const sweep_plan_t *pl;
    const char *dir;    /* the sweep's output directory */
    const size_t *todo; /* case indices to run */
    size_t todo_count;
    int jobs;           /* worker processes (>= 1) */
    const char *writer; /* record files DIR/parts/WRITER-wK.tsv: "local-PID", "slurm-J-T" */
    bool progress;      /* a progress bar on stderr when it is a terminal */
    volatile sig_atomic_t *stop; /* may be NULL: set (SIGINT) to stop the workers */
} sweep_local_opts_t;

typedef struct {
    size_t done, failed; /* recorded by this run (failed is part of done) */
    bool stopped;        /* *stop was set, or a worker kept dying */
} sweep_local_result_t;

/* Forks the workers (each opens its own runner and record file), hands out chunks through a
 * shared counter (one case at a time for long cases, up to 256 road cases), waits, respawns a
 * worker that died of a signal (its unfinished cases stay missing for a resume). 0, or -1 with
 * err when nothing could start. */
int sweep_local_run(const sweep_local_opts_t *o, sweep_local_result_t *out, char *err,
                    size_t err_len);

#endif
