/* A bench session: files, the simulated bench, sinks, the loop, summary and report. */
#include "host/bench/bench_session.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "common/base/units.h"
#include "common/vehicle/bench_laws.h"
#include "host/bench/bench_loop.h"
#include "host/bench/bench_stats.h"
#include "host/bench/driver_live.h"
#include "host/bench/driver_model.h"
#include "host/bench/driver_replay.h"
#include "host/bench/rt_clock.h"
#include "host/bench/sim_bench.h"
#include "host/cli/cli.h"
#include "host/files/cycle_file.h"
#include "host/files/plant_file.h"
#include "host/files/vehicle_file.h"
#include "host/sink/bench_plot_sink.h"
#include "host/sink/bench_trace_sink.h"
#include "host/sink/sink_thread.h"
#include "host/util/host_error.h"
#include "host/util/json_out.h"
#include "host/util/make_dirs.h"

#define DRIVER_MODEL_BW_RADPS 2.0f /* project default: a calm human driver */

/* The command in messages: "bench sim", or the rig's ("bench run"). */
static const char *who(const bench_session_opts_t *o)
{
    return o->rig ? o->rig->name : "bench sim";
}

/* Everything a run owns; bench_session_free() releases whatever was made, once. */
typedef struct {
    vehicle_params_t v;
    bench_plant_params_t pp;
    cycle_data_t cyc;
    bool have_cycle;
    driver_model_t model;
    driver_replay_t replay;
    driver_live_t live;
    bool have_live;
    driver_if_t driver;
    sim_bench_t sb;
    bool have_bench;
    bool have_rig; /* o->rig was opened: close it once */
    bench_trace_sink_t trace;
    bool have_trace;
    bench_plot_sink_t plots;
    bool have_plots;
    bench_stats_t stats;
    bool have_stats;
    sink_fan_t fan;
    sample_sink_t fan_sink, trace_sink, plot_sink, stats_sink;
    sink_thread_t thread;
    bool have_thread;
    rt_clock_t rt;
    bench_loop_result_t loop;
    bench_plant_counts_t counts;
    bool brake, safety_stop;
    double safety_stop_t_s, duration_s;
} bench_session_t;

static void bench_session_free(bench_session_t *ss, const bench_session_opts_t *o)
{
    if (ss->have_rig && o->rig)
        o->rig->close(o->rig->ctx);
    if (ss->have_thread)
        sink_thread_free(&ss->thread);
    if (ss->have_plots && ss->plots.pts)
        free(ss->plots.pts);
    if (ss->have_trace && ss->trace.f)
        fclose(ss->trace.f);
    if (ss->have_stats)
        bench_stats_free(&ss->stats);
    if (ss->have_bench)
        sim_bench_destroy(&ss->sb);
    if (ss->have_cycle)
        cycle_free(&ss->cyc);
    driver_replay_free(&ss->replay);
    if (ss->have_live)
        driver_live_stop(&ss->live);
}

/* Removes the outputs of an earlier run in dir, so a failed run never leaves a stale summary
 * or trace that looks like its own result. 0, or -1 with errno. */
static int clear_outputs(const char *dir)
{
    static const char *const outputs[] = {"trace.csv",   "summary.json", "speed.png", "torque.png",
                                          "braking.png", "energy.png",   NULL};
    for (const char *const *o = outputs; *o; o++) {
        char path[PATH_MAX];
        snprintf(path, sizeof path, "%s/%s", dir, *o);
        if (unlink(path) && errno != ENOENT)
            return -1;
    }
    return 0;
}

typedef struct {
    double wall0_s;
    bool tty, shown;
    const char *who;
} progress_t;

