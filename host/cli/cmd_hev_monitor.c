/* `hevlab hev monitor`: read telemetry from and send commands to a VCU board (or the FIL
 * pseudo-terminal). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "host/cli/cli.h"
#include "host/util/host_error.h"
#include "host/util/json_out.h"
#include "host/link/serial_link.h"
#include "host/files/cycle_file.h"
#include "host/hev/hev_cycle_load.h"
#include "common/hev/settings.h"

int cmd_hev_monitor(int argc, char **argv);

static const char monitor_help[] =
    "usage: hevlab hev monitor --port /dev/ttyACM0 [--seconds N] [--baud B] [--no-reset] "
    "[commands...]\n"
    "                          [--quiet] [--json]\n\n"
    "Opens the VCU's serial port (a real board, or the pseudo-terminal of `hevlab hev fil --pty`), "
    "waits\n"
    "for the board (opening an Uno's port resets it: its INFO frame comes after the bootloader, "
    "about\n"
    "1 s; nothing is sent before it), sends the commands in order (each waits for its ACK), then "
    "prints\n"
    "one line per telemetry frame for N seconds (default 5) while sending heartbeats, and ends "
    "with the\n"
    "link statistics. Nothing is sent that the command line did not ask for (heartbeats only "
    "while\n"
    "printing telemetry).\n"
    "commands: --stop --start --mode drive-cycle|driver|io --config "
    "electric|series|parallel|split\n"
    "          --soc-window LO,HI --driver-speed MPS --cycle udds --telem-ms N (0 = off)\n"
    "          --load-cycle NAME|FILE   (a drive cycle into the VCU's EEPROM: see below)\n"
    "          --get ID --set ID=VALUE --save --defaults   (IDs: docs/protocol-serial.md)\n"
    "The port must be a terminal or pseudo-terminal; bytes it received before it was opened are\n"
    "discarded. The board is up at its INFO frame, or when its telemetry has been arriving for\n"
    "0.25 s (it did not reset); 3 s without either is an error. --no-reset: for an adapter "
    "without\n"
    "auto-reset (no DTR): does not wait for INFO and clears HUPCL, so closing the port does not "
    "drop\n"
    "DTR. --baud: 9600, 19200, 38400, 57600, 115200 (default) or 230400. A command (or --get) "
    "with\n"
    "no answer within 1.5 s is sent again, 3 times in all. The statistics count the bytes the "
    "frame\n"
    "decoder dropped (noise).\n"
    "--load-cycle: the VCU's drive-cycle mode runs the cycle in its EEPROM (vcu.elf holds the "
    "UDDS,\n"
    "but the Uno's bootloader cannot write the EEPROM: make flash BOARD=vcu loads it this way).\n"
    "NAME is a built-in cycle (udds hwfet us06 sc03 nycc la92 ftp75 wltc3b nedc) or a CSV file at\n"
    "1 Hz from 0 s; speeds are kept in whole 0.1 mph and the run scales the cycle to the car's\n"
    "10 mph. The image must fit the VCU's 896 B (the UDDS takes 774 B); the board must be "
    "stopped.\n"
    "It is written in 16-byte pieces, header last (about 3 s); the board takes the cycle only\n"
    "when the whole image's CRC is right.\n"
    "Exit status: 0 ok, 1 the board does not answer, refuses a command or the port fails,\n"
    "2 bad input (an option, a value out of range, a port that is not a serial port).\n";

/* how long one attempt of a command (or --get) waits for its answer */
#define MONITOR_TRY_MS 1500
#define MONITOR_TRIES 3      /* attempts in all (the same frame again) */
#define MONITOR_BOOT_MS 3000 /* how long the monitor waits for the board after opening the port */

typedef struct {
    uint32_t telemetry, frames, other;
    int quiet, json;
    msg_telemetry_t last;
} mon_t;

