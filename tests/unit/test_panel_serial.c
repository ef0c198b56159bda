/* The panel's serial source (host/panel/panel_src_serial.c) against a scripted Uno on a
 * pseudo-terminal that resets when the port opens: nothing is sent before the board is up. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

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
#include "host/panel/panel_source.h"

/* The scripted board: like an Uno it resets when the port is opened (seen as the port set up
 * with CREAD) and its bootloader takes everything for boot_ms; then INFO, telemetry every 20 ms,
 * ACK OK to every command; START runs it, and after 10 running frames the run is DONE. */
typedef struct {
    int boot_ms;
    int info;   /* sends INFO at boot (else: a board that did not reset, telemetry only) */
    int silent; /* never comes up */
    int frames_before_boot, commands_in, hellos_in, starts_in;
} board_t;

typedef struct {
    int rc;
    char out[2048];
} child_t;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

static void send_frame(int fd, uint8_t id, uint8_t *seq, const uint8_t *p, uint8_t len)
{
    uint8_t buf[FRAME_MAX_BYTES];
    size_t n = frame_encode(buf, sizeof buf, id, (*seq)++, p, len);
    if (write(fd, buf, n) != (ssize_t)n)
        fprintf(stderr, "board: short write\n");
}

static int count_put(void *ctx, const sample_t *s)
{
    (void)s;
    (*(int *)ctx)++;
    return 0;
}

/* The panel's run in a child process (its stdout: one result line). */
static void run_source(const char *port, int out_fd)
{
    panel_source_t src;
    char err[400] = "";
    int samples = 0;
    if (panel_src_serial_open(port, false, &src, err, sizeof err) != 0) {
        dprintf(out_fd, "open failed: %s\n", err);
        _exit(2);
    }
    sample_sink_t sink = {.ctx = &samples, .name = "count", .put = count_put};
    panel_run_end_t end;
    memset(&end, 0, sizeof end);
    volatile sig_atomic_t stop = 0;
    int rc = src.run(src.ctx, &src.defaults, &sink, &stop, &end, err, sizeof err);
    dprintf(out_fd, "rc=%d end=%s samples=%d firmware=%s err=%s\n", rc, end.end, samples,
            end.firmware, err);
    src.destroy(src.ctx);
    _exit(rc == 0 ? 0 : 1);
}