static double mono_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void progress_cb(void *user, uint64_t t_us, uint64_t duration_us)
{
    progress_t *p = user;
    double t_s = (double)t_us / 1e6, duration_s = (double)duration_us / 1e6;
    if (!p->tty || mono_s() - p->wall0_s < 1.0)
        return;
    int pct = (int)(100.0 * t_s / duration_s);
    char bar[41];
    for (int i = 0; i < 40; i++)
        bar[i] = i < pct * 40 / 100 ? '#' : '.';
    bar[40] = '\0';
    fprintf(stderr, "\r%s [%s] %3d%% (t = %.0f / %.0f s)", p->who, bar, pct, t_s, duration_s);
    p->shown = true;
}

static void write_summary(FILE *f, const bench_session_opts_t *o, const vehicle_params_t *v,
                          bool brake, const bench_session_t *ss, const bench_results_t *b,
                          double duration_s)
{
    json_out_t j;
    json_begin(&j, f);
    json_str(&j, "bench", o->bench);
    json_str(&j, "cycle", o->cycle);
    json_str(&j, "mode", o->mode == SUP_MODE_DRIVE_CYCLE ? "drive-cycle" : "driver");
    json_str(&j, "driver", o->mode == SUP_MODE_DRIVER ? o->driver : "none");
    json_bool(&j, "braking_model", brake);
    json_bool(&j, "torque_feedforward", o->feedforward != 0);
    json_num(&j, "period_ms", o->period_ms);
    json_num(&j, "duration_s", duration_s);
    json_key_object(&j, "energy_wh");
    json_num(&j, "consumed", b->consumed_wh);
    json_num(&j, "recovered", b->recovered_wh);
    json_num(&j, "net", b->net_wh);
    json_num(&j, "friction", b->friction_wh);
    json_close(&j);
    json_num(&j, "max_dm_torque_nm", b->max_dm);
    json_num(&j, "min_dm_torque_nm", b->min_dm);
    json_num(&j, "max_dyno_torque_nm", b->max_dyno);
    json_num(&j, "min_dyno_torque_nm", b->min_dyno);
    json_num(&j, "min_speed_mps", b->min_speed_mps);
    json_bool(&j, "safety_stop", ss->safety_stop);
    json_num(&j, "safety_stop_t_s", ss->safety_stop ? ss->safety_stop_t_s : 0.0);
    /* SIGINT/SIGTERM: the figures are of the run up to there (duration_s stays the one asked) */
    bool interrupted = ss->loop.end == BENCH_END_STOPPED;
    json_bool(&j, "interrupted", interrupted);
    json_num(&j, "interrupted_t_s", interrupted ? (double)ss->loop.end_t_us / 1e6 : 0.0);
    json_num(&j, "dm_torque_saturated_s", b->dm_saturated_s);
    json_num(&j, "speed_error_rms_mps", b->speed.speed_error_rms_mps);
    json_num(&j, "speed_error_max_mps", b->speed.speed_error_max_mps);
    json_key_object(&j, "epa_tolerance");
    json_num(&j, "band_mph", 2.0);
    json_num(&j, "window_s", TRACE_EPA_WINDOW_S);
    json_int(&j, "excursions", b->speed.epa_excursions);
    json_num(&j, "excursion_s", b->speed.epa_excursion_s);
    json_close(&j);
    json_key_object(&j, "drive_quality");
    json_num(&j, "ER_pct", b->speed.j2951.er_pct);
    json_num(&j, "DR_pct", b->speed.j2951.dr_pct);
    json_num(&j, "EER_pct", b->speed.j2951.eer_pct);
    json_num(&j, "ASCR_pct", b->speed.j2951.ascr_pct);
    json_num(&j, "IWR_pct", b->speed.j2951.iwr_pct);
    json_num(&j, "RMSSE_kmh", b->speed.j2951.rmsse_kmh);
    json_close(&j);
    json_key_object(&j, "cvode");
    json_int(&j, "steps", ss->counts.steps);
    json_int(&j, "rhs_evals", ss->counts.rhs_evals);
    json_int(&j, "jac_evals", ss->counts.jac_evals);
    json_int(&j, "lin_setups", ss->counts.lin_setups);
    json_int(&j, "err_test_fails", ss->counts.err_test_fails);
    json_int(&j, "nonlin_conv_fails", ss->counts.nonlin_fails);
    json_int(&j, "reinits", ss->counts.reinits);
    json_int(&j, "ticks", (long long)ss->loop.ticks);
    json_close(&j);
    json_key_object(&j, "inertia_wheel_kgm2");
    json_num(&j, "computed", v->inertia_wheel_computed_kgm2);
    json_num(&j, "effective", v->inertia_wheel_kgm2);
    json_close(&j);
    json_key_object(&j, "ledger_closure_wh");
    json_num(&j, "dc_net", b->net_wh);
    json_num(&j, "dyno_absorbed", b->dyno_wh);
    json_num(&j, "pmsm_copper", b->pmsm_cu_wh);
    json_num(&j, "inverter_and_standby", b->inverter_wh);
    json_num(&j, "viscous", b->viscous_wh);
    json_num(&j, "shaft_damping", b->damping_wh);
    json_num(&j, "stored_end", b->stored_wh);
    json_num(&j, "residual", b->residual_wh);
    json_num(&j, "residual_pct_of_consumed", b->residual_pct);
    json_close(&j);
    json_num(&j, "wall_s", ss->loop.wall_s);
    json_num(&j, "realtime_ratio", ss->loop.wall_s > 0.0 ? duration_s / ss->loop.wall_s : 0.0);
    if (ss->have_live) {
        const driver_live_t *l = &ss->live;
        json_key_object(&j, "live_input");
        json_str(&j, "kind", l->kind == DRIVER_LIVE_KEYS ? "keys" : "stdin");
        json_int(&j, "lines", (long long)l->line);
        json_num(&j, "deadman_s", l->deadman_s);
        json_int(&j, "deadman_entries", l->silences);
        json_num(&j, "deadman_first_t_s", l->silences ? l->first_silent_t_s : 0.0);
        json_bool(&j, "deadman_at_end", l->silent);
        json_close(&j);
    }
    if (o->rig && o->rig->summary)
        o->rig->summary(o->rig->ctx, &j);
    json_end(&j);
}

