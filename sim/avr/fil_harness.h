/* Firmware-in-the-loop run: both unmodified AVR images in simavr, TWI bridged, the hev-sim car
 * attached as parts. */
#ifndef FIL_HARNESS_H
#define FIL_HARNESS_H

#include <stddef.h>
#include "sim/avr/fil_config.h"
#include "sim/hev/hev_record.h"

/* Fills the defaults: both ELFs under build_dir/avr/, series, cycle mode, 120 s, rest 1.5 s,
 * SOC 0.6, car defaults, scenarios off. */
void fil_defaults(fil_config_t *c, const char *build_dir);
/* Runs. on_sample gets one sample per VCU step after START (like hev_run). Returns 0, or -1
 * with a one-line reason in err. */
int fil_run(const fil_config_t *cfg, hev_run_sample_fn on_sample, void *ctx, fil_summary_t *sum,
            char *err, size_t err_len);

#endif
