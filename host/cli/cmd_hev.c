/* `hevlab hev`: the small-scale HEV (sub-table: sim; others add monitor, fil). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "host/cli/cli.h"
#include "host/files/cycle_file.h"
#include "host/files/hev_car_file.h"
#include "host/files/hev_dial_file.h"
#include "host/hev/hev_plots.h"
#include "host/hev/hev_run.h"
#include "host/hev/hev_trace.h"
#include "host/util/host_error.h"
#include "host/util/json_out.h"
#include "common/base/units.h"

int cmd_hev(int argc, char **argv);

static const char hev_sim_help[] =
    "usage: hevlab hev sim --config electric|series|parallel|split --cycle NAME|FILE --out DIR\n"
    "                      [--scale-max-mph F] [--repeat N] [--mode drive-cycle|driver --dial TRACE.csv]\n"
    "                      [--soc0 F] [--vcu-soc0-exact] [--soc-window LO,HI] [--cs-level F]\n"
    "                      [--car FILE.ini] [--trace-hz F] [--no-plots] [--json]\n\n"
    "Runs the common/ vehicle control unit in closed loop with the simulated small-scale HEV\n"
    "(SUNDIALS CVODE plant, sim/hev/hev_car) at 100 Hz and writes DIR/trace.csv, DIR/summary.json and\n"
    "four PNG plots (a speed, b component speeds, c currents, d SOC).\n"
    "  --config C         powertrain: electric, series (thermostat), parallel (power follower),\n"
    "                     split (charge depleting then sustaining)\n"
    "  --cycle NAME|FILE  built-in cycle (udds ...) or a cycle file; in driver mode it is optional\n"
    "  --scale-max-mph F  scale the cycle so its maximum is F mph (default 10; 0 = as published)\n"
    "  --repeat N         drive the cycle N times back to back (default 1)\n"
    "  --mode M           drive-cycle (default) or driver (reference = dial x 10 mph)\n"
    "  --dial FILE        driver mode: CSV 'time_s,dial_frac' (dial 0..1)\n"
    "  --soc0 F           true initial SOC of the pack, 0..1 (default 0.7); the VCU finds SOC_0\n"
    "                     from the rested pack voltage through the OCV polynomial\n"
    "  --vcu-soc0-exact   tell the VCU soc0 instead\n"
    "  --soc-window LO,HI series thermostat window (default 0.40,0.60)\n"
    "  --cs-level F       series-parallel charge-sustaining level (default 0.50)\n"
    "  --car FILE         parameter file (default: built-in = data/hev/car.ini)\n"
    "  --trace-hz F       rows per second in trace.csv (default 10; at most 100): every N-th\n"
    "                     100 Hz step, N = round(100 / F), so 30 gives 33.3 rows per second\n"
    "  --no-plots         skip the PNG plots\n"
    "  --json             print the summary as one JSON object on stdout\n"
    "Currents: + consuming, - generating; battery + charging, - discharging.\n"
    "Bad input: one line on stderr naming what and where, exit status 2.\n";

typedef struct {
    const char *config_name, *cycle, *out, *dial, *car;
    double scale_mph, soc0, soc_lo, soc_hi, cs_level, trace_hz;
    long repeat;
    int mode, vcu_exact, no_plots, json, have_window, have_cs;
} hev_sim_opts_t;

typedef int (*opt_fn)(hev_sim_opts_t *o, const char *val);

static int num_opt(const char *name, const char *val, double lo, double hi, double *out)
{
    double d;
    if (!val || !cli_parse_double(val, &d) || d < lo || d > hi)
        return cli_usage_error("hev sim: %s needs a number in [%g, %g] (got '%s')", name, lo, hi,
                               val ? val : "nothing");
    *out = d;
    return 0;
}

static int opt_config(hev_sim_opts_t *o, const char *v) { o->config_name = v; return 0; }
static int opt_cycle(hev_sim_opts_t *o, const char *v) { o->cycle = v; return 0; }
static int opt_out(hev_sim_opts_t *o, const char *v) { o->out = v; return 0; }
static int opt_dial(hev_sim_opts_t *o, const char *v) { o->dial = v; return 0; }
static int opt_car(hev_sim_opts_t *o, const char *v) { o->car = v; return 0; }
static int opt_scale(hev_sim_opts_t *o, const char *v) { return num_opt("--scale-max-mph", v, 0, 200, &o->scale_mph); }
static int opt_soc0(hev_sim_opts_t *o, const char *v) { return num_opt("--soc0", v, 0, 1, &o->soc0); }
static int opt_trace_hz(hev_sim_opts_t *o, const char *v) { return num_opt("--trace-hz", v, 0.01, 100, &o->trace_hz); }
static int opt_cs(hev_sim_opts_t *o, const char *v)
{
    o->have_cs = 1;
    return num_opt("--cs-level", v, 0.05, 0.95, &o->cs_level);
}
static int opt_repeat(hev_sim_opts_t *o, const char *v)
{
    double d = 0;
    int rc = num_opt("--repeat", v, 1, 1000, &d);
    if (rc == 0 && d != floor(d))
        return cli_usage_error("hev sim: --repeat needs a whole number (got '%s')", v);
    o->repeat = (long)d;
    return rc;
}
static int opt_mode(hev_sim_opts_t *o, const char *v)
{
    if (!strcmp(v, "drive-cycle"))
        o->mode = VCU_MODE_DRIVE_CYCLE;
    else if (!strcmp(v, "driver"))
        o->mode = VCU_MODE_DRIVER;
    else
        return cli_usage_error("hev sim: --mode '%s' is not drive-cycle or driver", v);
    return 0;
}
static int opt_window(hev_sim_opts_t *o, const char *v)
{
    char buf[64];
    snprintf(buf, sizeof buf, "%s", v);
    char *comma = strchr(buf, ',');
    if (comma)
        *comma = '\0';
    if (!comma || !cli_parse_double(buf, &o->soc_lo) || !cli_parse_double(comma + 1, &o->soc_hi) ||
        !(o->soc_lo >= 0 && o->soc_lo < o->soc_hi && o->soc_hi <= 1))
        return cli_usage_error("hev sim: --soc-window needs LO,HI with 0 <= LO < HI <= 1 (got '%s')", v);
    o->have_window = 1;
    return 0;
}

typedef struct {
    const char *name;
    opt_fn fn; /* NULL: a flag, set through the flag pointer */
    size_t flag_offset;
} hev_opt_t;

