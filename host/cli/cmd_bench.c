/* hevlab bench sim: the supervisor against the simulated bench; trace, summary, plots. */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "common/vehicle/bench_laws.h"
#include "host/cli/cli.h"
#include "host/files/cycle_file.h"
#include "host/bench/driver_model.h"
#include "host/bench/driver_replay.h"
#include "host/util/host_error.h"
#include "host/util/json_out.h"
#include "host/files/plant_file.h"
#include "host/sink/plot.h"
#include "host/bench/sim_drive.h"
#include "host/bench/trace_metrics.h"
#include "host/bench/trace_write.h"
#include "common/base/units.h"
#include "host/files/vehicle_file.h"

int cmd_bench(int argc, char **argv);

#define DRIVER_MODEL_BW_RADPS 2.0f /* project default: a calm human driver */
#define J_PER_WH 3600.0

typedef struct {
    const char *bench, *cycle, *out, *driver, *shaft;
    sup_mode_t mode;
    int brake;       /* -1 = the bench file's policy */
    int feedforward; /* 1 default */
    double period_ms, duration_s;
    bool json, plots;
} bench_opts_t;

static void bench_help(FILE *f)
{
    fputs("usage: hevlab bench sim --bench FILE --cycle NAME|FILE --out DIR [options]\n\n"
          "Runs the supervisory controller against the simulated bench (PMSM drive + DC-machine\n"
          "dynamometer + shaft + DC source, SUNDIALS CVODE) and writes DIR/trace.csv,\n"
          "DIR/summary.json and PNG plots (gnuplot).\n\n"
          "options:\n"
          "  --bench FILE          bench/vehicle INI file or name (bench_a, bench_b)\n"
          "  --cycle NAME|FILE     drive cycle (udds, hwfet, ... or a CSV)\n"
          "  --mode drive-cycle|driver   emulation mode (default drive-cycle)\n"
          "  --driver model|replay:TRACE.csv   driver-mode pedal source (default model); replay\n"
          "                        feeds TRACE.csv's dm_torque_nm column\n"
          "  --brake on|off        braking model (default: the file's [brake] policy)\n"
          "  --period-ms MS        control period, 0.1 to 50 (default 10; at most half the\n"
          "                        drives' 100 ms dead-man)\n"
          "  --duration S          simulate only the first S seconds (default: whole cycle)\n"
          "  --feedforward on|off  torque feed-forward to the speed-controlled drive (default on)\n"
          "  --shaft torsional|rigid   override the file's [shaft] model\n"
          "  --no-plots            skip the PNG plots\n"
          "  --out DIR             output directory (created)\n"
          "  --json                print the summary as one JSON object on stdout\n\n"
          "A progress bar is drawn on stderr when stderr is a terminal and the run takes\n"
          "longer than a second. Exit status: 0 ok, 1 run failed (solver), 2 bad input.\n",
          f);
}

static int need_value(int i, int argc, char **argv)
{
    if (i + 1 >= argc)
        return cli_usage_error("bench sim: option %s needs a value", argv[i]);
    return 0;
}

static int on_off(const char *opt, const char *v, int *out)
{
    if (!strcmp(v, "on"))
        *out = 1;
    else if (!strcmp(v, "off"))
        *out = 0;
    else
        return cli_usage_error("bench sim: %s must be on or off, not '%s'", opt, v);
    return 0;
}

