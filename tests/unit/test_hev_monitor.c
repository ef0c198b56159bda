/* Tests of `hevlab hev monitor` against a scripted board on a pseudo-terminal: ports, values,
 * answers, noise, boot. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include "common/link/frame.h"
#include "common/link/msg_serial.h"

int cmd_hev_monitor(int argc, char **argv); /* host/cli/cmd_hev_monitor.c */

/* What the scripted board does. Like an Uno, it boots when the monitor opens the port (seen as the
 * port's termios set up): INFO info_delay_ms later (100 ms unless told; the bootloader runs
 * before it), then telemetry. It answers every command with ACK OK and every PARAM_GET with the
 * PARAM_VALUE of the asked id (value 1000 + id), unless told otherwise. */
typedef struct {
    int stale_frames;        /* telemetry at t = 1.00 s queued before the monitor opens the port */
    int telem_ms;            /* fresh telemetry (t = 99.00 s) every telem_ms once booted */
    int info_delay_ms;       /* INFO this long after the open (0 = 100 ms) */
    int no_info;             /* boots without INFO (a board that did not reset) */
    int silent;              /* never boots: no INFO, no telemetry */
    int drop_commands;       /* ignores the first this many commands (not heartbeats) */
    int wrong_id_first;      /* a PARAM_GET is first answered with the value of another id */
    int flood_before_answer; /* telemetry frames sent before the answer to a PARAM_GET ... */
    int answer_delay_ms;     /* ... and the answer this late */
    int noise_bytes;         /* random bytes sent once the monitor spoke */
    uint8_t hangup_on;       /* close the port when this command arrives (0 = never) */
    /* seen */
    int frames_in, gets, sets;
    int frames_before_boot; /* frames the monitor sent before the board was up */
    int commands_in;        /* frames other than heartbeats */
    int stops_in;
    int hupcl_after; /* HUPCL of the port after the monitor ended */
    uint8_t set_id;
    int32_t set_value;
} board_t;

typedef struct {
    int rc;
    char out[8192], err[4096];
} run_t;

static void slurp(int fd, char *buf, size_t len)
{
    lseek(fd, 0, SEEK_SET);
    ssize_t n = read(fd, buf, len - 1);
    buf[n > 0 ? n : 0] = '\0';
    close(fd);
}

