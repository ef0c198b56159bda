/* Tests of `hevlab hev monitor` against a scripted board on a pseudo-terminal: ports, values, answers, noise. */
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

/* What the scripted board does. It answers every command with ACK OK and every PARAM_GET with
 * the PARAM_VALUE of the asked id (value 1000 + id), unless told otherwise. */
typedef struct {
    int stale_frames;        /* telemetry at t = 1.00 s queued before the monitor opens the port */
    int telem_ms;            /* fresh telemetry (t = 99.00 s) every telem_ms once the monitor spoke */
    int wrong_id_first;      /* a PARAM_GET is first answered with the value of another id */
    int flood_before_answer; /* telemetry frames sent before the answer to a PARAM_GET ... */
    int answer_delay_ms;     /* ... and the answer this late */
    int noise_bytes;         /* random bytes sent once the monitor spoke */
    uint8_t hangup_on;       /* close the port when this command arrives (0 = never) */
    /* seen */
    int frames_in, gets, sets;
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
    int status = 0, spoke = 0, answered_wrong = 0;
    double t0 = now_s(), next_telem = 0, answer_at = -1;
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
        struct pollfd pf = {master, POLLIN, 0};
        poll(&pf, 1, 5);
        uint8_t buf[256];
        ssize_t n = read(master, buf, sizeof buf);
        for (ssize_t i = 0; i < n; i++) {
            frame_decoder_push(&dec, buf[i]);
            frame_t f;
            while (frame_decoder_poll(&dec, &f)) {
                b->frames_in++;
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
        if (spoke && b->telem_ms > 0 && now_s() >= next_telem) {
            send_telemetry(master, &seq, 99000);
            next_telem = now_s() + b->telem_ms / 1000.0;
        }
    }
    if (master >= 0)
        close(master);
    if (slave >= 0)
        close(slave);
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
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
