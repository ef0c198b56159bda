/* VCU firmware: drive cycles stored in flash (PROGMEM). */
#ifndef FW_CYCLE_PGM_H
#define FW_CYCLE_PGM_H

#include "core_error.h"
#include "drive_cycle.h"
#include "vcu.h"

/* The UDDS (1 Hz) scaled so that its maximum is max_mps (the source: 10 mph). */
core_err_t cycle_pgm_udds(drive_cycle_t *c, float max_mps);
/* The same samples as an integer table for the VCU's reference (c from cycle_pgm_udds()). */
core_err_t cycle_pgm_udds_table(vcu_ref_table_t *t, const drive_cycle_t *c);

#endif
