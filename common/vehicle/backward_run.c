/* A whole backward run: every sample interval of the cycle through backward_step(). */
#include "common/vehicle/backward_run.h"

void backward_run(const vehicle_params_t *v, const drive_cycle_t *c, backward_step_cb cb,
                  void *user, backward_summary_t *out)
{
    *out = (backward_summary_t){0};
    uint32_t n = drive_cycle_total_samples(c);
    float t0, v0;
    drive_cycle_sample(c, 0, &t0, &v0);
    float t_start = t0;
    ledger_init(&out->ledger, backward_kinetic_j(v, v0));
    backward_step_t s;
    for (uint32_t i = 1; i < n; i++) {
        float t1, v1;
        drive_cycle_sample(c, i, &t1, &v1);
        float dt = t1 - t0;
        backward_step(v, t0, v0, v1, dt, &s);
        ledger_step(&out->ledger, &s.powers, backward_kinetic_j(v, v1), dt);
        out->distance_m += s.speed_mps * dt;
        if (i == 1 || s.dm_torque_nm > out->max_dm_torque_nm)
            out->max_dm_torque_nm = s.dm_torque_nm;
        if (i == 1 || s.dm_torque_nm < out->min_dm_torque_nm)
            out->min_dm_torque_nm = s.dm_torque_nm;
        if (i == 1 || s.dyno_torque_nm > out->max_dyno_torque_nm)
            out->max_dyno_torque_nm = s.dyno_torque_nm;
        if (i == 1 || s.dyno_torque_nm < out->min_dyno_torque_nm)
            out->min_dyno_torque_nm = s.dyno_torque_nm;
        if (i == 1 || s.dm_power_w > out->max_dm_power_w)
            out->max_dm_power_w = s.dm_power_w;
        if (i == 1 || s.dm_power_w < out->min_dm_power_w)
            out->min_dm_power_w = s.dm_power_w;
        if (s.torque_limited)
            out->torque_limited_steps++;
        if (cb)
            cb(&s, user);
        t0 = t1;
        v0 = v1;
    }
    out->steps = n - 1;
    out->duration_s = t0 - t_start;
}
