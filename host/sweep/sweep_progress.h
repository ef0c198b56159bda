/* The progress bar of a sweep on a terminal: cases done of all, failures, elapsed time, ETA. */
#ifndef SWEEP_PROGRESS_H
#define SWEEP_PROGRESS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

typedef struct {
    FILE *f;
    bool on; /* f is a terminal */
    bool shown;
    double t0_s;
    size_t total;
} sweep_progress_t;

/* On when f is a terminal (isatty); otherwise every call does nothing. */
void sweep_progress_init(sweep_progress_t *p, FILE *f, size_t total);
/* Redraws the line: "sweep [#####.....]  50% 500/1000 cases, 2 failed, 3 s, ETA 3 s". */
void sweep_progress_show(sweep_progress_t *p, size_t done, size_t failed);
/* Ends the line if one was drawn. */
void sweep_progress_end(sweep_progress_t *p);

/* Monotonic seconds. */
double sweep_progress_now_s(void);

#endif