static double monitor_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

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
            printf(
                "t=%8.2f run=%u mode=%u cfg=%u ref=%5.3f v=%5.3f m/s motor=%5u eng=%5u gen=%5u rpm "
                "pack=%5u mV %6d mA soc=%6.3f%% cmd=%5u thr=%4u duty=%4u faults=0x%04x step=%u "
                "cyc\n",
                t.time_ms * 1e-3, t.run_state, t.mode, t.config, t.ref_speed_mmps * 1e-3,
                t.speed_mmps * 1e-3, t.motor_rpm, t.engine_rpm, t.generator_rpm, t.pack_mv,
                t.pack_current_ma, t.soc_ppm * 1e-4, t.motor_speed_cmd_rpm, t.throttle_permille,
                t.gen_duty_permille, t.fault_flags, t.step_cycles);
    } else if (f->id == MSG_INFO && msg_unpack_info(f->payload, f->len, &info)) {
        fprintf(m->json ? stderr : stdout,
                "info: protocol %u, role %u, reset cause 0x%02x, settings %s, firmware %u.%u\n",
                info.protocol_version, info.board_role, info.reset_cause,
                info.settings_status ? "defaults" : "from EEPROM", (unsigned)(info.fw_version >> 8),
                (unsigned)(info.fw_version & 0xFFu));
    } else if (f->id == MSG_PARAM_VALUE && msg_unpack_param(f->payload, f->len, &p)) {
        /* not the answer to a --get of ours (that one is printed by param_get) */
        fprintf(m->json ? stderr : stdout, "param %u = %ld (unasked)\n", p.param_id, (long)p.value);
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

/* --get: sends PARAM_GET and waits MONITOR_ANSWER_MS for the PARAM_VALUE of that id (or the
 * ACK that refuses it); other frames go on as usual. 0, or an exit status. */
static int param_get(serial_link_t *l, mon_t *m, const char *port, uint8_t pid)
{
    uint8_t p[FRAME_MAX_PAYLOAD];
    msg_param_t prm = {.param_id = pid, .value = 0};
    uint8_t len = msg_pack_param(p, &prm);
    for (int k = 0; k < MONITOR_TRIES; k++) {
        if (serial_link_send(l, MSG_PARAM_GET, p, len) != 0)
            return fprintf(stderr, "hevlab: hev monitor: --get %u: %s: I/O error (%s)\n", pid, port,
                           serial_link_io_error(l)),
                   EXIT_FAILURE_RUN;
        double end = monitor_now_s() + MONITOR_TRY_MS / 1000.0;
        for (;;) {
            int left_ms = (int)((end - monitor_now_s()) * 1000.0);
            if (left_ms <= 0)
                break;
            frame_t f;
            int r = serial_link_recv(l, &f, left_ms);
            if (r < 0)
                return fprintf(stderr, "hevlab: hev monitor: --get %u: %s: I/O error (%s)\n", pid,
                               port, serial_link_io_error(l)),
                       EXIT_FAILURE_RUN;
            if (r == 0)
                continue;
            msg_param_t got;
            msg_ack_t a;
            if (f.id == MSG_PARAM_VALUE && msg_unpack_param(f.payload, f.len, &got) &&
                got.param_id == pid) {
                m->frames++;
                fprintf(m->json ? stderr : stdout, "param %u = %ld\n", got.param_id,
                        (long)got.value);
                return 0;
            }
            if (f.id == MSG_ACK && msg_unpack_ack(f.payload, f.len, &a) &&
                a.acked_id == MSG_PARAM_GET) {
                m->frames++;
                return fprintf(stderr, "hevlab: hev monitor: --get %u refused (%d)\n", pid,
                               a.status),
                       EXIT_FAILURE_RUN;
            }
            on_frame(m, &f);
        }
    }
    return fprintf(stderr, "hevlab: hev monitor: --get %u: no answer (sent %d times, %d ms each)\n",
                   pid, MONITOR_TRIES, MONITOR_TRY_MS),
           EXIT_FAILURE_RUN;
}

/* --load-cycle's image of the cycle NAME|FILE; 0, or an exit status (the message printed). */
static int cycle_image_of(const char *name, uint8_t *img, size_t *len, double *scale,
                          uint32_t *samples)
{
    cycle_data_t cd;
    char err[600];
    if (cycle_load(name, &cd, err, sizeof err) != 0)
        return fprintf(stderr, "hevlab: hev monitor: --load-cycle: %s\n", err), EXIT_BAD_INPUT;
    int rc = hev_cycle_image(&cd, img, HEV_CYCLE_IMAGE_MAX_BYTES, len, scale, err, sizeof err);
    *samples = cd.count;
    cycle_free(&cd);
    if (rc != 0)
        return fprintf(stderr, "hevlab: hev monitor: --load-cycle: %s\n", err), EXIT_BAD_INPUT;
    return 0;
}

/* --load-cycle: the image of the cycle, then its upload; 0, or an exit status. */
static int load_cycle(serial_link_t *l, mon_t *m, const char *port, const char *name)
{
    uint8_t img[HEV_CYCLE_IMAGE_MAX_BYTES];
    size_t len = 0;
    double scale = 1.0;
    uint32_t samples = 0;
    int rc = cycle_image_of(name, img, &len, &scale, &samples);
    if (rc != 0)
        return rc;
    int writes = 0;
    unsigned at = 0;
    int st =
        hev_cycle_upload(l, img, len, MONITOR_TRY_MS, MONITOR_TRIES, on_frame, m, &writes, &at);
    if (st == MSG_ACK_OK) {
        fprintf(m->json ? stderr : stdout,
                "--load-cycle %s: ok (%u samples, %zu B in %d writes, speeds in 0.1 mph x %.3f)\n",
                name, (unsigned)samples, len, writes, scale);
        return 0;
    }
    if (st == SERIAL_LINK_IO_ERROR)
        fprintf(stderr, "hevlab: hev monitor: --load-cycle %s: %s: I/O error (%s)\n", name, port,
                serial_link_io_error(l));
    else if (st == SERIAL_LINK_TIMEOUT)
        fprintf(stderr,
                "hevlab: hev monitor: --load-cycle %s: no answer to the write at byte %u (sent %d "
                "times, %d ms each)\n",
                name, at, MONITOR_TRIES, MONITOR_TRY_MS);
    else
        fprintf(stderr,
                "hevlab: hev monitor: --load-cycle %s: the write at byte %u refused (%d%s)\n", name,
                at, st,
                st == MSG_ACK_BAD_STATE              ? ": the board is running; --stop first"
                : at == 0 && st == MSG_ACK_BAD_VALUE ? ": the stored image is not whole"
                                                     : "");
    return EXIT_FAILURE_RUN;
}

/* Runs one command word (and its value); returns 0, or an exit status. */
static int run_command(serial_link_t *l, mon_t *m, const char *port, const char *a, const char *v,
                       int *used)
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
    } else if (!strcmp(a, "--load-cycle")) {
        return load_cycle(l, m, port, v);
    } else if (!strcmp(a, "--cycle")) {
        if (strcmp(v, "udds"))
            return cli_usage_error(
                "hev monitor: --cycle udds (the cycle stored in the VCU; --load-cycle NAME loads "
                "another)");
        id = MSG_SET_CYCLE, p[0] = 0, len = 1;
    } else if (!strcmp(a, "--soc-window")) {
        double lo, hi;
        if (!cli_parse_soc_window(v, &lo, &hi))
            return cli_usage_error(
                "hev monitor: --soc-window needs LO,HI with 0 <= LO < HI <= 1 (got '%s')", v);
        msg_soc_window_t w = {(uint16_t)lround(lo * 1000), (uint16_t)lround(hi * 1000)};
        id = MSG_SET_SOC_WINDOW, len = msg_pack_soc_window(p, &w);
    } else if (!strcmp(a, "--driver-speed")) {
        if (!cli_parse_double(v, &d) || d < 0 || d > 10)
            return cli_usage_error("hev monitor: --driver-speed needs 0..10 m/s");
        msg_driver_speed_t s = {(uint16_t)lround(d * 1000)};
        id = MSG_DRIVER_SPEED, len = msg_pack_driver_speed(p, &s);
    } else if (!strcmp(a, "--telem-ms")) {
        long ms;
        if (!cli_parse_long_in(v, 0, 60000, &ms))
            return cli_usage_error(
                "hev monitor: --telem-ms needs a whole number 0..60000 (got '%s')", v);
        msg_telem_rate_t r = {(uint16_t)ms};
        id = MSG_TELEM_RATE, len = msg_pack_telem_rate(p, &r);
    } else if (!strcmp(a, "--get")) {
        long pid;
        int rc = cli_parse_param("hev monitor", a, v, &pid, NULL);
        return rc ? rc : param_get(l, m, port, (uint8_t)pid);
    } else if (!strcmp(a, "--set")) {
        long pid, val;
        int rc = cli_parse_param("hev monitor", a, v, &pid, &val);
        if (rc)
            return rc;
        msg_param_t prm = {.param_id = (uint8_t)pid, .value = (int32_t)val};
        id = MSG_PARAM_SET;
        len = msg_pack_param(p, &prm);
    } else {
        return cli_usage_error("hev monitor: unknown argument '%s' (hevlab hev monitor --help)", a);
    }
    int sent = 0;
    int st =
        serial_link_command_tries(l, id, p, len, MONITOR_TRY_MS, MONITOR_TRIES, &sent, on_frame, m);
    if (st == SERIAL_LINK_IO_ERROR)
        return fprintf(stderr, "hevlab: hev monitor: %s%s%s: %s: I/O error (%s)\n", a,
                       *used ? " " : "", *used ? v : "", port, serial_link_io_error(l)),
               EXIT_FAILURE_RUN;
    if (st != MSG_ACK_OK) {
        fprintf(stderr, "hevlab: hev monitor: %s%s%s: %s", a, *used ? " " : "", *used ? v : "",
                st == SERIAL_LINK_TIMEOUT ? "no answer" : "refused");
        if (st == SERIAL_LINK_TIMEOUT)
            fprintf(stderr, " (sent %d times, %d ms each)\n", sent, MONITOR_TRY_MS);
        else
            fprintf(stderr, " (%d)\n", st);
        return EXIT_FAILURE_RUN;
    }
    fprintf(m->json ? stderr : stdout, "%s%s%s: ok\n", a, *used ? " " : "", *used ? v : "");
    return 0;
}

