/* Driver model: PI on speed error + inverse-vehicle feed-forward, through common/base/pi_ctrl. */
#include "host/bench/driver_model.h"

#include <math.h>

#include "common/vehicle/bench_laws.h"
#include "common/vehicle/road_load.h"

int driver_model_init(driver_model_t *d, const vehicle_params_t *v, const drive_cycle_t *c,
                      float bandwidth_radps, float torque_max_nm)
{
    *d = (driver_model_t){.vehicle = v, .cycle = c};
    if (!v || !c || !(bandwidth_radps > 0.0f) || !(torque_max_nm > 0.0f))
        return -1;
    const bench_params_t *b = &v->bench;
    /* vehicle inertia seen at the motor per m/s of speed: J_ew/(eta G^2) x G/r */
    float inertia_nm_per_mps2 = b->vehicle_inertia_wheel_kgm2 /
                                (b->drivetrain_eff * b->gear_ratio * b->gear_ratio) *
                                b->gear_ratio / b->wheel_radius_m;
    d->pi.kp = inertia_nm_per_mps2 * bandwidth_radps;
    d->pi.ki_ps = d->pi.kp * bandwidth_radps / 4.0f;
    d->pi.out_min = -4.0f * torque_max_nm;
    d->pi.out_max = torque_max_nm;
    if (pi_validate(&d->pi) != CORE_OK)
        return -1;
    pi_reset(&d->state, &d->pi, 0.0f, 0.0f);
    return 0;
}

float driver_model_demand_nm(void *ctx, float t_s, float dt_s, float speed_mps)
{
    driver_model_t *d = ctx;
    const vehicle_params_t *v = d->vehicle;
    const bench_params_t *b = &v->bench;
    float v0 = drive_cycle_speed_mps(d->cycle, t_s);
    float v1 = drive_cycle_speed_mps(d->cycle, t_s + dt_s);
    if (v0 <= 0.0f && v1 <= 0.0f && speed_mps <= 0.01f) {
        pi_reset(&d->state, &d->pi, 0.0f, 0.0f); /* standing: feet off the pedals */
        return 0.0f;
    }
    float a = (v1 - v0) / dt_s;
    float vm = 0.5f * (v0 + v1);
    float road_nm = vehicle_road_force_n(v, vm) * v->wheel_radius_m;
    float ff = bench_dm_torque_expected_nm(b, road_nm, b->gear_ratio * a / b->wheel_radius_m);
    return pi_step(&d->state, &d->pi, v0 - speed_mps, ff, dt_s);
}

void driver_model_bind(driver_model_t *d, driver_if_t *out)
{
    *out = (driver_if_t){.ctx = d, .name = "model", .demand_nm = driver_model_demand_nm};
}
