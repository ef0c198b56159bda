/* The panel's run control: settings, start/stop/dial, one run thread at a time, the logs of the
 * session. */
#ifndef PANEL_RUN_H
#define PANEL_RUN_H

#include <limits.h>
#include <pthread.h>
#include <signal.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "host/panel/panel_command.h"
#include "host/panel/panel_feed.h"
#include "host/panel/panel_log.h"
#include "host/panel/panel_source.h"
#include "host/panel/panel_sse.h"
#include "host/sink/sink_thread.h"

#define PANEL_RUNS_MAX 256u
#define PANEL_RING_SAMPLES                                                                         \
    (1u << 14) /* samples between the simulation and the feed (about 160 s at 100 Hz) */

typedef enum { PANEL_IDLE = 0, PANEL_RUNNING = 1, PANEL_STOPPING = 2 } panel_state_t;

/* One run of this session and its log. */
typedef struct {
    unsigned id;
    char csv[PATH_MAX];
    char started[32]; /* ISO 8601, UTC */
    panel_settings_t settings;
    bool finished;
    panel_run_end_t end;
    char error[256]; /* a failed run: why */
    uint64_t rows, dropped;
} panel_run_rec_t;

typedef struct {
    pthread_mutex_t mu;
    panel_source_t *src;
    panel_sse_t *hub;
    char dir[PATH_MAX]; /* where the logs go */
    panel_settings_t settings;
    panel_state_t state;
    uint64_t version; /* +1 at every change of state or settings (the page keeps the newest) */
    double dial;
    volatile sig_atomic_t stop;
    pthread_t thread;
    bool thread_joinable;
    unsigned next_id;
    panel_run_rec_t runs[PANEL_RUNS_MAX];
    unsigned nruns;
    /* the current run's pipeline: source -> ring -> feed -> log */
    sink_thread_t ring;
    panel_feed_t feed;
    sample_sink_t feed_sink;
    panel_log_t log;
} panel_run_t;

/* dir: the log directory (created; ids continue after the logs already there). 0, or -1 with err.
 */
int panel_run_init(panel_run_t *r, panel_source_t *src, panel_sse_t *hub, const char *dir,
                   char *err, size_t err_len);
/* Stops a run in progress, waits for it, frees. */
void panel_run_shutdown(panel_run_t *r);

/* Carries out one command; the HTTP status it deserves (200, 400 bad value, 409 not now, 500), with
 * a one-line reason in err when not 200. */
int panel_run_command(panel_run_t *r, const panel_command_t *c, char *err, size_t err_len);

/* The state as one JSON object (GET /api/status; the "state" SSE event): no newline. */
void panel_run_status_json(panel_run_t *r, FILE *f);
/* The runs of the session (GET /api/runs). */
void panel_run_list_json(panel_run_t *r, FILE *f);
/* The CSV path of run id (finished or not), false if unknown. */
bool panel_run_log_path(panel_run_t *r, unsigned id, char *path, size_t len);
/* Publishes the state event now (after a change). */
void panel_run_publish_state(panel_run_t *r);

#endif
