/* `hevlab can`: dump, send, stats on a CAN bus URI (can-utils' candump/cansend syntax), budget. */
#include <errno.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "host/can/can_budget.h"
#include "host/can/can_bus.h"
#include "host/can/can_capture.h"
#include "host/can/can_error.h"
#include "host/cli/cli.h"
#include "host/files/vehicle_file.h"
#include "host/util/host_error.h"
#include "host/util/json_out.h"

int cmd_can(int argc, char **argv);

static const char can_help[] =
    "usage: hevlab can dump BUS [--log FILE] [--capture FILE] [--count N] [--timeout S]\n"
    "       hevlab can send BUS ID#DATA... [--capture FILE] [--gap-ms G] [--repeat N]\n"
    "       hevlab can stats BUS [--seconds S] [--json]\n"
    "       hevlab can budget --bench FILE --period-ms P [--bitrate B] [--ceiling PCT] [--json]\n\n"
    "BUS is socketcan:IFACE (can0, vcan0), udp:GROUP[:PORT] (python-can's udp_multicast bus:\n"
    "udp:239.74.163.2, udp:[ff15::1]:43113, udp:ipv4, udp:ipv6; port 43113) or mem:NAME.\n"
    "Bus options of dump, send and stats:\n"
    "  --hop-limit N   udp: multicast hop limit (default 0: this machine only)\n"
    "  --receive-own   also receive the frames this process sends\n"
    "Frames as cansend writes them: 123#DEADBEEF (11-bit id), 1F334455#0102 (29-bit id),\n"
    "123#R or 123#R4 (remote request), 20000040#... (error frame), '.' between bytes allowed.\n\n"
    "dump:   print received frames as candump -L lines '(time) channel 123#DEADBEEF'\n"
    "        --log FILE      also write them to FILE (candump -L format)\n"
    "        --capture FILE  also write FILE.log (candump -L) or FILE.pcap (Wireshark, tshark)\n"
    "        --count N       stop after N frames (exit 1 if the timeout comes first)\n"
    "        --timeout S     stop after S seconds\n"
    "        error frames are decoded on stderr (bus-off, error passive, ...)\n"
    "send:   send the frames in order; --gap-ms G between frames, --repeat N times the list;\n"
    "        --capture FILE records what was sent\n"
    "stats:  listen --seconds S (default 1) and print the bus counters (frames, error frames,\n"
    "        drops, malformed datagrams, ...); --json for one JSON object\n"
    "budget: bus load of one SYNC period of a bench: SYNC + per drive one RPDO and one TPDO\n"
    "        of 8 bytes (the standard hevlab bench: 2 drives), worst-case bit stuffing;\n"
    "        refuses (exit 2) a load above the ceiling. --bitrate default 500000 bit/s,\n"
    "        --ceiling default 70 (%).\n";

static volatile sig_atomic_t can_stop;

static void on_signal(int sig)
{
    (void)sig;
    can_stop = 1;
}

static void catch_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal; /* no SA_RESTART: poll returns EINTR */
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    signal(SIGPIPE, SIG_IGN);
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The options of every subcommand (each reads the ones its table names). */
typedef struct {
    const char *bus;
    const char *capture;
    const char *log;
    double count;     /* 0 = unlimited */
    double timeout_s; /* 0 = none */
    double gap_ms;
    double repeat;
    double seconds;
    double hop_limit;
    bool receive_own;
    const char *bench; /* budget */
    double period_ms, bitrate_bps, ceiling_pct;
    bool json;
    const char *frames[256];
    int nframes;
} can_args_t;

typedef enum { ARG_FLAG, ARG_NUMBER, ARG_STRING } arg_kind_t;

typedef struct {
    const char *name;
    arg_kind_t kind;
    size_t offset; /* in can_args_t */
    double min, max;
    bool integer;
} arg_spec_t;

#define OFF(f) offsetof(can_args_t, f)

