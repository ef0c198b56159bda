/* The Slurm engine of a sweep: a job array whose tasks each run a chunk of the missing cases. */
#ifndef SWEEP_SLURM_H
#define SWEEP_SLURM_H

#include <stdbool.h>
#include <stddef.h>

#include "host/sweep/sweep_cases.h"

#define SWEEP_SLURM_TASK_S 120.0   /* work per task the chunks aim at */
#define SWEEP_SLURM_MAX_TASKS 1000 /* Slurm's default MaxArraySize is 1001 */

typedef struct {
    const char *partition, *time, *cpus_per_task; /* passed to sbatch as given (may be NULL) */
    size_t chunk;                                 /* cases per task; 0 = sized by the estimate */
} sweep_slurm_opts_t;

typedef struct {
    int submission; /* K of DIR/slurm/job-K.sh, tasks-K.txt */
    char job_id[64];
    size_t tasks, chunk;
} sweep_slurm_job_t;

/* Seconds one case of the plan's command is expected to take (UDDS-sized cases on one core). */
double sweep_slurm_case_s(const sweep_plan_t *pl);
/* Cases per task: enough that a task holds about task_s of work (Slurm costs ~1.4 s per task),
 * at least n / SWEEP_SLURM_MAX_TASKS, at most n. */
size_t sweep_slurm_chunk(double case_s, size_t n, double task_s);

/* Writes DIR/slurm/job-K.sh (runs `hevlab sweep task DIR K $SLURM_ARRAY_TASK_ID`) and
 * tasks-K.txt (the case indices of each task), submits them with sbatch --array and appends
 * the job to DIR/slurm/jobs.txt. DIR must hold sweep.ini. 0, or -1 with err. */
int sweep_slurm_submit(const sweep_plan_t *pl, const char *dir, const size_t *todo, size_t n,
                       const sweep_slurm_opts_t *o, sweep_slurm_job_t *job, char *err,
                       size_t err_len);

/* Waits until every task of the job has written its end marker, or squeue has not listed the
 * job for 3 s in a row (a task that died). 0, or -1 with err (squeue cannot run). */
int sweep_slurm_wait(const char *dir, const sweep_slurm_job_t *job, char *err, size_t err_len);

/* One array task: its chunk of DIR's cases on SLURM_CPUS_PER_TASK workers. Exit status. */
int sweep_slurm_task(const char *dir, int submission, long task);

/* True when a job of DIR/slurm/jobs.txt has a task without its end marker and squeue still
 * lists the job. */
bool sweep_slurm_active(const char *dir);

#endif
