/* Closed loop VCU + plant: sensors -> vcu_step -> actuators -> hev_car_advance, with a run summary.
 */
#include "host/hev/hev_run.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

void hev_run_defaults(hev_run_config_t *cfg, vcu_config_t config)
{
    memset(cfg, 0, sizeof *cfg);
    vcu_defaults(&cfg->vcu, config);
    hev_car_defaults(&cfg->car);
    cfg->soc0_frac = 0.7;
    cfg->vcu_soc0_exact = 0;
    cfg->dt_s = 0.01;
    cfg->rest_s = 1.0;
}

void hev_run_sync_drivetrain(hev_run_config_t *cfg)
{
    const hev_car_params_t *c = &cfg->car;
    hev_drivetrain_t *d = &cfg->vcu.drivetrain;
    d->wheel_radius_m = (float)c->wheel_radius_m;
    d->motor_per_wheel = (float)c->motor_per_wheel;
    d->engine_per_carrier = (float)c->engine_per_carrier;
    d->generator_k_vs_per_rad = (float)c->gen_k_vs_per_rad;
    d->generator_resistance_ohm = (float)c->gen_resistance_ohm;
    d->gear.sun_teeth = (uint8_t)c->sun_teeth;
    d->gear.ring_teeth = (uint8_t)c->ring_teeth;
    d->engine.peak_torque_nm = (float)c->engine_peak_torque_nm;
    d->engine.friction_nm = (float)c->engine_friction_nm;
    d->engine.friction_nms_per_rad = (float)c->engine_friction_nms_per_rad;
    d->engine.idle_speed_rpm = (float)c->engine_idle_rpm;
    d->engine.top_speed_rpm = (float)c->engine_top_rpm;
    cfg->vcu.soc.capacity_mah = (uint32_t)lround(c->battery.capacity_mah);
    cfg->vcu.soc.charge_eff_q16 = (uint16_t)lround(
        c->battery.charge_eff * 65536.0 > 65535.0 ? 65535.0 : c->battery.charge_eff * 65536.0);
    cfg->vcu.ocv.cells = (uint8_t)c->battery.cells;
}

static double wall_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* the speed board reports whole rpm in 16 bits */
static uint16_t hev_run_u16(double x)
{
    return (uint16_t)(x > 65535.0 ? 65535.0 : (x > 0.0 ? floor(x + 0.5) : 0.0));
}

static void sensors_to_vcu(const hev_run_config_t *cfg, const hev_car_outputs_t *o,
                           vcu_inputs_t *in)
{
    in->motor_speed_rpm = hev_run_u16(o->motor_hall_hz * 60.0 / cfg->car.motor_hall_ppr);
    in->engine_speed_rpm = hev_run_u16(o->engine_hall_hz * 60.0 / cfg->car.engine_hall_ppr);
    in->generator_speed_rpm = hev_run_u16(o->generator_hall_hz * 60.0 / cfg->car.gen_hall_ppr);
    in->pack_voltage_mv = o->pack_voltage_sensor_mv;
    in->pack_current_ma = o->current_sensor_ma;
}

static void vcu_to_plant(const vcu_outputs_t *vo, hev_car_locks_t locks, hev_car_inputs_t *u)
{
    u->drive_enable = vo->motor_enable;
    u->motor_speed_cmd_rpm = vo->motor_speed_cmd_rpm;
    u->throttle_frac = vo->throttle_permille * 1e-3;
    u->ignition = vo->engine_ignition;
    u->starter = vo->starter_on;
    u->generator_duty = vo->generator_duty_permille * 1e-3;
    u->locks = locks;
}

static double run_length_s(const hev_run_config_t *cfg)
{
    if (cfg->vcu.mode == VCU_MODE_DRIVER && cfg->dial)
        return drive_cycle_duration_s(cfg->dial);
    return cfg->cycle ? drive_cycle_duration_s(cfg->cycle) : 0.0;
}