/* Parses argv[1..] against specs; max_words: 0 = no positional words, 1 = the bus, more = the
 * bus and then frames (up to the size of a->frames). */
static int parse_args(const char *cmd, int argc, char **argv, const arg_spec_t *specs,
                      size_t nspecs, int max_words, can_args_t *a)
{
    for (int i = 1; i < argc; i++) {
        const char *w = argv[i];
        if (w[0] == '-' && w[1] == '-') {
            const arg_spec_t *s = NULL;
            for (size_t k = 0; k < nspecs; k++)
                if (!strcmp(specs[k].name, w))
                    s = &specs[k];
            if (!s)
                return cli_usage_error("can %s: unknown option '%s' (hevlab can --help)", cmd, w);
            char *field = (char *)a + s->offset;
            if (s->kind == ARG_FLAG) {
                *(bool *)field = true;
                continue;
            }
            if (i + 1 >= argc)
                return cli_usage_error("can %s: %s wants a value", cmd, w);
            const char *v = argv[++i];
            if (s->kind == ARG_STRING) {
                *(const char **)field = v;
                continue;
            }
            double x;
            if (!cli_parse_double(v, &x) || x < s->min || x > s->max ||
                (s->integer && x != floor(x)))
                return cli_usage_error("can %s: %s '%s' is not %s %g..%g", cmd, w, v,
                                       s->integer ? "a whole number" : "a number", s->min, s->max);
            memcpy(field, &x, sizeof x); /* the member at s->offset is a double */
        } else if (!a->bus && max_words > 0) {
            a->bus = w;
        } else if (a->bus && max_words > 1) {
            if (a->nframes == (int)(sizeof a->frames / sizeof a->frames[0]))
                return cli_usage_error("can %s: at most %d frames in one call ('%s' is one more)",
                                       cmd, a->nframes, w);
            a->frames[a->nframes++] = w;
        } else {
            return cli_usage_error("can %s: unexpected argument '%s' (hevlab can --help)", cmd, w);
        }
    }
    return EXIT_OK;
}

static int open_bus(const char *cmd, const can_args_t *a, can_bus_t **bus)
{
    if (!a->bus)
        return cli_usage_error("can %s: name a bus (socketcan:IFACE, udp:GROUP[:PORT], mem:NAME)",
                               cmd);
    can_bus_options_t o = can_bus_options_default();
    o.hop_limit = (int)a->hop_limit;
    o.receive_own = a->receive_own;
    o.rcvbuf_bytes = 1 << 20;
    char err[256];
    int rc = can_bus_open(bus, a->bus, &o, err, sizeof err);
    if (rc == CAN_BUS_INVALID)
        return cli_usage_error("can %s: %s", cmd, err);
    if (rc != 0) {
        fprintf(stderr, "hevlab: can %s: %s\n", cmd, err);
        return EXIT_FAILURE_RUN;
    }
    return EXIT_OK;
}

static int open_capture(const char *cmd, const char *path, const can_bus_t *bus, bool log_only,
                        can_capture_t **out)
{
    *out = NULL;
    if (!path)
        return EXIT_OK;
    if (log_only && can_capture_format_for(path) != CAN_CAPTURE_LOG)
        return cli_usage_error("can %s: %s: --log writes candump -L text: name it FILE.log", cmd,
                               path);
    char err[300];
    *out = can_capture_open(path, can_bus_channel(bus), err, sizeof err);
    if (!*out)
        return cli_usage_error("can %s: %s", cmd, err);
    return EXIT_OK;
}

#define BUS_SPECS                                                                                  \
    {"--hop-limit", ARG_NUMBER, OFF(hop_limit), 0, 255, true},                                     \
    {                                                                                              \
        "--receive-own", ARG_FLAG, OFF(receive_own), 0, 0, false                                   \
    }

