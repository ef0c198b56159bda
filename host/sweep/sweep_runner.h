/* The case-runner seam of a sweep: one case in, one result out (road in-process, sims in a child).
 */
#ifndef SWEEP_RUNNER_H
#define SWEEP_RUNNER_H

#include <stdbool.h>
#include <stddef.h>

#include "host/sweep/sweep_cases.h"
#include "host/sweep/sweep_result.h"

typedef struct sweep_runner sweep_runner_t;
struct sweep_runner {
    /* Runs one case into res (never stops the sweep: a failure is res->ok = false). */
    void (*run)(sweep_runner_t *r, const sweep_case_t *c, sweep_result_t *res);
    void (*close)(sweep_runner_t *r);
    bool long_cases; /* seconds per case: workers take one at a time and record starts */
};

/* The runner of the plan's command; dir is the sweep's output directory (sim cases write
 * DIR/cases/ID/). NULL with err. */
sweep_runner_t *sweep_runner_open(const sweep_plan_t *pl, const char *dir, char *err,
                                  size_t err_len);

/* The two kinds (host/sweep/sweep_road.c, host/sweep/sweep_sim.c). */
sweep_runner_t *sweep_road_open(const sweep_plan_t *pl, char *err, size_t err_len);
sweep_runner_t *sweep_sim_open(const sweep_plan_t *pl, const char *dir, char *err, size_t err_len);

#endif
