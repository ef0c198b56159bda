/* The signals of a panel sample, once: names with units (CSV header, SSE keys, workbook columns),
 * getters. */
#ifndef PANEL_SIGNALS_H
#define PANEL_SIGNALS_H

#include <stddef.h>

#include "host/sink/sample.h"

typedef struct {
    const char *name; /* unit in the name: speed_mps, motor_a, dm_torque_nm */
    double (*get)(const sample_t *s);
    int decimals; /* printed digits after the point */
} panel_signal_t;

/* The table for a kind of sample (SAMPLE_HEV, SAMPLE_BENCH); *count set. NULL for an unknown kind.
 */
const panel_signal_t *panel_signals(sample_kind_t kind, size_t *count);

/* Writes "name,name,...\n" (CSV header) into buf; the length, or 0 if buf is too small. */
size_t panel_signals_header(sample_kind_t kind, char *buf, size_t len);
/* Writes one CSV row "v,v,...\n"; the length, or 0 if buf is too small. */
size_t panel_signals_row(const sample_t *s, char *buf, size_t len);
/* Writes one JSON object {"name":v,...} (no newline); the length, or 0 if buf is too small.
 * Non-finite values are written as null. */
size_t panel_signals_json(const sample_t *s, char *buf, size_t len);

#endif
