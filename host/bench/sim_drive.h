/* The simulated drives behind the drive seam, and the simulated-bench run loop. */
#ifndef SIM_DRIVE_H
#define SIM_DRIVE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "sim/bench/bench_plant.h"
#include "host/bench/drive_if.h"
#include "host/bench/supervisor.h"

/* Dead-man time of a simulated drive (project default, like a CiA 402 drive's communication
 * timeout): no fresh reference for this long and the drive drops to zero torque, latched. */
#define SIM_DRIVE_DEADMAN_S 0.1

/* One simulated drive: the DM or the dyno of a bench_plant_t. */
typedef struct {
    bench_plant_t *plant;
    plant_drive_id_t id;
    plant_drive_cmd_t cmd;
    double now_s;            /* plant time, set by the run loop (sim_drive_watch) */
    double last_reference_s; /* when the master last sent a reference */
    double deadman_s;        /* SIM_DRIVE_DEADMAN_S unless changed after bind */
    bool tripped;            /* the dead-man fired: zero torque, further commands refused */
} sim_drive_t;

/* Fills `out` with the function table over `d` (d must outlive out). */
void sim_drive_bind(sim_drive_t *d, bench_plant_t *plant, plant_drive_id_t id, drive_if_t *out);

/* The drive's own watchdog, called by whatever advances the plant with the plant time: if no
 * reference arrived for more than deadman_s, the drive goes to its safe state (torque mode,
 * 0 N m: the machines coast) and stays there. Returns true when it is tripped. */
bool sim_drive_watch(sim_drive_t *d, double t_s);

/* One recorded instant of a run (a trace row). */
typedef struct {
    supervisor_sample_t sup;
    bench_plant_outputs_t plant;
    double friction_j; /* friction-brake energy so far (>= 0) */
    double speed_mps;  /* the bench's actual speed as vehicle speed: DM speed x r / G */
} sim_row_t;

/* Called at each tick (may be NULL): progress reporting, never I/O-heavy. */
typedef void (*sim_progress_fn)(void *user, double t_s, double duration_s);

typedef struct {
    const bench_plant_params_t *plant;
    supervisor_params_t sup;
    double duration_s;
    uint32_t record_every;     /* ticks between recorded rows (>= 1) */
    sim_row_t *rows;           /* preallocated: rows_capacity >= duration/period/record_every + 2 */
    size_t rows_capacity;
    sim_progress_fn progress;
    void *progress_user;
} sim_run_config_t;

typedef struct {
    size_t rows;
    uint64_t ticks;
    bench_plant_counts_t counts;
    bench_plant_outputs_t final;
    double friction_j;
    bool deadman_tripped;      /* a drive's dead-man fired (the supervisor stopped commanding) */
    bool safety_stop;          /* the supervisor's safety monitor stopped the run */
    double safety_stop_t_s;
    double wall_s;             /* CPU time of the run loop (clock_gettime CLOCK_PROCESS_CPUTIME_ID) */
} sim_run_result_t;

#define SIM_RUN_FAULT -2 /* sim_run: the supervisor's safety monitor stopped the run */

/* Runs the supervisor against the simulated plant from rest for duration_s. 0; -1 with a
 * one-line message in err (invalid parameters, a drive refused, a solver failure); or
 * SIM_RUN_FAULT with the message, the rows recorded up to the stop kept in res. */
int sim_run(const sim_run_config_t *cfg, sim_run_result_t *res, char *err, size_t err_len);

#endif