/* run_s: the whole run's length, or < 0 when it stopped early (the summed steps stay). */
static void finish_summary(hev_run_summary_t *sum, hev_car_t *car, double run_s, double wall0)
{
    const hev_car_outputs_t *o = hev_car_outputs(car);
    if (run_s >= 0.0)
        sum->duration_s = run_s;
    hev_record_finish(sum);
    sum->fuel_g = o->fuel_g;
    sum->battery_j = o->battery_energy_j;
    sum->motor_j = o->motor_energy_j;
    sum->generator_j = o->generator_energy_j;
    sum->engine_j = o->engine_energy_j;
    sum->dyno_j = o->dyno_energy_j;
    sum->rolling_j = o->rolling_energy_j;
    sum->starter_j = o->starter_energy_j;
    hev_car_stats(car, &sum->solver_steps, &sum->solver_rhs, &sum->solver_reinits);
    sum->wall_s = wall_now_s() - wall0;
    sum->realtime_ratio = sum->wall_s > 0 ? o->time_s / sum->wall_s : 0.0;
}

/* One control period: read sensors, step the VCU, advance the plant. */
static int run_step(hev_run_config_t *cfg, const vcu_coef_t *k, hev_car_t *car, vcu_state_t *vs,
                    hev_car_locks_t locks, double t, vcu_outputs_t *vo, char *err, size_t err_len)
{
    vcu_inputs_t in;
    memset(&in, 0, sizeof in);
    sensors_to_vcu(cfg, hev_car_outputs(car), &in);
    in.run = t >= cfg->rest_s - 1e-9;
    if (cfg->vcu.mode == VCU_MODE_DRIVER && cfg->dial)
        in.dial_permille = (uint16_t)lround(
            fmin(fmax(drive_cycle_speed_mps(cfg->dial, (float)(t - cfg->rest_s)), 0.0f), 1.0f) *
            1000.0);
    uint32_t dt_us = (uint32_t)lround(cfg->dt_s * 1e6);
    vcu_step(vs, k, &in, dt_us, vo);
    hev_car_inputs_t u;
    vcu_to_plant(vo, locks, &u);
    return hev_car_advance(car, &u, cfg->dt_s, err, err_len);
}

int hev_run(hev_run_config_t *cfg, hev_run_sample_fn on_sample, void *ctx, hev_run_summary_t *sum,
            char *err, size_t err_len)
{
    memset(sum, 0, sizeof *sum);
    cfg->vcu.cycle = cfg->cycle;
    cfg->vcu.period_us = (uint32_t)lround(cfg->dt_s * 1e6);
    vcu_coef_t coef;
    if (vcu_compile(&cfg->vcu, &coef) != CORE_OK) {
        snprintf(err, (size_t)err_len, "invalid VCU parameters");
        return -1;
    }
    hev_car_locks_t locks = hev_run_locks(cfg->vcu.config);
    hev_car_t *car = hev_car_create(&cfg->car, &locks, cfg->soc0_frac, err, err_len);
    if (!car)
        return -1;
    vcu_state_t vs;
    int32_t soc0_ppm = cfg->vcu_soc0_exact ? (int32_t)lround(cfg->soc0_frac * 1e6) : -1;
    vcu_init(&vs, &coef, soc0_ppm, hev_car_outputs(car)->pack_voltage_sensor_mv);
    double run_s = run_length_s(cfg), wall0 = wall_now_s();
    long steps = lround((cfg->rest_s + run_s) / cfg->dt_s);
    int rc = 0, first = 1, stopped = 0;
    for (long k = 0; k < steps && rc == 0; k++) {
        double t = (double)k * cfg->dt_s;
        vcu_outputs_t vo;
        int prev_engine = vs.engine_state;
        rc = run_step(cfg, &coef, car, &vs, locks, t, &vo, err, err_len);
        if (rc != 0)
            break;
        if (vo.engine_state == VCU_ENGINE_RUNNING && prev_engine != VCU_ENGINE_RUNNING)
            sum->engine_starts++;
        hev_run_sample_t x;
        hev_record_fill(&x, t + cfg->dt_s - cfg->rest_s, &vo, hev_car_outputs(car));
        if (cfg->vcu.mode == VCU_MODE_DRIVE_CYCLE && cfg->cycle) /* at the instant the VCU used */
            x.cycle_mps = drive_cycle_speed_mps(cfg->cycle, (float)(t - cfg->rest_s));
        if (t + 1e-9 >= cfg->rest_s) {
            hev_record_add(sum, &x, first, cfg->dt_s);
            first = 0;
            if (on_sample && on_sample(ctx, &x) != 0) {
                stopped = 1;
                break;
            }
        }
    }
    finish_summary(sum, car, stopped ? -1.0 : run_s, wall0);
    hev_car_destroy(car);
    return rc ? -1 : 0;
}
