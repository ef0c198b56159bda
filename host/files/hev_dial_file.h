/* Driver-mode dial traces for `hevlab hev sim --mode driver`: CSV time_s,dial_frac. */
#ifndef HEV_DIAL_FILE_H
#define HEV_DIAL_FILE_H

#include <stddef.h>
#include <stdint.h>

#include "common/vehicle/drive_cycle.h"

typedef struct {
    uint32_t count;
    float *time_s; /* heap, owned */
    float *dial_frac;
    drive_cycle_t trace; /* "speed" samples are dial fractions 0..1 */
} hev_dial_t;

/* Header "time_s,dial_frac", rows with time strictly increasing from 0 and dial in [0, 1];
 * '#' comments and blank lines skipped. Returns -1 with "FILE:LINE: problem" in err. */
int hev_dial_load(const char *path, hev_dial_t *out, char *err, size_t err_len);
void hev_dial_free(hev_dial_t *d);

#endif