static int temp_fd(void)
{
    char path[] = "/tmp/hevlab-test-monitor-XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    unlink(path);
    return fd;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void send_frame(int fd, uint8_t id, uint8_t seq, const uint8_t *p, uint8_t len)
{
    uint8_t buf[FRAME_MAX_BYTES];
    size_t n = frame_encode(buf, sizeof buf, id, seq, p, len);
    if (write(fd, buf, n) != (ssize_t)n)
        fprintf(stderr, "board: short write\n");
}

static void send_telemetry(int fd, uint8_t *seq, uint32_t time_ms)
{
    msg_telemetry_t t = {.time_ms = time_ms, .run_state = MSG_RUN_RUNNING, .speed_mmps = 1234};
    uint8_t p[FRAME_MAX_PAYLOAD];
    uint8_t len = msg_pack_telemetry(p, &t);
    send_frame(fd, MSG_TELEMETRY, (*seq)++, p, len);
}

static void send_param(int fd, uint8_t *seq, uint8_t id, int32_t value)
{
    msg_param_t v = {.param_id = id, .value = value};
    uint8_t p[FRAME_MAX_PAYLOAD];
    uint8_t len = msg_pack_param(p, &v);
    send_frame(fd, MSG_PARAM_VALUE, (*seq)++, p, len);
}

/* Runs the monitor with args (port first: NULL = the board's pseudo-terminal) in a child
 * process, the parent playing the board until the child ends (10 s at most). */
static void run_monitor(board_t *b, const char *port, const char *const *args, run_t *r)
{
    int master = -1, slave = -1;
    char name[256] = "";
    if (!port) {
        struct termios raw;
        memset(&raw, 0, sizeof raw);
        cfmakeraw(&raw);
        raw.c_cflag |= HUPCL; /* as a real port: DTR drops at the last close */
        assert_int_equal(openpty(&master, &slave, name, &raw, NULL), 0);
        port = name;
        fcntl(master, F_SETFL, O_NONBLOCK);
    }
    uint8_t seq = 0;
    for (int i = 0; b && i < b->stale_frames; i++)
        send_telemetry(master, &seq, 1000);
    int out = temp_fd(), err = temp_fd();
    char *argv[32];
    int argc = 0;
    argv[argc++] = "monitor";
    argv[argc++] = "--port";
    argv[argc++] = (char *)port;
    for (const char *const *a = args; *a; a++)
        argv[argc++] = (char *)*a;
    argv[argc] = NULL;
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        if (master >= 0)
            close(master);
        dup2(out, 1);
        dup2(err, 2);
        int rc = cmd_hev_monitor(argc, argv);
        fflush(stdout);
        fflush(stderr);
        _exit(rc);
    }
    frame_decoder_t dec;
    frame_decoder_init(&dec);
    int status = 0, spoke = 0, answered_wrong = 0, opened = 0, booted = 0, dropped = 0;
    double t0 = now_s(), next_telem = 0, answer_at = -1, boot_at = -1;
    uint8_t answer_id = 0;
    for (;;) {
        pid_t w = waitpid(pid, &status, WNOHANG);
        if (w == pid)
            break;
        if (now_s() - t0 > 10.0) {
            kill(pid, SIGKILL);
            waitpid(pid, &status, 0);
            fail_msg("the monitor did not end within 10 s");
        }
        if (master < 0) {
            usleep(5000);
            continue;
        }
        struct termios now;
        if (!opened && tcgetattr(slave, &now) == 0 && (now.c_cflag & CREAD)) {
            opened = 1; /* the monitor opened and set up the port: the board resets */
            boot_at = now_s() + (b->info_delay_ms ? b->info_delay_ms : 100) / 1000.0;
        }
        if (opened && !booted && !b->silent && now_s() >= boot_at) {
            booted = 1;
            if (!b->no_info) {
                msg_info_t info = {MSG_PROTOCOL_VERSION, 1, 0x02, 0, 0x0100};
                uint8_t p[FRAME_MAX_PAYLOAD];
                uint8_t len = msg_pack_info(p, &info);
                seq = 0;
                send_frame(master, MSG_INFO, seq++, p, len);
            }
        }
        struct pollfd pf = {master, POLLIN, 0};
        poll(&pf, 1, 5);
        uint8_t buf[256];
        ssize_t n = read(master, buf, sizeof buf);
        for (ssize_t i = 0; i < n; i++) {
            frame_decoder_push(&dec, buf[i]);
            frame_t f;
            while (frame_decoder_poll(&dec, &f)) {
                b->frames_in++;
                if (!booted)
                    b->frames_before_boot++;
                if (f.id != MSG_HEARTBEAT)
                    b->commands_in++;
                if (f.id == MSG_STOP)
                    b->stops_in++;
                if (f.id != MSG_HEARTBEAT && dropped < b->drop_commands) {
                    dropped++; /* lost (taken by the bootloader, or noise) */
                    continue;
                }
                if (!spoke) {
                    spoke = 1;
                    for (int k = 0; k < b->noise_bytes; k++) {
                        uint8_t x = (uint8_t)rand();
                        if (write(master, &x, 1) != 1)
                            break;
                    }
                }
                if (b->hangup_on && f.id == b->hangup_on) {
                    close(master);
                    master = -1;
                    break;
                }
                msg_param_t prm = {0};
                if (f.id == MSG_PARAM_GET && msg_unpack_param(f.payload, f.len, &prm)) {
                    b->gets++;
                    for (int k = 0; k < b->flood_before_answer; k++)
                        send_telemetry(master, &seq, 99000);
                    if (b->wrong_id_first && !answered_wrong) {
                        send_param(master, &seq, (uint8_t)(prm.param_id + 5), 77);
                        answered_wrong = 1;
                    }
                    answer_id = prm.param_id;
                    answer_at = now_s() + b->answer_delay_ms / 1000.0;
                    continue;
                }
                if (f.id == MSG_PARAM_SET && msg_unpack_param(f.payload, f.len, &prm)) {
                    b->sets++;
                    b->set_id = prm.param_id;
                    b->set_value = prm.value;
                }
                if (f.id != MSG_HEARTBEAT) {
                    msg_ack_t a = {.acked_id = f.id, .status = MSG_ACK_OK};
                    uint8_t p[FRAME_MAX_PAYLOAD];
                    uint8_t len = msg_pack_ack(p, &a);
                    send_frame(master, MSG_ACK, seq++, p, len);
                }
            }
            if (master < 0)
                break;
        }
        if (master < 0)
            continue;
        if (answer_at >= 0 && now_s() >= answer_at) {
            send_param(master, &seq, answer_id, 1000 + answer_id);
            answer_at = -1;
        }
        if (booted && b->telem_ms > 0 && now_s() >= next_telem) {
            send_telemetry(master, &seq, 99000);
            next_telem = now_s() + b->telem_ms / 1000.0;
        }
    }
    if (slave >= 0) {
        struct termios t;
        if (b && tcgetattr(slave, &t) == 0)
            b->hupcl_after = (t.c_cflag & HUPCL) != 0;
        close(slave);
    }
    if (master >= 0)
        close(master);
    r->rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    slurp(out, r->out, sizeof r->out);
    slurp(err, r->err, sizeof r->err);
}

