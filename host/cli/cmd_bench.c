/* hevlab bench sim: the supervisor against the simulated bench; trace, summary, plots. */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "host/bench/bench_session.h"
#include "host/cli/cli.h"
#include "host/util/host_error.h"

int cmd_bench(int argc, char **argv);


typedef bench_session_opts_t bench_opts_t;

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
          "  --realtime            pace the simulated bench to the wall clock (absolute deadlines,\n"
          "                        CLOCK_MONOTONIC); outputs are written by another thread\n"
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
        if (!strcmp(a, "--realtime")) {
            o->realtime = true;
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
            double us = o->period_ms * 1000.0;
            if (fabs(us - round(us)) > 1e-6)
                return cli_usage_error("bench sim: --period-ms must be a whole number of "
                                       "microseconds, not '%s'", v);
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

static volatile sig_atomic_t interrupted;

static void on_sigint(int sig)
{
    (void)sig;
    interrupted = 1;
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
    /* Ctrl-C ends the run at the next tick: the outputs are kept up to there. */
    o.stop = &interrupted;
    struct sigaction sa = {.sa_handler = on_sigint};
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    return bench_session_run(&o);
}