static int parse_opts(int argc, char **argv, bench_opts_t *o)
{
    *o = (bench_opts_t){.mode = SUP_MODE_DRIVE_CYCLE, .brake = -1, .feedforward = 1,
                        .period_ms = 10.0, .plots = true, .driver = "model"};
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--json")) {
            o->json = true;
            continue;
        }
        if (!strcmp(a, "--no-plots")) {
            o->plots = false;
            continue;
        }
        if (strncmp(a, "--", 2))
            return cli_usage_error("bench sim: unexpected argument '%s' (see --help)", a);
        static const char *const with_value[] = {"--bench", "--cycle", "--out", "--driver",
                                                 "--shaft", "--mode", "--brake", "--feedforward",
                                                 "--period-ms", "--duration", NULL};
        bool known = false;
        for (const char *const *w = with_value; *w; w++)
            known = known || !strcmp(a, *w);
        if (!known)
            return cli_usage_error("bench sim: unknown option '%s' (see --help)", a);
        if (need_value(i, argc, argv))
            return EXIT_BAD_INPUT;
        const char *v = argv[++i];
        if (!strcmp(a, "--bench"))
            o->bench = v;
        else if (!strcmp(a, "--cycle"))
            o->cycle = v;
        else if (!strcmp(a, "--out"))
            o->out = v;
        else if (!strcmp(a, "--driver"))
            o->driver = v;
        else if (!strcmp(a, "--shaft"))
            o->shaft = v;
        else if (!strcmp(a, "--mode")) {
            if (!strcmp(v, "drive-cycle"))
                o->mode = SUP_MODE_DRIVE_CYCLE;
            else if (!strcmp(v, "driver"))
                o->mode = SUP_MODE_DRIVER;
            else
                return cli_usage_error("bench sim: --mode must be drive-cycle or driver, not '%s'",
                                       v);
        } else if (!strcmp(a, "--brake")) {
            if (on_off(a, v, &o->brake))
                return EXIT_BAD_INPUT;
        } else if (!strcmp(a, "--feedforward")) {
            if (on_off(a, v, &o->feedforward))
                return EXIT_BAD_INPUT;
        } else if (!strcmp(a, "--period-ms")) {
            /* The simulated drives trip their 100 ms dead-man when a reference is 100 ms late:
             * a 100 ms period tripped it at the first tick. */
            if (!cli_parse_double(v, &o->period_ms) || o->period_ms < 0.1 || o->period_ms > 50.0)
                return cli_usage_error("bench sim: --period-ms must be a number in [0.1, 50] "
                                       "(the drives' dead-man is 100 ms), not '%s'", v);
        } else if (!strcmp(a, "--duration")) {
            if (!cli_parse_double(v, &o->duration_s) || !(o->duration_s > 0.0) ||
                o->duration_s > 1e6)
                return cli_usage_error("bench sim: --duration must be a positive number of "
                                       "seconds, not '%s'", v);
        } else {
            return cli_usage_error("bench sim: unknown option '%s' (see --help)", a);
        }
    }
    if (!o->bench || !o->cycle || !o->out)
        return cli_usage_error("bench sim: --bench, --cycle and --out are required (see --help)");
    if (o->shaft && strcmp(o->shaft, "torsional") && strcmp(o->shaft, "rigid"))
        return cli_usage_error("bench sim: --shaft must be torsional or rigid, not '%s'", o->shaft);
    if (strcmp(o->driver, "model") && strncmp(o->driver, "replay:", 7))
        return cli_usage_error("bench sim: --driver must be model or replay:TRACE.csv, not '%s'",
                               o->driver);
    if (o->mode == SUP_MODE_DRIVE_CYCLE && strcmp(o->driver, "model"))
        return cli_usage_error("bench sim: --driver applies to --mode driver only");
    return 0;
}

static int make_dir(const char *dir)
{
    char buf[PATH_MAX];
    snprintf(buf, sizeof buf, "%s", dir);
    for (char *p = buf + 1; *p; p++) {
        if (*p == '/') {
            *p = '\0';
            if (mkdir(buf, 0777) && errno != EEXIST)
                return -1;
            *p = '/';
        }
    }
    if (mkdir(buf, 0777) && errno != EEXIST)
        return -1;
    return 0;
}

/* Removes the outputs of an earlier run in dir, so a failed run never leaves a stale summary
 * or trace that looks like its own result. 0, or -1 with errno. */
static int clear_outputs(const char *dir)
{
    static const char *const outputs[] = {"trace.csv", "summary.json", "speed.png", "torque.png",
                                          "braking.png", "energy.png", NULL};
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
} progress_t;

static double mono_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void progress_cb(void *user, double t_s, double duration_s)
{
    progress_t *p = user;
    if (!p->tty || mono_s() - p->wall0_s < 1.0)
        return;
    int pct = (int)(100.0 * t_s / duration_s);
    char bar[41];
    for (int i = 0; i < 40; i++)
        bar[i] = i < pct * 40 / 100 ? '#' : '.';
    bar[40] = '\0';
    fprintf(stderr, "\rbench sim [%s] %3d%% (t = %.0f / %.0f s)", bar, pct, t_s, duration_s);
    p->shown = true;
}

/* Results computed from the run, for the summary. */
typedef struct {
    double consumed_wh, recovered_wh, net_wh, friction_wh;
    double max_dm, min_dm, max_dyno, min_dyno;
    double min_speed_mps;         /* lowest bench speed: negative = the bench ran backwards */
    double dm_saturated_s;        /* time the DM sat at its peak torque (the cycle needs more) */
    speed_metrics_t speed;
    double dyno_wh, pmsm_cu_wh, inverter_wh, viscous_wh, damping_wh, stored_wh, residual_wh,
        residual_pct;
} bench_results_t;

