/* The result of one sweep case: ok or failed with its error, and the command's summary figures. */
#ifndef SWEEP_RESULT_H
#define SWEEP_RESULT_H

#include <stdbool.h>
#include <stddef.h>

#define SWEEP_MAX_FIGURES 128
#define SWEEP_FIGURE_NAME 48
#define SWEEP_FIGURE_VALUE 32

typedef struct {
    bool ok;
    char error[400]; /* one line when !ok */
    double seconds;  /* wall time of the case (not in the table: it differs run to run) */
    size_t count;
    char name[SWEEP_MAX_FIGURES][SWEEP_FIGURE_NAME]; /* "energy_wh.net" */
    char value[SWEEP_MAX_FIGURES]
              [SWEEP_FIGURE_VALUE]; /* as text, "%.9g" or as the summary wrote it */
} sweep_result_t;

void sweep_result_clear(sweep_result_t *r);
/* Adds a figure (ignored beyond SWEEP_MAX_FIGURES). */
void sweep_result_num(sweep_result_t *r, const char *name, double value);
void sweep_result_text(sweep_result_t *r, const char *name, const char *value);
/* Marks the case failed with a message (printf-style); blanks replace tabs and newlines. */
void sweep_result_fail(sweep_result_t *r, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

#endif
