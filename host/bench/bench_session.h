/* A bench session: load the files, build the bench, run the loop into the sinks, free once. */
#ifndef BENCH_SESSION_H
#define BENCH_SESSION_H

#include <signal.h>
#include <stdbool.h>

#include "host/bench/supervisor.h"

typedef struct {
    const char *bench, *cycle, *out, *driver, *shaft;
    sup_mode_t mode;
    int brake;       /* -1 = the bench file's policy */
    int feedforward; /* 1 default */
    double period_ms, duration_s;
    bool json, plots;
    bool realtime;   /* pace the simulated bench to the wall clock; samples leave through a ring */
    volatile sig_atomic_t *stop; /* may be NULL: set to end the run early (SIGINT) */
} bench_session_opts_t;

/* Runs `hevlab bench sim` with these options: DIR/trace.csv, summary.json, plots, the report
 * on stdout. Returns the process exit status (0 ok, 1 run failed, 2 bad input); one line on
 * stderr says what failed. */
int bench_session_run(const bench_session_opts_t *o);

#endif
