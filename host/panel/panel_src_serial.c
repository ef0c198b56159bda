/* Panel sources serial:DEV and pty:PATH: a VCU board (or hev fil's pseudo-terminal) over the serial
 * protocol. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "common/link/msg_serial.h"
#include "host/link/serial_link.h"
#include "host/panel/panel_source.h"

#define SERIAL_BAUD 115200u
#define SERIAL_HEARTBEAT_NS 200000000LL /* well inside the board's dead-man time */
#define SERIAL_TELEM_MS 20u             /* 50 Hz telemetry from the board */
#define SERIAL_ACK_MS 3000
#define SERIAL_BOOT_MS 3000 /* how long a run waits for the board after opening its port */
#define SERIAL_SILENCE_NS 3000000000LL /* no telemetry this long while running: link lost */
#define DIAL_FULL_MMPS 4470.0          /* the dial at 1: 10 mph, as the VCU's own dial */

static const char *const serial_configs[] = {"electric", "series", "parallel", "split", NULL};
static const char *const serial_modes[] = {"drive-cycle", "driver", NULL};
static const char *const serial_cycles[] = {"udds", NULL}; /* the one cycle in the board's flash */

typedef struct {
    char port[256];
    int dial_ppm; /* atomic: written by the HTTP thread */
} serial_src_t;

static int64_t mono_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

static int serial_check(void *ctx, const panel_settings_t *s, char *err, size_t err_len)
{
    (void)ctx;
    if (panel_name_index(serial_configs, s->config) < 0)
        return snprintf(err, err_len,
                        "configuration '%s' is unknown (electric, series, parallel, split)",
                        s->config),
               -1;
    if (panel_name_index(serial_modes, s->mode) < 0)
        return snprintf(err, err_len, "mode '%s' is unknown (drive-cycle, driver)", s->mode), -1;
    if (panel_name_index(serial_cycles, s->cycle) < 0)
        return snprintf(err, err_len,
                        "cycle '%s': the board runs the cycle in its EEPROM (udds; another one "
                        "goes in with hevlab hev monitor --load-cycle)",
                        s->cycle),
               -1;
    return 0;
}

/* The board's telemetry as a small-car sample (what it does not measure is NaN: empty in the log).
 */
static void telemetry_sample(const msg_telemetry_t *t, sample_t *s)
{
    hev_run_sample_t *x = &s->u.hev;
    s->kind = SAMPLE_HEV;
    x->t_s = t->run_time_ms * 1e-3;
    x->ref_mps = x->cycle_mps = t->ref_speed_mmps * 1e-3;
    x->speed_mps = t->speed_mmps * 1e-3;
    x->motor_rpm = t->motor_rpm;
    x->engine_rpm = t->engine_rpm;
    x->generator_rpm = t->generator_rpm;
    x->motor_a = x->generator_a = x->soc_true = x->fuel_g = NAN;
    x->motor_w = x->engine_w = x->generator_w = NAN;
    x->battery_a = t->pack_current_ma * 1e-3;
    x->pack_v = t->pack_mv * 1e-3;
    x->soc_vcu = t->soc_ppm * 1e-6;
    x->throttle = t->throttle_permille * 1e-3;
    x->generator_duty = t->gen_duty_permille * 1e-3;
    x->engine_state = (t->outputs & MSG_OUT_ENGINE_ON) ? 2 : 0;
    x->flags = t->fault_flags;
}

typedef struct {
    const sample_sink_t *sink;
    msg_telemetry_t last;
    bool have_last;
    int64_t last_ns;
    char firmware[64];
} serial_feed_t;

static void on_frame(void *ctx, const frame_t *f)
{
    serial_feed_t *fd = ctx;
    msg_telemetry_t t;
    msg_info_t info;
    if (f->id == MSG_TELEMETRY && msg_unpack_telemetry(f->payload, f->len, &t)) {
        fd->last = t;
        fd->have_last = true;
        fd->last_ns = mono_ns();
        if (t.run_state != MSG_RUN_IDLE) {
            sample_t s;
            memset(&s, 0, sizeof s);
            telemetry_sample(&t, &s);
            fd->sink->put(fd->sink->ctx, &s);
        }
    } else if (f->id == MSG_INFO && msg_unpack_info(f->payload, f->len, &info)) {
        snprintf(fd->firmware, sizeof fd->firmware, "VCU firmware %u.%u, protocol %u",
                 (unsigned)(info.fw_version >> 8u), (unsigned)(info.fw_version & 0xFFu),
                 (unsigned)info.protocol_version);
    }
}