#define FLAG(f) NULL, offsetof(hev_sim_opts_t, f)
static const hev_opt_t hev_sim_opts[] = {
    {"--config", opt_config, 0},     {"--cycle", opt_cycle, 0},       {"--out", opt_out, 0},
    {"--dial", opt_dial, 0},         {"--car", opt_car, 0},           {"--scale-max-mph", opt_scale, 0},
    {"--soc0", opt_soc0, 0},         {"--trace-hz", opt_trace_hz, 0}, {"--cs-level", opt_cs, 0},
    {"--repeat", opt_repeat, 0},     {"--mode", opt_mode, 0},         {"--soc-window", opt_window, 0},
    {"--vcu-soc0-exact", FLAG(vcu_exact)}, {"--no-plots", FLAG(no_plots)}, {"--json", FLAG(json)},
};

static int parse_sim_opts(int argc, char **argv, hev_sim_opts_t *o)
{
    memset(o, 0, sizeof *o);
    o->scale_mph = 10.0;
    o->soc0 = 0.7;
    o->trace_hz = 10.0;
    o->repeat = 1;
    o->mode = VCU_MODE_DRIVE_CYCLE;
    for (int i = 1; i < argc; i++) {
        const hev_opt_t *opt = NULL;
        for (size_t k = 0; k < sizeof hev_sim_opts / sizeof hev_sim_opts[0]; k++)
            if (!strcmp(argv[i], hev_sim_opts[k].name))
                opt = &hev_sim_opts[k];
        if (!opt)
            return cli_usage_error("hev sim: unknown argument '%s' (hevlab hev sim --help)", argv[i]);
        if (!opt->fn) {
            *(int *)((char *)o + opt->flag_offset) = 1;
            continue;
        }
        if (i + 1 >= argc)
            return cli_usage_error("hev sim: %s needs a value", argv[i]);
        int rc = opt->fn(o, argv[++i]);
        if (rc)
            return rc;
    }
    if (!o->config_name)
        return cli_usage_error("hev sim: --config electric|series|parallel|split is required");
    if (!o->out)
        return cli_usage_error("hev sim: --out DIR is required");
    if (o->mode != VCU_MODE_DRIVER && o->dial)
        return cli_usage_error("hev sim: --dial applies to --mode driver only");
    if (o->mode == VCU_MODE_DRIVER ? !o->dial : !o->cycle)
        return cli_usage_error(o->mode == VCU_MODE_DRIVER ? "hev sim: driver mode needs --dial TRACE.csv"
                                                          : "hev sim: --cycle NAME|FILE is required");
    return 0;
}

static const char *const hev_config_names[VCU_CONFIG_COUNT] = {"electric", "series", "parallel", "split"};

static int config_from_name(const char *name, vcu_config_t *out)
{
    for (int i = 0; i < VCU_CONFIG_COUNT; i++)
        if (!strcmp(name, hev_config_names[i])) {
            *out = (vcu_config_t)i;
            return 0;
        }
    return cli_usage_error("hev sim: --config '%s' is not electric, series, parallel or split", name);
}

