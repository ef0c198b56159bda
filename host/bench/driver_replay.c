/* Replay driver: a recorded DM torque trace as the driver-mode torque command. */
#include "host/bench/driver_replay.h"

#include <math.h>
#include <stdio.h>

/* A replayed torque beyond this is not a bench torque; as a float it could be inf, which the
 * supervisor would silently replace by zero. */
#define REPLAY_MAX_ABS_TORQUE_NM 1e6

int driver_replay_load(driver_replay_t *d, const char *path, const char *column, char *err,
                       size_t err_len)
{
    *d = (driver_replay_t){0};
    if (csv_table_read(path, &d->table, err, err_len))
        return -1;
    d->col_t = csv_table_column(&d->table, "time_s");
    d->col_torque = csv_table_column(&d->table, column);
    if (d->col_t < 0 || d->col_torque < 0) {
        snprintf(err, err_len, "%s: no column '%s'", path, d->col_t < 0 ? "time_s" : column);
        csv_table_free(&d->table);
        return -1;
    }
    for (size_t i = 0; i < d->table.rows; i++) {
        if (fabs(csv_table_at(&d->table, i, d->col_torque)) > REPLAY_MAX_ABS_TORQUE_NM) {
            snprintf(err, err_len, "%s: %s beyond +-%g N m at data row %zu", path, column,
                     REPLAY_MAX_ABS_TORQUE_NM, i + 1);
            csv_table_free(&d->table);
            return -1;
        }
    }
    for (size_t i = 1; i < d->table.rows; i++) {
        if (csv_table_at(&d->table, i, d->col_t) < csv_table_at(&d->table, i - 1, d->col_t)) {
            snprintf(err, err_len, "%s: time_s decreases at data row %zu", path, i + 1);
            csv_table_free(&d->table);
            return -1;
        }
    }
    return 0;
}

void driver_replay_free(driver_replay_t *d)
{
    csv_table_free(&d->table);
}

float driver_replay_demand_nm(void *ctx, float t_s, float dt_s, float speed_mps)
{
    driver_replay_t *d = ctx;
    (void)speed_mps;
    return (float)csv_table_interp(&d->table, d->col_t, d->col_torque, t_s + 0.5 * dt_s,
                                   &d->cursor);
}

void driver_replay_bind(driver_replay_t *d, driver_if_t *out)
{
    *out = (driver_if_t){.ctx = d, .name = "replay", .demand_nm = driver_replay_demand_nm};
}