static int report_recv_error(const char *cmd, can_bus_t *bus, int rc)
{
    fprintf(stderr, "hevlab: can %s: %s: receive failed: %s (%s)\n", cmd, can_bus_uri(bus),
            can_bus_strerror(rc), strerror(can_bus_errno(bus)));
    return EXIT_FAILURE_RUN;
}

static int can_dump(int argc, char **argv)
{
    can_args_t a = {0};
    const arg_spec_t specs[] = {
        {"--log", ARG_STRING, OFF(log), 0, 0, false},
        {"--capture", ARG_STRING, OFF(capture), 0, 0, false},
        {"--count", ARG_NUMBER, OFF(count), 1, 1e12, true},
        {"--timeout", ARG_NUMBER, OFF(timeout_s), 0.001, 1e6, false},
        BUS_SPECS,
    };
    int rc = parse_args("dump", argc, argv, specs, sizeof specs / sizeof specs[0], 1, &a);
    if (rc)
        return rc;
    can_bus_t *bus;
    if ((rc = open_bus("dump", &a, &bus)))
        return rc;
    can_capture_t *cap = NULL, *log = NULL;
    if ((rc = open_capture("dump", a.capture, bus, false, &cap)) ||
        (rc = open_capture("dump", a.log, bus, true, &log))) {
        can_capture_close(cap);
        can_bus_close(bus);
        return rc;
    }
    catch_signals();
    setvbuf(stdout, NULL, _IOLBF, 0);
    double t0 = now_s();
    unsigned long long got = 0;
    int status = EXIT_OK;
    while (!can_stop && (a.count == 0 || got < (unsigned long long)a.count)) {
        int wait_ms = -1;
        if (a.timeout_s > 0) {
            double left = a.timeout_s - (now_s() - t0);
            if (left <= 0)
                break;
            wait_ms = (int)ceil(left * 1000.0);
        }
        struct pollfd p = {can_bus_fd(bus), POLLIN, 0};
        if (poll(&p, 1, wait_ms) < 0 && errno != EINTR) {
            status = report_recv_error("dump", bus, CAN_BUS_SYSTEM);
            break;
        }
        can_frame_t f;
        while ((a.count == 0 || got < (unsigned long long)a.count) &&
               (rc = can_bus_recv(bus, &f)) == CAN_BUS_OK) {
            char line[160];
            can_capture_log_line(&f, can_bus_channel(bus), line, sizeof line);
            puts(line);
            if (f.error) {
                char why[256];
                can_error_text(&f, why, sizeof why);
                fprintf(stderr, "error frame: %s\n", why);
            }
            if ((cap && can_capture_write(cap, &f) != 0) ||
                (log && can_capture_write(log, &f) != 0)) {
                fprintf(stderr, "hevlab: can dump: %s: cannot write: %s\n", cap ? a.capture : a.log,
                        strerror(errno));
                status = EXIT_FAILURE_RUN;
                can_stop = 1;
                break;
            }
            got++;
        }
        if (rc != CAN_BUS_OK && rc != CAN_BUS_AGAIN) {
            status = report_recv_error("dump", bus, rc);
            break;
        }
    }
    if (status == EXIT_OK && a.count > 0 && got < (unsigned long long)a.count && !can_stop) {
        fprintf(stderr, "hevlab: can dump: %s: %llu of %.0f frames in %g s\n", can_bus_uri(bus),
                got, a.count, a.timeout_s);
        status = EXIT_FAILURE_RUN;
    }
    if (can_capture_close(cap) || can_capture_close(log)) {
        fprintf(stderr, "hevlab: can dump: closing the capture failed: %s\n", strerror(errno));
        status = EXIT_FAILURE_RUN;
    }
    can_bus_close(bus);
    return status;
}

/* Sends one frame, waiting up to 1 s for room when the bus says CAN_BUS_AGAIN. */
static int send_one(can_bus_t *bus, const can_frame_t *f)
{
    double t0 = now_s();
    for (;;) {
        int rc = can_bus_send(bus, f);
        if (rc != CAN_BUS_AGAIN)
            return rc;
        if (now_s() - t0 > 1.0 || can_stop)
            return rc;
        struct pollfd p = {can_bus_fd(bus), POLLOUT, 0};
        poll(&p, 1, 10);
    }
}

