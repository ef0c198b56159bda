/* `hevlab hev monitor`: read telemetry from and send commands to a VCU board (or the FIL pseudo-terminal). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "host/cli/cli.h"
#include "host/util/host_error.h"
#include "host/util/json_out.h"
#include "host/link/serial_link.h"
#include "common/hev/settings.h"

int cmd_hev_monitor(int argc, char **argv);

static const char monitor_help[] =
    "usage: hevlab hev monitor --port /dev/ttyACM0 [--seconds N] [--baud B] [commands...] [--quiet] [--json]\n\n"
    "Opens the VCU's serial port (a real board, or the pseudo-terminal of `hevlab hev fil --pty`), sends\n"
    "the commands in order (each waits for its ACK), then prints one line per telemetry frame for N\n"
    "seconds (default 5) while sending heartbeats, and ends with the link statistics.\n"
    "commands: --stop --start --mode drive-cycle|driver|io --config electric|series|parallel|split\n"
    "          --soc-window LO,HI --driver-speed MPS --cycle udds --telem-ms N (0 = off)\n"
    "          --get ID --set ID=VALUE --save --defaults   (IDs: docs/protocol-serial.md)\n"
    "Exit status 1 when the board does not answer or a command is refused.\n";

typedef struct {
    uint32_t telemetry, frames, other;
    int quiet, json;
    msg_telemetry_t last;
} mon_t;

static void on_frame(void *ctx, const frame_t *f)
{
    mon_t *m = ctx;
    m->frames++;
    msg_telemetry_t t;
    msg_info_t info;
    msg_param_t p;
    if (f->id == MSG_TELEMETRY && msg_unpack_telemetry(f->payload, f->len, &t)) {
        m->telemetry++;
        m->last = t;
        if (!m->quiet)
            printf("t=%8.2f run=%u mode=%u cfg=%u ref=%5.3f v=%5.3f m/s motor=%5u eng=%5u gen=%5u rpm "
                   "pack=%5u mV %6d mA soc=%6.3f%% cmd=%5u thr=%4u duty=%4u faults=0x%04x step=%u cyc\n",
                   t.time_ms * 1e-3, t.run_state, t.mode, t.config, t.ref_speed_mmps * 1e-3, t.speed_mmps * 1e-3,
                   t.motor_rpm, t.engine_rpm, t.generator_rpm, t.pack_mv, t.pack_current_ma, t.soc_ppm * 1e-4,
                   t.motor_speed_cmd_rpm, t.throttle_permille, t.gen_duty_permille, t.fault_flags, t.step_cycles);
    } else if (f->id == MSG_INFO && msg_unpack_info(f->payload, f->len, &info)) {
        fprintf(m->json ? stderr : stdout, "info: protocol %u, role %u, reset cause 0x%02x, settings %s, firmware %u.%u\n",
               info.protocol_version, info.board_role, info.reset_cause,
               info.settings_status ? "defaults" : "from EEPROM", info.fw_version >> 8, info.fw_version & 0xFF);
    } else if (f->id == MSG_PARAM_VALUE && msg_unpack_param(f->payload, f->len, &p)) {
        fprintf(m->json ? stderr : stdout, "param %u = %ld\n", p.param_id, (long)p.value);
    } else {
        m->other++;
    }
    fflush(stdout);
}

static const char *const configs[] = {"electric", "series", "parallel", "split"};
static const char *const modes[] = {"drive-cycle", "driver", "io"};

static int index_of(const char *const *names, int n, const char *v)
{
    for (int i = 0; i < n; i++)
        if (!strcmp(names[i], v))
            return i;
    return -1;
}

/* Runs one command word (and its value); returns 0, or an exit status. */
static int run_command(serial_link_t *l, mon_t *m, const char *a, const char *v, int *used)
{
    uint8_t p[FRAME_MAX_PAYLOAD];
    uint8_t id = 0, len = 0;
    *used = 1;
    double d;
    if (!strcmp(a, "--start"))
        id = MSG_START, *used = 0;
    else if (!strcmp(a, "--stop"))
        id = MSG_STOP, *used = 0;
    else if (!strcmp(a, "--save"))
        id = MSG_PARAM_SAVE, *used = 0;
    else if (!strcmp(a, "--defaults"))
        id = MSG_PARAM_DEFAULTS, *used = 0;
    else if (!v)
        return cli_usage_error("hev monitor: %s needs a value (or is unknown)", a);
    else if (!strcmp(a, "--mode") || !strcmp(a, "--config")) {
        int k = !strcmp(a, "--mode") ? index_of(modes, 3, v) : index_of(configs, 4, v);
        if (k < 0)
            return cli_usage_error("hev monitor: %s '%s' is unknown", a, v);
        id = !strcmp(a, "--mode") ? MSG_SET_MODE : MSG_SET_CONFIG;
        p[0] = (uint8_t)k;
        len = 1;
    } else if (!strcmp(a, "--cycle")) {
        if (strcmp(v, "udds"))
            return cli_usage_error("hev monitor: --cycle udds (the only cycle in flash)");
        id = MSG_SET_CYCLE, p[0] = 0, len = 1;
    } else if (!strcmp(a, "--soc-window")) {
        double lo, hi;
        if (sscanf(v, "%lf,%lf", &lo, &hi) != 2)
            return cli_usage_error("hev monitor: --soc-window LO,HI (got '%s')", v);
        msg_soc_window_t w = {(uint16_t)lround(lo * 1000), (uint16_t)lround(hi * 1000)};
        id = MSG_SET_SOC_WINDOW, len = msg_pack_soc_window(p, &w);
    } else if (!strcmp(a, "--driver-speed")) {
        if (!cli_parse_double(v, &d) || d < 0 || d > 10)
            return cli_usage_error("hev monitor: --driver-speed needs 0..10 m/s");
        msg_driver_speed_t s = {(uint16_t)lround(d * 1000)};
        id = MSG_DRIVER_SPEED, len = msg_pack_driver_speed(p, &s);
    } else if (!strcmp(a, "--telem-ms")) {
        if (!cli_parse_double(v, &d) || d < 0 || d > 60000)
            return cli_usage_error("hev monitor: --telem-ms needs 0..60000");
        msg_telem_rate_t r = {(uint16_t)d};
        id = MSG_TELEM_RATE, len = msg_pack_telem_rate(p, &r);
    } else if (!strcmp(a, "--get") || !strcmp(a, "--set")) {
        long pid = 0, val = 0;
        if (!strcmp(a, "--get") ? sscanf(v, "%ld", &pid) != 1 : sscanf(v, "%ld=%ld", &pid, &val) != 2)
            return cli_usage_error("hev monitor: %s needs ID%s", a, !strcmp(a, "--get") ? "" : "=VALUE");
        msg_param_t prm = {(uint8_t)pid, (int32_t)val};
        id = !strcmp(a, "--get") ? MSG_PARAM_GET : MSG_PARAM_SET;
        len = msg_pack_param(p, &prm);
        if (id == MSG_PARAM_GET) { /* answered by PARAM_VALUE, or an ACK on error */
            serial_link_send(l, id, p, len);
            frame_t f;
            for (int tries = 0; tries < 50; tries++) {
                int r = serial_link_recv(l, &f, 100);
                if (r < 0)
                    return EXIT_FAILURE_RUN;
                if (r == 0)
                    continue;
                on_frame(m, &f);
                if (f.id == MSG_PARAM_VALUE)
                    return 0;
                if (f.id == MSG_ACK)
                    return fprintf(stderr, "hevlab: hev monitor: --get %ld refused\n", pid), EXIT_FAILURE_RUN;
            }
            return fprintf(stderr, "hevlab: hev monitor: no answer to --get\n"), EXIT_FAILURE_RUN;
        }
    } else {
        return cli_usage_error("hev monitor: unknown argument '%s' (hevlab hev monitor --help)", a);
    }
    int st = serial_link_command(l, id, p, len, 3000, on_frame, m);
    if (st != MSG_ACK_OK) {
        fprintf(stderr, "hevlab: hev monitor: %s %s: %s (%d)\n", a, *used ? v : "",
                st == 1 ? "no answer" : "refused", st);
        return EXIT_FAILURE_RUN;
    }
    fprintf(m->json ? stderr : stdout, "%s%s%s: ok\n", a, *used ? " " : "", *used ? v : "");
    return 0;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int cmd_hev_monitor(int argc, char **argv)
{
    if (cli_wants_help(argc, argv))
        return fputs(monitor_help, stdout), EXIT_OK;
    const char *port = NULL;
    double seconds = 5, baud = 115200;
    mon_t m;
    memset(&m, 0, sizeof m);
    int json = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--port") && i + 1 < argc)
            port = argv[++i];
        else if (!strcmp(argv[i], "--seconds") && i + 1 < argc) {
            if (!cli_parse_double(argv[++i], &seconds) || seconds < 0)
                return cli_usage_error("hev monitor: --seconds needs a number >= 0");
        } else if (!strcmp(argv[i], "--baud") && i + 1 < argc) {
            if (!cli_parse_double(argv[++i], &baud))
                return cli_usage_error("hev monitor: --baud needs a number");
        } else if (!strcmp(argv[i], "--quiet"))
            m.quiet = 1;
        else if (!strcmp(argv[i], "--json"))
            json = 1, m.quiet = 1, m.json = 1;
    }
    if (!port)
        return cli_usage_error("hev monitor: --port DEVICE is required");
    serial_link_t l;
    char err[300];
    if (serial_link_open(&l, port, (uint32_t)baud, err, sizeof err) != 0)
        return fprintf(stderr, "hevlab: hev monitor: %s\n", err), EXIT_BAD_INPUT;
    int rc = 0;
    for (int i = 1; i < argc && rc == 0; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--port") || !strcmp(a, "--seconds") || !strcmp(a, "--baud")) {
            i++;
            continue;
        }
        if (!strcmp(a, "--quiet") || !strcmp(a, "--json"))
            continue;
        int used = 0;
        rc = run_command(&l, &m, a, i + 1 < argc ? argv[i + 1] : NULL, &used);
        i += used;
    }
    double end = now_s() + seconds, next_hb = 0;
    while (rc == 0 && now_s() < end) {
        if (now_s() >= next_hb) {
            serial_link_send(&l, MSG_HEARTBEAT, NULL, 0);
            next_hb = now_s() + 0.2;
        }
        frame_t f;
        int r = serial_link_recv(&l, &f, 50);
        if (r < 0) {
            fprintf(stderr, "hevlab: hev monitor: %s: connection lost\n", port);
            rc = EXIT_FAILURE_RUN;
        } else if (r > 0) {
            on_frame(&m, &f);
        }
    }
    if (json) {
        json_out_t j;
        json_begin(&j, stdout);
        json_int(&j, "frames", m.frames);
        json_int(&j, "telemetry", m.telemetry);
        json_int(&j, "crc_errors", l.dec.stats.crc_errors);
        json_int(&j, "length_errors", l.dec.stats.length_errors);
        json_int(&j, "seq_gaps", l.seq_gaps);
        json_int(&j, "run_state", m.last.run_state);
        json_int(&j, "fault_flags", m.last.fault_flags);
        json_num(&j, "speed_mps", m.last.speed_mmps * 1e-3);
        json_num(&j, "soc", m.last.soc_ppm * 1e-6);
        json_end(&j);
    } else {
        printf("monitor: %u frames, %u telemetry, %u CRC errors, %u length errors, %u sequence gaps\n", m.frames,
               m.telemetry, l.dec.stats.crc_errors, l.dec.stats.length_errors, l.seq_gaps);
    }
    serial_link_close(&l);
    if (rc == 0 && seconds > 0 && m.telemetry == 0)
        return fprintf(stderr, "hevlab: hev monitor: no telemetry from %s\n", port), EXIT_FAILURE_RUN;
    return rc;
}
