/* Cycle loader: every accepted format, and one clear error per kind of bad input. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "host/files/cycle_file.h"

static char err[512];

static int parse(const char *text, cycle_data_t *d)
{
    err[0] = '\0';
    return cycle_parse("t.csv", text, strlen(text), d, err, sizeof err);
}

static void expect_error(const char *text, const char *fragment)
{
    cycle_data_t d;
    int rc = parse(text, &d);
    if (rc != -1 || !strstr(err, fragment)) {
        print_error("input <<%s>>: rc %d, message '%s', wanted '%s'\n", text, rc, err, fragment);
        fail();
    }
}

static void accepts_mps_mph_kmh_and_epa(void **state)
{
    (void)state;
    cycle_data_t d;
    assert_int_equal(parse("time_s,speed_mps\n0,0\n1,1.5\n2,0\n", &d), 0);
    assert_int_equal(d.count, 3);
    assert_float_equal(d.speed_mps[1], 1.5, 1e-6);
    cycle_free(&d);
    assert_int_equal(parse("time_s,speed_mph\n0,0\n1,10\n", &d), 0);
    assert_float_equal(d.speed_mps[1], 4.4704, 1e-5);
    cycle_free(&d);
    assert_int_equal(parse("time_s,speed_kmh\r\n0,0\r\n1,36\r\n", &d), 0);
    assert_float_equal(d.speed_mps[1], 10.0, 1e-5);
    cycle_free(&d);
    /* EPA schedule text: a title line, a quoted header, tab-separated data. */
    assert_int_equal(parse("UDDS.TXT Urban Dynamometer Driving Schedule\n"
                           "\"Test Time, secs\",\"Target Speed, mph\"\n0\t0.0\n1\t3.0\n2\t5.9\n",
                           &d),
                     0);
    assert_int_equal(d.count, 3);
    assert_float_equal(d.speed_mps[2], 5.9 * 0.44704, 1e-5);
    cycle_free(&d);
    /* Extra columns, comments and blank lines are fine; column order is read from the header. */
    assert_int_equal(parse("# my cycle\nspeed_mps,time_s,grade\n\n0,0,0\n2,1,0\n", &d), 0);
    assert_float_equal(d.time_s[1], 1.0, 0);
    assert_float_equal(d.speed_mps[1], 2.0, 0);
    cycle_free(&d);
}

static void rejects_each_bad_input(void **state)
{
    (void)state;
    expect_error("", "empty file");
    expect_error("time_s,speed_mps\n", "no data lines");
    expect_error("\n\n# only a comment\n", "empty file");
    expect_error("time_s,speed_mps\n0,0\n1,abc\n", "t.csv:3: speed 'abc' is not a number");
    expect_error("time_s,speed_mps\n0,0\nx1,2\n", "t.csv:3: time 'x1' is not a number");
    expect_error("time_s,speed_mps\n0,0\n1\n", "t.csv:3: missing column");
    expect_error("time_s,velocity\n0,0\n", "missing column speed_mps");
    expect_error("t,speed_mps\n0,0\n", "missing column time_s");
    expect_error("time_s,speed\n0,0\n", "does not name its unit");
    expect_error("time_s,speed_mps\n0,0\n1,1\n1,2\n", "t.csv:4: duplicate time 1 s");
    expect_error("time_s,speed_mps\n0,0\n2,1\n1,2\n", "t.csv:4: time goes backwards");
    expect_error("time_s,speed_mps\n0,0\n1,-1\n", "t.csv:3: negative speed");
    expect_error("time_s,speed_mps\n0,0\n1,nan\n", "t.csv:3: speed is not finite");
    expect_error("time_s,speed_mps\n0,0\n1,inf\n", "t.csv:3: speed is not finite");
    expect_error("time_s,speed_mps\n0,0\n1,11\n", "t.csv:3: acceleration 11.00 m/s^2 beyond");
    expect_error("time_s,speed_mps\n0,0\n", "fewer than 2 samples");
    expect_error("0,0\n1,1\n", "no header line");
    expect_error("time_s,speed_mps\n0,0\n1,1e999\n", "speed '1e999' is not a number");
    char longline[400];
    memset(longline, '1', sizeof longline - 1);
    longline[sizeof longline - 1] = '\0';
    char text[600];
    snprintf(text, sizeof text, "time_s,speed_mps\n0,0\n%s\n", longline);
    expect_error(text, "t.csv:3: line longer than 256 characters");
    cycle_data_t d;
    const char nul[] = "time_s,speed_mps\n0,0\n1,\0\n";
    assert_int_equal(cycle_parse("t.csv", nul, sizeof nul - 1, &d, err, sizeof err), -1);
    assert_non_null(strstr(err, "NUL"));
}

static void size_limit_and_missing_file(void **state)
{
    (void)state;
    cycle_data_t d;
    /* Over the size limit: refused before parsing. */
    size_t big = CYCLE_FILE_MAX_BYTES + 10;
    char *buf = malloc(big);
    assert_non_null(buf);
    memset(buf, '\n', big);
    assert_int_equal(cycle_parse("big.csv", buf, big, &d, err, sizeof err), -1);
    assert_non_null(strstr(err, "limit"));
    char path[] = "/tmp/hevlab_cycle_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    assert_int_equal(write(fd, buf, big), (ssize_t)big);
    close(fd);
    assert_int_equal(cycle_load(path, &d, err, sizeof err), -1);
    assert_non_null(strstr(err, "limit"));
    unlink(path);
    free(buf);
    assert_int_equal(cycle_load("/nonexistent/x.csv", &d, err, sizeof err), -1);
    assert_non_null(strstr(err, "cannot open"));
    assert_int_equal(cycle_load("notacycle", &d, err, sizeof err), -1);
    assert_non_null(strstr(err, "unknown cycle"));
}

static void random_garbage_never_crashes(void **state)
{
    (void)state;
    /* A deterministic fuzz pass: mutated valid files and random bytes; the loader must return
     * 0 or -1 with a message, never crash (run under ASan/valgrind in CI for memory errors). */
    const char base[] = "time_s,speed_mps\n0,0\n1,1.2\n2,2.5\n3,1\n4,0\n";
    uint32_t x = 12345;
    for (int iter = 0; iter < 3000; iter++) {
        char text[128];
        size_t n = sizeof base - 1;
        memcpy(text, base, n);
        int flips = 1 + iter % 4;
        for (int k = 0; k < flips; k++) {
            x = x * 1664525u + 1013904223u;
            text[(x >> 8) % n] = (char)(x >> 24);
        }
        cycle_data_t d;
        err[0] = '\0';
        int rc = cycle_parse("fuzz", text, n, &d, err, sizeof err);
        if (rc == 0)
            cycle_free(&d);
        else
            assert_true(err[0] != '\0');
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(accepts_mps_mph_kmh_and_epa),
        cmocka_unit_test(rejects_each_bad_input),
        cmocka_unit_test(size_limit_and_missing_file),
        cmocka_unit_test(random_garbage_never_crashes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