static void sleep_ms(double ms)
{
    if (ms <= 0)
        return;
    struct timespec ts = {(time_t)(ms / 1000.0), (long)(fmod(ms, 1000.0) * 1e6)};
    while (nanosleep(&ts, &ts) != 0 && errno == EINTR && !can_stop)
        ;
}

static int can_send(int argc, char **argv)
{
    can_args_t a = {.repeat = 1};
    const arg_spec_t specs[] = {
        {"--capture", ARG_STRING, OFF(capture), 0, 0, false},
        {"--gap-ms", ARG_NUMBER, OFF(gap_ms), 0, 60000, false},
        {"--repeat", ARG_NUMBER, OFF(repeat), 1, 1e9, true},
        BUS_SPECS,
    };
    int max_words = 1 + (int)(sizeof a.frames / sizeof a.frames[0]);
    int rc = parse_args("send", argc, argv, specs, sizeof specs / sizeof specs[0], max_words, &a);
    if (rc)
        return rc;
    if (!a.bus || !a.nframes)
        return cli_usage_error(
            "can send: name a bus and at least one frame ID#DATA (hevlab can --help)");
    can_frame_t frames[sizeof a.frames / sizeof a.frames[0]];
    for (int i = 0; i < a.nframes; i++) {
        char err[160];
        if (can_frame_parse(a.frames[i], &frames[i], err, sizeof err) != 0)
            return cli_usage_error("can send: frame %d '%.40s': %s", i + 1, a.frames[i], err);
    }
    can_bus_t *bus;
    if ((rc = open_bus("send", &a, &bus)))
        return rc;
    can_capture_t *cap = NULL;
    if ((rc = open_capture("send", a.capture, bus, false, &cap))) {
        can_bus_close(bus);
        return rc;
    }
    catch_signals();
    int status = EXIT_OK;
    long repeat = (long)a.repeat; /* a whole number 1..1e9 (parse_args) */
    for (long r = 0; r < repeat && status == EXIT_OK && !can_stop; r++)
        for (int i = 0; i < a.nframes && !can_stop; i++) {
            if ((r > 0 || i > 0))
                sleep_ms(a.gap_ms);
            rc = send_one(bus, &frames[i]);
            if (rc != CAN_BUS_OK) {
                fprintf(stderr, "hevlab: can send: %s: frame %d '%s': %s%s%s\n", can_bus_uri(bus),
                        i + 1, a.frames[i], can_bus_strerror(rc), rc == CAN_BUS_SYSTEM ? ": " : "",
                        rc == CAN_BUS_SYSTEM ? strerror(can_bus_errno(bus)) : "");
                status = EXIT_FAILURE_RUN;
                break;
            }
            if (cap && can_capture_write(cap, &frames[i]) != 0) {
                fprintf(stderr, "hevlab: can send: %s: cannot write: %s\n", a.capture,
                        strerror(errno));
                status = EXIT_FAILURE_RUN;
                break;
            }
        }
    if (can_capture_close(cap) != 0 && status == EXIT_OK) {
        fprintf(stderr, "hevlab: can send: %s: cannot write: %s\n", a.capture, strerror(errno));
        status = EXIT_FAILURE_RUN;
    }
    can_bus_close(bus);
    return status;
}

