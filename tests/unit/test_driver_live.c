/* Live driver input: the stream's line syntax (every rejection in words), the pedals through a
 * pipe in lockstep (timed lines applied at their bench time, accelerator and brake scaled as the
 * driver model's), the dead-man (silence -> gentle braking while moving, 0 N m at a standstill,
 * back on the next line), estop lines and bad lines as E-stops naming their line; and the capture
 * tap (every frame sent and received on a mem: bus, in order, none lost in lockstep). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "host/bench/driver_live.h"
#include "host/can/can_bus.h"
#include "host/can/can_capture.h"
#include "host/hil/hil_capture.h"

static void parse_good_lines(void **state)
{
    (void)state;
    driver_live_update_t u;
    char err[200];
    assert_int_equal(driver_live_parse_line("accel 0.3", &u, err, sizeof err), 0);
    assert_true(u.t_s < 0.0);
    assert_float_equal(u.accel, 0.3f, 1e-6f);
    assert_true(u.brake < 0.0f);
    assert_int_equal(driver_live_parse_line("  12.5\tbrake 1 # full\r", &u, err, sizeof err), 0);
    assert_float_equal(u.t_s, 12.5, 1e-12);
    assert_float_equal(u.brake, 1.0f, 0.0f);
    assert_true(u.accel < 0.0f);
    assert_int_equal(driver_live_parse_line("3 release", &u, err, sizeof err), 0);
    assert_float_equal(u.accel, 0.0f, 0.0f);
    assert_float_equal(u.brake, 0.0f, 0.0f);
    assert_false(u.estop);
    assert_int_equal(driver_live_parse_line("estop", &u, err, sizeof err), 0);
    assert_true(u.estop);
    assert_int_equal(driver_live_parse_line("   # a comment", &u, err, sizeof err), 1);
    assert_int_equal(driver_live_parse_line("", &u, err, sizeof err), 1);
}

static void expect_bad(const char *line, const char *words)
{
    driver_live_update_t u;
    char err[200] = "";
    assert_int_equal(driver_live_parse_line(line, &u, err, sizeof err), -1);
    if (!strstr(err, words))
        fail_msg("'%s': '%s' does not say '%s'", line, err, words);
}

static void parse_bad_lines(void **state)
{
    (void)state;
    expect_bad("acel 0.3", "unknown command 'acel'");
    expect_bad("accel", "accel needs a value from 0 to 1");
    expect_bad("accel 1.5", "outside 0 to 1");
    expect_bad("brake -0.1", "outside 0 to 1");
    expect_bad("accel 0.3 0.4", "unexpected '0.4'");
    expect_bad("accel 0x1", "accel needs a value"); /* no hexadecimal */
    expect_bad("accel nan", "needs a value");
    expect_bad("release now", "unexpected 'now' after release");
    expect_bad("-1 accel 0.3", "time -1 s is outside");
    expect_bad("5 ", "a time alone");
    expect_bad("ac\x01l 1", "unknown command 'ac?l'");
}

typedef struct {
    driver_live_t d;
    bench_estop_t estop;
    FILE *msg;
    int wfd;
} rig_t;

static void start(rig_t *r, const char *text)
{
    memset(r, 0, sizeof *r);
    int p[2];
    assert_int_equal(pipe(p), 0);
    r->msg = tmpfile();
    assert_non_null(r->msg);
    char err[200];
    assert_int_equal(driver_live_start(&r->d, DRIVER_LIVE_STREAM, p[0], true, 100.0f, 500,
                                       &r->estop, r->msg, err, sizeof err),
                     0);
    size_t n = strlen(text);
    assert_int_equal(write(p[1], text, n), (ssize_t)n);
    close(p[1]);
}

static void finish(rig_t *r, char *said, size_t n)
{
    driver_live_stop(&r->d);
    close(r->d.fd);
    rewind(r->msg);
    size_t got = fread(said, 1, n - 1, r->msg);
    said[got] = '\0';
    fclose(r->msg);
}

static void stream_in_lockstep(void **state)
{
    (void)state;
    rig_t r;
    start(&r, "# pedals\n0 accel 0.25\n0.3 accel 0.5\n0.6 brake 0.5\n0.6 accel 0\n1.0 release\n"
              "2.0 accel 1\n");
    float dt = 0.01f;
    /* t = 0 .. 0.29: 25 % of the 100 N m accelerator */
    assert_float_equal(driver_live_demand_nm(&r.d, 0.0f, dt, 5.0f), 25.0f, 1e-4f);
    assert_float_equal(driver_live_demand_nm(&r.d, 0.29f, dt, 5.0f), 25.0f, 1e-4f);
    assert_float_equal(driver_live_demand_nm(&r.d, 0.3f, dt, 5.0f), 50.0f, 1e-4f);
    /* the brake pedal reaches 4x the accelerator's torque: 50 % = -200 N m */
    assert_float_equal(driver_live_demand_nm(&r.d, 0.6f, dt, 5.0f), -200.0f, 1e-4f);
    assert_float_equal(driver_live_demand_nm(&r.d, 1.0f, dt, 5.0f), 0.0f, 1e-6f);
    /* 0.5 s of silence after 1.0: at 1.51 the dead-man brakes gently (10 % = -40 N m) */
    assert_float_equal(driver_live_demand_nm(&r.d, 1.5f, dt, 5.0f), 0.0f, 1e-6f);
    assert_false(r.d.silent);
    assert_float_equal(driver_live_demand_nm(&r.d, 1.51f, dt, 5.0f), -40.0f, 1e-4f);
    assert_true(r.d.silent);
    /* ...and holds 0 N m at a standstill */
    assert_float_equal(driver_live_demand_nm(&r.d, 1.8f, dt, 0.05f), 0.0f, 1e-6f);
    /* the next line takes over again */
    assert_float_equal(driver_live_demand_nm(&r.d, 2.0f, dt, 0.0f), 100.0f, 1e-4f);
    assert_false(r.d.silent);
    /* the stream ended at 2.0: silent again from 2.51 */
    assert_float_equal(driver_live_demand_nm(&r.d, 2.6f, dt, 3.0f), -40.0f, 1e-4f);
    assert_int_equal(r.d.silences, 2);
    assert_null(bench_estop_cause(&r.estop));
    char said[1000];
    finish(&r, said, sizeof said);
    assert_non_null(strstr(said, "live input silent for 0.5 s at t = 1.51 s"));
    assert_non_null(strstr(said, "live input silent for 0.5 s at t = 2.60 s"));
}

