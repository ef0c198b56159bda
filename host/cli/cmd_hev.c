/* `hevlab hev`: the small-scale HEV (sub-table: sim; others add monitor, fil). */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "host/cli/cli.h"
#include "host/hev/hev_run.h"
#include "host/hev/hev_session.h"
#include "host/util/host_error.h"

int cmd_hev(int argc, char **argv);

static const char hev_sim_help[] =
    "usage: hevlab hev sim --config electric|series|parallel|split --cycle NAME|FILE --out DIR\n"
    "                      [--scale-max-mph F] [--repeat N] [--mode drive-cycle|driver --dial "
    "TRACE.csv]\n"
    "                      [--soc0 F] [--vcu-soc0-exact] [--soc-window LO,HI] [--cs-level F]\n"
    "                      [--car FILE.ini] [--trace-hz F] [--no-plots] [--json]\n\n"
    "Runs the common/ vehicle control unit in closed loop with the simulated small-scale HEV\n"
    "(SUNDIALS CVODE plant, sim/hev/hev_car) at 100 Hz and writes DIR/trace.csv, DIR/summary.json "
    "and\n"
    "four PNG plots (a speed, b component speeds, c currents, d SOC).\n"
    "  --config C         powertrain: electric, series (thermostat), parallel (power follower),\n"
    "                     split (charge depleting then sustaining)\n"
    "  --cycle NAME|FILE  built-in cycle (udds ...) or a cycle file; in driver mode it is "
    "optional\n"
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
    "Bad input: one line on stderr naming what and where, exit status 2. A run failure: exit 1.\n"
    "Ctrl-C or SIGTERM ends the run after the current step: trace, summary.json (\"interrupted\":\n"
    "true) and plots are kept up to there, exit status 1. The trace is written in whole rows at\n"
    "least once a second, so even a killed run (kill -9) leaves whole rows.\n";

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

static int opt_config(hev_sim_opts_t *o, const char *v)
{
    o->config_name = v;
    return 0;
}
static int opt_cycle(hev_sim_opts_t *o, const char *v)
{
    o->cycle = v;
    return 0;
}
static int opt_out(hev_sim_opts_t *o, const char *v)
{
    o->out = v;
    return 0;
}
static int opt_dial(hev_sim_opts_t *o, const char *v)
{
    o->dial = v;
    return 0;
}
static int opt_car(hev_sim_opts_t *o, const char *v)
{
    o->car = v;
    return 0;
}
static int opt_scale(hev_sim_opts_t *o, const char *v)
{
    return num_opt("--scale-max-mph", v, 0, 200, &o->scale_mph);
}
static int opt_soc0(hev_sim_opts_t *o, const char *v)
{
    return num_opt("--soc0", v, 0, 1, &o->soc0);
}
static int opt_trace_hz(hev_sim_opts_t *o, const char *v)
{
    return num_opt("--trace-hz", v, 0.01, 100, &o->trace_hz);
}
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
    if (!cli_parse_soc_window(v, &o->soc_lo, &o->soc_hi))
        return cli_usage_error(
            "hev sim: --soc-window needs LO,HI with 0 <= LO < HI <= 1 (got '%s')", v);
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
    {"--config", opt_config, 0},
    {"--cycle", opt_cycle, 0},
    {"--out", opt_out, 0},
    {"--dial", opt_dial, 0},
    {"--car", opt_car, 0},
    {"--scale-max-mph", opt_scale, 0},
    {"--soc0", opt_soc0, 0},
    {"--trace-hz", opt_trace_hz, 0},
    {"--cs-level", opt_cs, 0},
    {"--repeat", opt_repeat, 0},
    {"--mode", opt_mode, 0},
    {"--soc-window", opt_window, 0},
    {"--vcu-soc0-exact", FLAG(vcu_exact)},
    {"--no-plots", FLAG(no_plots)},
    {"--json", FLAG(json)},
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
            return cli_usage_error("hev sim: unknown argument '%s' (hevlab hev sim --help)",
                                   argv[i]);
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
        return cli_usage_error(o->mode == VCU_MODE_DRIVER
                                   ? "hev sim: driver mode needs --dial TRACE.csv"
                                   : "hev sim: --cycle NAME|FILE is required");
    return 0;
}

static const char *const hev_config_names[VCU_CONFIG_COUNT] = {"electric", "series", "parallel",
                                                               "split"};

static int config_from_name(const char *name, vcu_config_t *out)
{
    for (int i = 0; i < VCU_CONFIG_COUNT; i++)
        if (!strcmp(name, hev_config_names[i])) {
            *out = (vcu_config_t)i;
            return 0;
        }
    return cli_usage_error("hev sim: --config '%s' is not electric, series, parallel or split",
                           name);
}

static volatile sig_atomic_t hev_interrupted;

static void on_stop_signal(int sig)
{
    (void)sig;
    hev_interrupted = 1;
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
    if (rc)
        return rc;
    /* Ctrl-C or SIGTERM ends the run after the current step: the outputs are kept up to there. */
    o.stop = &hev_interrupted;
    struct sigaction sa = {.sa_handler = on_stop_signal};
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    return hev_sim_session_run(&o, config);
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
