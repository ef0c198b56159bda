/* Simulated drives (over sim/bench/bench_plant) behind the drive seam, and the simulated-bench loop. */
#include "host/bench/sim_drive.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

static int sd_commit(sim_drive_t *d)
{
    bench_plant_command(d->plant, d->id, &d->cmd);
    return 0;
}

static int sd_set_mode(void *ctx, drive_mode_t mode)
{
    sim_drive_t *d = ctx;
    if (d->tripped)
        return -1;
    if (mode != DRIVE_MODE_TORQUE && mode != DRIVE_MODE_SPEED)
        return -1;
    d->cmd.mode = mode == DRIVE_MODE_SPEED ? PLANT_MODE_SPEED : PLANT_MODE_TORQUE;
    /* a new mode starts from where the machine is: no step */
    d->cmd.reference = mode == DRIVE_MODE_SPEED ? bench_plant_speed_radps(d->plant, d->id)
                                                : bench_plant_torque_nm(d->plant, d->id);
    d->cmd.reference_rate = 0.0;
    return sd_commit(d);
}

static int sd_set_reference(void *ctx, float reference, float rate)
{
    sim_drive_t *d = ctx;
    if (d->tripped || !isfinite(reference) || !isfinite(rate))
        return -1;
    d->last_reference_s = d->now_s;
    d->cmd.reference = reference;
    d->cmd.reference_rate = rate;
    return sd_commit(d);
}

static int sd_set_torque_ff(void *ctx, float torque_nm)
{
    sim_drive_t *d = ctx;
    if (!isfinite(torque_nm))
        return -1;
    d->cmd.torque_ff_nm = torque_nm;
    return sd_commit(d);
}

static int sd_set_torque_limits(void *ctx, float min_nm, float max_nm)
{
    sim_drive_t *d = ctx;
    if (!(min_nm <= max_nm))
        return -1;
    if (d->cmd.torque_min_nm == min_nm && d->cmd.torque_max_nm == max_nm)
        return 0;
    d->cmd.torque_min_nm = min_nm;
    d->cmd.torque_max_nm = max_nm;
    return sd_commit(d);
}

static float sd_speed(void *ctx)
{
    sim_drive_t *d = ctx;
    return (float)bench_plant_speed_radps(d->plant, d->id);
}

static float sd_torque(void *ctx)
{
    sim_drive_t *d = ctx;
    return (float)bench_plant_torque_nm(d->plant, d->id);
}

void sim_drive_bind(sim_drive_t *d, bench_plant_t *plant, plant_drive_id_t id, drive_if_t *out)
{
    d->plant = plant;
    d->id = id;
    d->cmd = *bench_plant_command_of(plant, id);
    d->now_s = 0.0;
    d->last_reference_s = 0.0;
    d->deadman_s = SIM_DRIVE_DEADMAN_S;
    d->tripped = false;
    *out = (drive_if_t){.ctx = d,
                        .name = id == PLANT_DRIVE_DM ? "sim-pmsm" : "sim-dcm",
                        .set_mode = sd_set_mode,
                        .set_reference = sd_set_reference,
                        .set_torque_feedforward = sd_set_torque_ff,
                        .set_torque_limits = sd_set_torque_limits,
                        .speed_radps = sd_speed,
                        .torque_nm = sd_torque};
}

bool sim_drive_watch(sim_drive_t *d, double t_s)
{
    d->now_s = t_s;
    if (!d->tripped && t_s - d->last_reference_s > d->deadman_s) {
        d->tripped = true;
        d->cmd.mode = PLANT_MODE_TORQUE;
        d->cmd.reference = 0.0;
        d->cmd.reference_rate = 0.0;
        d->cmd.torque_ff_nm = 0.0;
        sd_commit(d);
    }
    return d->tripped;
}