static void run(board_t *b, child_t *c)
{
    int master, slave;
    char name[128];
    struct termios raw;
    memset(&raw, 0, sizeof raw);
    cfmakeraw(&raw);
    raw.c_cflag &= (tcflag_t)~CREAD;
    assert_int_equal(openpty(&master, &slave, name, &raw, NULL), 0);
    fcntl(master, F_SETFL, O_NONBLOCK);
    int pipefd[2];
    assert_int_equal(pipe(pipefd), 0);
    fflush(stdout);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        close(master);
        close(pipefd[0]);
        run_source(name, pipefd[1]);
    }
    close(pipefd[1]);
    frame_decoder_t dec;
    frame_decoder_init(&dec);
    int status = 0, opened = 0, booted = 0, running = 0, run_frames = 0;
    double t0 = now_s(), boot_at = 0, next_tm = 0;
    uint8_t seq = 0;
    for (;;) {
        if (waitpid(pid, &status, WNOHANG) == pid)
            break;
        if (now_s() - t0 > 15.0) {
            kill(pid, SIGKILL);
            waitpid(pid, &status, 0);
            fail_msg("the panel's run did not end within 15 s");
        }
        struct termios t;
        if (!opened && tcgetattr(slave, &t) == 0 && (t.c_cflag & CREAD)) {
            opened = 1; /* the port is open and set up: DTR reset, the bootloader runs */
            boot_at = now_s() + b->boot_ms * 1e-3;
        }
        if (opened && !booted && !b->silent && now_s() >= boot_at) {
            booted = 1;
            seq = 0;
            if (b->info) {
                msg_info_t info = {MSG_PROTOCOL_VERSION, 1, 0x02, 0, 0x0100};
                uint8_t p[FRAME_MAX_PAYLOAD];
                send_frame(master, MSG_INFO, &seq, p, msg_pack_info(p, &info));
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
                if (!booted) {
                    b->frames_before_boot++; /* the bootloader takes it */
                    continue;
                }
                if (f.id == MSG_HEARTBEAT)
                    continue;
                b->commands_in++;
                if (f.id == MSG_HELLO) {
                    b->hellos_in++;
                    msg_info_t info = {MSG_PROTOCOL_VERSION, 1, 0x00, 0, 0x0100};
                    uint8_t p[FRAME_MAX_PAYLOAD];
                    send_frame(master, MSG_INFO, &seq, p, msg_pack_info(p, &info));
                    continue;
                }
                if (f.id == MSG_START)
                    b->starts_in++, running = 1;
                if (f.id == MSG_STOP)
                    running = 0;
                msg_ack_t a = {.acked_id = f.id, .status = MSG_ACK_OK};
                uint8_t p[FRAME_MAX_PAYLOAD];
                send_frame(master, MSG_ACK, &seq, p, msg_pack_ack(p, &a));
            }
        }
        if (booted && now_s() >= next_tm) {
            msg_telemetry_t tm = {.time_ms = 1000, .speed_mmps = 1234};
            tm.run_state = !running            ? MSG_RUN_IDLE
                           : run_frames++ < 10 ? MSG_RUN_RUNNING
                                               : MSG_RUN_DONE;
            uint8_t p[FRAME_MAX_PAYLOAD];
            send_frame(master, MSG_TELEMETRY, &seq, p, msg_pack_telemetry(p, &tm));
            next_tm = now_s() + 0.02;
        }
    }
    ssize_t got = read(pipefd[0], c->out, sizeof c->out - 1);
    c->out[got > 0 ? got : 0] = '\0';
    close(pipefd[0]);
    close(master);
    close(slave);
    c->rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/* Before: HELLO and SET_CONFIG went out at once, into the bootloader, and the run failed on "the
 * board did not answer the configuration" 3 s later. */
static void waits_for_the_board_after_the_reset(void **state)
{
    (void)state;
    board_t b = {.boot_ms = 800, .info = 1};
    child_t c;
    run(&b, &c);
    if (c.rc != 0)
        fail_msg("the run failed: %s", c.out);
    assert_int_equal(b.frames_before_boot, 0);
    assert_int_equal(b.hellos_in, 0); /* its INFO came with the boot: nothing to ask */
    assert_int_equal(b.starts_in, 1);
    assert_non_null(strstr(c.out, "end=done"));
    assert_non_null(strstr(c.out, "firmware=VCU firmware 1.0"));
    const char *n = strstr(c.out, "samples=");
    assert_non_null(n);
    assert_true(atoi(n + 8) >= 10); /* the 10 running frames (and the DONE one) */
}

/* hev fil's pty (or an adapter without DTR): no reset, no INFO, telemetry: up after 0.25 s, and
 * HELLO asks for the firmware's INFO. */
static void a_running_board_is_asked_for_its_info(void **state)
{
    (void)state;
    board_t b = {.boot_ms = 0, .info = 0};
    child_t c;
    run(&b, &c);
    if (c.rc != 0)
        fail_msg("the run failed: %s", c.out);
    assert_int_equal(b.hellos_in, 1);
    assert_non_null(strstr(c.out, "firmware=VCU firmware 1.0"));
}

static void a_board_that_never_comes_up(void **state)
{
    (void)state;
    board_t b = {.silent = 1};
    child_t c;
    run(&b, &c);
    assert_int_equal(c.rc, 1);
    assert_int_equal(b.frames_before_boot, 0); /* nothing was sent at all */
    assert_non_null(strstr(c.out, "did not come up within 3000 ms of opening the port"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(waits_for_the_board_after_the_reset),
        cmocka_unit_test(a_running_board_is_asked_for_its_info),
        cmocka_unit_test(a_board_that_never_comes_up),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
