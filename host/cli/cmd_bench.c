/* hevlab bench sim|run: the supervisor against the simulated bench or CANopen drives; trace,
 * summary, plots. */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "host/bench/bench_session.h"
#include "host/can/can_capture.h"
#include "host/cli/cli.h"
#include "host/files/canopen_file.h"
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
        "bench sim, plus the bus and timing figures (summary.json's \"hil\" object). The bench\n"
        "file's [canopen], [canopen.dm], [canopen.dyno], [canopen.source] sections set the\n"
        "node ids (default 1, 2, 3; master 127), PDO maps, scaling and a node's EDS or DCF\n"
        "(docs/hil.md \"Nodes, PDOs, scaling\"); drives sim reads the same.\n\n"
        "options (and every option of bench sim but --shaft):\n"
        "  --bus URI             socketcan:IFACE, udp:GROUP[:PORT] or mem:NAME\n"
        "  --drives sim          the simulated drives in this process (mem: only): lockstep,\n"
        "                        faster than real time, unless --realtime\n"
        "  --boot-timeout-ms MS  wait for the nodes' boot-up (default 3000)\n"
        "  --drop-pct P          with --drives sim: the drives lose P % of the frames (test)\n"
        "  --fault-at S          with --drives sim: the DM drive faults at S seconds (test)\n"
        "  --capture FILE        every frame in and out of the master to FILE: .log (candump\n"
        "                        -L) or .pcap (LINKTYPE_CAN_SOCKETCAN); written by a thread\n"
        "                        outside the tick, complete up to a trip or a signal\n"
        "  --driver keys|stdin   (with --mode driver) live pedals: keys on the terminal (up/down\n"
        "                        or w/s 10 % steps, 0-9 accelerator 0-90 %, space release, '.'\n"
        "                        hold, e E-stop; real time only), or lines on stdin:\n"
        "                        '[T] accel X', '[T] brake X' (X 0..1), '[T] release',\n"
        "                        '[T] estop', '#' comments; T = bench time in s, required in\n"
        "                        lockstep (the run then waits for the stream); a bad line is\n"
        "                        an E-stop naming its line\n"
        "  --deadman-ms MS       live input silent this long: accelerator released, 10 % brake\n"
        "                        pedal until input is back (default 1000 stdin, 3000 keys)\n\n"
        "Any trip (heartbeat or TPDO timeout, EMCY, NMT state, bus-off, consecutive overruns)\n"
        "brings both drives to quick stop at 0 N m and keeps the outputs up to the trip. So does\n"
        "an E-stop: the e key, an estop line, SIGINT (Ctrl-C), SIGTERM or SIGHUP, taken at the\n"
        "next tick (summary.json: hil.estop, hil.trip_cause). Exit status: 0 ok, 1 run failed,\n"
        "tripped or E-stopped, 2 bad input.\n",
        f);
}

/* The subcommand in messages: "bench sim" or "bench run". */
static const char *cmd = "bench sim";

static int need_value(int i, int argc, char **argv)
{
    if (i + 1 >= argc)
        return cli_usage_error("%s: option %s needs a value", cmd, argv[i]);
    return 0;
}

static int on_off(const char *opt, const char *v, int *out)
{
    if (!strcmp(v, "on"))
        *out = 1;
    else if (!strcmp(v, "off"))
        *out = 0;
    else
        return cli_usage_error("%s: %s must be on or off, not '%s'", cmd, opt, v);
    return 0;
}

/* The options only `bench run` has: 1 when a was one of them (i moved past its value), 0 when
 * not, or the exit status of a bad value. */
