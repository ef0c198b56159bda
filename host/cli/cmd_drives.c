/* hevlab drives: the simulated CiA 402 drives and DC source of the bench on a CAN bus; EDS files.
 */
#include <math.h>
#include <sched.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/mman.h>

#include "host/can/can_bus.h"
#include "host/canopen/co_eds.h"
#include "host/canopen/co_sim_drives.h"
#include "host/cli/cli.h"
#include "host/files/canopen_file.h"
#include "host/files/plant_file.h"
#include "host/files/vehicle_file.h"
#include "host/util/host_error.h"

int cmd_drives(int argc, char **argv);

static volatile sig_atomic_t stop_requested;

static void on_signal(int sig)
{
    (void)sig;
    stop_requested = 1;
}

static void drives_help(FILE *f)
{
    fputs(
        "usage: hevlab drives sim --bus URI --bench FILE [options]\n"
        "       hevlab drives eds --out DIR\n\n"
        "sim: puts the simulated bench on the bus as three CANopen nodes (docs/hil.md): the PMSM\n"
        "drive (node 1) and the DC dynamometer drive (node 2), CiA 402, over one shaft plant, and\n"
        "the DC source (node 3) with its energy meter; the bench file's [canopen.dm],\n"
        "[canopen.dyno], [canopen.source] sections may set other node ids, PDO maps and scaling\n"
        "(the same bench run reads). Each SYNC advances the plant by one\n"
        "period; when the SYNCs stop the plant runs on the wall clock and the drives' own\n"
        "timeouts (RPDO 100 ms, master heartbeat) bring them to quick stop. Runs until SIGINT.\n"
        "eds: writes the three nodes' EDS files (CiA 306) into DIR.\n\n"
        "options:\n"
        "  --bus URI          socketcan:IFACE, udp:GROUP[:PORT] or mem:NAME\n"
        "  --bench FILE       bench file (the plant and [canopen*] sections)\n"
        "  --period-ms MS     the master's SYNC period (default 10)\n"
        "  --shaft torsional|rigid   override the file's [shaft] model\n"
        "  --drop-pct P       lose P % of the received frames (fault injection)\n"
        "  --delay-ms D       hold every received frame D ms, in order (fault injection; not\n"
        "                     on mem:; 0 to 1000, to within 1 ms)\n"
        "  --jitter-ms J      and a further uniform 0..J ms (never reordered; 0 to 1000)\n"
        "  --fault-at S       the DM drive faults (0x2310) at S seconds of plant time\n"
        "  --verbose          progress on stderr\n",
        f);
}

static int drives_eds(int argc, char **argv)
{
    const char *dir = NULL;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--out") && i + 1 < argc)
            dir = argv[++i];
        else
            return cli_usage_error("drives eds: unexpected argument '%s' (see --help)", argv[i]);
    }
    if (!dir)
        return cli_usage_error("drives eds: --out DIR is required");
    char err[512];
    if (co_eds_write_bench(dir, err, sizeof err)) {
        fprintf(stderr, "hevlab: drives eds: %s\n", err);
        return EXIT_FAILURE_RUN;
    }
    return EXIT_OK;
}

