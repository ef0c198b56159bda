/* The panel's source seam: what produces samples (a simulation, a board on a serial port) and takes
 * controls. */
#ifndef PANEL_SOURCE_H
#define PANEL_SOURCE_H

#include <signal.h>
#include <stdbool.h>
#include <stddef.h>

#include "host/panel/panel_command.h"
#include "host/sink/sample_sink.h"

/* What the page may choose for this source (GET /api/source). Name lists end with NULL. */
typedef struct {
    const char *const *configs;
    const char *const *modes;
    const char *const *cycles;
    bool soc_window, cs_level, braking_model, time_scale; /* which settings apply */
    const char *dial_label;                               /* "dial (speed)" or "pedal (torque)" */
    double dial_min, dial_max;                            /* the part of -1..1 the dial uses */
    double dial_full_scale; /* the dial at 1 means this much (dial_unit) */
    const char *dial_unit;
} panel_source_caps_t;

/* How a run ended (filled by run()). */
typedef struct {
    char end[16];      /* "done", "stopped", "fault", "error" */
    char detail[256];  /* one line: what faulted or failed */
    char firmware[64]; /* "host simulation" or the board's firmware version */
} panel_run_end_t;

typedef struct {
    void *ctx;
    const char *uri;
    sample_kind_t kind;
    panel_source_caps_t caps;
    panel_settings_t defaults;
    /* Checks settings against the source's names and limits: 0, or -1 with one line. */
    int (*check)(void *ctx, const panel_settings_t *s, char *err, size_t err_len);
    /* One run, blocking, in the panel's run thread: samples to sink until the end, a fault, a
     * failure or *stop. 0, or -1 with err (a run that could not start or failed). */
    int (*run)(void *ctx, const panel_settings_t *s, const sample_sink_t *sink,
               volatile sig_atomic_t *stop, panel_run_end_t *end, char *err, size_t err_len);
    /* The driver input, from any thread (value in caps.dial_min .. dial_max). */
    void (*dial)(void *ctx, double value);
    void (*destroy)(void *ctx);
} panel_source_t;

/* Opens a source from its URI: sim:hev, sim:bench, serial:DEV, pty:PATH (bus:URI is recognised
 * and refused until the HIL loop exists). 0, or -1 with one line in err. */
int panel_source_open(const char *uri, panel_source_t *out, char *err, size_t err_len);

/* The sources (host/panel/panel_src_*.c). */
int panel_src_hev_open(panel_source_t *out, char *err, size_t err_len);
int panel_src_bench_open(panel_source_t *out, char *err, size_t err_len);
int panel_src_serial_open(const char *port, bool pty, panel_source_t *out, char *err,
                          size_t err_len);

/* The index of name in a NULL-terminated list, or -1. */
int panel_name_index(const char *const *names, const char *name);

#endif
