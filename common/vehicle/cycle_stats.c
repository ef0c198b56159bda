/* Statistics of a drive cycle over its samples (scaled and repeated as configured). */
#include "common/vehicle/cycle_stats.h"

cycle_stats_t cycle_stats_compute(const drive_cycle_t *c)
{
    cycle_stats_t s = {0};
    uint32_t n = drive_cycle_total_samples(c);
    float t_prev, v_prev, idle_s = 0.0f;
    drive_cycle_sample(c, 0, &t_prev, &v_prev);
    float t_first = t_prev;
    s.max_speed_mps = v_prev;
    for (uint32_t i = 1; i < n; i++) {
        float t, v;
        drive_cycle_sample(c, i, &t, &v);
        float dt = t - t_prev;
        s.distance_m += 0.5f * (v + v_prev) * dt;
        float a = (v - v_prev) / dt;
        if (a > s.max_accel_mps2)
            s.max_accel_mps2 = a;
        if (a < s.max_decel_mps2)
            s.max_decel_mps2 = a;
        if (v > s.max_speed_mps)
            s.max_speed_mps = v;
        if (v == 0.0f && v_prev == 0.0f)
            idle_s += dt;
        t_prev = t;
        v_prev = v;
    }
    s.duration_s = t_prev - t_first;
    s.samples = n;
    if (s.duration_s > 0.0f) {
        s.mean_speed_mps = s.distance_m / s.duration_s;
        s.idle_fraction = idle_s / s.duration_s;
    }
    return s;
}