static int setup_driver(const bench_session_opts_t *o, bench_session_t *ss)
{
    char err[512];
    const vehicle_params_t *v = &ss->v;
    if (!strncmp(o->driver, "replay:", 7)) {
        if (driver_replay_load(&ss->replay, o->driver + 7, "dm_torque_nm", err, sizeof err))
            return cli_usage_error("%s: --driver: %s", who(o), err);
        if (csv_table_cut_note(&ss->replay.table, o->driver + 7, err, sizeof err))
            fprintf(stderr, "hevlab: %s: --driver: %s\n", who(o), err);
        driver_replay_bind(&ss->replay, &ss->driver);
        return 0;
    }
    bool keys = !strcmp(o->driver, "keys");
    if (keys || !strcmp(o->driver, "stdin")) {
        if (!o->estop)
            return cli_usage_error("%s: --driver %s is bench run's (live input ends in an "
                                   "E-stop of the CANopen bench)",
                                   who(o), o->driver);
        if (driver_live_start(&ss->live, keys ? DRIVER_LIVE_KEYS : DRIVER_LIVE_STREAM, 0,
                              o->lockstep, v->motor_peak_torque_nm, o->deadman_ms, o->estop, stderr,
                              err, sizeof err))
            return cli_usage_error("%s: %s", who(o), err);
        ss->have_live = true;
        ss->live.signal = o->estop_signal;
        driver_live_bind(&ss->live, &ss->driver);
        return 0;
    }
    if (driver_model_init(&ss->model, v, &ss->cyc.cycle, DRIVER_MODEL_BW_RADPS,
                          v->motor_peak_torque_nm))
        return cli_usage_error("%s: driver model: invalid vehicle parameters", who(o));
    driver_model_bind(&ss->model, &ss->driver);
    return 0;
}

