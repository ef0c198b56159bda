/* Input edge cases of the file loaders (issue 15, defect 11): FIFOs, NUL bytes, empty INI, hex,
 * close times, memory. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "host/cli/cli.h"
#include "host/files/cycle_file.h"
#include "host/files/hev_dial_file.h"
#include "host/files/vehicle_file.h"
#include "host/util/ini_file.h"
#include "host/util/trace_csv.h"

static char err[512];

static void write_file(const char *path, const char *bytes, size_t n)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(bytes, 1, n, f), n);
    fclose(f);
}

static void temp_path(char *out, size_t len, const char *name)
{
    snprintf(out, len, "/tmp/hevlab-test-edges-%d-%s", (int)getpid(), name);
}

/* ---- a FIFO as an input file blocked forever in fopen: refused at once ---- */

typedef int (*load_fn)(const char *path);

static int load_cycle(const char *path)
{
    cycle_data_t c;
    int rc = cycle_load(path, &c, err, sizeof err);
    if (rc == 0)
        cycle_free(&c);
    return rc;
}

static int load_vehicle(const char *path)
{
    vehicle_params_t v;
    return vehicle_load(path, &v, err, sizeof err);
}

static int load_csv(const char *path)
{
    csv_table_t t;
    int rc = csv_table_read(path, &t, err, sizeof err);
    if (rc == 0)
        csv_table_free(&t);
    return rc;
}

static int load_dial(const char *path)
{
    hev_dial_t d;
    int rc = hev_dial_load(path, &d, err, sizeof err);
    if (rc == 0)
        hev_dial_free(&d);
    return rc;
}

/* In a child with a 3 s alarm: exit 0 when the loader refused the FIFO naming it. */
static void expect_fifo_refused(load_fn load, const char *what)
{
    char path[128];
    temp_path(path, sizeof path, "fifo");
    unlink(path);
    assert_int_equal(mkfifo(path, 0600), 0);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        alarm(3);
        int rc = load(path);
        _exit(rc == -1 && strstr(err, "not a regular file") && strstr(err, path) ? 0 : 1);
    }
    int status;
    waitpid(pid, &status, 0);
    unlink(path);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        fail_msg("%s: a FIFO was %s", what,
                 WIFSIGNALED(status) ? "waited on (killed by the 3 s alarm)"
                                     : "not refused as such");
}

static void fifo_inputs_are_refused(void **state)
{
    (void)state;
    expect_fifo_refused(load_cycle, "cycle");
    expect_fifo_refused(load_vehicle, "vehicle INI");
    expect_fifo_refused(load_csv, "CSV table (replay trace)");
    expect_fifo_refused(load_dial, "dial file");
}

/* ---- INI: NUL bytes, empty files, hexadecimal numbers ---- */

static void expect_vehicle_error(const char *bytes, size_t n, const char *fragment)
{
    char path[128];
    temp_path(path, sizeof path, "v.ini");
    write_file(path, bytes, n);
    err[0] = '\0';
    int rc = load_vehicle(path);
    unlink(path);
    if (rc != -1 || !strstr(err, fragment))
        fail_msg("rc %d, message '%s', wanted '%s'", rc, err, fragment);
}

static void ini_nul_empty_and_hex(void **state)
{
    (void)state;
    static const char nul_in_line[] = "[vehicle]\nmass_kg = 4\0"
                                      "00\n";
    expect_vehicle_error(nul_in_line, sizeof nul_in_line - 1, ":2: binary data (NUL byte)");
    static const char nul_only[] = "\0\0\0\0\0\0\0\0";
    expect_vehicle_error(nul_only, sizeof nul_only - 1, ":1: binary data (NUL byte)");
    expect_vehicle_error("", 0, "no key = value line");
    expect_vehicle_error("; only a comment\n\n", 18, "no key = value line");
    static const char hex[] = "[vehicle]\nmass_kg = 0x190\n";
    expect_vehicle_error(hex, sizeof hex - 1, ":2:");
}

/* ---- the shared number parser of the options: --repeat 0x10 was 16 ---- */