static void write_summary_json(FILE *f, const char *config, const char *cycle, const hev_run_summary_t *s,
                               const char *dir)
{
    json_out_t j;
    json_begin(&j, f);
    hev_summary_fields(&j, config, cycle, dir, s);
    json_end(&j);
}

static void print_text(const char *config, const hev_run_summary_t *s, const char *dir)
{
    printf("hev sim %s: %.0f s, %.0f m, SOC %.3f -> %.3f (min %.3f, max %.3f), engine on %.0f s "
           "(%ld starts), fuel %.2f g, speed error rms %.4f m/s, %.0fx real time\nwrote %s/trace.csv, "
           "%s/summary.json\n",
           config, s->duration_s, s->distance_m, s->soc_start, s->soc_end, s->soc_min, s->soc_max, s->engine_on_s,
           s->engine_starts, s->fuel_g, s->speed_error_rms_mps, s->realtime_ratio, dir, dir);
}

/* Creates dir and removes an earlier run's outputs in it, so a failed run never leaves a stale
 * summary or plots that look like its own result. */
static int make_dir(const char *dir)
{
    static const char *const outputs[] = {"trace.csv", "summary.json", "plot_a_speed.png",
                                          "plot_b_component_speeds.png", "plot_c_currents.png",
                                          "plot_d_soc.png", NULL};
    char buf[1024];
    snprintf(buf, sizeof buf, "%s", dir);
    for (char *p = buf + 1; *p; p++) { /* parents too, as bench sim does */
        if (*p != '/')
            continue;
        *p = '\0';
        if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
            fprintf(stderr, "hevlab: %s: cannot create directory: %s\n", buf, strerror(errno));
            return EXIT_BAD_INPUT;
        }
        *p = '/';
    }
    struct stat st;
    if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "hevlab: %s: cannot create directory: %s\n", dir, strerror(errno));
        return EXIT_BAD_INPUT;
    }
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        fprintf(stderr, "hevlab: %s: --out is not a directory\n", dir);
        return EXIT_BAD_INPUT;
    }
    for (const char *const *o = outputs; *o; o++) {
        char path[1200];
        snprintf(path, sizeof path, "%s/%s", dir, *o);
        if (unlink(path) != 0 && errno != ENOENT) {
            fprintf(stderr, "hevlab: %s: cannot replace: %s\n", path, strerror(errno));
            return EXIT_BAD_INPUT;
        }
    }
    return 0;
}

/* Loads the parameters, the cycle and the dial into cfg; exit status on failure. */
static int sim_setup(const hev_sim_opts_t *o, vcu_config_t config, hev_run_config_t *cfg, cycle_data_t *cyc,
                     hev_dial_t *dial, int *have_cycle, int *have_dial)
{
    char err[700];
    hev_run_defaults(cfg, config);
    if (o->car && hev_car_file_load(o->car, &cfg->car, &cfg->vcu, err, sizeof err) != 0)
        return fprintf(stderr, "hevlab: %s\n", err), EXIT_BAD_INPUT;
    hev_run_sync_drivetrain(cfg);
    cfg->vcu.mode = (vcu_mode_t)o->mode;
    cfg->soc0_frac = o->soc0;
    cfg->vcu_soc0_exact = o->vcu_exact;
    if (o->have_window) {
        cfg->vcu.thermostat.soc_low_ppm = (int32_t)lround(o->soc_lo * 1e6);
        cfg->vcu.thermostat.soc_high_ppm = (int32_t)lround(o->soc_hi * 1e6);
    }
    if (o->have_cs)
        cfg->vcu.split.cs_soc_ppm = (int32_t)lround(o->cs_level * 1e6);
    if (o->cycle) {
        if (cycle_load(o->cycle, cyc, err, sizeof err) != 0)
            return fprintf(stderr, "hevlab: %s\n", err), EXIT_BAD_INPUT;
        *have_cycle = 1;
        if (o->repeat > 1 && cyc->speed_mps[0] != cyc->speed_mps[cyc->count - 1])
            /* Back to back, the pass's last sample would be replaced by the next pass's first. */
            return cli_usage_error("hev sim: %s: --repeat needs a cycle that ends at its starting "
                                   "speed (%g m/s at the end, %g m/s at the start)",
                                   o->cycle, (double)cyc->speed_mps[cyc->count - 1],
                                   (double)cyc->speed_mps[0]);
        if (o->scale_mph > 0 && drive_cycle_scale_to_max(&cyc->cycle, mps_from_mph((float)o->scale_mph)) != CORE_OK)
            return cli_usage_error("hev sim: cycle '%s' cannot be scaled (all speeds zero?)", o->cycle);
        cyc->cycle.repeat_count = (uint16_t)o->repeat;
        cfg->cycle = &cyc->cycle;
    }
    if (o->dial) {
        if (hev_dial_load(o->dial, dial, err, sizeof err) != 0)
            return fprintf(stderr, "hevlab: %s\n", err), EXIT_BAD_INPUT;
        *have_dial = 1;
        cfg->dial = &dial->trace;
    }
    return vcu_validate(&cfg->vcu) == CORE_OK ? 0
                                               : cli_usage_error("hev sim: the VCU parameters are inconsistent "
                                                                 "(check the SOC window and the strategy sections)");
}

