/* Drive-cycle files: CSV (time_s + speed_mps|speed_mph|speed_kmh) and EPA two-column text. */
#ifndef CYCLE_FILE_H
#define CYCLE_FILE_H

#include <stddef.h>
#include <stdint.h>

#include "common/vehicle/drive_cycle.h"

#define CYCLE_FILE_MAX_BYTES (8u * 1024u * 1024u) /* larger files are refused */
#define CYCLE_FILE_MAX_LINE 256                   /* longer lines are refused */
#define CYCLE_FILE_MAX_ACCEL_MPS2 10.0f           /* |dv/dt| beyond this is refused */

typedef struct {
    char name[64];  /* built-in name or file base name */
    char path[512]; /* file read */
    uint32_t count;
    float *time_s; /* heap arrays owned by this struct */
    float *speed_mps;
    drive_cycle_t cycle; /* ready to use; points into the arrays above */
} cycle_data_t;

/* Loads a built-in name (udds hwfet us06 sc03 nycc la92 ftp75 wltc3b nedc) or a file path.
 * On error returns -1 and writes one line "FILE:LINE: problem" into err (may also be the
 * "unknown cycle" message). Never crashes on any input. */
int cycle_load(const char *name_or_path, cycle_data_t *out, char *err, size_t err_len);
/* Parses a cycle from memory; `label` names it in messages. */
int cycle_parse(const char *label, const char *text, size_t len, cycle_data_t *out, char *err,
                size_t err_len);
void cycle_free(cycle_data_t *c);

/* Built-in cycle names, NULL-terminated; and the data directory (HEVLAB_DATA or the source tree).
 */
extern const char *const cycle_builtin_names[];
const char *hevlab_data_dir(void);

#endif
