/* Closed loop of the common/ VCU with the simulated small-scale HEV at a fixed control period. */
#ifndef HEV_RUN_H
#define HEV_RUN_H

#include <stdint.h>

#include "drive_cycle.h"
#include "hev_car.h"
#include "vcu.h"

typedef struct {
    vcu_params_t vcu;          /* vcu.config / vcu.mode select the strategy and mode */
    hev_car_params_t car;
    const drive_cycle_t *cycle;/* drive-cycle mode reference (also the run length in driver mode if dial NULL) */
    const drive_cycle_t *dial; /* driver mode: dial fraction vs time (read as "speed" samples), or NULL */
    double soc0_frac;          /* the pack's true initial SOC (default 0.7) */
    int vcu_soc0_exact;        /* 1: the VCU is told soc0; 0: it finds SOC_0 from the rested pack voltage */
    double dt_s;               /* control period (0.01 = 100 Hz) */
    double rest_s;             /* standstill before the start: current-offset calibration */
} hev_run_config_t;

typedef struct {
    double t_s, ref_mps, speed_mps;
    double motor_rpm, engine_rpm, generator_rpm;
    double motor_a, generator_a, battery_a; /* + consuming / charging, - generating / discharging */
    double soc_vcu, soc_true, pack_v, throttle, generator_duty, fuel_g;
    int engine_state, engine_firing, phase;
    unsigned flags;
} hev_run_sample_t;

typedef struct {
    double duration_s, soc_start, soc_end, soc_min, soc_max;
    double true_soc_start, true_soc_end, true_soc_min, true_soc_max;
    double engine_on_s, fuel_g, speed_error_rms_mps, speed_error_max_mps;
    double battery_j, motor_j, generator_j, engine_j, dyno_j, rolling_j, starter_j;
    double distance_m, wall_s, realtime_ratio;
    long engine_starts, solver_steps, solver_rhs, solver_reinits;
    unsigned flags_seen; /* OR of VCU_FLAG_* over the run (after calibration) */
} hev_run_summary_t;

/* Called once per control step (after the plant advanced); nonzero return stops the run. */
typedef int (*hev_run_sample_fn)(void *ctx, const hev_run_sample_t *s);

/* Loads defaults into cfg for config (car defaults, VCU defaults, 100 Hz, 1 s rest). */
void hev_run_defaults(hev_run_config_t *cfg, vcu_config_t config);
/* Copies the plant's geometry, engine and generator constants into the VCU's drivetrain calibration. */
void hev_run_sync_drivetrain(hev_run_config_t *cfg);
/* Mechanical locks of a configuration (SPEC 4.2). */
hev_car_locks_t hev_run_locks(vcu_config_t config);
/* Runs the loop. Returns 0, or -1 with a one-line reason in err (bad parameter, solver failure). */
int hev_run(hev_run_config_t *cfg, hev_run_sample_fn on_sample, void *ctx, hev_run_summary_t *sum, char *err,
            int err_len);

#endif