/* Loads and checks everything the run needs: 0, or the exit status with its one-line message. */
static int prepare(const bench_session_opts_t *o, bench_session_t *ss)
{
    char err[512];
    if (vehicle_load(o->bench, &ss->v, err, sizeof err))
        return cli_usage_error("%s", err);
    if (plant_file_load(o->bench, &ss->v, &ss->pp, err, sizeof err))
        return cli_usage_error("%s", err);
    if (o->shaft)
        ss->pp.shaft.rigid = !strcmp(o->shaft, "rigid");
    if (cycle_load(o->cycle, &ss->cyc, err, sizeof err))
        return cli_usage_error("%s", err);
    ss->have_cycle = true;
    int rc;
    if (o->mode == SUP_MODE_DRIVER && (rc = setup_driver(o, ss)))
        return rc;
    if (o->brake < 0 && ss->v.brake.policy == BRAKE_POLICY_NONE)
        /* The supervisor has the braking model (split) or the DM braking alone (all-regen);
         * friction-only braking would silently become all-regen, the opposite. */
        return cli_usage_error("%s: [brake] policy = none (friction only) is not emulated by the "
                               "bench: give --brake on or --brake off",
                               o->bench);
    ss->brake = o->brake < 0 ? ss->v.brake.policy == BRAKE_POLICY_SPLIT : o->brake == 1;
    double period = o->period_ms / 1000.0;
    double cycle_s = drive_cycle_duration_s(&ss->cyc.cycle);
    if (o->duration_s > cycle_s + 1e-9)
        return cli_usage_error("%s: --duration %g s is longer than the cycle (%g s)", who(o),
                               o->duration_s, cycle_s);
    ss->duration_s = o->duration_s > 0.0 ? o->duration_s : cycle_s;
    double duration = ss->duration_s;
    /* Beyond its drives' speed limits the plant cannot follow the cycle: it used to end in a
     * misleading "too much work: loosen [solver] tolerances" (ev_compact on UDDS at 116 s). */
    const cycle_data_t *cyc = &ss->cyc;
    double v_max = drive_cycle_speed_mps(&cyc->cycle, (float)duration);
    for (uint32_t i = 0; i < cyc->count && cyc->time_s[i] - cyc->time_s[0] <= duration; i++)
        v_max = fmax(v_max, cyc->speed_mps[i]);
    double w_need = bench_motor_radps_from_vehicle_mps(&ss->v.bench, (float)v_max);
    const bench_plant_params_t *pp = &ss->pp;
    double w_lim = fmin(pp->pmsm.loop.speed_max_radps, pp->dcm.loop.speed_max_radps);
    if (w_need > w_lim)
        return cli_usage_error("%s: %s at %.1f m/s needs %.0f rpm at the motor; the simulated "
                               "drives reach %.0f rpm (DM) and %.0f rpm (dyno)",
                               who(o), o->cycle, v_max, w_need * 60.0 / (2.0 * M_PI),
                               pp->pmsm.loop.speed_max_radps * 60.0 / (2.0 * M_PI),
                               pp->dcm.loop.speed_max_radps * 60.0 / (2.0 * M_PI));
    if (ss->replay.table.rows) {
        /* Past its end the replay would hold its last torque for the rest of the run. */
        double t_end = csv_table_at(&ss->replay.table, ss->replay.table.rows - 1, ss->replay.col_t);
        if (t_end < duration - period)
            return cli_usage_error("%s: --driver replay trace ends at %g s, the run at %g s "
                                   "(record it over the whole run, or give --duration)",
                                   who(o), t_end, duration);
    }
    if (make_dirs(o->out, NULL, 0) || clear_outputs(o->out)) {
        int e = errno;
        return cli_usage_error("%s: cannot use --out %s (%s)", who(o), o->out, strerror(e));
    }
    return 0;
}