static int command(serial_link_t *l, serial_feed_t *fd, uint8_t id, const uint8_t *p, uint8_t len,
                   const char *what, char *err, size_t err_len)
{
    int st = serial_link_command(l, id, p, len, SERIAL_ACK_MS, on_frame, fd);
    if (st == MSG_ACK_OK)
        return 0;
    snprintf(err, err_len, "the board %s %s (%s)",
             st == SERIAL_LINK_TIMEOUT ? "did not answer" : "refused", what,
             st == SERIAL_LINK_IO_ERROR ? serial_link_io_error(l) : "see docs/protocol-serial.md");
    return -1;
}

/* Opening an Uno's port resets it (DTR): its bootloader listens for about 1 s and takes or drops
 * whatever arrives, so nothing is sent before the board is up (its INFO frame after the bootloader,
 * or 0.25 s of telemetry from a board that did not reset, as hev fil's pty: serial_link_wait_boot).
 * HELLO only asks for the INFO that such a board did not send. */
static int wait_board(serial_link_t *l, serial_feed_t *fd, const char *port, char *err,
                      size_t err_len)
{
    int up = serial_link_wait_boot(l, SERIAL_BOOT_MS, on_frame, fd);
    if (up < 0)
        return snprintf(err, err_len, "%s: I/O error while waiting for the board (%s)", port,
                        serial_link_io_error(l)),
               -1;
    if (up == 0)
        return snprintf(err, err_len,
                        "%s: the board did not come up within %d ms of opening the port (no INFO "
                        "frame, no telemetry): is it a VCU board, and is the port right?",
                        port, SERIAL_BOOT_MS),
               -1;
    if (up == SERIAL_LINK_BOOT_RUNNING)
        serial_link_send(l, MSG_HELLO, NULL, 0);
    return 0;
}

static int set_up(serial_link_t *l, serial_feed_t *fd, const panel_settings_t *s, char *err,
                  size_t err_len)
{
    uint8_t p[FRAME_MAX_PAYLOAD];
    p[0] = (uint8_t)panel_name_index(serial_configs, s->config);
    if (command(l, fd, MSG_SET_CONFIG, p, 1, "the configuration", err, err_len))
        return -1;
    p[0] = strcmp(s->mode, "driver") ? MSG_MODE_CYCLE : MSG_MODE_DRIVER;
    if (command(l, fd, MSG_SET_MODE, p, 1, "the mode", err, err_len))
        return -1;
    p[0] = 0;
    if (command(l, fd, MSG_SET_CYCLE, p, 1, "the cycle", err, err_len))
        return -1;
    msg_soc_window_t w = {(uint16_t)lround(s->soc_low_frac * 1000),
                          (uint16_t)lround(s->soc_high_frac * 1000)};
    if (command(l, fd, MSG_SET_SOC_WINDOW, p, msg_pack_soc_window(p, &w), "the SOC window", err,
                err_len))
        return -1;
    msg_telem_rate_t r = {SERIAL_TELEM_MS};
    if (command(l, fd, MSG_TELEM_RATE, p, msg_pack_telem_rate(p, &r), "the telemetry rate", err,
                err_len))
        return -1;
    return command(l, fd, MSG_START, NULL, 0, "START", err, err_len);
}

