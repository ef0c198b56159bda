/* The simulated full-scale bench: PMSM drive + DC-machine dyno + shaft + DC source in CVODE. */
#ifndef BENCH_PLANT_H
#define BENCH_PLANT_H

#include <stdbool.h>
#include <stddef.h>

#include <sundials/sundials_types.h>

#include "sim/bench/dc_machine.h"
#include "sim/bench/dc_source.h"
#include "sim/bench/inverter_loss.h"
#include "sim/bench/pmsm.h"
#include "sim/bench/shaft.h"
#include "sim/bench/speed_loop.h"
#include "sim/solver/cvode_solver.h"

typedef enum { PLANT_DRIVE_DM = 0, PLANT_DRIVE_DYNO = 1 } plant_drive_id_t;

#define BENCH_PLANT_ENERGY_COUNT 9

typedef struct {
    pmsm_params_t pmsm;
    inverter_loss_params_t inverter; /* DM inverter, referred to its phase-current amplitude */
    dc_machine_params_t dcm;
    shaft_params_t shaft;
    dc_source_params_t source;
    sunrealtype rtol;           /* CVODE relative tolerance */
    sunrealtype atol_current_a; /* absolute tolerances per kind of state */
    sunrealtype atol_speed_radps;
    sunrealtype atol_twist_rad;
    sunrealtype atol_torque_nm;  /* speed-PI integrators */
    sunrealtype reinit_jump_nm;  /* command jumps beyond this (in N m) re-initialise CVODE */
    long max_steps_per_interval; /* CVODE mxstep: a stuck solver fails instead of hanging */
} bench_plant_params_t;

/* Sampled outputs at the current time (what the drives and the battery emulator measure). */
typedef struct {
    sunrealtype t_s;
    sunrealtype omega_dm_radps, omega_dyno_radps;
    sunrealtype torque_dm_nm, torque_dyno_nm;         /* air-gap torques, motoring positive */
    sunrealtype torque_dm_ref_nm, torque_dyno_ref_nm; /* what the current loops are asked for */
    sunrealtype shaft_torque_nm;
    sunrealtype id_a, iq_a, ia_a, vd_v, vq_v, va_v, duty;
    sunrealtype dc_voltage_v, dc_current_a, dc_power_w;
    sunrealtype inverter_loss_w;
    bool pmsm_voltage_limited, dcm_voltage_limited;
    /* integrals since the start (J; angle in rad) */
    sunrealtype dc_positive_j, dc_negative_j; /* consumed (>= 0) and recovered (<= 0) */
    sunrealtype pmsm_copper_j, inverter_j, viscous_j, damping_j, dcm_copper_j;
    sunrealtype dyno_absorbed_j; /* mechanical work into the dyno's air gap (-T_dyno w) */
    sunrealtype angle_dm_rad;    /* integral of the DM speed */
    sunrealtype stored_j;        /* rotor kinetic + spring + PMSM magnetic energy now */
} bench_plant_outputs_t;

typedef cvode_solver_counts_t bench_plant_counts_t; /* CVODE totals since create */

typedef struct {
    bench_plant_params_t p;
    cvode_solver_t *solver;
    sunrealtype *y; /* the solver's state vector */
    bool failed;    /* a failed advance: the plant refuses to go on */
    plant_drive_cmd_t cmd[2];
    sunrealtype t_s;
    bool need_reinit;
    int n;                         /* state size */
    int i_w2, i_twist, i_x1, i_x2; /* indices (rigid: i_w2 = omega_dm, i_twist = -1) */
    /* energy integrals (J, angle rad), trapezoidal over CVODE's internal steps */
    sunrealtype energy[BENCH_PLANT_ENERGY_COUNT];
    sunrealtype power_prev[BENCH_PLANT_ENERGY_COUNT];
    bool powers_stale;
    sunrealtype stored_start_j;
} bench_plant_t;

/* Project defaults (docs/bench-sim.md; SPEC 3.5). Vehicle-side numbers (inertias, viscous
 * friction) are set by the caller from the bench file. */
void bench_plant_defaults(bench_plant_params_t *p);
/* 0, or -1 with "section.key: problem" in err. */
int bench_plant_validate(const bench_plant_params_t *p, char *err, size_t err_len);

/* Creates the integrator at t0 with both rotors at omega0 and both drives in torque mode at 0.
 * Returns 0, or -1 with a message (invalid parameters or a SUNDIALS failure). */
int bench_plant_create(bench_plant_t *bp, const bench_plant_params_t *p, sunrealtype t0_s,
                       sunrealtype omega0_radps, char *err, size_t err_len);
void bench_plant_destroy(bench_plant_t *bp);

/* New command for one drive from the current time on (held, first-order hold of the reference).
 * A mode change is bumpless (the speed-PI integrator starts at the present torque); jumps
 * beyond reinit_jump_nm mark the integrator for re-initialisation at the next advance. */
void bench_plant_command(bench_plant_t *bp, plant_drive_id_t drive, const plant_drive_cmd_t *c);
/* Programs the DC source's voltage (V); -1 if outside its range. */
int bench_plant_set_source_voltage(bench_plant_t *bp, sunrealtype voltage_v);

/* Integrates to t_next (> current time) with CVODE stopping exactly there. 0, or -1 with a
 * one-line message naming the SUNDIALS failure (the plant is unusable afterwards). */
int bench_plant_advance(bench_plant_t *bp, sunrealtype t_next_s, char *err, size_t err_len);

void bench_plant_outputs(const bench_plant_t *bp, bench_plant_outputs_t *out);
void bench_plant_counts(const bench_plant_t *bp, bench_plant_counts_t *out);
/* Cheap samples for the drive seam: rotor speed (rad/s) and air-gap torque (N m) of a drive. */
sunrealtype bench_plant_speed_radps(const bench_plant_t *bp, plant_drive_id_t drive);
sunrealtype bench_plant_torque_nm(const bench_plant_t *bp, plant_drive_id_t drive);
/* Integral of the DM speed since the start (rad): cheap, for per-tick energy bookkeeping. */
sunrealtype bench_plant_angle_dm_rad(const bench_plant_t *bp);
/* The drive's current command (read back by the drive interface). */
const plant_drive_cmd_t *bench_plant_command_of(const bench_plant_t *bp, plant_drive_id_t drive);

#endif