static int run_opt(int *i, int argc, char **argv, hil_opts_t *h, bool *realtime_given,
                   uint32_t *deadman_ms)
{
    const char *a = argv[*i];
    if (!strcmp(a, "--realtime")) {
        *realtime_given = true;
        return 1;
    }
    static const char *const with_value[] = {"--bus",        "--drives",   "--boot-timeout-ms",
                                             "--drop-pct",   "--fault-at", "--capture",
                                             "--deadman-ms", NULL};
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
    } else if (!strcmp(a, "--capture")) {
        if (can_capture_format_for(v) < 0)
            return -cli_usage_error("bench run: --capture %s: a capture file ends in .log "
                                    "(candump -L) or .pcap",
                                    v);
        h->capture = v;
    } else if (!strcmp(a, "--deadman-ms")) {
        if (!cli_parse_double(v, &x) || x < 100 || x > 60000 || x != floor(x))
            return -cli_usage_error("bench run: --deadman-ms must be a whole number from 100 to "
                                    "60000, not '%s'",
                                    v);
        *deadman_ms = (uint32_t)x;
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
            int r = run_opt(&i, argc, argv, h, &realtime_given, &o->deadman_ms);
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
            return cli_usage_error("%s: unexpected argument '%s' (see --help)", cmd, a);
        static const char *const with_value[] = {
            "--bench", "--cycle",       "--out",       "--driver",   "--shaft", "--mode",
            "--brake", "--feedforward", "--period-ms", "--duration", NULL};
        bool known = false;
        for (const char *const *w = with_value; *w; w++)
            known = known || !strcmp(a, *w);
        if (!known)
            return cli_usage_error("%s: unknown option '%s' (see --help)", cmd, a);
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
                return cli_usage_error("%s: --mode must be drive-cycle or driver, not '%s'", cmd,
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
                return cli_usage_error("%s: --period-ms must be a number in [0.1, 50] "
                                       "(the drives' dead-man is 100 ms), not '%s'",
                                       cmd, v);
            double us = o->period_ms * 1000.0;
            if (fabs(us - round(us)) > 1e-6)
                return cli_usage_error("%s: --period-ms must be a whole number of "
                                       "microseconds, not '%s'",
                                       cmd, v);
        } else if (!strcmp(a, "--duration")) {
            if (!cli_parse_double(v, &o->duration_s) || !(o->duration_s > 0.0) ||
                o->duration_s > 1e6)
                return cli_usage_error("%s: --duration must be a positive number of "
                                       "seconds, not '%s'",
                                       cmd, v);
        } else {
            return cli_usage_error("%s: unknown option '%s' (see --help)", cmd, a);
        }
    }
    if (!o->bench || !o->cycle || !o->out)
        return cli_usage_error("%s: --bench, --cycle and --out are required (see --help)", cmd);
    if (o->shaft && strcmp(o->shaft, "torsional") && strcmp(o->shaft, "rigid"))
        return cli_usage_error("%s: --shaft must be torsional or rigid, not '%s'", cmd, o->shaft);
    bool live = !strcmp(o->driver, "keys") || !strcmp(o->driver, "stdin");
    if (strcmp(o->driver, "model") && strncmp(o->driver, "replay:", 7) && !(h && live))
        return cli_usage_error(h ? "%s: --driver must be model, replay:TRACE.csv, keys or stdin, "
                                   "not '%s'"
                                 : "%s: --driver must be model or replay:TRACE.csv, not '%s' "
                                   "(keys and stdin are bench run's)",
                               cmd, o->driver);
    if (o->mode == SUP_MODE_DRIVE_CYCLE && strcmp(o->driver, "model"))
        return cli_usage_error("%s: --driver applies to --mode driver only", cmd);
    if (h) {
        if (!h->bus_uri)
            return cli_usage_error("bench run: --bus is required (see --help)");
        if (o->shaft)
            return cli_usage_error(
                "bench run: --shaft is the simulated drives' (hevlab drives sim)");
        if (!h->sim_drives && (h->sim.drop_fraction > 0 || h->sim.fault_at_us))
            return cli_usage_error("bench run: --drop-pct and --fault-at need --drives sim");
        h->realtime = realtime_given || !h->sim_drives;
        if (o->deadman_ms && !live)
            return cli_usage_error("bench run: --deadman-ms is for --driver keys or stdin");
        if (!strcmp(o->driver, "keys") && !h->realtime)
            return cli_usage_error("bench run: --driver keys needs a real-time run (--realtime "
                                   "with --drives sim, or drives on a bus)");
    }
    return 0;
}

/* bench sim: 1 = interrupted; bench run: the signal's number, an E-stop at the next tick */
static volatile sig_atomic_t interrupted;

static void on_sigint(int sig)
{
    interrupted = sig;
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
    cmd = run ? "bench run" : "bench sim";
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
    /* the bench file's [canopen*] (node ids, PDO maps, scaling, EDS/DCF) and [hil] (bench run's
     * limits and guard thresholds): bench sim uses neither but checks both, so that a mistake in
     * the file is found by whichever command reads it first */
    static co_net_t net;
    char nerr[1024];
    if (canopen_file_load(o.bench, &net, nerr, sizeof nerr))
        return cli_usage_error("%s", nerr);
    h.net = &net;
    char lerr[512];
    if (hil_limits_load(o.bench, &h.limits, lerr, sizeof lerr))
        return cli_usage_error("%s", lerr);
    static hil_rig_t rig; /* large; lives for the one run of the process */
    static bench_estop_t estop;
    bench_rig_t provider;
    /* bench sim: Ctrl-C ends the run at the next tick, the outputs kept up to there; bench run:
     * a signal is an E-stop (a trip at the next tick: quick stop, 0 N m, outputs kept) */
    o.stop = &interrupted;
    if (run) {
        h.signal = &interrupted;
        h.estop = &estop;
        provider = hil_rig_bind(&rig, &h);
        o.rig = &provider;
        o.realtime = false; /* the rig paces itself (SYNC clock) */
        o.stop = NULL;
        o.estop = &estop;
        o.estop_signal = &interrupted;
        o.lockstep = !h.realtime;
    }
    struct sigaction sa = {.sa_handler = on_sigint};
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    if (run)
        sigaction(SIGHUP, &sa, NULL);
    return bench_session_run(&o);
}
