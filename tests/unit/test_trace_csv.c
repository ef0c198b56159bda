/* host/util/trace_csv: a last line without its newline is not read (a writer killed between pages
 * of a write() leaves one, cut anywhere, even inside a number that still parses), with its line
 * number for the caller's note; comments and blank lines at the end are not rows to lose. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "host/util/trace_csv.h"

static char path[128], err[512], note[512];

static int read_text(const char *text, csv_table_t *t)
{
    snprintf(path, sizeof path, "/tmp/trace-csv-ut-%d.csv", (int)getpid());
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
    err[0] = '\0';
    int rc = csv_table_read(path, t, err, sizeof err);
    unlink(path);
    return rc;
}

static void cut_last_row_is_not_read(void **state)
{
    (void)state;
    csv_table_t t;
    /* "3,3.7" parses, but it is "3,3.75\n" cut by a kill */
    assert_int_equal(read_text("# a trace\ntime_s,x\n0,1\n1,2\n2,3\n3,3.7", &t), 0);
    assert_int_equal(t.rows, 3);
    assert_int_equal(t.cut_line, 6);
    assert_true(csv_table_at(&t, 2, 1) == 3.0);
    assert_int_equal(csv_table_cut_note(&t, path, note, sizeof note), 1);
    assert_non_null(strstr(note, ":6: the last line has no newline"));
    assert_non_null(strstr(note, path));
    csv_table_free(&t);
    /* a fragment that does not parse is not an error either: the rows before it are whole */
    assert_int_equal(read_text("time_s,x\n0,1\n1,2\n2,", &t), 0);
    assert_int_equal(t.rows, 2);
    assert_int_equal(t.cut_line, 4);
    csv_table_free(&t);
}

static void whole_files_are_read_whole(void **state)
{
    (void)state;
    csv_table_t t;
    assert_int_equal(read_text("time_s,x\n0,1\n1,2\n2,3\n", &t), 0);
    assert_int_equal(t.rows, 3);
    assert_int_equal(t.cut_line, 0);
    assert_int_equal(csv_table_cut_note(&t, path, note, sizeof note), 0);
    csv_table_free(&t);
    /* a comment or CRLF blank at the end without a newline loses no row */
    assert_int_equal(read_text("time_s,x\r\n0,1\r\n1,2\r\n# end", &t), 0);
    assert_int_equal(t.rows, 2);
    assert_int_equal(t.cut_line, 0);
    csv_table_free(&t);
}

static void too_few_whole_rows_says_why(void **state)
{
    (void)state;
    csv_table_t t;
    assert_int_equal(read_text("time_s,x\n0,1\n1,2", &t), -1);
    assert_non_null(strstr(err, "fewer than 2 data rows (the last line has no newline"));
    assert_null(t.data);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(cut_last_row_is_not_read),
        cmocka_unit_test(whole_files_are_read_whole),
        cmocka_unit_test(too_few_whole_rows_says_why),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
