/* The bench loop: enable, tick, account friction energy, sample, wait for the next instant. */
#include "host/bench/bench_loop.h"

#include <stdio.h>
#include <string.h>
#include <time.h>

static double mono_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int enable_drives(const bench_loop_config_t *c, bench_loop_result_t *r, char *err,
                         size_t err_len)
{
    for (uint32_t i = 0; i < BENCH_ENABLE_TIMEOUT_TICKS; i++) {
        sup_status_t st = supervisor_enable(&r->state, c->sup, c->dm, c->dyno, 0);
        r->enable_ticks = i;
        if (st == SUP_OK)
            return 0;
        if (st != SUP_ENABLING) {
            r->status = st;
            snprintf(err, err_len, "enabling the drives: %s (%s)", sup_status_name(st),
                     drive_err_name(r->state.drive_err));
            return -1;
        }
        if (c->clock->idle && c->clock->idle(c->clock->ctx, err, err_len))
            return -1;
    }
    drive_feedback_t a = {0}, b = {0};
    c->dm->read(c->dm->ctx, 0, &a);
    c->dyno->read(c->dyno->ctx, 0, &b);
    snprintf(err, err_len,
             "the drives did not reach operation enabled in %u periods (%s: %s, %s: %s)",
             BENCH_ENABLE_TIMEOUT_TICKS, c->dm->name, drive_state_name(a.state), c->dyno->name,
             drive_state_name(b.state));
    return -1;
}

static void emit(const bench_loop_config_t *c, bench_loop_result_t *r, bench_sample_t *s)
{
    if (c->meter)
        c->meter->read(c->meter->ctx, s);
    const vehicle_params_t *v = c->sup->vehicle;
    double omega = s->has_meter ? s->meter.omega_dm_radps : (double)s->sup.omega_dm_radps;
    s->speed_mps = omega * v->wheel_radius_m / v->gear_ratio;
    r->last = *s;
    r->samples++;
    if (c->sink) {
        sample_t x = {.kind = SAMPLE_BENCH};
        x.u.bench = *s;
        if (c->sink->put(c->sink->ctx, &x))
            r->sink_failures++;
    }
}

static void fail_message(const bench_loop_config_t *c, const bench_loop_result_t *r, uint64_t t_us,
                         char *err, size_t err_len)
{
    const char *who = r->status == SUP_ERR_DM_READ || r->status == SUP_ERR_DM_COMMAND
                          ? c->dm->name
                          : c->dyno->name;
    snprintf(err, err_len, "t = %.3f s: %s (%s: %s)", (double)t_us / 1e6,
             sup_status_name(r->status), who, drive_err_name(r->state.drive_err));
}

int bench_loop_run(const bench_loop_config_t *c, bench_loop_result_t *r, char *err, size_t err_len)
{
    memset(r, 0, sizeof *r);
    const supervisor_params_t *sp = c->sup;
    if (c->duration_us == 0 || sp->period_us == 0 || c->record_every < 1) {
        snprintf(err, err_len, "duration and period must be positive");
        r->end = BENCH_END_ERROR;
        return -1;
    }
    r->status = supervisor_init(&r->state, sp);
    if (r->status != SUP_OK) {
        snprintf(err, err_len,
                 "supervisor parameters invalid (period, vehicle, brake geometry or "
                 "driver)");
        r->end = BENCH_END_ERROR;
        return -1;
    }
    double wall0 = mono_s();
    if (enable_drives(c, r, err, err_len)) {
        r->end = BENCH_END_ERROR;
        return -1;
    }
    uint64_t n = (c->duration_us + sp->period_us - 1) / sp->period_us;
    double gear = sp->vehicle->gear_ratio;
    double friction_j = 0.0, pos_prev = 0.0;
    float friction_prev_nm = 0.0f;
    int rc = 0;
    r->end = BENCH_END_DONE;
    for (uint64_t k = 0;; k++) {
        uint64_t t_us = k * sp->period_us;
        if (c->clock->wait_until(c->clock->ctx, t_us, err, err_len)) {
            r->end = BENCH_END_ERROR;
            rc = -1;
            break;
        }
        bench_sample_t s = {.tick = k};
        r->status = supervisor_tick(&r->state, sp, c->dm, c->dyno, t_us, &s.sup);
        r->end_t_us = t_us;
        if (r->status == SUP_ERR_DM_READ || r->status == SUP_ERR_DYNO_READ) {
            fail_message(c, r, t_us, err, err_len);
            r->end = BENCH_END_ERROR;
            rc = -1;
            break;
        }
        /* friction brakes: last tick's torque over the wheel angle since */
        if (k > 0)
            friction_j += (double)friction_prev_nm * (s.sup.dm.position_rad - pos_prev) / gear;
        pos_prev = s.sup.dm.position_rad;
        friction_prev_nm = s.sup.friction_front_wheel_nm + s.sup.friction_rear_wheel_nm;
        s.friction_j = friction_j;
        r->friction_j = friction_j;
        r->ticks = k;
        if (r->status <= SUP_FAULT_REVERSE) {
            emit(c, r, &s);
            snprintf(err, err_len, "t = %.3f s: %s", (double)t_us / 1e6,
                     sup_status_name(r->status));
            r->end = BENCH_END_FAULT;
            rc = -1;
            break;
        }
        if (r->status != SUP_OK) {
            fail_message(c, r, t_us, err, err_len);
            r->end = BENCH_END_ERROR;
            rc = -1;
            break;
        }
        bool stop = c->stop && *c->stop;
        if (k % c->record_every == 0 || k == n || stop)
            emit(c, r, &s);
        if (k == n)
            break;
        if (stop) {
            r->end = BENCH_END_STOPPED;
            break;
        }
        if (c->progress && (k & 255u) == 0)
            c->progress(c->progress_user, t_us, c->duration_us);
    }
    supervisor_stop(&r->state, c->dm, c->dyno, r->end_t_us);
    r->wall_s = mono_s() - wall0;
    return rc;
}
