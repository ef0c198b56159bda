/* hevlab bench sim: the supervisor against the simulated bench; trace, summary, plots. */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "host/bench/bench_session.h"
#include "host/cli/cli.h"
#include "host/hil/hil_rig.h"
#include "host/util/host_error.h"

int cmd_bench(int argc, char **argv);

typedef bench_session_opts_t bench_opts_t;

static void bench_help(FILE *f)
{
    fputs(
        "usage: hevlab bench sim --bench FILE --cycle NAME|FILE --out DIR [options]\n\n"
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
        "longer than a second. Ctrl-C or SIGTERM ends the run at the next tick with trace,\n"
        "summary (\"interrupted\": true) and plots kept. Exit status: 0 ok, 1 run failed\n"
        "(solver, a write error, a full stdout), tripped or interrupted, 2 bad input.\n",
        f);
}

static void run_help(FILE *f)
{
    fputs(
        "usage: hevlab bench run --bus URI --bench FILE --cycle NAME|FILE --out DIR [options]\n\n"
        "Runs the supervisory controller against CANopen CiA 402 drives (docs/hil.md): boots and\n"
        "configures the nodes by SDO, then per period sends SYNC, takes the drives' TPDOs, runs\n"
        "the supervisor and sends the RPDOs. Writes the same trace.csv, summary.json and plots as\n"
        "bench sim, plus the bus and timing figures (summary.json's \"hil\" object).\n\n"
        "options (and every option of bench sim but --shaft):\n"
        "  --bus URI             socketcan:IFACE, udp:GROUP[:PORT] or mem:NAME\n"
        "  --drives sim          the simulated drives in this process (mem: only): lockstep,\n"
        "                        faster than real time, unless --realtime\n"
        "  --boot-timeout-ms MS  wait for the nodes' boot-up (default 3000)\n"
        "  --drop-pct P          with --drives sim: the drives lose P %% of the frames (test)\n"
        "  --fault-at S          with --drives sim: the DM drive faults at S seconds (test)\n\n"
        "Any trip (heartbeat or TPDO timeout, EMCY, NMT state, bus-off, consecutive overruns)\n"
        "brings both drives to quick stop at 0 N m and keeps the outputs up to the trip.\n"
        "Exit status: 0 ok, 1 run failed or tripped, 2 bad input.\n",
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

/* The options only `bench run` has: 1 when a was one of them (i moved past its value), 0 when
 * not, or the exit status of a bad value. */
static int run_opt(int *i, int argc, char **argv, hil_opts_t *h, bool *realtime_given)
{
    const char *a = argv[*i];
    if (!strcmp(a, "--realtime")) {
        *realtime_given = true;
        return 1;
    }
    static const char *const with_value[] = {"--bus",      "--drives",   "--boot-timeout-ms",
                                             "--drop-pct", "--fault-at", NULL};
    bool known = false;
    for (const char *const *w = with_value; *w; w++)
        known = known || !strcmp(a, *w);
    if (!known)
        return 0;
    if (need_value(*i, argc, argv))
        return -EXIT_BAD_INPUT;
    const char *v = argv[++*i];
    double x;
    if (!strcmp(a, "--bus")) {
        h->bus_uri = v;
    } else if (!strcmp(a, "--drives")) {
        if (strcmp(v, "sim"))
            return -cli_usage_error("bench run: --drives must be sim, not '%s'", v);
        h->sim_drives = true;
    } else if (!strcmp(a, "--boot-timeout-ms")) {
        if (!cli_parse_double(v, &x) || x < 1 || x > 60000)
            return -cli_usage_error("bench run: --boot-timeout-ms must be 1 to 60000, not '%s'", v);
        h->boot_timeout_ms = (uint32_t)x;
    } else if (!strcmp(a, "--drop-pct")) {
        if (!cli_parse_double(v, &x) || x < 0 || x > 100)
            return -cli_usage_error("bench run: --drop-pct must be 0 to 100, not '%s'", v);
        h->sim.drop_fraction = x / 100.0;
    } else {
        if (!cli_parse_double(v, &x) || !(x > 0) || x > 1e6)
            return -cli_usage_error("bench run: --fault-at must be a positive time in s, not '%s'",
                                    v);
        h->sim.fault_at_us = (uint64_t)(x * 1e6);
    }
    return 1;
}

static int parse_opts(int argc, char **argv, bench_opts_t *o, hil_opts_t *h)
{
    *o = (bench_opts_t){.mode = SUP_MODE_DRIVE_CYCLE,
                        .brake = -1,
                        .feedforward = 1,
                        .period_ms = 10.0,
                        .plots = true,
                        .driver = "model"};
    bool realtime_given = false;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (h) {
            int r = run_opt(&i, argc, argv, h, &realtime_given);
            if (r < 0)
                return -r;
            if (r)
                continue;
        }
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
        static const char *const with_value[] = {
            "--bench", "--cycle",       "--out",       "--driver",   "--shaft", "--mode",
            "--brake", "--feedforward", "--period-ms", "--duration", NULL};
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
                                       "(the drives' dead-man is 100 ms), not '%s'",
                                       v);
            double us = o->period_ms * 1000.0;
            if (fabs(us - round(us)) > 1e-6)
                return cli_usage_error("bench sim: --period-ms must be a whole number of "
                                       "microseconds, not '%s'",
                                       v);
        } else if (!strcmp(a, "--duration")) {
            if (!cli_parse_double(v, &o->duration_s) || !(o->duration_s > 0.0) ||
                o->duration_s > 1e6)
                return cli_usage_error("bench sim: --duration must be a positive number of "
                                       "seconds, not '%s'",
                                       v);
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
    if (h) {
        if (!h->bus_uri)
            return cli_usage_error("bench run: --bus is required (see --help)");
        if (o->shaft)
            return cli_usage_error(
                "bench run: --shaft is the simulated drives' (hevlab drives sim)");
        if (!h->sim_drives && (h->sim.drop_fraction > 0 || h->sim.fault_at_us))
            return cli_usage_error("bench run: --drop-pct and --fault-at need --drives sim");
        h->realtime = realtime_given || !h->sim_drives;
    }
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
        fputs("usage: hevlab bench sim|run [options]   (hevlab bench sim --help)\n"
              "  sim   run the supervisory controller against the simulated bench\n"
              "  run   run it against CANopen CiA 402 drives on a bus (hevlab bench run --help)\n",
              stdout);
        return EXIT_OK;
    }
    bool run = !strcmp(argv[1], "run");
    if (strcmp(argv[1], "sim") && !run)
        return cli_usage_error("bench: unknown subcommand '%s' (try hevlab bench --help)", argv[1]);
    if (cli_wants_help(argc - 1, argv + 1)) {
        if (run)
            run_help(stdout);
        else
            bench_help(stdout);
        return EXIT_OK;
    }
    bench_opts_t o;
    hil_opts_t h = hil_opts_default();
    int rc = parse_opts(argc - 1, argv + 1, &o, run ? &h : NULL);
    if (rc)
        return rc;
    /* the bench file's [hil] section: bench run's limits and guard thresholds */
    char lerr[512];
    if (run && hil_limits_load(o.bench, &h.limits, lerr, sizeof lerr))
        return cli_usage_error("%s", lerr);
    static hil_rig_t rig; /* large; lives for the one run of the process */
    bench_rig_t provider;
    if (run) {
        provider = hil_rig_bind(&rig, &h);
        o.rig = &provider;
        o.realtime = false; /* the rig paces itself (SYNC clock) */
    }
    /* Ctrl-C ends the run at the next tick: the outputs are kept up to there. */
    o.stop = &interrupted;
    struct sigaction sa = {.sa_handler = on_sigint};
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    return bench_session_run(&o);
}