int cmd_hev_monitor(int argc, char **argv)
{
    if (cli_wants_help(argc, argv))
        return fputs(monitor_help, stdout), EXIT_OK;
    const char *port = NULL;
    double seconds = 5;
    long baud = 115200;
    mon_t m;
    memset(&m, 0, sizeof m);
    int json = 0, no_reset = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--port") && i + 1 < argc)
            port = argv[++i];
        else if (!strcmp(argv[i], "--seconds") && i + 1 < argc) {
            if (!cli_parse_double(argv[++i], &seconds) || seconds < 0 || seconds > 1e7)
                return cli_usage_error("hev monitor: --seconds needs a number in [0, 1e7]");
        } else if (!strcmp(argv[i], "--baud") && i + 1 < argc) {
            const char *b = argv[++i];
            if (!cli_parse_long_in(b, 1, 4000000, &baud) ||
                !serial_link_baud_supported((uint32_t)baud))
                return cli_usage_error(
                    "hev monitor: --baud '%s' is not a supported rate (9600, 19200, "
                    "38400, 57600, 115200 or 230400)",
                    b);
        } else if (!strcmp(argv[i], "--quiet"))
            m.quiet = 1;
        else if (!strcmp(argv[i], "--json"))
            json = 1, m.quiet = 1, m.json = 1;
        else if (!strcmp(argv[i], "--no-reset"))
            no_reset = 1;
        else if (!strcmp(argv[i], "--load-cycle") && i + 1 < argc) {
            /* the cycle checked before the port is opened (and built again when it is sent) */
            uint8_t img[HEV_CYCLE_IMAGE_MAX_BYTES];
            size_t len;
            double scale;
            uint32_t samples;
            int rc = cycle_image_of(argv[++i], img, &len, &scale, &samples);
            if (rc != 0)
                return rc;
        }
    }
    if (!port)
        return cli_usage_error("hev monitor: --port DEVICE is required");
    serial_link_t l;
    char err[300];
    if (serial_link_open(&l, port, (uint32_t)baud, err, sizeof err) != 0)
        return fprintf(stderr, "hevlab: hev monitor: %s\n", err), EXIT_BAD_INPUT;
    int rc = 0;
    if (no_reset) {
        if (serial_link_keep_dtr(&l) != 0)
            fprintf(stderr, "hevlab: hev monitor: %s: cannot clear HUPCL (DTR drops at close)\n",
                    port);
    } else {
        int up = serial_link_wait_boot(&l, MONITOR_BOOT_MS, on_frame, &m);
        if (up < 0) {
            fprintf(stderr, "hevlab: hev monitor: %s: I/O error while waiting for the board (%s)\n",
                    port, serial_link_io_error(&l));
            rc = EXIT_FAILURE_RUN;
        } else if (up == 0) {
            fprintf(
                stderr,
                "hevlab: hev monitor: %s: the board did not come up within %d ms of opening the "
                "port (no INFO frame, no telemetry; an Uno resets when its port opens and "
                "answers after its bootloader): check the port and --baud; for a board that "
                "does not reset and sends no telemetry, --no-reset\n",
                port, MONITOR_BOOT_MS);
            rc = EXIT_FAILURE_RUN;
        }
    }
    for (int i = 1; i < argc && rc == 0; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--port") || !strcmp(a, "--seconds") || !strcmp(a, "--baud")) {
            i++;
            continue;
        }
        if (!strcmp(a, "--quiet") || !strcmp(a, "--json") || !strcmp(a, "--no-reset"))
            continue;
        int used = 0;
        rc = run_command(&l, &m, port, a, i + 1 < argc ? argv[i + 1] : NULL, &used);
        i += used;
    }
    double end = monitor_now_s() + seconds, next_hb = 0;
    while (rc == 0 && monitor_now_s() < end) {
        if (monitor_now_s() >= next_hb) {
            serial_link_send(&l, MSG_HEARTBEAT, NULL, 0);
            next_hb = monitor_now_s() + 0.2;
        }
        frame_t f;
        int r = serial_link_recv(&l, &f, 50);
        if (r < 0) {
            fprintf(stderr, "hevlab: hev monitor: %s: connection lost (%s)\n", port,
                    serial_link_io_error(&l));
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
        json_int(&j, "bytes_dropped", l.dec.stats.bytes_dropped);
        json_int(&j, "seq_gaps", l.seq_gaps);
        json_int(&j, "run_state", m.last.run_state);
        json_int(&j, "fault_flags", m.last.fault_flags);
        json_num(&j, "speed_mps", m.last.speed_mmps * 1e-3);
        json_num(&j, "soc", m.last.soc_ppm * 1e-6);
        json_end(&j);
    } else {
        printf(
            "monitor: %u frames, %u telemetry, %u CRC errors, %u length errors, %u bytes dropped, "
            "%u sequence gaps\n",
            m.frames, m.telemetry, l.dec.stats.crc_errors, l.dec.stats.length_errors,
            l.dec.stats.bytes_dropped, l.seq_gaps);
    }
    serial_link_close(&l);
    if (rc == 0 && seconds > 0 && m.telemetry == 0)
        return fprintf(stderr, "hevlab: hev monitor: no telemetry from %s\n", port),
               EXIT_FAILURE_RUN;
    return rc;
}
