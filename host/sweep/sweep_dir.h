/* The output directory of a sweep: its copy of the sweep file, its records, the cases still to do.
 */
#ifndef SWEEP_DIR_H
#define SWEEP_DIR_H

#include <stdbool.h>
#include <stddef.h>

#include "host/sweep/sweep_cases.h"
#include "host/sweep/sweep_record.h"

/* Creates DIR (and parents) and DIR/parts, and copies the sweep file to DIR/sweep.ini (through
 * a temporary file and a rename; a later run with an edited or extended file replaces it: ids
 * keep the recorded cases). 0, or -1 with err. */
int sweep_dir_prepare(const char *dir, const char *sweep_path, char *err, size_t err_len);

/* Loads DIR/sweep.ini and lays out its cases. 0, or -1 with err ("DIR: not a sweep directory"
 * when there is no sweep.ini). sweep_dir_close frees both. */
int sweep_dir_open(const char *dir, sweep_file_t *sf, sweep_plan_t *pl, char *err, size_t err_len);
void sweep_dir_close(sweep_file_t *sf, sweep_plan_t *pl);

/* The indices of the cases without a result (with retry_failed also the failed ones), malloc'd
 * into *todo (NULL when none). 0, or -1 (out of memory). */
int sweep_dir_todo(const sweep_plan_t *pl, const sweep_records_t *rs, bool retry_failed,
                   size_t **todo, size_t *n);

/* FNV-1a 64 of a file's bytes as 16 hex digits ("" when unreadable). */
void sweep_dir_fingerprint(const char *path, char out[17]);

#endif
