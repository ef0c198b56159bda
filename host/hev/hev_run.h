/* Closed loop of the common/ VCU with the simulated small-scale HEV at a fixed control period. */
#ifndef HEV_RUN_H
#define HEV_RUN_H

#include <stddef.h>
#include <stdint.h>

#include "common/vehicle/drive_cycle.h"
#include "sim/hev/hev_car.h"
#include "sim/hev/hev_record.h"
#include "common/hev/vcu.h"

typedef struct {
    vcu_params_t vcu; /* vcu.config / vcu.mode select the strategy and mode */
    hev_car_params_t car;
    const drive_cycle_t
        *cycle; /* drive-cycle mode reference (also the run length in driver mode if dial NULL) */
    const drive_cycle_t
        *dial;          /* driver mode: dial fraction vs time (read as "speed" samples), or NULL */
    double soc0_frac;   /* the pack's true initial SOC (default 0.7) */
    int vcu_soc0_exact; /* 1: the VCU is told soc0; 0: it finds SOC_0 from the rested pack voltage
                         */
    double dt_s;        /* control period (0.01 = 100 Hz) */
    double rest_s;      /* standstill before the start: current-offset calibration */
} hev_run_config_t;

/* on_sample is called once per control step (after the plant advanced); a nonzero return stops
 * the run there: the summary is then of the steps driven (duration_s, the RMS errors). */
/* Loads defaults into cfg for config (car defaults, VCU defaults, 100 Hz, 1 s rest). */
void hev_run_defaults(hev_run_config_t *cfg, vcu_config_t config);
/* Copies the plant's geometry, engine and generator constants into the VCU's drivetrain
 * calibration. */
void hev_run_sync_drivetrain(hev_run_config_t *cfg);
/* Runs the loop. Returns 0, or -1 with a one-line reason in err (bad parameter, solver failure). */
int hev_run(hev_run_config_t *cfg, hev_run_sample_fn on_sample, void *ctx, hev_run_summary_t *sum,
            char *err, size_t err_len);

#endif
