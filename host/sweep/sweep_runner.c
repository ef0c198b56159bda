/* Picks the case runner of a sweep's command. */
#include "host/sweep/sweep_runner.h"

sweep_runner_t *sweep_runner_open(const sweep_plan_t *pl, const char *dir, char *err,
                                  size_t err_len)
{
    if (pl->sf->command == SWEEP_CMD_ROAD)
        return sweep_road_open(pl, err, err_len);
    return sweep_sim_open(pl, dir, err, err_len);
}
