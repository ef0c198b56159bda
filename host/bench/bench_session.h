/* A bench session: load the files, build the bench, run the loop into the sinks, free once. */
#ifndef BENCH_SESSION_H
#define BENCH_SESSION_H

#include <signal.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "host/bench/bench_clock.h"
#include "host/bench/bench_estop.h"
#include "host/bench/bench_sample.h"
#include "host/bench/drive_if.h"
#include "host/bench/supervisor.h"
#include "host/util/json_out.h"
#include "sim/bench/bench_plant.h"

/* What a run needs of a bench other than the simulated one (the CANopen bench of
 * `hevlab bench run`): its two drives, its clock, its instruments. */
typedef struct {
    const drive_if_t *dm, *dyno;
    const bench_clock_t *clock;
    const bench_meter_t *meter; /* may be NULL */
    const bench_plant_t *plant; /* the plant behind it, for CVODE's counters; may be NULL */
    bool ring;                  /* samples leave the tick through a ring and a thread */
    /* with ring: set to the ring's drop count (the health guard reads it in the tick); or NULL */
    const uint64_t **trace_dropped;
} bench_rig_parts_t;

/* A bench provider: open() builds the parts for a run of `ticks` ticks of period_us (0, or -1
 * with a message); summary() adds its keys to summary.json, report() its lines to the report
 * (stdout, or stderr after a trip); close() frees it, once, whatever happened. */
typedef struct {
    void *ctx;
    const char *name; /* the command, in messages: "bench run" */
    int (*open)(void *ctx, const vehicle_params_t *v, const bench_plant_params_t *pp,
                uint32_t period_us, uint64_t ticks, bench_rig_parts_t *out, char *err,
                size_t err_len);
    void (*summary)(void *ctx, json_out_t *j);
    void (*report)(void *ctx, FILE *f);
    int (*finish)(void *ctx, char *err, size_t err_len); /* after the loop, before the summary:
                                                          * 0, or -1 (a capture write failed) */
    void (*close)(void *ctx);
} bench_rig_t;

typedef struct {
    const char *bench, *cycle, *out, *driver, *shaft;
    sup_mode_t mode;
    int brake;       /* -1 = the bench file's policy */
    int feedforward; /* 1 default */
    double period_ms, duration_s;
    bool json, plots;
    bool realtime; /* pace the simulated bench to the wall clock; samples leave through a ring */
    volatile sig_atomic_t *stop; /* may be NULL: set to end the run early (SIGINT) */
    const bench_rig_t *rig;      /* NULL: the simulated bench (bench sim); else this bench */
    /* --driver keys|stdin (bench run): the live input's dead-man (0: its default), whether the
     * bench runs in lockstep (the stream is then the pace), and the E-stop latch it sets */
    uint32_t deadman_ms;
    bool lockstep;
    bench_estop_t *estop;
    volatile sig_atomic_t *estop_signal; /* the signal flag the rig trips on (may be NULL) */
} bench_session_opts_t;

/* Runs `hevlab bench sim` (or, with o->rig, `bench run` on that bench) with these options:
 * DIR/trace.csv, summary.json, plots, the report on stdout. Returns the process exit status (0 ok,
 * 1 run failed, 2 bad input); one line on stderr says what failed. */
int bench_session_run(const bench_session_opts_t *o);

#endif