static int compute_results(const vehicle_params_t *v, const sim_row_t *rows, size_t n,
                           const sim_run_result_t *r, double dm_peak_nm, bench_results_t *b)
{
    memset(b, 0, sizeof *b);
    const bench_plant_outputs_t *f = &r->final;
    b->consumed_wh = f->dc_positive_j / J_PER_WH;
    b->recovered_wh = f->dc_negative_j / J_PER_WH;
    b->net_wh = b->consumed_wh + b->recovered_wh;
    b->friction_wh = -r->friction_j / J_PER_WH;
    b->max_dm = b->max_dyno = -1e30;
    b->min_dm = b->min_dyno = 1e30;
    b->min_speed_mps = 1e30;
    double *t = malloc(n * sizeof *t), *ref = malloc(n * sizeof *ref), *drv = malloc(n * sizeof *drv);
    if (!t || !ref || !drv) {
        free(t);
        free(ref);
        free(drv);
        return -1;
    }
    for (size_t i = 0; i < n; i++) {
        const supervisor_sample_t *s = &rows[i].sup;
        b->max_dm = fmax(b->max_dm, s->dm_torque_nm);
        b->min_dm = fmin(b->min_dm, s->dm_torque_nm);
        b->max_dyno = fmax(b->max_dyno, s->dyno_torque_nm);
        b->min_dyno = fmin(b->min_dyno, s->dyno_torque_nm);
        t[i] = s->t_s;
        ref[i] = s->speed_ref_mps;
        drv[i] = rows[i].speed_mps;
        b->min_speed_mps = fmin(b->min_speed_mps, rows[i].speed_mps);
        if (i + 1 < n && fabs(s->dm_torque_nm) >= dm_peak_nm - 0.01)
            b->dm_saturated_s += rows[i + 1].sup.t_s - s->t_s;
    }
    speed_metrics_compute(v, t, ref, drv, n, &b->speed);
    free(t);
    free(ref);
    free(drv);
    b->dyno_wh = f->dyno_absorbed_j / J_PER_WH;
    b->pmsm_cu_wh = f->pmsm_copper_j / J_PER_WH;
    b->inverter_wh = f->inverter_j / J_PER_WH;
    b->viscous_wh = f->viscous_j / J_PER_WH;
    b->damping_wh = f->damping_j / J_PER_WH;
    b->stored_wh = f->stored_j / J_PER_WH;
    b->residual_wh = b->net_wh - (b->dyno_wh + b->pmsm_cu_wh + b->inverter_wh + b->viscous_wh +
                                  b->damping_wh + b->stored_wh);
    b->residual_pct = b->consumed_wh > 0.0 ? 100.0 * b->residual_wh / b->consumed_wh : 0.0;
    return 0;
}

static void write_summary(FILE *f, const bench_opts_t *o, const vehicle_params_t *v, bool brake,
                          const sim_run_result_t *r, const bench_results_t *b, double duration_s)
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
    json_bool(&j, "safety_stop", r->safety_stop);
    json_num(&j, "safety_stop_t_s", r->safety_stop ? r->safety_stop_t_s : 0.0);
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
    json_int(&j, "steps", r->counts.steps);
    json_int(&j, "rhs_evals", r->counts.rhs_evals);
    json_int(&j, "jac_evals", r->counts.jac_evals);
    json_int(&j, "lin_setups", r->counts.lin_setups);
    json_int(&j, "err_test_fails", r->counts.err_test_fails);
    json_int(&j, "nonlin_conv_fails", r->counts.nonlin_fails);
    json_int(&j, "reinits", r->counts.reinits);
    json_int(&j, "ticks", (long long)r->ticks);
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
    json_num(&j, "wall_s", r->wall_s);
    json_num(&j, "realtime_ratio", r->wall_s > 0.0 ? duration_s / r->wall_s : 0.0);
    json_end(&j);
}

/* Column numbers of trace.csv (trace_write.c) used by the plots: numeric columns with "every"
 * keep gnuplot fast on 137k rows (named columns are 10x slower). */
