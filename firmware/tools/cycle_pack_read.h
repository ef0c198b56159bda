/* Build tool (host): the drive-cycle reader of cycle_pack: a 1 Hz CSV (time_s,speed_mps) as whole
 * 0.1 mph samples. */
#ifndef CYCLE_PACK_READ_H
#define CYCLE_PACK_READ_H

#include <stddef.h>
#include <stdint.h>

#include "common/vehicle/cycle_image.h" /* CYCLE_IMAGE_MPS_PER_RAW: 0.1 mph */

#define PACK_MAX_SAMPLES 4096u
#define PACK_HEADER "time_s,speed_mps"

/* Reads the samples of path into v (at most PACK_MAX_SAMPLES), each speed rounded to whole 0.1 mph
 * within the code's 0..CYCLE_CODE_VALUE_MAX; times must be 0, 1, 2, ... s. 0, or -1 with one line
 * "path[:line]: what" in err. */
int cycle_pack_read(const char *path, uint16_t *v, uint16_t *n, char *err, size_t err_len);

#endif
