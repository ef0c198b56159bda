/* A whole backward run over a drive cycle: per-step results, ledger and summary extremes. */
#ifndef BACKWARD_RUN_H
#define BACKWARD_RUN_H

#include "common/vehicle/backward.h"
#include "common/vehicle/drive_cycle.h"
#include "common/vehicle/energy_ledger.h"

typedef struct {
    float max_dm_torque_nm, min_dm_torque_nm;
    float max_dyno_torque_nm, min_dyno_torque_nm;
    float max_dm_power_w, min_dm_power_w;
    float distance_m;
    float duration_s;
    uint32_t steps;
    uint32_t torque_limited_steps; /* steps where the DM would exceed its peak torque or power */
    energy_ledger_t ledger;
} backward_summary_t;

/* Called after each step (may be NULL); `user` is passed through. */
typedef void (*backward_step_cb)(const backward_step_t *step, void *user);

void backward_run(const vehicle_params_t *v, const drive_cycle_t *c, backward_step_cb cb,
                  void *user, backward_summary_t *out);

#endif