static void estop_line_and_bad_line(void **state)
{
    (void)state;
    rig_t r;
    start(&r, "0 accel 0.5\n0.2 estop\n");
    assert_float_equal(driver_live_demand_nm(&r.d, 0.1f, 0.01f, 1.0f), 50.0f, 1e-4f);
    assert_null(bench_estop_cause(&r.estop));
    driver_live_demand_nm(&r.d, 0.2f, 0.01f, 1.0f);
    assert_string_equal(bench_estop_cause(&r.estop), "estop on stdin line 2 (bench time 0.200 s)");
    char said[1000];
    finish(&r, said, sizeof said);

    start(&r, "0 accel 0.5\n\n0.5 accel 0.5\n0.7 acel 0.1\n1 accel 0.2\n");
    /* the tick waits for the stream: line 5 is never read, the E-stop names line 4 */
    assert_float_equal(driver_live_demand_nm(&r.d, 0.6f, 0.01f, 1.0f), 50.0f, 1e-4f);
    assert_float_equal(driver_live_demand_nm(&r.d, 0.8f, 0.01f, 1.0f), 50.0f, 1e-4f);
    assert_string_equal(bench_estop_cause(&r.estop),
                        "live input: stdin line 4: unknown command 'acel' (accel X, brake X, "
                        "release, estop)");
    finish(&r, said, sizeof said);

    start(&r, "1 accel 0.5\n0.5 accel 0.5\n");
    driver_live_demand_nm(&r.d, 0.0f, 0.01f, 1.0f);
    driver_live_demand_nm(&r.d, 1.0f, 0.01f, 1.0f);
    assert_string_equal(bench_estop_cause(&r.estop),
                        "live input: stdin line 2: time 0.5 s is before the previous line's 1 s");
    finish(&r, said, sizeof said);

    start(&r, "0 accel 0.5\naccel 0.5\n"); /* lockstep: every line timed */
    driver_live_demand_nm(&r.d, 0.0f, 0.01f, 1.0f);
    driver_live_demand_nm(&r.d, 0.5f, 0.01f, 1.0f);
    assert_non_null(
        strstr(bench_estop_cause(&r.estop), "stdin line 2: a lockstep run needs a time"));
    finish(&r, said, sizeof said);
}

static void capture_tap_lossless(void **state)
{
    (void)state;
    can_bus_t *a, *b;
    char err[300];
    assert_int_equal(can_bus_open(&a, "mem:tap", NULL, err, sizeof err), 0);
    assert_int_equal(can_bus_open(&b, "mem:tap", NULL, err, sizeof err), 0);
    char path[64];
    snprintf(path, sizeof path, "/tmp/test_driver_live_%d.log", (int)getpid());
    hil_capture_t c;
    uint64_t bench_us = 0;
    assert_int_equal(hil_capture_open(&c, path, a, &bench_us, err, sizeof err), 0);
    /* more frames than the ring holds: in lockstep the tap waits, none is lost */
    unsigned n = HIL_CAPTURE_RING_FRAMES + 5000u;
    for (unsigned i = 0; i < n; i++) {
        bench_us = i * 10u;
        can_frame_t f = {
            .id = 0x180u + (i % 4u), .dlc = 2, .data = {(uint8_t)i, (uint8_t)(i >> 8)}};
        assert_int_equal(can_bus_send(a, &f), 0);
        can_frame_t g = {.id = 0x200u, .dlc = 1, .data = {(uint8_t)i}};
        assert_int_equal(can_bus_send(b, &g), 0);
        can_frame_t r;
        assert_int_equal(can_bus_recv(a, &r), 0); /* b's frame, received by a: tapped too */
    }
    assert_int_equal(hil_capture_close(&c, err, sizeof err), 0);
    assert_int_equal(hil_capture_written(&c), 2u * n);
    assert_int_equal(c.dropped, 0);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[128], ch[32];
    unsigned k = 0;
    while (fgets(line, sizeof line, f)) {
        can_frame_t x;
        line[strcspn(line, "\n")] = '\0';
        assert_int_equal(can_capture_parse_log_line(line, &x, ch, sizeof ch, err, sizeof err), 0);
        unsigned i = k / 2;
        if (k % 2 == 0) {
            assert_int_equal(x.id, 0x180u + (i % 4u));
            assert_int_equal(x.data[0], (uint8_t)i);
        } else {
            assert_int_equal(x.id, 0x200u);
        }
        /* dated by the bench time from the capture's start */
        assert_int_equal((x.timestamp_ns - c.epoch_ns / 1000 * 1000) / 1000, (int64_t)i * 10);
        k++;
    }
    fclose(f);
    assert_int_equal(k, 2u * n);
    unlink(path);
    can_bus_close(a);
    can_bus_close(b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(parse_good_lines),     cmocka_unit_test(parse_bad_lines),
        cmocka_unit_test(stream_in_lockstep),   cmocka_unit_test(estop_line_and_bad_line),
        cmocka_unit_test(capture_tap_lossless),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