static void options_refuse_hex(void **state)
{
    (void)state;
    double d = -1;
    assert_false(cli_parse_double("0x10", &d));
    assert_false(cli_parse_double("0x1p3", &d));
    assert_false(cli_parse_double("inf", &d));
    assert_false(cli_parse_double("nan", &d));
    assert_false(cli_parse_double("", &d));
    assert_false(cli_parse_double("1e400", &d));
    assert_true(cli_parse_double("16", &d) && d == 16.0);
    assert_true(cli_parse_double("-2.5e-3", &d) && d == -2.5e-3);
    assert_true(cli_parse_double(".5", &d) && d == 0.5);
}

/* ---- cycle files ---- */

static void expect_cycle_error(const char *text, const char *fragment)
{
    cycle_data_t c;
    err[0] = '\0';
    int rc = cycle_parse("c.csv", text, strlen(text), &c, err, sizeof err);
    if (rc == 0)
        cycle_free(&c);
    if (rc != -1 || !strstr(err, fragment))
        fail_msg("<<%s>>: rc %d, message '%s', wanted '%s'", text, rc, err, fragment);
}

static void cycle_times_and_numbers(void **state)
{
    (void)state;
    expect_cycle_error("time_s,speed_mps\n0,0\n0x10,1\n", "c.csv:3: time '0x10' is not a number");
    expect_cycle_error("time_s,speed_mps\n0,0\n1,0x1\n", "c.csv:3: speed '0x1' is not a number");
    /* compared after float rounding, 0.100000001 came "before" 0.1 */
    expect_cycle_error("time_s,speed_mps\n0,0\n0.1,0\n0.100000001,0\n",
                       "c.csv:4: time 0.100000001 s is too close to the previous 0.1 s");
    /* near 1e6 s the float step is 0.0625 s: was "not strictly increasing" with no line */
    expect_cycle_error("time_s,speed_mps\n0,0\n999999.87,0\n999999.88,0\n",
                       "c.csv:4: time 999999.88 s is too close to the previous 999999.87 s");
    expect_cycle_error("time_s,speed_mps\n0,0\n2,1\n1.5,1\n",
                       "c.csv:4: time goes backwards (1.5 s after 2 s)");
    /* a cycle that starts at t = 100 or -100 was shifted to 0 without a word */
    expect_cycle_error("time_s,speed_mps\n100,0\n101,1\n",
                       "c.csv:2: the first sample is at t = 100 s");
    expect_cycle_error("time_s,speed_mps\n-100,0\n-99,1\n",
                       "c.csv:2: the first sample is at t = -100 s");
    /* still fine */
    cycle_data_t c;
    const char *good = "time_s,speed_mps\n0,0\n0.1,0.5\n0.2,1\n";
    assert_int_equal(cycle_parse("c.csv", good, strlen(good), &c, err, sizeof err), 0);
    assert_int_equal(c.count, 3);
    cycle_free(&c);
}

/* cycle_load allocated CYCLE_FILE_MAX_BYTES (8 MiB) for every file: with 4 MiB of address
 * space to spare a small file loads. */
static void cycle_load_allocates_what_the_file_needs(void **state)
{
    (void)state;
    char path[128];
    temp_path(path, sizeof path, "small.csv");
    const char *text = "time_s,speed_mps\n0,0\n1,1\n2,0\n";
    write_file(path, text, strlen(text));
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        long pages = 0;
        FILE *f = fopen("/proc/self/statm", "r");
        if (!f || fscanf(f, "%ld", &pages) != 1)
            _exit(2);
        fclose(f);
        rlim_t now = (rlim_t)pages * (rlim_t)sysconf(_SC_PAGESIZE);
        struct rlimit rl = {now + (4u << 20), now + (4u << 20)};
        if (setrlimit(RLIMIT_AS, &rl) != 0)
            _exit(2);
        int rc = load_cycle(path);
        if (rc != 0)
            fprintf(stderr, "cycle_load: %s\n", err);
        _exit(rc == 0 ? 0 : 1);
    }
    int status;
    waitpid(pid, &status, 0);
    unlink(path);
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(fifo_inputs_are_refused),
        cmocka_unit_test(ini_nul_empty_and_hex),
        cmocka_unit_test(options_refuse_hex),
        cmocka_unit_test(cycle_times_and_numbers),
        cmocka_unit_test(cycle_load_allocates_what_the_file_needs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