static int lines(const char *s)
{
    int n = 0;
    for (; *s; s++)
        n += *s == '\n';
    return n;
}

/* Bad input: exit 2, one line on stderr containing pat, no frame sent to the board. */
static void expect_refused(const char *const *args, const char *pat)
{
    board_t b = {.telem_ms = 20};
    run_t r;
    run_monitor(&b, NULL, args, &r);
    if (r.rc != 2 || lines(r.err) != 1 || !strstr(r.err, pat) || b.frames_in != 0)
        fail_msg("%s %s: rc %d, %d frames sent, stderr: %s", args[0], args[1] ? args[1] : "", r.rc,
                 b.frames_in, r.err);
}

/* Defect 1: a regular file as --port took the frames. */
static void regular_file_is_not_a_port(void **state)
{
    (void)state;
    char path[] = "/tmp/hevlab-test-port-XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    run_t r;
    const char *args[] = {"--stop", "--seconds", "0.2", NULL};
    run_monitor(NULL, path, args, &r);
    off_t size = lseek(fd, 0, SEEK_END);
    close(fd);
    unlink(path);
    assert_int_equal(r.rc, 2);
    assert_int_equal(lines(r.err), 1);
    assert_non_null(strstr(r.err, "not a serial port"));
    assert_int_equal(size, 0);
}

/* Defect 2: ids and values were truncated (257 -> 1, 4294967396 -> 100, 300abc -> 300). */
static void param_ids_and_values_are_checked(void **state)
{
    (void)state;
    const char *a1[] = {"--get", "257", "--seconds", "0", NULL};
    expect_refused(a1, "0..255");
    const char *a2[] = {"--set", "260=200", "--seconds", "0", NULL};
    expect_refused(a2, "0..255");
    const char *a3[] = {"--set", "4=4294967396", "--seconds", "0", NULL};
    expect_refused(a3, "whole number in");
    const char *a4[] = {"--set", "4=300abc", "--seconds", "0", NULL};
    expect_refused(a4, "whole number in");
    const char *a5[] = {"--set", "4=0x10", "--seconds", "0", NULL};
    expect_refused(a5, "whole number in");
    const char *a6[] = {"--get", "-1", "--seconds", "0", NULL};
    expect_refused(a6, "0..255");
    const char *a7[] = {"--set", "4", "--seconds", "0", NULL};
    expect_refused(a7, "ID=VALUE");
    const char *a8[] = {"--telem-ms", "12.7", "--seconds", "0", NULL};
    expect_refused(a8, "whole number");
    const char *a9[] = {"--soc-window", "0.4,0.6abc", "--seconds", "0", NULL};
    expect_refused(a9, "LO,HI");
    /* and a good one still goes through, exactly */
    board_t b = {0};
    run_t r;
    const char *ok[] = {"--set", "4=-2147483648", "--seconds", "0", NULL};
    run_monitor(&b, NULL, ok, &r);
    assert_int_equal(r.rc, 0);
    assert_int_equal(b.sets, 1);
    assert_int_equal(b.set_id, 4);
    assert_int_equal(b.set_value, INT32_MIN);
}