/* The sinks of a run: trace.csv, the statistics, the plots; behind a ring when paced. */
static int open_sinks(const bench_session_opts_t *o, bench_session_t *ss, const char *title,
                      size_t expected_samples)
{
    char err[512], path[PATH_MAX];
    sink_fan_init(&ss->fan);
    snprintf(path, sizeof path, "%s/trace.csv", o->out);
    if (bench_trace_sink_open(&ss->trace, path, title, err, sizeof err)) {
        fprintf(stderr, "hevlab: %s: %s\n", who(o), err);
        return EXIT_FAILURE_RUN;
    }
    ss->have_trace = true;
    ss->trace_sink = bench_trace_sink_bind(&ss->trace);
    sink_fan_add(&ss->fan, &ss->trace_sink);
    bench_stats_init(&ss->stats, &ss->v, ss->v.motor_peak_torque_nm);
    ss->have_stats = true;
    ss->stats_sink = bench_stats_bind(&ss->stats);
    sink_fan_add(&ss->fan, &ss->stats_sink);
    if (o->plots) {
        if (bench_plot_sink_open(&ss->plots, o->out, title, expected_samples)) {
            fprintf(stderr, "hevlab: %s: out of memory for the plots\n", who(o));
            return EXIT_FAILURE_RUN;
        }
        ss->have_plots = true;
        ss->plot_sink = bench_plot_sink_bind(&ss->plots);
        sink_fan_add(&ss->fan, &ss->plot_sink);
    }
    ss->fan_sink = sink_fan_bind(&ss->fan);
    return 0;
}

