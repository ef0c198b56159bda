/* What a run of the small car records: one sample per control step and the run's summary,
 * shared by the host closed loop (host/hev/hev_run) and firmware in the loop (sim/avr). */
#ifndef HEV_RECORD_H
#define HEV_RECORD_H

#include <stdbool.h>

#include "sim/hev/hev_car.h"
#include "common/hev/vcu.h"

typedef struct {
    double t_s, ref_mps, speed_mps;
    double cycle_mps; /* the drive cycle at the VCU's instant (= ref_mps without a cycle): the VCU
                       * holds its reference at 0 with an empty battery, the cycle does not */
    double motor_rpm, engine_rpm, generator_rpm;
    double motor_a, generator_a, battery_a; /* + consuming / charging, - generating / discharging */
    double soc_vcu, soc_true, pack_v, throttle, generator_duty, fuel_g;
    int engine_state, engine_firing, phase;
    unsigned flags;
    /* mechanical power into the drivetrain (W): motor and engine shafts (+ driving), generator
     * on the sun (- generating); the wheels get their sum (ideal gear). Not in trace.csv. */
    double motor_w, engine_w, generator_w;
} hev_run_sample_t;

typedef struct {
    double duration_s, soc_start, soc_end, soc_min, soc_max;
    double true_soc_start, true_soc_end, true_soc_min, true_soc_max;
    double engine_on_s, fuel_g, speed_error_rms_mps,
        speed_error_max_mps;                                     /* against the VCU's reference */
    double speed_error_cycle_rms_mps, speed_error_cycle_max_mps; /* against the drive cycle */
    double battery_j, motor_j, generator_j, engine_j, dyno_j, rolling_j, starter_j;
    double distance_m, wall_s, realtime_ratio;
    long engine_starts, solver_steps, solver_rhs, solver_reinits;
    unsigned flags_seen; /* OR of VCU_FLAG_* over the run (after calibration) */
} hev_run_summary_t;

typedef int (*hev_run_sample_fn)(void *ctx, const hev_run_sample_t *s);

/* The plant's gear locks for a configuration (SPEC 4.2). */
hev_car_locks_t hev_run_locks(vcu_config_t config);

/* One sample at time t from the VCU's outputs and the plant's outputs (cycle_mps = the reference;
 * a caller with a drive cycle sets it). */
void hev_record_fill(hev_run_sample_t *x, double t_s, const vcu_outputs_t *vo,
                     const hev_car_outputs_t *o);

/* Adds one sample of dt_s to the summary (first = the run's first sample): SOC extremes,
 * speed error (speed_error_rms_mps holds the integral of e^2 until hev_record_finish),
 * engine-on time, distance, flags, duration. Engine starts are counted by the caller. */
void hev_record_add(hev_run_summary_t *s, const hev_run_sample_t *x, bool first, double dt_s);

/* Turns the speed-error integral into the RMS over duration_s. */
void hev_record_finish(hev_run_summary_t *s);

#endif