/* Defect 8: --baud -1 / 1e308 was a float-to-integer cast; unsupported rates became 115200. */
static void baud_rates_are_checked(void **state)
{
    (void)state;
    const char *bad[] = {"-1", "1e308", "12345", "9600.5", "0x2580", "nan", NULL};
    for (const char *const *v = bad; *v; v++) {
        const char *args[] = {"--baud", *v, "--seconds", "0.2", NULL};
        expect_refused(args, "not a supported rate");
    }
    board_t b = {.telem_ms = 20};
    run_t r;
    const char *ok[] = {"--baud", "57600", "--seconds", "0.3", "--quiet", NULL};
    run_monitor(&b, NULL, ok, &r);
    assert_int_equal(r.rc, 0);
}

/* Defect 3: telemetry queued before the port was opened was printed as if it were live. */
static void stale_input_is_discarded(void **state)
{
    (void)state;
    board_t b = {.stale_frames = 20, .telem_ms = 20};
    run_t r;
    const char *args[] = {"--seconds", "0.4", NULL};
    run_monitor(&b, NULL, args, &r);
    assert_int_equal(r.rc, 0);
    assert_non_null(strstr(r.out, "t=   99.00"));
    if (strstr(r.out, "t=    1.00"))
        fail_msg("stale telemetry printed:\n%.600s", r.out);
}

/* Defect 3: --get took the PARAM_VALUE of another id. */
static void get_waits_for_its_own_id(void **state)
{
    (void)state;
    board_t b = {.wrong_id_first = 1};
    run_t r;
    const char *args[] = {"--get", "3", "--seconds", "0", NULL};
    run_monitor(&b, NULL, args, &r);
    assert_int_equal(r.rc, 0);
    if (!strstr(r.out, "param 3 = 1003\n"))
        fail_msg("no 'param 3 = 1003' in:\n%s\nstderr: %s", r.out, r.err);
}

/* Defect 3: --get gave up after 50 frames, not after a time (a busy link answers later). */
static void get_waits_for_a_time_not_a_frame_count(void **state)
{
    (void)state;
    board_t b = {.flood_before_answer = 120, .answer_delay_ms = 300};
    run_t r;
    const char *args[] = {"--get", "6", "--seconds", "0", "--quiet", NULL};
    run_monitor(&b, NULL, args, &r);
    if (r.rc != 0 || !strstr(r.out, "param 6 = 1006\n"))
        fail_msg("rc %d, stdout: %.300s, stderr: %s", r.rc, r.out, r.err);
}

/* Defect 10: 400 KB of noise showed as a handful of CRC and length errors: dropped bytes are
 * counted and reported. */
static void dropped_bytes_are_reported(void **state)
{
    (void)state;
    srand(7);
    board_t b = {.noise_bytes = 3000, .telem_ms = 20};
    run_t r;
    const char *args[] = {"--seconds", "0.5", "--json", NULL};
    run_monitor(&b, NULL, args, &r);
    assert_int_equal(r.rc, 0);
    const char *k = strstr(r.out, "\"bytes_dropped\":");
    if (!k)
        fail_msg("no bytes_dropped in %s", r.out);
    long dropped = strtol(k + strlen("\"bytes_dropped\":"), NULL, 10);
    if (dropped < 2500)
        fail_msg("bytes_dropped %ld for 3000 bytes of noise", dropped);
    run_t t;
    const char *text[] = {"--seconds", "0.3", "--quiet", NULL};
    board_t b2 = {.noise_bytes = 500, .telem_ms = 20};
    run_monitor(&b2, NULL, text, &t);
    assert_non_null(strstr(t.out, " bytes dropped"));
}

/* Defect 11: an I/O error while waiting for an ACK was printed as "refused (-100)". */
static void io_error_is_not_a_refusal(void **state)
{
    (void)state;
    board_t b = {.hangup_on = MSG_STOP};
    run_t r;
    const char *args[] = {"--stop", "--seconds", "0", NULL};
    run_monitor(&b, NULL, args, &r);
    assert_int_equal(r.rc, 1);
    assert_int_equal(lines(r.err), 1);
    if (!strstr(r.err, "I/O error") || strstr(r.err, "refused"))
        fail_msg("stderr: %s", r.err);
}

/* Issue 16: the port's open resets an Uno; the monitor sent its first command at once (lost in the
 * bootloader) and never again. Now: nothing before INFO, and a command with no answer is sent
 * again. The board boots 800 ms after the open and drops the first command. */
