/* Reads a summary.json into sweep figures: every number and boolean leaf, named by its path. */
#ifndef SWEEP_JSON_H
#define SWEEP_JSON_H

#include <stddef.h>

#include "host/sweep/sweep_result.h"

/* Parses one JSON object (text) and adds each number leaf as "a.b.c" = the number as written,
 * each boolean as 1 or 0; strings, nulls and arrays are skipped, and so are the keys named in
 * skip (NULL-terminated: timings such as wall_s that differ run to run). 0, or -1 with the
 * problem in msg (not JSON). */
int sweep_json_figures(const char *text, const char *const *skip, sweep_result_t *r, char *msg,
                       size_t len);

#endif
