/* host/files/csv_reader's file buffer: it grows with the file instead of taking
 * CSV_MAX_FILE_BYTES (8 MiB) for every one (found by fuzz_csv_reader's rate: 9 files/s under
 * ASan), reads files across its growth steps whole, and still refuses one byte over the limit. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cmocka.h>

#include "host/files/csv_reader.h"

static char path[128], err[512];

static void write_rows(size_t rows, size_t pad)
{
    snprintf(path, sizeof path, "/tmp/csv-reader-ut-%d.csv", (int)getpid());
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs("name,value\n", f);
    for (size_t i = 0; i < rows; i++)
        fprintf(f, "row%zu,%*zu\n", i, (int)pad, i);
    assert_int_equal(fclose(f), 0);
}

/* With 4 MiB of address space to spare a small file loads (the 8 MiB buffer did not fit). */
static void small_file_needs_little_memory(void **state)
{
    (void)state;
    write_rows(3, 1);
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
        csv_table_t t;
        int rc = csv_read(path, &t, err, sizeof err);
        if (rc != 0)
            fprintf(stderr, "csv_read: %s\n", err);
        else
            csv_free(&t);
        _exit(rc == 0 ? 0 : 1);
    }
    int status;
    waitpid(pid, &status, 0);
    unlink(path);
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 0);
}

/* 600 kB: read through several growth steps, every record whole and in order. */
static void large_file_read_whole(void **state)
{
    (void)state;
    write_rows(15000, 30);
    csv_table_t t;
    int rc = csv_read(path, &t, err, sizeof err);
    unlink(path);
    if (rc != 0)
        fail_msg("%s", err);
    assert_int_equal(t.count, 15001);
    char want[64];
    for (size_t i = 0; i < 15000; i += 1499) {
        snprintf(want, sizeof want, "row%zu", i);
        assert_string_equal(t.records[i + 1].fields[0].text, want);
        assert_int_equal(strtol(t.records[i + 1].fields[1].text, NULL, 10), (long)i);
        assert_int_equal(t.records[i + 1].line, (int)i + 2);
    }
    csv_free(&t);
}

/* Exactly the limit is read; one byte more is refused. */
static void the_limit_holds(void **state)
{
    (void)state;
    snprintf(path, sizeof path, "/tmp/csv-reader-ut-%d.csv", (int)getpid());
    for (int extra = 0; extra <= 1; extra++) {
        FILE *f = fopen(path, "w");
        assert_non_null(f);
        size_t total = CSV_MAX_FILE_BYTES + (size_t)extra, n = 0;
        char line[1001]; /* 1,000 bytes a record: within the reader's 20,000 records */
        memset(line, 'x', 997);
        memcpy(line + 997, ",1\n", 4);
        fputs("a,b\n", f);
        n = 4;
        while (n + 1000 <= total) {
            fputs(line, f);
            n += 1000;
        }
        for (; n + 1 < total; n++) /* pad the last record's field, then end it */
            fputc('y', f);
        fputc('\n', f);
        assert_int_equal(fclose(f), 0);
        csv_table_t t;
        int rc = csv_read(path, &t, err, sizeof err);
        if (extra == 0) {
            if (rc != 0)
                fail_msg("at the limit: %s", err);
            csv_free(&t);
        } else {
            assert_int_equal(rc, -1);
            assert_non_null(strstr(err, "larger than 8388608 bytes"));
        }
    }
    unlink(path);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(small_file_needs_little_memory),
        cmocka_unit_test(large_file_read_whole),
        cmocka_unit_test(the_limit_holds),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