static int sim_execute(const hev_sim_opts_t *o, hev_run_config_t *cfg, const char *cycle_name)
{
    char path[1200], err[700];
    snprintf(path, sizeof path, "%s/trace.csv", o->out);
    hev_trace_t t;
    if (hev_trace_open(&t, path, o->trace_hz) != 0)
        return fprintf(stderr, "hevlab: %s: cannot write: %s\n", path, strerror(errno)), EXIT_BAD_INPUT;
    hev_run_summary_t s;
    sample_sink_t sink = hev_trace_sink_bind(&t);
    int rc = hev_run(cfg, sink_put_hev, &sink, &s, err, (int)sizeof err);
    char close_err[64];
    if (sink.close(sink.ctx, close_err, sizeof close_err) != 0 && rc == 0) {
        rc = -1;
        snprintf(err, sizeof err, "%s: write failed", path);
    }
    if (rc != 0) {
        remove(path); /* a partial trace without a summary is not a result */
        return fprintf(stderr, "hevlab: hev sim: %s\n", err), EXIT_FAILURE_RUN;
    }
    snprintf(path, sizeof path, "%s/summary.json", o->out);
    FILE *f = fopen(path, "w");
    if (!f)
        return fprintf(stderr, "hevlab: %s: cannot write: %s\n", path, strerror(errno)), EXIT_BAD_INPUT;
    write_summary_json(f, o->config_name, cycle_name, &s, o->out);
    fclose(f);
    char title[200];
    snprintf(title, sizeof title, "%s, %s", o->config_name, cycle_name);
    if (!o->no_plots && hev_plots_write(o->out, title, err, sizeof err) != 0)
        return fprintf(stderr, "hevlab: hev sim: plots: %s\n", err), EXIT_FAILURE_RUN;
    if (o->json)
        write_summary_json(stdout, o->config_name, cycle_name, &s, o->out);
    else
        print_text(o->config_name, &s, o->out);
    return EXIT_OK;
}

static int hev_sim(int argc, char **argv)
{
    if (cli_wants_help(argc, argv))
        return fputs(hev_sim_help, stdout), EXIT_OK;
    hev_sim_opts_t o;
    vcu_config_t config;
    int rc = parse_sim_opts(argc, argv, &o);
    if (rc == 0)
        rc = config_from_name(o.config_name, &config);
    if (rc == 0)
        rc = make_dir(o.out);
    if (rc)
        return rc;
    hev_run_config_t cfg;
    cycle_data_t cyc;
    hev_dial_t dial;
    int have_cycle = 0, have_dial = 0;
    rc = sim_setup(&o, config, &cfg, &cyc, &dial, &have_cycle, &have_dial);
    if (rc == 0)
        rc = sim_execute(&o, &cfg, have_cycle ? cyc.name : "dial");
    if (have_cycle)
        cycle_free(&cyc);
    if (have_dial)
        hev_dial_free(&dial);
    return rc;
}

int cmd_hev_fil(int argc, char **argv);     /* host/cli/cmd_hev_fil.c [firmware] */
int cmd_hev_monitor(int argc, char **argv); /* host/cli/cmd_hev_monitor.c [firmware] */

/* Sub-table of `hevlab hev`: one line per subcommand. */
static const cli_command_t hev_subcommands[] = {
    {"sim", "closed-loop simulation of the small-scale HEV over a cycle or a dial trace", hev_sim},
    {"fil", "firmware in the loop: both AVR images in simavr with the simulated car", cmd_hev_fil},
    {"monitor", "read and command a VCU board over its serial port", cmd_hev_monitor},
    {0, 0, 0},
};

static void hev_usage(FILE *f)
{
    fputs("usage: hevlab hev SUBCOMMAND [options]   (hevlab hev SUBCOMMAND --help)\n", f);
    for (const cli_command_t *c = hev_subcommands; c->name; c++)
        fprintf(f, "  %-8s %s\n", c->name, c->summary);
}

int cmd_hev(int argc, char **argv)
{
    if (argc < 2)
        return cli_usage_error("hev: no subcommand given (hevlab hev --help lists them)");
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
        hev_usage(stdout);
        return EXIT_OK;
    }
    for (const cli_command_t *c = hev_subcommands; c->name; c++)
        if (!strcmp(argv[1], c->name))
            return c->run(argc - 1, argv + 1);
    return cli_usage_error("hev: unknown subcommand '%s' (hevlab hev --help)", argv[1]);
}