int bench_session_run(const bench_session_opts_t *o)
{
    bench_session_t ss_storage;
    bench_session_t *ss = &ss_storage;
    memset(ss, 0, sizeof *ss);
    char err[512];
    int rc = prepare(o, ss);
    if (rc)
        goto done;
    double period = o->period_ms / 1000.0;
    uint32_t period_us = (uint32_t)llround(o->period_ms * 1000.0);
    uint32_t every = period >= 0.01 ? 1u : (uint32_t)lround(0.01 / period);
    uint64_t duration_us = (uint64_t)llround(ss->duration_s * 1e6);
    size_t expected = (size_t)(duration_us / period_us / every) + 2;
    char title[256];
    snprintf(title, sizeof title, "%s, %s, %s mode, braking model %s", o->bench, o->cycle,
             o->mode == SUP_MODE_DRIVE_CYCLE ? "drive-cycle" : "driver", ss->brake ? "on" : "off");
    if ((rc = open_sinks(o, ss, title, expected)))
        goto done;
    bench_rig_parts_t parts = {0};
    if (o->rig) {
        if (o->rig->open(o->rig->ctx, &ss->v, &ss->pp, period_us, duration_us / period_us + 1,
                         &parts, err, sizeof err)) {
            ss->have_rig = true; /* close() frees what open() made before it failed */
            clear_outputs(o->out);
            fprintf(stderr, "hevlab: %s: %s\n", o->rig->name, err);
            rc = EXIT_FAILURE_RUN;
            goto done;
        }
        ss->have_rig = true;
    } else {
        if (sim_bench_create(&ss->sb, &ss->pp, period_us, err, sizeof err)) {
            fprintf(stderr, "hevlab: %s: %s\n", who(o), err);
            rc = EXIT_FAILURE_RUN;
            goto done;
        }
        ss->have_bench = true;
        parts = (bench_rig_parts_t){.dm = &ss->sb.dm,
                                    .dyno = &ss->sb.dyno,
                                    .clock = &ss->sb.clock,
                                    .meter = &ss->sb.meter,
                                    .plant = &ss->sb.plant,
                                    .ring = o->realtime};
    }
    const sample_sink_t *sink = &ss->fan_sink;
    const bench_clock_t *clock = parts.clock;
    sample_sink_t ring_sink;
    bench_clock_t rt;
    if (o->realtime || parts.ring) {
        /* paced: the files are written by another thread, the tick only pushes into a ring */
        if (sink_thread_start(&ss->thread, 1u << 14, &ss->fan_sink, err, sizeof err)) {
            fprintf(stderr, "hevlab: %s: %s\n", who(o), err);
            rc = EXIT_FAILURE_RUN;
            goto done;
        }
        ss->have_thread = true;
        ring_sink = sink_thread_bind(&ss->thread);
        if (parts.trace_dropped)
            *parts.trace_dropped = &ss->thread.ring.dropped;
        sink = &ring_sink;
        if (!o->rig) {
            rt = rt_clock_bind(&ss->rt, period_us, &ss->sb.clock);
            clock = &rt;
        }
    }
    supervisor_params_t sp = {.mode = o->mode,
                              .braking_model = ss->brake,
                              .period_us = period_us,
                              .period_s = (float)period,
                              .vehicle = &ss->v,
                              .cycle = &ss->cyc.cycle,
                              .driver = ss->driver,
                              .dm_torque_max_nm = ss->v.motor_peak_torque_nm,
                              .torque_feedforward = o->feedforward != 0};
    progress_t prog = {.wall0_s = mono_s(),
                       .tty = isatty(2) != 0 && !o->realtime && !ss->have_live,
                       .who = who(o)};
    bench_loop_config_t lc = {.sup = &sp,
                              .dm = parts.dm,
                              .dyno = parts.dyno,
                              .clock = clock,
                              .meter = parts.meter,
                              .sink = sink,
                              .duration_us = duration_us,
                              .record_every = every,
                              .progress = progress_cb,
                              .progress_user = &prog,
                              .stop = o->stop};
    int run_rc = bench_loop_run(&lc, &ss->loop, err, sizeof err);
    if (prog.shown)
        fputc('\n', stderr);
    if (ss->have_live) /* what the live input still has to say comes before the report */
        driver_live_stop(&ss->live);
    /* the rig's slow side (its capture) is closed before the summary counts it */
    char finish_err[512] = "";
    int finish_rc =
        o->rig && o->rig->finish ? o->rig->finish(o->rig->ctx, finish_err, sizeof finish_err) : 0;
    if (parts.plant)
        bench_plant_counts(parts.plant, &ss->counts);
    char close_err[512] = "";
    int close_rc = sink->close(sink->ctx, close_err, sizeof close_err);
    ss->have_trace = false; /* closed by the fan-out */
    if (ss->have_plots)
        ss->plots.pts = NULL;
    /* A fault keeps what was recorded up to it (trace, summary, plots), then fails. */
    bool fault = ss->loop.end == BENCH_END_FAULT;
    ss->safety_stop = fault;
    ss->safety_stop_t_s = ss->loop.last.sup.t_s;
    if (run_rc && !fault) {
        /* a failed run leaves no partial trace that could pass for a result */
        clear_outputs(o->out);
        fprintf(stderr, "hevlab: %s: %s\n", who(o), err);
        rc = EXIT_FAILURE_RUN;
        goto done;
    }
    if (close_rc) {
        fprintf(stderr, "hevlab: %s: %s\n", who(o), close_err);
        rc = EXIT_FAILURE_RUN;
        goto done;
    }
    if (bench_stats_finish(&ss->stats)) {
        fprintf(stderr, "hevlab: %s: out of memory\n", who(o));
        rc = EXIT_FAILURE_RUN;
        goto done;
    }
    const bench_results_t *b = &ss->stats.r;
    const vehicle_params_t *v = &ss->v;
    if (!fault && b->dm_saturated_s > 0.0 && b->min_speed_mps < -mps_from_mph(2.0f))
        /* The dyno's law assumes the trace is met; beyond the DM's peak torque its inertia term
         * drives the shaft backwards. Not an error of the program, but never a valid emulation. */
        fprintf(stderr,
                "hevlab: %s: warning: the DM sat at its %.0f N m peak for %.1f s and "
                "the bench ran backwards (%.1f m/s): the cycle needs more torque than the DM "
                "has (hevlab road: torque_limited_steps)\n",
                who(o), (double)v->motor_peak_torque_nm, b->dm_saturated_s, b->min_speed_mps);
    char path[PATH_MAX];
    snprintf(path, sizeof path, "%s/summary.json", o->out);
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "hevlab: %s: %s: cannot write (%s)\n", who(o), path, strerror(errno));
        rc = EXIT_FAILURE_RUN;
        goto done;
    }
    write_summary(f, o, v, ss->brake, ss, b, ss->duration_s);
    if (fclose(f)) {
        fprintf(stderr, "hevlab: %s: %s: write failed (%s)\n", who(o), path, strerror(errno));
        rc = EXIT_FAILURE_RUN;
        goto done;
    }
    if (fault) {
        const supervisor_state_t *st = &ss->loop.state;
        if (ss->loop.status == SUP_FAULT_REVERSE)
            fprintf(stderr,
                    "hevlab: %s: safety stop at t = %.2f s: the bench ran backwards "
                    "(%.2f m/s): the cycle needs more torque than the DM has; both drives "
                    "set to 0 N m (trace kept up to the stop)\n",
                    who(o), ss->safety_stop_t_s, (double)st->fault_speed_mps);
        else
            fprintf(stderr,
                    "hevlab: %s: stopped at t = %.2f s: %s (%s, error code 0x%04x); "
                    "both drives held at 0 N m (trace kept up to the stop)\n",
                    who(o), ss->safety_stop_t_s, sup_status_name(ss->loop.status),
                    drive_state_name(st->fault_drive_state), st->fault_code);
        if (o->rig && o->rig->report)
            o->rig->report(o->rig->ctx, stderr);
        rc = EXIT_FAILURE_RUN;
    } else if (o->json) {
        write_summary(stdout, o, v, ss->brake, ss, b, ss->duration_s);
    } else {
        printf("%s\n", title);
        printf("  energy (Wh): consumed %.2f  recovered %.2f  net %.2f  lost to friction %.2f\n",
               b->consumed_wh, b->recovered_wh, b->net_wh, b->friction_wh);
        printf("  DM torque %.1f .. %.1f N m; dyno torque %.1f .. %.1f N m\n", b->min_dm, b->max_dm,
               b->min_dyno, b->max_dyno);
        printf("  speed error rms %.4f m/s, max %.4f m/s; EPA excursions %u (%.2f s)\n",
               b->speed.speed_error_rms_mps, b->speed.speed_error_max_mps, b->speed.epa_excursions,
               b->speed.epa_excursion_s);
        double wall = ss->loop.wall_s;
        printf("  CVODE %ld steps, %ld RHS evals; %.0fx real time; outputs in %s/\n",
               ss->counts.steps, ss->counts.rhs_evals, wall > 0 ? ss->duration_s / wall : 0.0,
               o->out);
        if (o->realtime && !o->rig)
            printf("  paced: %llu ticks, %llu overruns, latest wake-up %.0f us late; %llu samples "
                   "dropped\n",
                   (unsigned long long)ss->rt.ticks, (unsigned long long)ss->rt.overruns,
                   (double)ss->rt.late_max_ns / 1e3,
                   (unsigned long long)sink_thread_dropped(&ss->thread));
        if (o->rig && o->rig->report)
            o->rig->report(o->rig->ctx, stdout);
    }
    if (fflush(stdout) != 0 || ferror(stdout)) { /* --json or the report into a full disk or pipe */
        fprintf(stderr, "hevlab: %s: writing to stdout failed: %s\n", who(o), strerror(errno));
        rc = EXIT_FAILURE_RUN;
        goto done;
    }
    if (finish_rc) {
        fprintf(stderr, "hevlab: %s: %s\n", who(o), finish_err);
        rc = EXIT_FAILURE_RUN;
    }
    if (ss->loop.end == BENCH_END_STOPPED) {
        fprintf(stderr,
                "hevlab: %s: interrupted at t = %.2f s (trace and summary kept up "
                "to there)\n",
                who(o), (double)ss->loop.end_t_us / 1e6);
        rc = EXIT_FAILURE_RUN;
    }
done:
    bench_session_free(ss, o);
    return rc;
}