static void plot_all(const char *dir, const char *title, const bench_results_t *b, size_t rows)
{
    char script[4096], err[200];
    const char *term = plot_png_terminal();
    unsigned every = rows > 20000 ? (unsigned)(rows / 20000) : 1u;
    static const char *const plots[][3] = {
        {"speed.png", "speed (m/s)",
         "'%s/trace.csv' using 1:2 every %u with lines lw 2 title 'reference', "
         "'' using 1:3 every %u with lines title 'actual (DM)'"},
        {"torque.png", "torque (N m)",
         "'%s/trace.csv' using 1:9 every %u with lines title 'DM actual', "
         "'' using 1:11 every %u with lines title 'dyno actual (+ = resisting)'"},
        {"braking.png", "torque (N m)",
         "'%s/trace.csv' using 1:12 every %u with lines title 'regen (DM, motor shaft)', "
         "'' using 1:(-$13) every %u with lines title 'front friction (wheel, shown negative)', "
         "'' using 1:(-$14) every %u with lines title 'rear friction (wheel, shown negative)'"},
    };
    for (size_t i = 0; i < sizeof plots / sizeof plots[0]; i++) {
        char data[1024];
        snprintf(data, sizeof data, plots[i][2], dir, every, every, every);
        snprintf(script, sizeof script,
                 "%sset termoption noenhanced\nset output '%s/%s'\nset datafile separator ','\nset grid\nset title '%s'\n"
                 "set xlabel 'time (s)'\nset ylabel '%s'\nplot %s\n",
                 term, dir, plots[i][0], title, plots[i][1], data);
        if (plot_run(script, err, sizeof err))
            fprintf(stderr, "hevlab: bench sim: plot %s skipped: %s\n", plots[i][0], err);
    }
    snprintf(script, sizeof script,
             "%sset termoption noenhanced\nset output '%s/energy.png'\nset grid ytics\nset title '%s: energy'\n"
             "set ylabel 'Wh'\nset style fill solid 0.6\nset boxwidth 0.6\n"
             "set xtics ('consumed' 0, 'recovered' 1, 'net' 2, 'lost to friction' 3)\n"
             "set xrange [-0.5:3.5]\n$E << EOD\n0 %.3f\n1 %.3f\n2 %.3f\n3 %.3f\nEOD\n"
             "plot $E using 1:2 with boxes notitle, $E using 1:2:(sprintf('%%.1f', $2)) "
             "with labels offset 0,1 notitle\n",
             term, dir, title, b->consumed_wh, b->recovered_wh, b->net_wh, b->friction_wh);
    if (plot_run(script, err, sizeof err))
        fprintf(stderr, "hevlab: bench sim: plot energy.png skipped: %s\n", err);
}

static int setup_driver(const bench_opts_t *o, const vehicle_params_t *v, const cycle_data_t *c,
                        driver_model_t *model, driver_replay_t *replay, driver_if_t *out)
{
    char err[512];
    if (!strncmp(o->driver, "replay:", 7)) {
        if (driver_replay_load(replay, o->driver + 7, "dm_torque_nm", err, sizeof err))
            return cli_usage_error("bench sim: --driver: %s", err);
        driver_replay_bind(replay, out);
        return 0;
    }
    if (driver_model_init(model, v, &c->cycle, DRIVER_MODEL_BW_RADPS, v->motor_peak_torque_nm))
        return cli_usage_error("bench sim: driver model: invalid vehicle parameters");
    driver_model_bind(model, out);
    return 0;
}

