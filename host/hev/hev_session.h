/* A small-car session: the output directory, the trace sink, the run, summary, plots, free once. */
#ifndef HEV_SESSION_H
#define HEV_SESSION_H

#include <signal.h>
#include <stdbool.h>
#include <stddef.h>

#include "host/hev/hev_run.h"
#include "host/util/json_out.h"

/* The run itself, behind a seam: the host closed loop (hev_run) or firmware in the loop
 * (fil_run). It hands every control step to on_sample and fills the summary; 0 or -1 with err. */
typedef int (*hev_runner_fn)(void *ctx, hev_run_sample_fn on_sample, void *sample_ctx,
                             hev_run_summary_t *sum, char *err, size_t err_len);

typedef struct {
    const char *tool; /* "hev sim" or "hev fil", for messages */
    const char *out, *config_name, *cycle_name, *title;
    double trace_hz; /* rows per second in trace.csv */
    bool plots, json;
    hev_runner_fn run;
    void *run_ctx;
    /* summary.json keys of the runner beside the common ones (may be NULL) */
    void (*summary_extra)(void *ctx, json_out_t *j);
    /* the one-paragraph report on stdout without --json */
    void (*print_text)(void *ctx, const hev_run_summary_t *s, const char *dir);
    void *ctx; /* of summary_extra and print_text */
    /* set (by a SIGINT/SIGTERM handler) to end the run after the current step, with the trace,
     * summary.json ("interrupted": true) and plots kept and exit status 1; NULL: no such stop
     * (and no "interrupted" key) */
    const volatile sig_atomic_t *stop;
} hev_session_t;

/* Creates DIR (and its parents) and removes an earlier run's outputs in it, so a failed run
 * never leaves a stale summary or plots that look like its own result. 0 or exit status 2. */
int hev_session_prepare_out(const char *tool, const char *dir);

/* Runs into DIR/trace.csv, writes DIR/summary.json and the plots, reports. Exit status. */
int hev_session_run(const hev_session_t *s);

/* `hevlab hev sim`'s options (host/cli/cmd_hev.c parses them). */
typedef struct {
    const char *config_name, *cycle, *out, *dial, *car;
    double scale_mph, soc0, soc_lo, soc_hi, cs_level, trace_hz;
    long repeat;
    int mode, vcu_exact, no_plots, json, have_window, have_cs;
    const volatile sig_atomic_t *stop; /* see hev_session_t */
} hev_sim_opts_t;

/* `hevlab hev sim`: loads the car file, cycle and dial, runs hev_run through hev_session_run,
 * frees what it loaded. Exit status. */
int hev_sim_session_run(const hev_sim_opts_t *o, vcu_config_t config);

#endif
