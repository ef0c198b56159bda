/* Writes a simulated-bench run as trace.csv (one row per recorded tick, units in the names). */
#ifndef TRACE_WRITE_H
#define TRACE_WRITE_H

#include <stddef.h>

#include "host/bench/sim_drive.h"

/* 0, or -1 with "PATH: problem" in err. `title` goes into the leading '#' comment line. */
int trace_write_csv(const char *path, const char *title, const sim_row_t *rows, size_t n,
                    char *err, size_t err_len);

#endif