static int serial_run(void *ctx, const panel_settings_t *s, const sample_sink_t *sink,
                      volatile sig_atomic_t *stop, panel_run_end_t *end, char *err, size_t err_len)
{
    serial_src_t *src = ctx;
    serial_link_t l;
    if (serial_link_open(&l, src->port, SERIAL_BAUD, err, (int)err_len))
        return -1;
    serial_feed_t fd = {.sink = sink};
    snprintf(fd.firmware, sizeof fd.firmware, "VCU board (no INFO frame)");
    __atomic_store_n(&src->dial_ppm, 0, __ATOMIC_RELAXED);
    int rc = wait_board(&l, &fd, src->port, err, err_len);
    bool up = rc == 0;
    if (up)
        rc = set_up(&l, &fd, s, err, err_len);
    bool driver = !strcmp(s->mode, "driver");
    int sent_dial = -1;
    int64_t next_hb = 0, start_ns = mono_ns();
    fd.last_ns = start_ns;
    snprintf(end->end, sizeof end->end, "stopped");
    while (rc == 0 && !*stop) {
        int64_t now = mono_ns();
        if (now >= next_hb) {
            serial_link_send(&l, MSG_HEARTBEAT, NULL, 0);
            next_hb = now + SERIAL_HEARTBEAT_NS;
        }
        int dial = __atomic_load_n(&src->dial_ppm, __ATOMIC_RELAXED);
        if (driver && dial != sent_dial) {
            uint8_t p[MSG_DRIVER_SPEED_LEN];
            msg_driver_speed_t d = {(uint16_t)lround(dial * 1e-6 * DIAL_FULL_MMPS)};
            serial_link_send(&l, MSG_DRIVER_SPEED, p, msg_pack_driver_speed(p, &d));
            sent_dial = dial;
        }
        frame_t f;
        int r = serial_link_recv(&l, &f, 20);
        if (r < 0) {
            snprintf(err, err_len, "%s: connection lost (%s)", src->port, serial_link_io_error(&l));
            rc = -1;
        } else if (r > 0) {
            on_frame(&fd, &f);
        }
        if (now - fd.last_ns > SERIAL_SILENCE_NS) {
            snprintf(err, err_len, "%s: no telemetry for 3 s", src->port);
            rc = -1;
        } else if (fd.have_last && fd.last.run_state == MSG_RUN_DONE) {
            snprintf(end->end, sizeof end->end, "done");
            break;
        } else if (fd.have_last && fd.last.run_state == MSG_RUN_FAULT) {
            snprintf(end->end, sizeof end->end, "fault");
            snprintf(end->detail, sizeof end->detail,
                     "the board latched faults 0x%04x (docs/protocol-serial.md)",
                     fd.last.fault_flags);
            break;
        }
    }
    if (up) /* the safe state; a board that never came up is sent nothing */
        serial_link_command(&l, MSG_STOP, NULL, 0, SERIAL_ACK_MS, on_frame, &fd);
    snprintf(end->firmware, sizeof end->firmware, "%s", fd.firmware);
    serial_link_close(&l);
    return rc;
}

static void serial_dial(void *ctx, double value)
{
    serial_src_t *s = ctx;
    double v = value < 0.0 ? 0.0 : value > 1.0 ? 1.0 : value;
    __atomic_store_n(&s->dial_ppm, (int)lround(v * 1e6), __ATOMIC_RELAXED);
}

static void serial_destroy(void *ctx)
{
    free(ctx);
}

int panel_src_serial_open(const char *port, bool pty, panel_source_t *out, char *err,
                          size_t err_len)
{
    (void)pty; /* a pseudo-terminal is opened like a tty; the baud rate is ignored there */
    if (access(port, R_OK | W_OK))
        return snprintf(err, err_len, "%s: %s (is the board plugged in, or hev fil --pty running?)",
                        port, strerror(errno)),
               -1;
    serial_src_t *s = calloc(1, sizeof *s);
    if (!s)
        return snprintf(err, err_len, "serial: out of memory"), -1;
    snprintf(s->port, sizeof s->port, "%s", port);
    *out = (panel_source_t){.ctx = s,
                            .kind = SAMPLE_HEV,
                            .caps = {.configs = serial_configs,
                                     .modes = serial_modes,
                                     .cycles = serial_cycles,
                                     .soc_window = true,
                                     .dial_label = "dial (speed)",
                                     .dial_min = 0.0,
                                     .dial_max = 1.0,
                                     .dial_full_scale = DIAL_FULL_MMPS * 1e-3,
                                     .dial_unit = "m/s"},
                            .check = serial_check,
                            .run = serial_run,
                            .dial = serial_dial,
                            .destroy = serial_destroy};
    panel_settings_t *d = &out->defaults;
    snprintf(d->config, sizeof d->config, "series");
    snprintf(d->mode, sizeof d->mode, "drive-cycle");
    snprintf(d->cycle, sizeof d->cycle, "udds");
    d->soc_low_frac = 0.4;
    d->soc_high_frac = 0.6;
    d->time_scale = 1.0;
    return 0;
}