static void print_stats(const can_bus_t *bus, double seconds, bool json)
{
    can_stats_t s;
    can_bus_stats(bus, &s);
    const struct {
        const char *key, *label;
        uint64_t v;
    } rows[] = {
        {"frames_in", "frames in", s.frames_in},
        {"frames_out", "frames out", s.frames_out},
        {"error_frames", "error frames", s.error_frames},
        {"drops", "drops", s.drops},
        {"malformed", "malformed", s.malformed},
        {"unsupported", "unsupported (CAN FD)", s.unsupported},
        {"own_filtered", "own filtered", s.own_filtered},
        {"send_errors", "send errors", s.send_errors},
    };
    if (json) {
        json_out_t j;
        json_begin(&j, stdout);
        json_str(&j, "bus", can_bus_uri(bus));
        json_num(&j, "seconds", seconds);
        for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++)
            json_int(&j, rows[i].key, (long long)rows[i].v);
        json_str(&j, "last_problem", can_bus_last_problem(bus));
        json_end(&j);
        return;
    }
    printf("%-22s %s\n", "bus", can_bus_uri(bus));
    printf("%-22s %.3f\n", "seconds", seconds);
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++)
        printf("%-22s %llu\n", rows[i].label, (unsigned long long)rows[i].v);
    if (*can_bus_last_problem(bus))
        printf("%-22s %s\n", "last problem", can_bus_last_problem(bus));
}

static int can_stats(int argc, char **argv)
{
    can_args_t a = {.seconds = 1};
    const arg_spec_t specs[] = {
        {"--seconds", ARG_NUMBER, OFF(seconds), 0, 1e6, false},
        {"--json", ARG_FLAG, OFF(json), 0, 0, false},
        BUS_SPECS,
    };
    int rc = parse_args("stats", argc, argv, specs, sizeof specs / sizeof specs[0], 1, &a);
    if (rc)
        return rc;
    can_bus_t *bus;
    if ((rc = open_bus("stats", &a, &bus)))
        return rc;
    catch_signals();
    double t0 = now_s(), left;
    int status = EXIT_OK;
    while (!can_stop && (left = a.seconds - (now_s() - t0)) > 0) {
        struct pollfd p = {can_bus_fd(bus), POLLIN, 0};
        poll(&p, 1, (int)ceil(left * 1000.0));
        can_frame_t f;
        while ((rc = can_bus_recv(bus, &f)) == CAN_BUS_OK)
            ;
        if (rc != CAN_BUS_AGAIN) {
            status = report_recv_error("stats", bus, rc);
            break;
        }
    }
    if (status == EXIT_OK)
        print_stats(bus, now_s() - t0, a.json);
    can_bus_close(bus);
    return status;
}