static int run_sim(const bench_opts_t *o)
{
    char err[512];
    vehicle_params_t v;
    if (vehicle_load(o->bench, &v, err, sizeof err))
        return cli_usage_error("%s", err);
    bench_plant_params_t pp;
    if (plant_file_load(o->bench, &v, &pp, err, sizeof err))
        return cli_usage_error("%s", err);
    if (o->shaft)
        pp.shaft.rigid = !strcmp(o->shaft, "rigid");
    cycle_data_t cyc;
    if (cycle_load(o->cycle, &cyc, err, sizeof err))
        return cli_usage_error("%s", err);
    driver_model_t model;
    driver_replay_t replay = {0};
    driver_if_t driver = {0};
    int rc = EXIT_OK;
    if (o->mode == SUP_MODE_DRIVER && (rc = setup_driver(o, &v, &cyc, &model, &replay, &driver))) {
        cycle_free(&cyc);
        return rc;
    }
    if (o->brake < 0 && v.brake.policy == BRAKE_POLICY_NONE) {
        /* The supervisor has the braking model (split) or the DM braking alone (all-regen);
         * friction-only braking would silently become all-regen, the opposite. */
        cycle_free(&cyc);
        driver_replay_free(&replay);
        return cli_usage_error("%s: [brake] policy = none (friction only) is not emulated by the "
                               "bench: give --brake on or --brake off", o->bench);
    }
    bool brake = o->brake < 0 ? v.brake.policy == BRAKE_POLICY_SPLIT : o->brake == 1;
    double period = o->period_ms / 1000.0;
    double cycle_s = drive_cycle_duration_s(&cyc.cycle);
    if (o->duration_s > cycle_s + 1e-9) {
        cycle_free(&cyc);
        driver_replay_free(&replay);
        return cli_usage_error("bench sim: --duration %g s is longer than the cycle (%g s)",
                               o->duration_s, cycle_s);
    }
    double duration = o->duration_s > 0.0 ? o->duration_s : cycle_s;
    /* Beyond its drives' speed limits the plant cannot follow the cycle: it used to end in a
     * misleading "too much work: loosen [solver] tolerances" (ev_compact on UDDS at 116 s). */
    double v_max = drive_cycle_speed_mps(&cyc.cycle, (float)duration);
    for (uint32_t i = 0; i < cyc.count && cyc.time_s[i] - cyc.time_s[0] <= duration; i++)
        v_max = fmax(v_max, cyc.speed_mps[i]);
    double w_need = bench_motor_radps_from_vehicle_mps(&v.bench, (float)v_max);
    double w_lim = fmin(pp.pmsm.loop.speed_max_radps, pp.dcm.loop.speed_max_radps);
    if (w_need > w_lim) {
        cycle_free(&cyc);
        driver_replay_free(&replay);
        return cli_usage_error("bench sim: %s at %.1f m/s needs %.0f rpm at the motor; the simulated "
                               "drives reach %.0f rpm (DM) and %.0f rpm (dyno)",
                               o->cycle, v_max, w_need * 60.0 / (2.0 * M_PI),
                               pp.pmsm.loop.speed_max_radps * 60.0 / (2.0 * M_PI),
                               pp.dcm.loop.speed_max_radps * 60.0 / (2.0 * M_PI));
    }
    if (replay.table.rows) {
        /* Past its end the replay would hold its last torque for the rest of the run. */
        double t_end = csv_table_at(&replay.table, replay.table.rows - 1, replay.col_t);
        if (t_end < duration - period) {
            cycle_free(&cyc);
            driver_replay_free(&replay);
            return cli_usage_error("bench sim: --driver replay trace ends at %g s, the run at %g s "
                                   "(record it over the whole run, or give --duration)",
                                   t_end, duration);
        }
    }
    uint32_t every = period >= 0.01 ? 1u : (uint32_t)lround(0.01 / period);
    size_t cap = (size_t)(duration / period / every) + 4;
    sim_row_t *rows = calloc(cap, sizeof *rows);
    if (!rows) {
        cycle_free(&cyc);
        driver_replay_free(&replay);
        fprintf(stderr, "hevlab: bench sim: out of memory for %zu trace rows\n", cap);
        return EXIT_FAILURE_RUN;
    }
    if (make_dir(o->out) || clear_outputs(o->out)) {
        int e = errno;
        free(rows);
        cycle_free(&cyc);
        driver_replay_free(&replay);
        return cli_usage_error("bench sim: cannot use --out %s (%s)", o->out, strerror(e));
    }
    progress_t prog = {.wall0_s = mono_s(), .tty = isatty(2) != 0};
    sim_run_config_t cfg = {.plant = &pp, .duration_s = duration, .record_every = every,
                            .rows = rows, .rows_capacity = cap, .progress = progress_cb,
                            .progress_user = &prog};
    cfg.sup = (supervisor_params_t){.mode = o->mode, .braking_model = brake,
                                    .period_s = (float)period, .vehicle = &v,
                                    .cycle = &cyc.cycle, .driver = driver,
                                    .dm_torque_max_nm = v.motor_peak_torque_nm,
                                    .torque_feedforward = o->feedforward != 0};
    sim_run_result_t res;
    int run_rc = sim_run(&cfg, &res, err, sizeof err);
    if (prog.shown)
        fputc('\n', stderr);
    /* A safety stop keeps what was recorded up to it (trace, summary, plots), then fails. */
    bool safety_stop = run_rc == SIM_RUN_FAULT;
    char stop_msg[512] = "";
    if (safety_stop)
        snprintf(stop_msg, sizeof stop_msg, "%s", err);
    if (run_rc && !safety_stop) {
        fprintf(stderr, "hevlab: %s%s\n", strncmp(err, "bench sim: ", 11) ? "bench sim: " : "", err);
        rc = EXIT_FAILURE_RUN;
        goto done;
    }
    char path[PATH_MAX], title[256];
    snprintf(title, sizeof title, "%s, %s, %s mode, braking model %s", o->bench, o->cycle,
             o->mode == SUP_MODE_DRIVE_CYCLE ? "drive-cycle" : "driver", brake ? "on" : "off");
    snprintf(path, sizeof path, "%s/trace.csv", o->out);
    if (trace_write_csv(path, title, rows, res.rows, err, sizeof err)) {
        fprintf(stderr, "hevlab: bench sim: %s\n", err);
        rc = EXIT_FAILURE_RUN;
        goto done;
    }
    bench_results_t b;
    if (compute_results(&v, rows, res.rows, &res, v.motor_peak_torque_nm, &b)) {
        fprintf(stderr, "hevlab: bench sim: out of memory\n");
        rc = EXIT_FAILURE_RUN;
        goto done;
    }
    if (!safety_stop && b.dm_saturated_s > 0.0 && b.min_speed_mps < -mps_from_mph(2.0f))
        /* The dyno's law assumes the trace is met; beyond the DM's peak torque its inertia term
         * drives the shaft backwards. Not an error of the program, but never a valid emulation. */
        fprintf(stderr, "hevlab: bench sim: warning: the DM sat at its %.0f N m peak for %.1f s and "
                        "the bench ran backwards (%.1f m/s): the cycle needs more torque than the DM "
                        "has (hevlab road: torque_limited_steps)\n",
                (double)v.motor_peak_torque_nm, b.dm_saturated_s, b.min_speed_mps);
    snprintf(path, sizeof path, "%s/summary.json", o->out);
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "hevlab: bench sim: %s: cannot write (%s)\n", path, strerror(errno));
        rc = EXIT_FAILURE_RUN;
        goto done;
    }
    write_summary(f, o, &v, brake, &res, &b, duration);
    fclose(f);
    if (o->plots)
        plot_all(o->out, title, &b, res.rows);
    if (safety_stop) {
        fprintf(stderr, "hevlab: %s\n", stop_msg);
        rc = EXIT_FAILURE_RUN;
    } else if (o->json) {
        write_summary(stdout, o, &v, brake, &res, &b, duration);
    } else {
        printf("%s\n", title);
        printf("  energy (Wh): consumed %.2f  recovered %.2f  net %.2f  lost to friction %.2f\n",
               b.consumed_wh, b.recovered_wh, b.net_wh, b.friction_wh);
        printf("  DM torque %.1f .. %.1f N m; dyno torque %.1f .. %.1f N m\n", b.min_dm, b.max_dm,
               b.min_dyno, b.max_dyno);
        printf("  speed error rms %.4f m/s, max %.4f m/s; EPA excursions %u (%.2f s)\n",
               b.speed.speed_error_rms_mps, b.speed.speed_error_max_mps, b.speed.epa_excursions,
               b.speed.epa_excursion_s);
        printf("  CVODE %ld steps, %ld RHS evals; %.0fx real time; outputs in %s/\n",
               res.counts.steps, res.counts.rhs_evals, res.wall_s > 0 ? duration / res.wall_s : 0.0,
               o->out);
    }
done:
    free(rows);
    cycle_free(&cyc);
    driver_replay_free(&replay);
    return rc;
}

int cmd_bench(int argc, char **argv)
{
    if (argc < 2)
        return cli_usage_error("bench: no subcommand given (hevlab bench --help lists them)");
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
        fputs("usage: hevlab bench sim [options]   (hevlab bench sim --help)\n"
              "  sim   run the supervisory controller against the simulated bench\n",
              stdout);
        return EXIT_OK;
    }
    if (strcmp(argv[1], "sim"))
        return cli_usage_error("bench: unknown subcommand '%s' (try hevlab bench --help)", argv[1]);
    if (cli_wants_help(argc - 1, argv + 1)) {
        bench_help(stdout);
        return EXIT_OK;
    }
    bench_opts_t o;
    int rc = parse_opts(argc - 1, argv + 1, &o);
    if (rc)
        return rc;
    return run_sim(&o);
}