static void waits_for_info_and_retries(void **state)
{
    (void)state;
    board_t b = {.info_delay_ms = 800, .drop_commands = 1, .telem_ms = 50};
    run_t r;
    const char *args[] = {"--stop", "--seconds", "0.3", "--quiet", NULL};
    double t0 = now_s();
    run_monitor(&b, NULL, args, &r);
    if (r.rc != 0 || !strstr(r.out, "--stop: ok") || !strstr(r.out, "info: protocol"))
        fail_msg("rc %d, stdout: %.400s, stderr: %s", r.rc, r.out, r.err);
    assert_int_equal(b.frames_before_boot, 0); /* nothing sent into the bootloader */
    assert_int_equal(b.stops_in, 2);           /* dropped, then sent again */
    assert_int_equal(b.commands_in, 2);        /* and nothing else but heartbeats */
    assert_true(now_s() - t0 >= 0.8);
}

/* Nothing from the board within the wait: a clear message, exit 1, nothing sent. */
static void board_that_never_comes_up(void **state)
{
    (void)state;
    board_t b = {.silent = 1};
    run_t r;
    const char *args[] = {"--stop", "--seconds", "0", NULL};
    run_monitor(&b, NULL, args, &r);
    assert_int_equal(r.rc, 1);
    assert_int_equal(lines(r.err), 1);
    if (!strstr(r.err, "did not come up within 3000 ms") || !strstr(r.err, "--no-reset"))
        fail_msg("stderr: %s", r.err);
    assert_int_equal(b.frames_in, 0);
}

/* A board that did not reset (no INFO) but sends telemetry is up after 0.25 s of it. */
static void running_board_without_info(void **state)
{
    (void)state;
    board_t b = {.no_info = 1, .telem_ms = 50};
    run_t r;
    const char *args[] = {"--stop", "--seconds", "0", NULL};
    run_monitor(&b, NULL, args, &r);
    if (r.rc != 0 || !strstr(r.out, "--stop: ok"))
        fail_msg("rc %d, stdout: %.400s, stderr: %s", r.rc, r.out, r.err);
    assert_int_equal(b.stops_in, 1);
}

/* A command that never gets an answer: sent 3 times, then "no answer", exit 1. */
static void command_without_answer_gives_up(void **state)
{
    (void)state;
    board_t b = {.drop_commands = 10};
    run_t r;
    const char *args[] = {"--stop", "--seconds", "0", NULL};
    run_monitor(&b, NULL, args, &r);
    assert_int_equal(r.rc, 1);
    if (!strstr(r.err, "--stop: no answer (sent 3 times"))
        fail_msg("stderr: %s", r.err);
    assert_int_equal(b.stops_in, 3);
}

/* --no-reset (adapters without DTR): no wait for INFO, commands at once, HUPCL cleared. */
static void no_reset_does_not_wait_and_keeps_dtr(void **state)
{
    (void)state;
    board_t b = {.silent = 1};
    run_t r;
    const char *args[] = {"--no-reset", "--stop", "--seconds", "0", NULL};
    double t0 = now_s();
    run_monitor(&b, NULL, args, &r);
    assert_int_equal(r.rc, 0);
    assert_int_equal(b.stops_in, 1);
    assert_int_equal(b.hupcl_after, 0);
    assert_true(now_s() - t0 < 2.5);
    board_t d = {0}; /* without it, the port keeps HUPCL */
    const char *plain[] = {"--seconds", "0", NULL};
    run_monitor(&d, NULL, plain, &r);
    assert_int_equal(r.rc, 0);
    assert_int_equal(d.hupcl_after, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(regular_file_is_not_a_port),
        cmocka_unit_test(param_ids_and_values_are_checked),
        cmocka_unit_test(baud_rates_are_checked),
        cmocka_unit_test(stale_input_is_discarded),
        cmocka_unit_test(get_waits_for_its_own_id),
        cmocka_unit_test(get_waits_for_a_time_not_a_frame_count),
        cmocka_unit_test(dropped_bytes_are_reported),
        cmocka_unit_test(io_error_is_not_a_refusal),
        cmocka_unit_test(waits_for_info_and_retries),
        cmocka_unit_test(board_that_never_comes_up),
        cmocka_unit_test(running_board_without_info),
        cmocka_unit_test(command_without_answer_gives_up),
        cmocka_unit_test(no_reset_does_not_wait_and_keeps_dtr),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