static int can_budget(int argc, char **argv)
{
    can_args_t a = {.bitrate_bps = 500000, .ceiling_pct = CAN_BUDGET_DEFAULT_CEILING * 100.0};
    const arg_spec_t specs[] = {
        {"--bench", ARG_STRING, OFF(bench), 0, 0, false},
        {"--period-ms", ARG_NUMBER, OFF(period_ms), 0.001, 10000, false},
        {"--bitrate", ARG_NUMBER, OFF(bitrate_bps), 10000, 1000000, true},
        {"--ceiling", ARG_NUMBER, OFF(ceiling_pct), 0.1, 100, false},
        {"--json", ARG_FLAG, OFF(json), 0, 0, false},
    };
    int rc = parse_args("budget", argc, argv, specs, sizeof specs / sizeof specs[0], 0, &a);
    if (rc)
        return rc;
    const char *bench = a.bench;
    double period_ms = a.period_ms, ceiling_pct = a.ceiling_pct;
    if (!bench)
        return cli_usage_error(
            "can budget: --bench FILE is required (a vehicle/bench INI, e.g. bench_a)");
    if (period_ms <= 0)
        return cli_usage_error("can budget: --period-ms P is required (the SYNC period)");
    vehicle_params_t v;
    char err[512];
    if (vehicle_load(bench, &v, err, sizeof err) != 0)
        return cli_usage_error("can budget: %s", err);
    can_budget_frame_t frames[3];
    size_t n = can_budget_bench_frames(2, frames);
    can_budget_params_t p = {(uint32_t)a.bitrate_bps, (uint32_t)lround(period_ms * 1000.0),
                             ceiling_pct / 100.0};
    if (fabs(p.period_us - period_ms * 1000.0) > 1e-6)
        return cli_usage_error("can budget: --period-ms %g is not a whole number of microseconds",
                               period_ms);
    can_budget_t b;
    if (can_budget_compute(frames, n, &p, &b, err, sizeof err) != 0)
        return cli_usage_error("can budget: %s", err);
    if (!b.fits)
        return cli_usage_error(
            "can budget: %s: SYNC + %u PDOs of 8 bytes take %.1f us per %.3f ms period "
            "at %u bit/s (worst-case stuffing): %.1f %% bus load, above the %g %% "
            "ceiling (nominal %.1f %%)",
            bench, b.frames - 1, b.worst_us, period_ms, (unsigned)p.bitrate_bps,
            b.worst_load_frac * 100.0, ceiling_pct, b.nominal_load_frac * 100.0);
    if (a.json) {
        json_out_t j;
        json_begin(&j, stdout);
        json_str(&j, "bench", bench);
        json_int(&j, "drives", 2);
        json_int(&j, "bitrate_bps", p.bitrate_bps);
        json_num(&j, "period_ms", period_ms);
        json_int(&j, "frames_per_period", b.frames);
        json_int(&j, "nominal_bits", b.nominal_bits);
        json_int(&j, "worst_bits", b.worst_bits);
        json_num(&j, "nominal_us", b.nominal_us);
        json_num(&j, "worst_us", b.worst_us);
        json_num(&j, "nominal_load_pct", b.nominal_load_frac * 100.0);
        json_num(&j, "worst_load_pct", b.worst_load_frac * 100.0);
        json_num(&j, "ceiling_pct", ceiling_pct);
        json_end(&j);
        return EXIT_OK;
    }
    printf("CAN budget of %s: 2 drives, %u bit/s, SYNC period %.3f ms, ceiling %g %%\n", bench,
           (unsigned)p.bitrate_bps, period_ms, ceiling_pct);
    printf("%-30s %5s %5s %8s %8s %10s\n", "frame", "count", "bytes", "bits", "worst", "worst us");
    double bit_us = 1e6 / p.bitrate_bps;
    for (size_t i = 0; i < n; i++) {
        can_frame_bits_t fb = can_budget_frame_bits(frames[i].extended, frames[i].dlc);
        printf("%-30s %5u %5u %8u %8u %10.1f\n", frames[i].name, frames[i].count, frames[i].dlc,
               fb.nominal_bits, fb.worst_bits, frames[i].count * fb.worst_bits * bit_us);
    }
    printf("%-30s %5u %5s %8u %8u %10.1f\n", "total per period", b.frames, "", b.nominal_bits,
           b.worst_bits, b.worst_us);
    printf("bus load %.1f %% nominal, %.1f %% worst case (ceiling %g %%)\n",
           b.nominal_load_frac * 100.0, b.worst_load_frac * 100.0, ceiling_pct);
    return EXIT_OK;
}

typedef struct {
    const char *name;
    int (*run)(int argc, char **argv);
} can_sub_t;

static const can_sub_t can_subs[] = {
    {"dump", can_dump},
    {"send", can_send},
    {"stats", can_stats},
    {"budget", can_budget},
};

int cmd_can(int argc, char **argv)
{
    if (argc < 2)
        return cli_usage_error(
            "can: no subcommand given: dump, send, stats or budget (hevlab can --help)");
    if (cli_wants_help(argc, argv)) {
        fputs(can_help, stdout);
        return EXIT_OK;
    }
    for (size_t i = 0; i < sizeof can_subs / sizeof can_subs[0]; i++)
        if (!strcmp(argv[1], can_subs[i].name))
            return can_subs[i].run(argc - 1, argv + 1);
    return cli_usage_error("can: unknown subcommand '%s': dump, send, stats or budget", argv[1]);
}