static double now_s(clockid_t id)
{
    struct timespec ts;
    clock_gettime(id, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void record(const sim_run_config_t *cfg, sim_run_result_t *res, const bench_plant_t *plant,
                   const supervisor_sample_t *s, double friction_j)
{
    if (res->rows >= cfg->rows_capacity)
        return;
    sim_row_t *r = &cfg->rows[res->rows++];
    r->sup = *s;
    bench_plant_outputs(plant, &r->plant);
    r->friction_j = friction_j;
    const vehicle_params_t *v = cfg->sup.vehicle;
    r->speed_mps = r->plant.omega_dm_radps * v->wheel_radius_m / v->gear_ratio;
}

int sim_run(const sim_run_config_t *cfg, sim_run_result_t *res, char *err, size_t err_len)
{
    memset(res, 0, sizeof *res);
    const supervisor_params_t *sp = &cfg->sup;
    if (!(cfg->duration_s > 0.0) || !(sp->period_s > 0.0f) || cfg->record_every < 1) {
        snprintf(err, err_len, "bench sim: duration and period must be positive");
        return -1;
    }
    bench_plant_t plant;
    if (bench_plant_create(&plant, cfg->plant, 0.0, 0.0, err, err_len))
        return -1;
    sim_drive_t dm_sim, dyno_sim;
    drive_if_t dm, dyno;
    sim_drive_bind(&dm_sim, &plant, PLANT_DRIVE_DM, &dm);
    sim_drive_bind(&dyno_sim, &plant, PLANT_DRIVE_DYNO, &dyno);
    supervisor_state_t st;
    if (supervisor_init(&st, sp, &dm, &dyno)) {
        snprintf(err, err_len, "bench sim: supervisor parameters invalid (period, vehicle, brake "
                               "geometry or driver)");
        bench_plant_destroy(&plant);
        return -1;
    }
    double period = round((double)sp->period_s * 1e9) / 1e9; /* 0.01f -> 0.01 */
    uint64_t n = (uint64_t)ceil(cfg->duration_s / period - 1e-9);
    double gear = sp->vehicle->gear_ratio;
    double friction_j = 0.0;
    double wall0 = now_s(CLOCK_MONOTONIC);
    int rc = 0;
    for (uint64_t k = 0;; k++) {
        double t = (double)k * period;
        sim_drive_watch(&dm_sim, t);
        sim_drive_watch(&dyno_sim, t);
        supervisor_sample_t s;
        int tick_rc = supervisor_tick(&st, sp, &dm, &dyno, (float)t, &s);
        if (tick_rc == SUP_FAULT) {
            record(cfg, res, &plant, &s, friction_j);
            snprintf(err, err_len, "bench sim: safety stop at t = %.2f s: the bench ran backwards "
                     "(%.2f m/s): the cycle needs more torque than the DM has; both drives set to "
                     "0 N m (trace kept up to the stop)", (double)st.fault_t_s,
                     (double)st.fault_speed_mps);
            res->safety_stop = true;
            res->safety_stop_t_s = st.fault_t_s;
            rc = SIM_RUN_FAULT;
            break;
        }
        if (tick_rc) {
            snprintf(err, err_len, "bench sim: a drive refused a command at t = %.3f s", t);
            rc = -1;
            break;
        }
        if (k % cfg->record_every == 0 || k == n)
            record(cfg, res, &plant, &s, friction_j);
        if (k == n)
            break;
        double a0 = bench_plant_angle_dm_rad(&plant);
        if (bench_plant_advance(&plant, (double)(k + 1) * period, err, err_len)) {
            rc = -1;
            break;
        }
        double da = bench_plant_angle_dm_rad(&plant) - a0;
        friction_j += (s.friction_front_wheel_nm + s.friction_rear_wheel_nm) * da / gear;
        res->ticks = k + 1;
        if (cfg->progress && (k & 255u) == 0)
            cfg->progress(cfg->progress_user, t, cfg->duration_s);
    }
    res->deadman_tripped = dm_sim.tripped || dyno_sim.tripped;
    res->wall_s = now_s(CLOCK_MONOTONIC) - wall0;
    bench_plant_counts(&plant, &res->counts);
    bench_plant_outputs(&plant, &res->final);
    res->friction_j = friction_j;
    bench_plant_destroy(&plant);
    return rc;
}