static int drives_sim(int argc, char **argv)
{
    const char *bus_uri = NULL, *bench = NULL, *shaft = NULL;
    double period_ms = 10.0, drop_pct = 0.0, fault_at_s = 0.0, delay_ms = 0.0, jitter_ms = 0.0;
    bool verbose = false;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--verbose")) {
            verbose = true;
            continue;
        }
        if (i + 1 >= argc)
            return cli_usage_error("drives sim: unknown option or missing value '%s' (see --help)",
                                   a);
        const char *v = argv[++i];
        if (!strcmp(a, "--bus"))
            bus_uri = v;
        else if (!strcmp(a, "--bench"))
            bench = v;
        else if (!strcmp(a, "--shaft"))
            shaft = v;
        else if (!strcmp(a, "--period-ms")) {
            if (!cli_parse_double(v, &period_ms) || period_ms < 1.0 || period_ms > 50.0 ||
                fabs(period_ms * 1000.0 - round(period_ms * 1000.0)) > 1e-6)
                return cli_usage_error(
                    "drives sim: --period-ms must be 1 to 50 (whole us), not '%s'", v);
        } else if (!strcmp(a, "--drop-pct")) {
            if (!cli_parse_double(v, &drop_pct) || drop_pct < 0.0 || drop_pct > 100.0)
                return cli_usage_error("drives sim: --drop-pct must be 0 to 100, not '%s'", v);
        } else if (!strcmp(a, "--delay-ms") || !strcmp(a, "--jitter-ms")) {
            double *dst = a[2] == 'd' ? &delay_ms : &jitter_ms;
            if (!cli_parse_double(v, dst) || *dst < 0.0 || *dst > 1000.0)
                return cli_usage_error("drives sim: %s must be 0 to 1000 ms, not '%s'", a, v);
        } else if (!strcmp(a, "--fault-at")) {
            if (!cli_parse_double(v, &fault_at_s) || !(fault_at_s > 0.0) || fault_at_s > 1e6)
                return cli_usage_error("drives sim: --fault-at must be a positive time, not '%s'",
                                       v);
        } else {
            return cli_usage_error("drives sim: unknown option '%s' (see --help)", a);
        }
    }
    if (!bus_uri || !bench)
        return cli_usage_error("drives sim: --bus and --bench are required (see --help)");
    if ((delay_ms > 0.0 || jitter_ms > 0.0) && !strncmp(bus_uri, "mem:", 4))
        return cli_usage_error("drives sim: --delay-ms and --jitter-ms are wall-clock delays: "
                               "not on a mem: bus (lockstep)");
    if (shaft && strcmp(shaft, "torsional") && strcmp(shaft, "rigid"))
        return cli_usage_error("drives sim: --shaft must be torsional or rigid, not '%s'", shaft);
    char err[512];
    vehicle_params_t v;
    bench_plant_params_t pp;
    static co_net_t net; /* the same node ids, maps and scaling as bench run takes */
    if (vehicle_load(bench, &v, err, sizeof err) ||
        plant_file_load(bench, &v, &pp, err, sizeof err) ||
        canopen_file_load(bench, &net, err, sizeof err))
        return cli_usage_error("%s", err);
    if (shaft)
        pp.shaft.rigid = !strcmp(shaft, "rigid");
    can_bus_t *bus = NULL;
    can_bus_options_t bo = can_bus_options_default();
    bo.rcvbuf_bytes = 1 << 20; /* 1 MiB: a second of the bus while the process is held up */
    if (can_bus_open(&bus, bus_uri, &bo, err, sizeof err)) {
        fprintf(stderr, "hevlab: drives sim: %s\n", err);
        return EXIT_FAILURE_RUN;
    }
    static co_sim_drives_t h; /* large; one per process */
    co_sim_drives_opts_t opt = {.drop_fraction = drop_pct / 100.0,
                                .fault_at_us = (uint64_t)(fault_at_s * 1e6),
                                .delay_us = (uint32_t)llround(delay_ms * 1000.0),
                                .jitter_us = (uint32_t)llround(jitter_ms * 1000.0),
                                .net = &net};
    if (co_sim_drives_create(&h, &pp, (uint32_t)llround(period_ms * 1000.0), bus, &opt, err,
                             sizeof err)) {
        fprintf(stderr, "hevlab: drives sim: %s\n", err);
        can_bus_close(bus);
        return EXIT_FAILURE_RUN;
    }
    struct sigaction sa = {.sa_handler = on_signal};
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    /* the simulated drives answer SYNC like hardware would: SCHED_FIFO below the master's 80
     * when permitted (silently otherwise: they only model the drives' own timing) */
    struct sched_param sp = {.sched_priority = 70};
    bool fifo = sched_setscheduler(0, SCHED_FIFO, &sp) == 0;
    bool locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0; /* no page fault in a reply */
    if (verbose)
        fprintf(stderr, "hevlab: drives sim: SCHED_FIFO %s, mlockall %s\n", fifo ? "yes" : "no",
                locked ? "yes" : "no");
    int rc = co_sim_drives_serve(&h, &stop_requested, verbose, err, sizeof err);
    drive_feedback_t dm = {0}, dyno = {0};
    h.sb.dm.read(h.sb.dm.ctx, h.t_us, &dm);
    h.sb.dyno.read(h.sb.dyno.ctx, h.t_us, &dyno);
    /* a drive held in fault by its node (0x6007 = 1) reports fault on the bus */
    if (h.dm.latched)
        dm.state = DRIVE_STATE_FAULT;
    if (h.dyno.latched)
        dyno.state = DRIVE_STATE_FAULT;
    fprintf(stderr,
            "hevlab: drives sim: %s at t = %.2f s: %llu SYNCs, %llu frames in (%llu "
            "dropped by --drop-pct, %llu held by --delay-ms, %llu not CANopen); DM %s, dyno %s; "
            "EMCYs sent %llu\n",
            rc ? "stopped (error)" : "stopped", (double)h.t_us / 1e6, (unsigned long long)h.syncs,
            (unsigned long long)h.frames_in, (unsigned long long)h.frames_dropped,
            (unsigned long long)h.delay.delayed, (unsigned long long)h.frames_ignored,
            drive_state_name(dm.state), drive_state_name(dyno.state),
            (unsigned long long)h.dm.emcys_sent + (unsigned long long)h.dyno.emcys_sent);
    if (rc)
        fprintf(stderr, "hevlab: drives sim: %s\n", err);
    co_sim_drives_destroy(&h);
    can_bus_close(bus);
    return rc ? EXIT_FAILURE_RUN : EXIT_OK;
}

int cmd_drives(int argc, char **argv)
{
    if (argc < 2 || cli_wants_help(argc, argv)) {
        drives_help(argc < 2 ? stderr : stdout);
        return argc < 2 ? EXIT_BAD_INPUT : EXIT_OK;
    }
    if (!strcmp(argv[1], "sim"))
        return drives_sim(argc - 1, argv + 1);
    if (!strcmp(argv[1], "eds"))
        return drives_eds(argc - 1, argv + 1);
    return cli_usage_error("drives: unknown subcommand '%s' (sim, eds)", argv[1]);
}
