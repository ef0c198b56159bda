/* Replay driver for driver mode: feeds a recorded DM torque trace (the duality experiment). */
#ifndef DRIVER_REPLAY_H
#define DRIVER_REPLAY_H

#include <stddef.h>

#include "host/bench/driver_if.h"
#include "host/util/trace_csv.h"

typedef struct {
    csv_table_t table;
    int col_t, col_torque;
    size_t cursor;
} driver_replay_t;

/* Loads a trace CSV with columns time_s and `column` (dm_torque_nm for a bench sim trace).
 * 0, or -1 with "FILE:LINE: problem" / "FILE: no column X" in err. */
int driver_replay_load(driver_replay_t *d, const char *path, const char *column, char *err,
                       size_t err_len);
void driver_replay_free(driver_replay_t *d);
void driver_replay_bind(driver_replay_t *d, driver_if_t *out);

/* The recorded torque interpolated at the middle of [t, t + dt] (the interval's mean for a
 * smooth trace); speed is ignored: the replay does not look at the road. */
float driver_replay_demand_nm(void *ctx, float t_s, float dt_s, float speed_mps);

#endif
